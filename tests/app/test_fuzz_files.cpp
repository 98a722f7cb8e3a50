// Fuzz of each file a command reads that users and other programs write (issue 17): sweep files
// for `sweep`, series.csv for `compare` and `figure`, trade.csv for `trade-plot`. Every mutation
// is refused with a message naming the file (exit 1), or accepted and run (exit 0, its output
// written); never a crash, never exit 0 on a mutation that makes the file unreadable (NaN, a
// ragged row, an unknown key, ...). Fixed seeds: the same mutations every time. The counts are
// printed: mutations, refused, accepted.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <random>
#include <sstream>

#include "../common/test_files.h"
#include "run_binary.h"

namespace {

namespace fs = std::filesystem;
using namespace ovallab::test;

fs::path fresh(const std::string& name) { return scratch_dir("fuzz", name); }

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}
std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// One mutation of a table: byte-level damage, or a cell replaced by a token; `unreadable` says
// whether the mutation certainly makes the file one that must be refused
struct Mutation {
  std::string text, what;
  bool unreadable = false;
};

// a CSV file's cells: `numeric` tells which columns hold numbers (from the header)
Mutation mutate_table(const std::string& base, std::mt19937_64& rng, const std::function<bool(const std::string&)>& numeric) {
  static const char* tokens[] = {"nan", "inf", "-inf", "1e999", "x", "", "-1", "0", "4294967297", "2147483647", "1e-300",
                                 "sideways", "loading", "unloading", "\"q\"", "-0", "7"};
  static const std::string alphabet = ",.-+e0123456789\n\"nai x";
  std::vector<std::string> lines = lines_of(base);
  const std::vector<std::string> header = [&] {
    std::vector<std::string> h;
    std::stringstream ss(lines[0]);
    for (std::string c; std::getline(ss, c, ',');) h.push_back(c);
    return h;
  }();
  Mutation m;
  const std::size_t data = lines.size() - 1;
  const std::size_t row = 1 + rng() % data;
  switch (rng() % 8) {
    case 0:
    case 1: {  // a cell replaced by a token
      std::vector<std::string> cells;
      std::stringstream ss(lines[row]);
      for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
      if (lines[row].back() == ',') cells.push_back("");
      const std::size_t c = rng() % std::min(cells.size(), header.size());
      const std::string t = tokens[rng() % (sizeof tokens / sizeof *tokens)];
      m.what = "row " + std::to_string(row) + " " + header[c] + " = '" + t + "'";
      // a numeric cell that is no finite number (quoted names, e.g. "q", are text in trade.csv)
      const bool bad_number = t == "nan" || t == "inf" || t == "-inf" || t == "1e999" || t == "x" || t == "" ||
                              t == "sideways" || t == "loading" || t == "unloading" || t == "\"q\"";
      m.unreadable = numeric(header[c]) && bad_number;
      cells[c] = t;
      std::string l;
      for (std::size_t k = 0; k < cells.size(); ++k) l += (k ? "," : "") + cells[k];
      lines[row] = l;
      m.text = join(lines);
      break;
    }
    case 2:  // a row with a cell fewer
      m.what = "row " + std::to_string(row) + " a cell fewer";
      lines[row] = lines[row].substr(0, lines[row].rfind(','));
      m.unreadable = true;
      m.text = join(lines);
      break;
    case 3:  // a NUL byte
      m.text = join(lines);
      m.text.insert(rng() % m.text.size(), 1, '\0');
      m.what = "a NUL byte";
      m.unreadable = true;
      break;
    case 4:  // a line deleted (the header too, sometimes)
      m.what = "line " + std::to_string(row % 3 == 0 ? 0 : row) + " deleted";
      lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(row % 3 == 0 ? 0 : row));
      m.unreadable = row % 3 == 0;
      m.text = join(lines);
      break;
    case 5:  // cut anywhere
      m.text = join(lines).substr(0, rng() % join(lines).size());
      m.what = "cut at byte " + std::to_string(m.text.size());
      break;
    default: {  // bytes changed, inserted or erased
      m.text = join(lines);
      for (int k = 0, n = 1 + static_cast<int>(rng() % 3); k < n && !m.text.empty(); ++k) {
        const std::size_t at = rng() % m.text.size();
        switch (rng() % 3) {
          case 0: m.text[at] = alphabet[rng() % alphabet.size()]; break;
          case 1: m.text.insert(at, 1, alphabet[rng() % alphabet.size()]); break;
          default: m.text.erase(at, 1 + rng() % 6); break;
        }
      }
      m.what = "bytes";
    }
  }
  return m;
}

