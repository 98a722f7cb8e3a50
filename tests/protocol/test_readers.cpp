// The readers of what ovallab writes: the one CSV reader, the checked series reader, a run
// directory's completeness, and the last hole of the scene reader (issue 17). Each bad input is refused naming the
// file, the line and what is wrong.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../common/test_files.h"
#include "ovallab/engine/error.h"
#include "ovallab/protocol/compare.h"
#include "ovallab/files/csv.h"
#include "ovallab/protocol/run.h"
#include "ovallab/files/run_files.h"
#include "ovallab/protocol/schema.h"

namespace ovallab {
namespace {

namespace fs = std::filesystem;
using test::slurp;

std::string error_of(const std::function<void()>& f) { return test::error_of<Error>(f); }

fs::path scratch(const std::string& name) { return test::scratch_dir("readers", name); }


// the tiny scene run to its end, once per process
const fs::path& tiny_run() {
  static const fs::path d = [] {
    const fs::path r = scratch("tiny") / "run";
    Run run(load_scene(OVALLAB_TESTDATA "/tiny.toml"), r.string());
    while (!run.done()) run.step();
    run.finish();
    return r;
  }();
  return d;
}

// the series with one cell of one row replaced (row 1 the first after the header, column by name)
std::string with_cell(const std::string& series, int row, const std::string& column, const std::string& value) {
  std::stringstream in(series);
  std::string line, out;
  std::vector<std::string> header;
  for (int k = 0; std::getline(in, line); ++k) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (line.back() == ',') cells.push_back("");
    if (k == 0) header = cells;
    if (k == row)
      for (std::size_t c = 0; c < header.size(); ++c)
        if (header[c] == column) cells[c] = value;
    for (std::size_t c = 0; c < cells.size(); ++c) out += (c ? "," : "") + cells[c];
    out += "\n";
  }
  return out;
}

// Every damage the commands met (issue 17, item 10) is refused by the one series reader, with the
// file, the line and the cause; before, NaN and inf were read, stage 4294967297 wrapped to 1,
// phase "sideways" and steps out of order passed, and a row of stage 6 of a 2-stage run reached
// the figures' stage table.
TEST(SeriesReader, RefusesEveryDamageByName) {
  const std::string good = slurp(tiny_run() / "series.csv");
  const Scene scene = load_scene((tiny_run() / "scene.toml").string());
  SeriesCheck check;
  check.scene = &scene;
  const std::string path = "run/series.csv";
  EXPECT_EQ(error_of([&] { parse_series(good, path, check); }), "");
  std::string swapped = good;
  {
    const auto a = swapped.find('\n') + 1, b = swapped.find('\n', a) + 1, c = swapped.find('\n', b) + 1;
    swapped = swapped.substr(0, a) + swapped.substr(b, c - b) + swapped.substr(a, b - a) + swapped.substr(c);
  }
  const std::vector<std::pair<std::string, std::string>> cases = {
      {with_cell(good, 3, "q_over_p", "nan"), "series.csv:4: column 'q_over_p' = 'nan' is not a finite number"},
      {with_cell(good, 3, "Z", "inf"), "series.csv:4: column 'Z' = 'inf' is not a finite number"},
      {with_cell(good, 3, "stage", "4294967297"), "series.csv:4: column 'stage' = '4294967297' is not a whole number"},
      {with_cell(good, 3, "stage", "-99999"), "series.csv:4: column 'stage' = '-99999' is not a whole number"},
      {with_cell(good, 3, "stage", "6"), "series.csv:4: column 'stage' = 6, but the run's scene has 2 stages"},
      {with_cell(good, 3, "cycle", "2147483647"), "series.csv:4: cycle 2147483647 with phase ''"},
      {with_cell(good, 3, "phase", "sideways"), "series.csv:4: column 'phase' = 'sideways' is not a phase"},
      {with_cell(good, 3, "step", "1"), "series.csv:4: step 1 after step"},
      {swapped, "series.csv:3: step"},
      {with_cell(good, 3, "eps_1", "0.1x"), "series.csv:4: column 'eps_1' = '0.1x' is not a finite number"},
      {with_cell(good, 3, "eps_1", ""), "series.csv:4: column 'eps_1' = '' is not a finite number"},
      {good.substr(0, good.find('\n') + 1) + "1,2,3\n", "series.csv:2: 3 values where the header has"},
      {"step,time\n", "series.csv:1: not the series header of this ovallab version: column 2 is 'time'"},
      {std::string("step\0,x\n", 8), "series.csv is not a text file (a NUL byte"},
      {"", "series.csv is empty"},
      {good.substr(0, good.find('\n') + 1) + "\n", "series.csv:2: an empty line"},
  };
  for (const auto& [text, want] : cases) {
    const std::string m = error_of([&] { parse_series(text, path, check); });
    EXPECT_NE(m.find(want), std::string::npos) << "want: " << want << "\ngot: " << m;
  }
  // a row of the shear with the cycles the shear does not have
  const auto last_shear_row = static_cast<int>(read_series_file((tiny_run() / "series.csv").string()).size());
  const std::string m = error_of([&] { parse_series(with_cell(good, last_shear_row, "cycle", "5"), path, check); });
  EXPECT_NE(m.find("a cyclic_shear stage of 1 cycle"), std::string::npos) << m;
}

// A series cut mid-row is read up to its last whole row and said to be cut; a run directory says
// whether the run is complete, and why not: before, a series cut at 99 % was compared as whole.
TEST(SeriesReader, ACutOrUnfinishedRunIsNamedIncomplete) {
  const std::string good = slurp(tiny_run() / "series.csv");
  const SeriesFile cut = parse_series(good.substr(0, good.size() * 99 / 100), "s.csv");
  EXPECT_TRUE(cut.cut);
  EXPECT_GT(cut.rows.size(), 10u);
  EXPECT_TRUE(read_run_files(tiny_run().string()).complete);
  const fs::path d = scratch("cut") / "run";
  fs::copy(tiny_run(), d, fs::copy_options::recursive);
  std::ofstream(d / "series.csv") << good.substr(0, good.size() * 99 / 100);
  RunFiles f = read_run_files(d.string());
  EXPECT_FALSE(f.complete);
  EXPECT_NE(f.incomplete.find("partial row"), std::string::npos) << f.incomplete;
  // cut at a whole row: the manifest's last step is not reached
  std::ofstream(d / "series.csv") << good.substr(0, good.rfind('\n', good.size() - 2) + 1);
  f = read_run_files(d.string());
  EXPECT_FALSE(f.complete);
  EXPECT_NE(f.incomplete.find("series.csv cut short"), std::string::npos) << f.incomplete;
  // and compared as such: no partial half cycle's last row is taken for a reversal
  const auto full = read_series_file((tiny_run() / "series.csv").string());
  const CurveErrors e = compare_shear(full, f.series, 1, true, false);
  EXPECT_EQ(e.half_cycles, 2);
  EXPECT_EQ(e.reversals, 1);
}

TEST(Csv, QuotedCellsAndCheckedNumbers) {
  const CsvTable t = parse_csv("run,cost\n\"a, \"\"b\"\"\",1.5\nc,2\n", "t.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.text(0, 0), "a, \"b\"");
  EXPECT_EQ(t.number(1, t.col("cost")), 2.0);
  EXPECT_NE(error_of([&] { t.number(0, 0); }).find("t.csv:2: column 'run' = 'a, \"b\"' is not a finite number"), std::string::npos);
  EXPECT_NE(error_of([&] { t.col("Z"); }).find("no column 'Z'"), std::string::npos);
  EXPECT_NE(error_of([&] { t.integer(0, 1, 0, 10); }).find("is not a whole number in 0 .. 10"), std::string::npos);
  EXPECT_EQ(csv_field("a, \"b\""), "\"a, \"\"b\"\"\"");
  EXPECT_EQ(parse_csv(csv_field("x\ny") + "\n1\n", "u.csv").header[0], "x y");  // a row is one line
  EXPECT_NE(error_of([&] { parse_csv("a\n\"b\n", "q.csv"); }).find("q.csv:2: a quote is not closed"), std::string::npos);
  EXPECT_NE(error_of([] { read_csv(fs::temp_directory_path().string()); }).find("is not a file but a directory"),
            std::string::npos);
}

// a scene name with a NUL or a newline passed info, then run wrote a scene.toml it could not read
TEST(SceneText, ControlCharactersAreRefusedAndNeverWritten) {
  const std::string stages = "[[stage]]\ntype = \"compression\"\n";
  for (const char* name : {"a\\u0000b", "a\\nb", "tab\\there"}) {
    const std::string m = error_of([&] { parse_scene(std::string("name = \"") + name + "\"\n" + stages, "n.toml"); });
    EXPECT_NE(m.find("n.toml:1: key 'name' holds a control character"), std::string::npos) << name << ": " << m;
  }
  EXPECT_EQ(schema::toml_literal(std::string("a\nb")), "\"a\\u000ab\"");  // and a value written reads back
}

}  // namespace
}  // namespace ovallab