struct Counts {
  int mutations = 0, refused = 0, accepted = 0;
};

// the outcome of one mutation: refused naming the file, or accepted; anything else fails
void judge(const Output& o, const Mutation& m, const std::string& file, const std::string& command, Counts& n,
           const std::function<void()>& accepted_check) {
  ++n.mutations;
  ASSERT_GE(o.code, 0) << command << " crashed on " << m.what << ":\n" << o.text;
  if (o.code == 0) {
    EXPECT_FALSE(m.unreadable) << command << " exit 0 on an unreadable file (" << m.what << "):\n" << o.text;
    accepted_check();
    ++n.accepted;
    return;
  }
  EXPECT_EQ(o.code, 1) << command << " on " << m.what << ":\n" << o.text;
  EXPECT_NE(o.text.find(file), std::string::npos) << command << " refused " << m.what << " without naming " << file << ":\n" << o.text;
  EXPECT_NE(o.text.find(": error: "), std::string::npos) << o.text;
  ++n.refused;
}

const fs::path& finished_run() {
  static const fs::path d = [] {
    const fs::path r = fresh("run") / "run";
    EXPECT_EQ(capture(bin() + " run " + tiny() + " --out " + r.string() + " --no-figures --quiet").code, 0);
    return r;
  }();
  return d;
}

bool series_numeric(const std::string& column) { return column != "phase"; }

// series.csv of run B for compare, and of the run for figure
TEST(FuzzFiles, SeriesForCompareAndFigure) {
  const fs::path d = fresh("series") / "b";
  fs::copy(finished_run(), d, fs::copy_options::recursive);
  const std::string good = slurp(finished_run() / "series.csv");
  std::mt19937_64 rng(17);
  Counts compare, figure;
  Counts info;
  for (int trial = 0; trial < 300; ++trial) {
    const Mutation m = mutate_table(good, rng, series_numeric);
    spit(d / "series.csv", m.text);
    const std::string cmd = trial % 4 == 3 ? "figure" : trial % 4 == 2 ? "info" : "compare";
    const std::string args = cmd == "figure" ? " figure " + d.string() + " --out " + (d / "f.png").string() + " --width 64 --height 48"
                             : cmd == "info" ? " info " + d.string()
                                             : " compare " + finished_run().string() + " " + d.string();
    const Output o = capture(bin() + args);
    judge(o, m, "series.csv", cmd, cmd == "figure" ? figure : cmd == "info" ? info : compare, [&] {
      if (cmd == "info") {
        EXPECT_NE(o.text.find("fabric of the last snapshot"), std::string::npos) << o.text;
        EXPECT_EQ(o.text.find("nan"), std::string::npos) << m.what << ": " << o.text;
      } else if (cmd == "compare") {
        EXPECT_NE(o.text.find("RMS"), std::string::npos) << o.text;
        EXPECT_EQ(o.text.find("nan"), std::string::npos) << m.what << ": " << o.text;
        EXPECT_EQ(o.text.find("inf"), std::string::npos) << m.what << ": " << o.text;
      } else if (OVALLAB_HAS_RENDER) {
        EXPECT_TRUE(fs::exists(d / "f.png")) << o.text;
      }
    });
    fs::remove(d / "f.png");
  }
  std::printf("series.csv for compare: %d mutations, %d refused, %d accepted\n", compare.mutations, compare.refused, compare.accepted);
  std::printf("series.csv for figure: %d mutations, %d refused, %d accepted\n", figure.mutations, figure.refused, figure.accepted);
  std::printf("series.csv for info: %d mutations, %d refused, %d accepted\n", info.mutations, info.refused, info.accepted);
  EXPECT_GT(compare.refused, 60);
  EXPECT_GT(compare.accepted, 10);
}

// a snapshot's files as info RUN_DIR and figure --kind rose read them (issue 18's fabric
// readers): contacts.csv, particles.csv and cell.json of the run's last snapshot
const fs::path& last_snapshot_of(const fs::path& run) {
  static const fs::path s = [&] {
    fs::path last;
    for (const auto& e : fs::directory_iterator(run / "snapshots"))
      if (last.empty() || std::stoll(e.path().filename().string()) > std::stoll(last.filename().string())) last = e.path();
    return last;
  }();
  return s;
}

// cell.json: a value replaced by one of another type or range, a line deleted, bytes damaged.
// The keys the readers take (H_m, step, time_s, stage, phase, cycle) refuse every value that
// is not theirs; the others (material, stress) are not read.
Mutation mutate_cell(const std::string& base, std::mt19937_64& rng) {
  static const char* tokens[] = {"-1", "1.5", "\"x\"", "null", "true", "[]", "0", "nan", "18446744073709551616", "1e300", "2"};
  std::vector<std::string> lines = lines_of(base);
  Mutation m;
  const std::size_t at = 1 + rng() % (lines.size() - 2);
  std::string& line = lines[at];
  const std::size_t colon = line.find("\": ");
  const std::size_t open = line.find_first_not_of(' ');
  // the key of the line; an H_m entry is a number on its own line, before the line "  ],"
  std::string key = colon != std::string::npos ? line.substr(open + 1, colon - open - 1) : "";
  const auto h_end = std::find(lines.begin(), lines.end(), "  ],") - lines.begin();
  if (colon == std::string::npos && static_cast<std::ptrdiff_t>(at) < h_end && line.find_first_of("[]") == std::string::npos)
    key = "H_m";
  const bool value_line = !key.empty() && line.back() != '{' && line.back() != '[';
  switch (value_line ? rng() % 4 : 3) {
    case 0:
    case 1: {
      const std::string t = tokens[rng() % (sizeof tokens / sizeof *tokens)];
      const bool comma = line.back() == ',';
      line = (colon != std::string::npos ? line.substr(0, colon + 3) : line.substr(0, open)) + t + (comma ? "," : "");
      m.what = key + " = " + t;
      const bool whole = key == "step" || key == "cycle", number = key == "H_m" || key == "time_s", text = key == "stage" || key == "phase";
      m.unreadable = t == "nan" ||  // not JSON
                     (whole && t != "0" && t != "2") || (number && (t == "\"x\"" || t == "null" || t == "true" || t == "[]")) ||
                     (key == "time_s" && t == "-1") || (text && t != "\"x\"") || (key == "phase" && t == "\"x\"");
      m.text = join(lines);
      break;
    }
    case 2:
      m.what = "line " + std::to_string(at + 1) + " deleted";
      lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(at));
      m.text = join(lines);
      break;
    default: {
      m.text = join(lines);
      for (int k = 0, n = 1 + static_cast<int>(rng() % 3); k < n; ++k) {
        const std::size_t p = rng() % m.text.size();
        if (rng() % 2) m.text.erase(p, 1 + rng() % 4);
        else m.text.insert(p, 1, "{}[],:\"0-e. x"[rng() % 13]);
      }
      m.what = "bytes";
    }
  }
  return m;
}

TEST(FuzzFiles, SnapshotFilesForInfoAndRose) {
  const fs::path d = fresh("snapshot") / "run";
  fs::copy(finished_run(), d, fs::copy_options::recursive);
  const fs::path snap = d / "snapshots" / last_snapshot_of(finished_run()).filename();
  std::mt19937_64 rng(18);
  for (const std::string file : {"contacts.csv", "particles.csv", "cell.json"}) {
    const std::string good = slurp(snap / file);
    Counts info, rose;
    for (int trial = 0; trial < 120; ++trial) {
      const Mutation m = file == "cell.json" ? mutate_cell(good, rng) : mutate_table(good, rng, [](const std::string&) { return true; });
      spit(snap / file, m.text);
      // the last snapshot is the end of the shear's one cycle: its second reversal
      const bool draw = trial % 4 == 3 && OVALLAB_HAS_RENDER;
      const std::string args = draw ? " figure " + d.string() + " --kind rose --at 2 --width 64 --height 48 --out " + (d / "r.png").string()
                                    : " info " + d.string();
      const Output o = capture(bin() + args);
      judge(o, m, file, draw ? "figure --kind rose" : "info", draw ? rose : info, [&] {
        if (draw) {
          EXPECT_TRUE(fs::exists(d / "r.png")) << o.text;
        } else {
          EXPECT_NE(o.text.find("fabric of the last snapshot"), std::string::npos) << o.text;
          EXPECT_EQ(o.text.find("nan"), std::string::npos) << m.what << ": " << o.text;
        }
      });
      fs::remove(d / "r.png");
    }
    spit(snap / file, good);
    std::printf("%s for info: %d mutations, %d refused, %d accepted\n", file.c_str(), info.mutations, info.refused, info.accepted);
    std::printf("%s for figure --kind rose: %d mutations, %d refused, %d accepted\n", file.c_str(), rose.mutations, rose.refused,
                rose.accepted);
    EXPECT_GT(info.refused, 20) << file;
    EXPECT_GT(info.accepted, 5) << file;
  }
}

bool trade_numeric(const std::string& column) { return column == "cost_s" || column == "qp_rms" || column == "Z_rms"; }

TEST(FuzzFiles, TradeTableForTradePlot) {
  if (!OVALLAB_HAS_RENDER) GTEST_SKIP() << "built without the renderer: trade-plot draws nothing";
  const fs::path d = fresh("trade");
  const std::string good =
      "run,kind,key,value,cost_s,qp_rms,Z_rms,verdict\nreference,reference,,,10.2,0,0,\n\"noise floor\",noise floor,,,9.8,0.0013,0.007,\n"
      "seed 4,seed,seed,4,11,0.0072,0.0197,\n\"stage.2.strain_increment=1e-6\",shear variant,stage.2.strain_increment,1e-6,4.1,"
      "0.0045,0.0198,within the seed scatter\n";
  std::mt19937_64 rng(21);
  Counts n;
  for (int trial = 0; trial < 90; ++trial) {
    Mutation m = mutate_table(good, rng, trade_numeric);
    // a cost must be a positive time, an error at least 0
    if (m.what.find("cost_s = '0'") != std::string::npos || m.what.find("cost_s = '-1'") != std::string::npos ||
        m.what.find("_rms = '-1'") != std::string::npos)
      m.unreadable = true;
    spit(d / "trade.csv", m.text);
    const Output o = capture(bin() + " trade-plot " + d.string());
    judge(o, m, "trade.csv", "trade-plot", n, [&] { EXPECT_TRUE(fs::exists(d / "trade.png")) << o.text; });
    fs::remove(d / "trade.png");
  }
  std::printf("trade.csv for trade-plot: %d mutations, %d refused, %d accepted\n", n.mutations, n.refused, n.accepted);
  EXPECT_GT(n.refused, 30);
  EXPECT_GT(n.accepted, 5);
}

// a sweep file: TOML damage, keys misspelt, values of other types and ranges, keys added
TEST(FuzzFiles, SweepFiles) {
  const fs::path d = fresh("sweep");
  const std::string good = "scene = \"" + tiny() + "\"\n[grid]\n\"sample.aspect_ratio\" = [1.25, 1.43]\nseed = [1, 2]\n"
                           "[run]\nthreads = 1\njobs = 2\n[slurm]\npartition = \"debug\"\naccount = \"lab\"\ntime_factor = 2.0\n";
  static const char* values[] = {"\"4\"", "2.5", "-1", "nan", "inf", "3", "true", "[1]", "{}", "\"debug; touch X #\"",
                                 "\"a b\"", "0", "1e9", "[]", "\"\"", "[1.3, \"x\"]", "\"../x\"", "2", "4", "1.5", "[1.3, 1.5]",
                                 "[5]", "[1.3]", "\"gpu\"", "\"lab-2\""};
  static const std::string alphabet = " =[]{}\"'#.,\n-+e0123456789abcdefghijklmnopqrstuvwxyz_\\";
  std::mt19937_64 rng(9);
  Counts n;
  for (int trial = 0; trial < 110; ++trial) {
    std::vector<std::string> lines = lines_of(good);
    Mutation m;
    // the lines with a key (the scene's path is kept: a new one only says "cannot open")
    std::vector<std::size_t> keyed;
    for (std::size_t k = 1; k < lines.size(); ++k)
      if (lines[k].find(" = ") != std::string::npos) keyed.push_back(k);
    const std::size_t at = keyed[rng() % keyed.size()];
    const std::string key = lines[at].substr(0, lines[at].find(" = "));
    switch (rng() % 6) {
      case 5:  // a comment, a blank line: nothing for the reader
        lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(at), rng() % 2 ? "# a note" : "");
        m.what = "a comment or blank line";
        m.text = join(lines);
        break;
      case 0:
      case 1:  // a value of another type or range
        m.what = key + " = " + values[rng() % (sizeof values / sizeof *values)];
        lines[at] = m.what;
        m.text = join(lines);
        break;
      case 2:  // a key misspelt: one letter dropped
        lines[at].erase(rng() % key.size(), 1);
        m.what = "misspelt: " + lines[at];
        m.unreadable = true;  // an unknown key (or broken TOML: a quote dropped)
        m.text = join(lines);
        break;
      case 3:  // a key added where it is not known
        lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(at) + 1, "extra_key = 1");
        m.what = "extra_key after line " + std::to_string(at + 1);
        m.unreadable = true;
        m.text = join(lines);
        break;
      default: {  // TOML damage
        m.text = join(lines);
        for (int k = 0, c = 1 + static_cast<int>(rng() % 3); k < c && !m.text.empty(); ++k) {
          const std::size_t p = m.text.find('\n') + 1 + rng() % (m.text.size() - m.text.find('\n') - 1);
          switch (rng() % 3) {
            case 0: m.text[p] = alphabet[rng() % alphabet.size()]; break;
            case 1: m.text.insert(p, 1, alphabet[rng() % alphabet.size()]); break;
            default: m.text.erase(p, 1 + rng() % 6); break;
          }
        }
        m.what = "bytes";
      }
    }
    if (m.what.find("\"debug; touch X #\"") != std::string::npos || m.what.find("\"a b\"") != std::string::npos)
      m.unreadable = key == "partition" || key == "account";  // not a plain name
    spit(d / "sweep.toml", m.text);
    fs::remove_all(d / "s");
    const Output o = capture(bin() + " sweep " + (d / "sweep.toml").string() + " --out " + (d / "s").string() + " --run none");
    judge(o, m, "sweep.toml", "sweep", n, [&] {
      for (const char* f : {"points.csv", "Snakefile", "config.yaml", "slurm_array.sh"})
        EXPECT_TRUE(fs::exists(d / "s" / f)) << f << " after " << m.what;
      EXPECT_EQ(capture("bash -n " + (d / "s/slurm_array.sh").string()).code, 0) << m.what;
    });
    if (o.code != 0) {
      EXPECT_FALSE(fs::exists(d / "s")) << "a refused sweep wrote " << d / "s" << " (" << m.what << ")";
    }
  }
  std::printf("sweep files: %d mutations, %d refused, %d accepted\n", n.mutations, n.refused, n.accepted);
  EXPECT_GT(n.refused, 50);
  EXPECT_GT(n.accepted, 10);
}

}  // namespace
