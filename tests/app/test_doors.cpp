// Every door of the ovallab binary as strong as `run` (issue 17): each reproducer of the issue
// refused or fixed, as a user meets it, and one test that tries every command against a finished
// run, a sweep and a trade: nothing written outside the directory asked for, no finished run
// overwritten. OVALLAB_TEST_BIN runs these against another binary (to show them failing on the
// one before the fixes).
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>
#include <sstream>

#include "../common/test_files.h"
#include "run_binary.h"

namespace {

namespace fs = std::filesystem;
using namespace ovallab::test;

std::string q(const fs::path& p) { return sq(p.string()); }
Output ovallab(const std::string& args) { return capture(bin() + " " + args); }

// a directory of this process's own, not made yet
fs::path fresh(const std::string& name) {
  const fs::path d = scratch_dir("doors", name);
  fs::remove(d);
  return d;
}

// the tiny scene run to its end, once per process
const fs::path& finished_run() {
  static const fs::path d = [] {
    const fs::path r = fresh("finished");
    EXPECT_EQ(ovallab("run " + tiny() + " --out " + q(r) + " --no-figures --quiet").code, 0);
    return r;
  }();
  return d;
}

// a copy of the finished run
fs::path copy_of_finished(const std::string& name) {
  const fs::path d = fresh(name);
  fs::copy(finished_run(), d, fs::copy_options::recursive);
  return d;
}

// the tiny scene stopped mid-shear (step 35000 of 37120) with a checkpoint, and its kept rows
fs::path stopped_run(const std::string& name, long long step = 35000) {
  const fs::path d = fresh(name);
  EXPECT_EQ(ovallab("run " + tiny() + " --out " + q(d) + " --no-figures --quiet --stop-after " + std::to_string(step)).code, 0);
  return d;
}

// --- crashes -------------------------------------------------------------------------------

// Issue 17, item 1: a kept series row of stage -99999, then --resume: exit 139 in the figures
// before (0 with --no-figures); now refused naming series.csv.
TEST(Doors, ResumeRefusesADamagedKeptRow) {
  for (const char* figures : {"", " --no-figures"}) {
    const fs::path d = stopped_run("damaged_row");
    std::string s = slurp(d / "series.csv");
    const auto row2 = s.find('\n') + 1;
    const auto stage = s.find(',', s.find(',', row2) + 1) + 1;  // the third cell of row 2
    s.replace(stage, s.find(',', stage) - stage, "-99999");
    spit(d / "series.csv", s);
    const Output o = ovallab("run --resume " + q(d) + " --quiet" + figures);
    EXPECT_EQ(o.code, 1) << figures << ": " << o.text;
    EXPECT_NE(o.text.find("series.csv"), std::string::npos) << o.text;
  }
}

// Item 2: scene.toml cut at its last [[stage]] (the run stopped in that stage), or without the
// stage before it (the shear becomes stage 1): exit 139 in Protocol::step before; now refused
// naming the stage.
TEST(Doors, ResumeRefusesACutScene) {
  const fs::path d = stopped_run("cut_scene");
  const std::string scene = slurp(d / "scene.toml");
  const auto last = scene.rfind("[[stage]]"), first = scene.find("[[stage]]");
  for (const auto& [text, want] : {std::pair{scene.substr(0, last), std::string("stage.2 [[stage]] cyclic_shear -> (none)")},
                                   std::pair{scene.substr(0, first) + scene.substr(last), std::string("stage.1 [[stage]] compression -> [[stage]] cyclic_shear")}}) {
    spit(d / "scene.toml", text);
    const Output o = ovallab("run --resume " + q(d) + " --quiet --no-figures");
    EXPECT_EQ(o.code, 1) << o.text;
    EXPECT_NE(o.text.find(want), std::string::npos) << o.text;
  }
}

// --- silent wrong results and lost data ---------------------------------------------------

// Item 3: each edit of scene.toml of the issue resumed with exit 0 before; now each is refused
// naming the key (every key: tests/protocol/test_resume_policy.cpp)
TEST(Doors, ResumeRefusesAnEditedScene) {
  const fs::path d = stopped_run("edited");
  const std::string scene = slurp(d / "scene.toml");
  const auto edit = [&](const std::string& from, const std::string& to, std::size_t from_at = 0) {
    std::string s = scene;
    const auto at = s.find(from, from_at);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? s : s.replace(at, from.size(), to);
  };
  const auto shear = scene.rfind("[[stage]]");  // the shear, the last stage
  const std::vector<std::pair<std::string, std::string>> cases = {
      {edit("kn_N_m = 1e+08", "kn_N_m = 5e7"), "material.kn_N_m 1e+08 -> 5e+07"},
      {edit("friction = 0 ", "friction = 0.3 "), "stage.1.friction 0 -> 0.3"},
      {edit("cycles = 1 ", "cycles = 3 "), "stage.2.cycles 1 -> 3"},
      {edit("pressures_Pa = [50000, 1e+05]", "pressures_Pa = [50000, 80000, 100000]"),
       "stage.1.pressures_Pa [50000, 1e+05] -> [50000, 80000, 1e+05]"},
      {edit("amplitude = 0.001 ", "amplitude = 0.0005 "), "stage.2.amplitude 0.001 -> 5e-04"},
      {scene.substr(0, shear) + "[[stage]]\ntype = \"compression\"\n", "stage.2 [[stage]] cyclic_shear -> [[stage]] compression"},
      {scene.substr(0, shear), "stage.2 [[stage]] cyclic_shear -> (none)"},
  };
  for (const auto& [text, want] : cases) {
    spit(d / "scene.toml", text);
    const Output o = ovallab("run --resume " + q(d) + " --quiet --no-figures");
    EXPECT_EQ(o.code, 1) << want << ": " << o.text;
    EXPECT_NE(o.text.find(want), std::string::npos) << o.text;
  }
  // the scene as written resumes, and --set changes what the policy allows, recorded
  spit(d / "scene.toml", scene);
  Output o = ovallab("run --resume " + q(d) + " --quiet --no-figures --set material.kn_N_m=5e7");
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.text.find("material.kn_N_m 1e+08 -> 5e+07: it changes the steps already taken"), std::string::npos) << o.text;
  o = ovallab("run --resume " + q(d) + " --quiet --no-figures --set output.series_every=50");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(slurp(d / "manifest.json").find("\"key\": \"output.series_every\""), std::string::npos);
  EXPECT_EQ(slurp(d / "scene.toml").rfind("# changed on resume at step 35000: output.series_every 100 -> 50", 0), 0u);
}

// Item 5: a trade into an existing directory (an earlier trade, or one holding other files)
// reran into it with exit 0 before; now refused, nothing written
TEST(Doors, TradeRefusesAnExistingDirectory) {
  const fs::path d = fresh("trade_existing");
  fs::create_directories(d);
  spit(d / "notes.txt", "mine");
  const Output o = ovallab("trade " + tiny() + " --vary stage.2.strain_increment=2e-6 --out " + q(d) + " --quiet");
  EXPECT_EQ(o.code, 1) << o.text;
  EXPECT_NE(o.text.find("already exists and holds files"), std::string::npos) << o.text;
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1);
}

// --- shell scripts and paths ----------------------------------------------------------------

std::string sweep_file(const fs::path& dir, const std::string& extra = "") {
  fs::create_directories(dir);
  spit(dir / "sweep.toml", "scene = \"" + tiny() + "\"\n" + extra + "[grid]\n\"sample.aspect_ratio\" = [1.25, 1.43]\n");
  return (dir / "sweep.toml").string();
}

// Item 7: [slurm] partition = "debug; touch PWNED #" went unquoted into slurm_array.sh. Now the
// name is refused (file, line, key), and every value the script holds is quoted: run with a
// stand-in sbatch from a sweep directory and a binary whose paths hold quotes and spaces, it
// runs no command but sbatch, and sbatch gets each value whole.
TEST(Doors, SlurmScriptRunsNoInjectedCommand) {
  const fs::path d = fresh("slurm");
  Output o = ovallab("sweep " + sweep_file(d, "[slurm]\npartition = \"debug; touch PWNED #\"\n") + " --out " + q(d / "s") + " --run none");
  EXPECT_EQ(o.code, 1) << o.text;
  EXPECT_NE(o.text.find("sweep.toml:3: [slurm] key 'partition' = \"debug; touch PWNED #\" is not a plain name"), std::string::npos)
      << o.text;
  EXPECT_FALSE(fs::exists(d / "s"));
  // a binary and a sweep directory with a quote, a space and a $ in their paths
  const fs::path odd = d / "it's a $HOME dir";
  fs::create_directories(odd / "bin");
  fs::copy_file(bin(), odd / "bin/ovallab");
  fs::permissions(odd / "bin/ovallab", fs::perms::owner_all);
  o = capture(sq((odd / "bin/ovallab").string()) + " sweep " + sweep_file(d, "[slurm]\npartition = \"debug\"\naccount = \"lab-1\"\n") +
              " --out " + sq((odd / "s").string()) + " --run none");
  ASSERT_EQ(o.code, 0) << o.text;
  // sbatch stands in: it writes each argument on its own line
  fs::create_directories(d / "path");
  spit(d / "path/sbatch", "#!/bin/sh\nfor a in \"$@\"; do printf '%s\\n' \"$a\"; done >> " + sq((d / "sbatch.log").string()) + "\necho 7\n");
  fs::permissions(d / "path/sbatch", fs::perms::owner_all);
  o = capture("cd / && PATH=" + sq((d / "path").string()) + ":/usr/bin:/bin bash " + sq((odd / "s/slurm_array.sh").string()));
  EXPECT_EQ(o.code, 0) << o.text;
  const std::string log = slurp(d / "sbatch.log");
  EXPECT_NE(log.find("\n-p\ndebug\n-A\nlab-1\n"), std::string::npos) << log;
  // the wrapped command reaches sbatch as one word, quoted for the job's shell
  const std::string wanted = sq((odd / "bin/ovallab").string()) + " sweep-point . \"$(printf p%03d \"$SLURM_ARRAY_TASK_ID\")\"\n";
  EXPECT_NE(log.find("--wrap\n" + wanted), std::string::npos) << log;
  EXPECT_NE(log.find("--wrap\n" + sq((odd / "bin/ovallab").string()) + " summarize .\n"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists("/PWNED"));
  EXPECT_FALSE(fs::exists(odd / "s/PWNED"));
  // the job's shell runs the wrapped command as that binary (sweep-point, with the id it makes)
  spit(d / "wrap.sh", wanted);
  o = capture("cd " + q(odd / "s") + " && SLURM_ARRAY_TASK_ID=1 sh " + q(d / "wrap.sh"));
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_TRUE(fs::exists(odd / "s/runs/p001/status.json")) << o.text;
  // and Snakemake reads the Snakefile with the odd paths quoted
  if (std::system("command -v snakemake > /dev/null 2>&1") != 0) GTEST_SKIP() << "snakemake is not installed";
  o = capture("cd " + q(odd / "s") + " && snakemake -n -p -j 1 2>&1");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("sweep-point . p000"), std::string::npos) << o.text;
}

// Item 8: 'p000/../p001' wrote runs/p001/status.json marked failed, and '../x' wrote DIR/x/
// outside runs/; now only the sweep's own ids are accepted, and nothing is written
TEST(Doors, SweepPointTakesOnlyItsOwnIds) {
  const fs::path d = fresh("point_ids");
  ASSERT_EQ(ovallab("sweep " + sweep_file(d) + " --out " + q(d / "s") + " --run none").code, 0);
  for (const char* id : {"p000/../p001", "../x", "p999", "p0001"}) {
    const Output o = ovallab("sweep-point " + q(d / "s") + " '" + id + "'");
    EXPECT_EQ(o.code, 1) << id << ": " << o.text;
    EXPECT_NE(o.text.find("is not a point of the sweep"), std::string::npos) << o.text;
  }
  EXPECT_FALSE(fs::exists(d / "s/runs/p001"));
  EXPECT_FALSE(fs::exists(d / "s/x"));
  EXPECT_TRUE(fs::is_empty(d / "s/runs"));
}

// --- accepted without a message -----------------------------------------------------------

// Item 9: unknown keys, wrong types and ranges of a sweep file ran with exit 0 (threads = "4"
// and 2.5 became 1, time_factor = 3 became 2); now refused like a scene's (every case:
// tests/protocol/test_readers.cpp, SweepFile)
TEST(Doors, SweepFileIsCheckedLikeAScene) {
  const fs::path d = fresh("sweep_keys");
  for (const auto& [extra, want] : {std::pair{"[run]\njob = 2\n", "sweep.toml:3: [run] key 'job' is not a known key"},
                                    std::pair{"[run]\nthreads = \"4\"\n", "sweep.toml:3: [run] key 'threads' must be an integer"},
                                    std::pair{"[run]\njobs = -1\n", "[run] key 'jobs' = -1 is out of range"},
                                    std::pair{"run = 3\n", "sweep.toml:2: key 'run' must be a table [run]"},
                                    std::pair{"[slurm]\npartiton = \"x\"\n", "[slurm] key 'partiton' is not a known key"},
                                    std::pair{"[slurm]\ntime_factor = nan\n", "[slurm] key 'time_factor' = nan is out of range"}}) {
    const Output o = ovallab("sweep " + sweep_file(d, extra) + " --out " + q(d / "s") + " --run none");
    EXPECT_EQ(o.code, 1) << extra << o.text;
    EXPECT_NE(o.text.find(want), std::string::npos) << o.text;
    EXPECT_FALSE(fs::exists(d / "s"));
  }
  // an integer time_factor is that factor (it became 2): the quick scene's points (about 20 s
  // each) get 100 x their estimate, not the 5-minute floor
  spit(d / "quick.toml", std::string("scene = \"") + OVALLAB_ASSETS + "/scenes/quick.toml\"\n[slurm]\ntime_factor = 100\n[grid]\nseed = [1]\n");
  const Output o = ovallab("sweep " + q(d / "quick.toml") + " --out " + q(d / "s") + " --run none");
  ASSERT_EQ(o.code, 0) << o.text;
  const std::string cfg = slurp(d / "s/config.yaml");
  EXPECT_EQ(cfg.find("runtime_min: 5,"), std::string::npos) << "time_factor 100 is not 2: " << cfg;
}

// a trade.csv: the columns trade-plot reads, one reference and one noise floor
std::string trade_csv(const std::string& floor_cost) {
  return "run,kind,cost_s,qp_rms,Z_rms\nreference,reference,10,0,0\n\"noise floor\",noise floor," + floor_cost +
         ",0.001,0.01\n\"stage.2.x=1\",shear variant,5,0.004,0.02\n";
}

// Item 10: compare and figure read NaN, inf, a wrapped stage, cycle 2^31-1, phase "sideways",
// steps out of order and a row of stage 6 of a 2-stage run (compare printed "RMS nan"); a
// series cut at 99 % was compared without a word; trade-plot drew from NaN, inf, negative and
// zero costs and from a header-only file. Now each is refused naming the file and line, and a
// cut run is named incomplete.
TEST(Doors, CompareFigureAndTradePlotRefuseWhatTheyCannotRead) {
  const fs::path d = copy_of_finished("bad_series");
  const std::string good = slurp(d / "series.csv");
  const auto row = [&](int n) {  // the start of row n (1: the first after the header)
    std::size_t at = 0;
    for (int k = 0; k < n; ++k) at = good.find('\n', at) + 1;
    return at;
  };
  const auto cell = [&](int n, int column, const std::string& v) {  // column from 0
    std::string s = good;
    std::size_t at = row(n);
    for (int c = 0; c < column; ++c) at = s.find(',', at) + 1;
    return s.replace(at, s.find_first_of(",\n", at) - at, v);
  };
  const std::string rows_swapped = good.substr(0, row(5)) + good.substr(row(6), row(7) - row(6)) +
                                   good.substr(row(5), row(6) - row(5)) + good.substr(row(7));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {cell(5, 14, "nan"), "series.csv:6: column 'q_over_p' = 'nan' is not a finite number"},
      {cell(5, 16, "inf"), "series.csv:6: column 'Z' = 'inf' is not a finite number"},
      {cell(5, 2, "4294967297"), "series.csv:6: column 'stage' = '4294967297' is not a whole number"},
      {cell(5, 3, "2147483647"), "series.csv:6: cycle 2147483647 with phase ''"},
      {cell(5, 4, "sideways"), "series.csv:6: column 'phase' = 'sideways' is not a phase"},
      {rows_swapped, "series.csv:7: step"},
      {cell(5, 2, "5"), "series.csv:6: column 'stage' = 5, but the run's scene has 2 stages"},
  };
  for (const auto& [text, want] : cases) {
    spit(d / "series.csv", text);
    for (const std::string& cmd : {"compare " + q(finished_run()) + " " + q(d), "figure " + q(d) + " --out " + q(d / "f.png")}) {
      const Output o = ovallab(cmd);
      EXPECT_EQ(o.code, 1) << cmd << "\n" << want << "\n" << o.text;
      EXPECT_NE(o.text.find(want), std::string::npos) << cmd << ": " << o.text;
    }
  }
  // cut at 99 %: compared as far as it goes, and said to be incomplete
  spit(d / "series.csv", good.substr(0, good.size() * 99 / 100));
  Output o = ovallab("compare " + q(finished_run()) + " " + q(d));
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("note: run B (" + d.string() + ") is incomplete: series.csv ends with a partial row"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("over 1 reversals both runs reached"), std::string::npos) << o.text;
  // trade-plot
  const fs::path t = fresh("bad_trade");
  fs::create_directories(t);
  for (const auto& [text, want] : {std::pair{trade_csv("nan"), "trade.csv:3: column 'cost_s' = 'nan' is not a finite number"},
                                   std::pair{trade_csv("inf"), "trade.csv:3: column 'cost_s' = 'inf' is not a finite number"},
                                   std::pair{trade_csv("-3"), "trade.csv:3: column 'cost_s' = -3 is out of range"},
                                   std::pair{trade_csv("0"), "trade.csv:3: column 'cost_s' = 0 is out of range"},
                                   std::pair{std::string("run,kind,cost_s,qp_rms,Z_rms\n"), "trade.csv holds no runs"},
                                   std::pair{std::string(), "trade.csv is empty"},
                                   std::pair{std::string("\x89PNG\r\n\x1a\n\0\0", 10), "trade.csv is not a text file"}}) {
    spit(t / "trade.csv", text);
    o = ovallab("trade-plot " + q(t));
    EXPECT_EQ(o.code, 1) << want << ": " << o.text;
    EXPECT_NE(o.text.find(want), std::string::npos) << o.text;
    EXPECT_FALSE(fs::exists(t / "trade.png"));
  }
}

// Item 11: summarize on a fresh sweep said only "[json.exception.type_error.306] cannot use
// value() with null"; now it says no point has run and what to do
TEST(Doors, SummarizeOfAFreshSweepSaysWhy) {
  const fs::path d = fresh("fresh_sweep");
  ASSERT_EQ(ovallab("sweep " + sweep_file(d) + " --out " + q(d / "s") + " --run none").code, 0);
  Output o = ovallab("summarize " + q(d / "s"));
  EXPECT_EQ(o.code, 1) << o.text;
  EXPECT_NE(o.text.find("no point of the sweep in " + (d / "s").string() + " has run yet"), std::string::npos) << o.text;
  EXPECT_EQ(o.text.find("json.exception"), std::string::npos) << o.text;
  // one point run: the summary holds it, and names the other as not run yet
  ASSERT_EQ(ovallab("sweep-point " + q(d / "s") + " p000").code, 0);
  o = ovallab("summarize " + q(d / "s"));
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(slurp(d / "s/failures.csv").find("p001,not run yet"), std::string::npos);
}

// Issue 34, item 11: a points.csv row repeated (a file edited or damaged) was summarized twice:
// summary.csv held p001 twice. Which row is the grid's is not known, so it is refused, naming the
// two lines, and nothing is written
TEST(Doors, SummarizeRefusesARepeatedPoint) {
  const fs::path d = fresh("repeated_point");
  ASSERT_EQ(ovallab("sweep " + sweep_file(d) + " --out " + q(d / "s") + " --run none").code, 0);
  ASSERT_EQ(ovallab("sweep-point " + q(d / "s") + " p000").code, 0);
  const std::string points = slurp(d / "s/points.csv");
  const std::string last = points.substr(points.rfind('\n', points.size() - 2) + 1);
  spit(d / "s/points.csv", points + last);
  const Output o = ovallab("summarize " + q(d / "s"));
  EXPECT_EQ(o.code, 1) << o.text;
  EXPECT_NE(o.text.find("points.csv:4: column 'id' = 'p001' is listed twice (also on line 3)"), std::string::npos) << o.text;
  EXPECT_FALSE(fs::exists(d / "s/summary.csv"));
}

// Item 12: info exited 0 for a cell one grain wide that run refuses; a scene name with a NUL or
// a newline passed info, then run failed naming no file and left a scene.toml it could not
// read; a directory as import_csv was "no grains in the packing"
TEST(Doors, InfoRefusesWhatRunRefuses) {
  const fs::path d = fresh("info");
  fs::create_directories(d / "pack.csv");
  std::string text = slurp(tiny());
  const std::vector<std::pair<std::string, std::string>> cases = {
      {std::string(text).replace(text.find("columns = 6"), 11, "columns = 1"), "less than two grain diameters"},
      {std::string(text).replace(text.find("name = \"tiny\""), 13, "name = \"a\\u0000b\""), "s.toml:2: key 'name' holds a control character"},
      {std::string(text).replace(text.find("name = \"tiny\""), 13, "name = \"a\\nb\""), "s.toml:2: key 'name' holds a control character"},
      {std::string(text).replace(text.find("[sample]\n"), 9, "[sample]\nimport_csv = \"pack.csv\"\ncell_x_m = 0.1\ncell_y_m = 0.1\n"),
       "pack.csv' named by import_csv in " + (d / "s.toml").string() + " is not a file but a directory"}};
  for (const auto& [scene, want] : cases) {
    spit(d / "s.toml", scene);
    for (const std::string& cmd : {"info " + q(d / "s.toml"), "run " + q(d / "s.toml") + " --out " + q(d / "run") + " --quiet"}) {
      const Output o = ovallab(cmd);
      EXPECT_EQ(o.code, 1) << cmd << ": " << o.text;
      EXPECT_NE(o.text.find(want), std::string::npos) << cmd << ": " << o.text;
      EXPECT_FALSE(fs::exists(d / "run/scene.toml")) << cmd;
    }
  }
}

// Item 13: the checkpoint header's step field (bytes 48-55) was outside the CRC: a flipped step
// resumed. Now every header byte is checked (format 6).
TEST(Doors, ResumeRefusesAFlippedStepField) {
  const fs::path d = stopped_run("step_field");
  std::string c = slurp(d / "checkpoint.bin");
  ASSERT_GT(c.size(), 56u);
  c[50] = static_cast<char>(c[50] ^ 0x10);
  spit(d / "checkpoint.bin", c);
  const Output o = ovallab("run --resume " + q(d) + " --quiet --no-figures");
  EXPECT_EQ(o.code, 1) << o.text;
  EXPECT_NE(o.text.find("checkpoint.bin is damaged"), std::string::npos) << o.text;
}

// The fabric readers (issue 18's info RUN_DIR, figure --kind rose and fabric, over a snapshot's
// cell.json, contacts.csv and particles.csv and the series' fabric columns) are doors too:
// before, info and the roses read a degenerate cell, a normal of length 2, an image shift of
// 0.5 and a grain of size -1, and every command read a_c = -0.5, a direction of 200 deg and a
// strong fraction of 1.5; a snapshot directory named by 20 digits stopped info with "stoll".
// Now each is refused naming the file, the line and the column.
TEST(Doors, FabricReadersRefuseDamagedSnapshotsAndSeries) {
  const fs::path d = copy_of_finished("fabric_files");
  std::vector<fs::path> snaps;
  for (const auto& e : fs::directory_iterator(d / "snapshots")) snaps.push_back(e.path());
  ASSERT_FALSE(snaps.empty());
  // a copy of each snapshot's file with one edit, the same in every snapshot
  const auto in_every_snapshot = [&](const std::string& file, const std::function<std::string(std::string)>& edit) {
    for (const auto& s : snaps) spit(s / file, edit(slurp(finished_run() / "snapshots" / s.filename() / file)));
  };
  const auto cell_of_row1 = [](std::string text, int column, const std::string& v) {  // row 1 of a table, column from 0
    std::size_t at = text.find('\n') + 1;
    for (int c = 0; c < column; ++c) at = text.find(',', at) + 1;
    return text.replace(at, text.find_first_of(",\n", at) - at, v);
  };
  const auto restore = [&] {
    fs::remove_all(d / "snapshots");
    fs::copy(finished_run() / "snapshots", d / "snapshots", fs::copy_options::recursive);
    fs::copy_file(finished_run() / "series.csv", d / "series.csv", fs::copy_options::overwrite_existing);
  };
  const std::string info = "info " + q(d), rose = "figure " + q(d) + " --kind rose --out " + q(d / "r.png");
  const std::string fabric = "figure " + q(d) + " --kind fabric --out " + q(d / "f.png");
  struct Case {
    std::function<void()> damage;
    std::string want;
    std::vector<std::string> commands;
  };
  const auto h_degenerate = [](std::string t) {
    const std::size_t at = t.find("\"H_m\"");
    return t.replace(at, t.find("],", t.find("]", t.find("]", at) + 1)) + 1 - at, "\"H_m\": [[1, 0], [0, 0]]");
  };
  std::vector<Case> cases = {
      {[&] { in_every_snapshot("cell.json", h_degenerate); }, "cell.json: key 'H_m' is a degenerate cell", {info, rose}},
      {[&] { in_every_snapshot("cell.json", [](std::string t) { return t.substr(0, t.size() / 2); }); }, "cell.json: not JSON", {info, rose}},
      {[&] { in_every_snapshot("contacts.csv", [&](std::string t) { return cell_of_row1(t, 6, "2"); }); },
       "contacts.csv:2: column 'nx' and ny are not a unit normal", {info, rose}},
      {[&] { in_every_snapshot("contacts.csv", [&](std::string t) { return cell_of_row1(t, 2, "0.5"); }); },
       "contacts.csv:2: column 'image_x' = '0.5' is not a whole number in -8 .. 8", {info, rose}},
      {[&] { in_every_snapshot("contacts.csv", [&](std::string t) { return cell_of_row1(t, 0, "72"); }); },
       "contacts.csv:2: column 'i' = 72 names no grain", {info, rose}},
      {[&] { in_every_snapshot("particles.csv", [&](std::string t) { return cell_of_row1(t, 4, "-1"); }); },
       "particles.csv:2: column 'a' = -1 is out of range", {info, rose}},
      {[&] { fs::create_directories(d / "snapshots/99999999999999999999"); }, "is no snapshot ovallab writes", {info, rose}},
  };
  // the series' fabric columns, for every command that reads them
  const std::string series = slurp(finished_run() / "series.csv");
  const auto column_of = [&](const std::string& name) {
    std::stringstream header(series.substr(0, series.find('\n')));
    int k = 0;
    for (std::string c; std::getline(header, c, ',') && c != name;) ++k;
    return k;
  };
  const auto series_row5 = [&](const std::string& name, const std::string& v) {
    std::string s = series;
    std::size_t at = 0;
    for (int k = 0; k < 5; ++k) at = s.find('\n', at) + 1;
    for (int c = 0; c < column_of(name); ++c) at = s.find(',', at) + 1;
    spit(d / "series.csv", s.replace(at, s.find_first_of(",\n", at) - at, v));
  };
  const std::vector<std::string> all = {info, rose, fabric, "compare " + q(finished_run()) + " " + q(d)};
  cases.push_back({[&] { series_row5("a_c", "-0.5"); }, "series.csv:6: column 'a_c' = -0.5 is out of range; allowed >= 0", all});
  cases.push_back({[&] { series_row5("theta_n_strong_deg", "200"); },
                         "series.csv:6: column 'theta_n_strong_deg' = 200 is out of range; allowed 0 .. 180", all});
  cases.push_back({[&] { series_row5("strong_fraction", "1.5"); },
                         "series.csv:6: column 'strong_fraction' = 1.5 is out of range; allowed 0 .. 1", all});
  for (const Case& c : cases) {
    restore();
    c.damage();
    for (const std::string& cmd : c.commands) {
      if (cmd.rfind("figure", 0) == 0 && !OVALLAB_HAS_RENDER) continue;
      const Output o = ovallab(cmd);
      EXPECT_EQ(o.code, 1) << cmd << "\n" << c.want << "\n" << o.text;
      EXPECT_NE(o.text.find(c.want), std::string::npos) << cmd << ": " << o.text;
      EXPECT_FALSE(fs::exists(d / "r.png") || fs::exists(d / "f.png")) << cmd << " drew from a file it refused";
    }
  }
  // the undamaged run reads back whole
  restore();
  const Output o = ovallab(info);
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("fabric of the last snapshot"), std::string::npos) << o.text;
}

// --- every door -----------------------------------------------------------------------------

// every file under a directory with its content
std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> t;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file() && e.path().filename() != ".lock") t[fs::relative(e.path(), root).string()] = slurp(e.path());
  return t;
}

// what changed between two trees: every path added, removed or rewritten
std::vector<std::string> changed(const std::map<std::string, std::string>& a, const std::map<std::string, std::string>& b) {
  std::vector<std::string> out;
  for (const auto& [p, text] : b)
    if (!a.count(p) || a.at(p) != text) out.push_back(p);
  for (const auto& [p, text] : a)
    if (!b.count(p)) out.push_back(p + " (removed)");
  return out;
}

// Every command, run from an empty working directory against a finished run, a sweep, a
// trade and fresh directories beside them: each writes only inside the directory it was asked
// to write to (or nothing, when it refuses), and no finished run's files change.
// counts past 32 bits and tilings past the machine's memory: refused with the size, before any
// allocation (`--tile 4294967297` timed 1 x 1; `--tile 1000` died with a bare std::bad_alloc;
// the test assumes a machine of less than 90 GB)
TEST(Doors, BenchTilingsPastWhatTheMachineHoldsAreRefusedWithTheirSize) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"4294967297", "whole counts 1 .. 1024"},    // wrapped to 1 before
      {"4294967298x2", "whole counts 1 .. 1024"},  // wrapped to 2 x 2 before
      {"1000", "give fewer copies"},               // 7.2e7 grains: about 90 GB
  };
  for (const auto& [tile, why] : bad) {
    const Output o = capture(bin() + " bench " + tiny() + " --steps 1 --repeats 1 --threads 1 --tile " + tile);
    EXPECT_NE(o.code, 0) << tile << ": " << o.text;
    EXPECT_NE(o.text.find(why), std::string::npos) << tile << ": " << o.text;
    EXPECT_EQ(o.text.find("bad_alloc"), std::string::npos) << tile << ": " << o.text;
  }
  const Output big = capture(bin() + " bench " + tiny() + " --steps 1 --repeats 1 --threads 1 --tile 1000");
  EXPECT_NE(big.text.find(" needed; this machine has "), std::string::npos) << big.text;
  EXPECT_NE(big.text.find("available"), std::string::npos) << big.text;
}

TEST(Doors, NothingWrittenOutsideTheDirectoryAskedForAndNoFinishedRunOverwritten) {
  const fs::path root = fresh("every_door");
  fs::create_directories(root / "cwd");
  fs::copy(finished_run(), root / "run", fs::copy_options::recursive);
  fs::copy(finished_run(), root / "run2", fs::copy_options::recursive);
  sweep_file(root / "files");
  spit(root / "files/other.toml", "scene = \"" + tiny() + "\"\n[grid]\nseed = [7, 8]\n");
  ASSERT_EQ(ovallab("sweep " + q(root / "files/sweep.toml") + " --out " + q(root / "sweep") + " --run none").code, 0);
  ASSERT_EQ(ovallab("sweep-point " + q(root / "sweep") + " p000").code, 0);
  ASSERT_EQ(ovallab("trade " + tiny() + " --vary stage.2.strain_increment=2e-6 --out " + q(root / "trade") + " --quiet").code, 0);
  const std::string cd = "cd " + q(root / "cwd") + " && " + bin() + " ";
  struct Door {
    std::string args;
    std::string may_write;  // the directory (or file) it may write, relative to root; "" for none
    bool refused;
  };
  const std::vector<Door> doors = {
      {"run " + tiny() + " --out ../run --quiet", "", true},
      {"run --resume ../run --quiet", "", false},  // a finished run: nothing to resume, nothing rewritten
      {"run --resume ../run --quiet --set output.series_every=7", "", true},
      {"run --resume ../run --quiet --set material.kn_N_m=5e7", "", true},
      {"trade " + tiny() + " --vary stage.2.strain_increment=2e-6 --out ../run --quiet", "", true},
      {"trade " + tiny() + " --vary stage.2.strain_increment=2e-6 --out ../trade --quiet", "", true},
      {"trade " + tiny() + " --vary 'sample.import_csv=\"../../x\"' --out ../trade2 --quiet", "", true},
      {"sweep ../files/sweep.toml --out ../run --run none", "", true},
      {"sweep ../files/other.toml --out ../sweep --run none", "", true},
      {"sweep ../files/sweep.toml --out ../sweep --run none", "sweep", false},  // the same sweep again
      {"sweep-point ../sweep '../x'", "", true},
      {"sweep-point ../sweep 'p000/../p001'", "", true},
      {"sweep-point ../sweep p000", "", false},  // done: skipped
      {"summarize ../sweep", "sweep", false},
      {"compare ../run ../run2", "", false},
      {"figure ../run --out ../fig.png", "fig.png", false},
      {"render ../run --width 64 --height 48", "run/rendered", false},
      {"trade-plot ../trade", "trade/trade.png", false},
      {"info " + tiny(), "", false},
      {"info ../run", "", false},
      {"figure ../run --kind rose --out ../rose.png --width 64 --height 48", "rose.png", false},
      {"figure ../run --kind fabric --out ../fabric.png --width 64 --height 48", "fabric.png", false},
      {"keys", "", false},
      {"trade " + tiny() + " --vary stage.2.strain_increment=2e-6 --out ../trade3 --quiet", "trade3", false},
  };
  for (const Door& door : doors) {
    const auto before = tree(root);
    const Output o = capture(cd + door.args);
    if (door.refused) EXPECT_EQ(o.code, 1) << door.args << ": " << o.text;
    else EXPECT_EQ(o.code, 0) << door.args << ": " << o.text;
    for (const auto& p : changed(before, tree(root))) {
      const bool inside = !door.may_write.empty() && p.rfind(door.may_write, 0) == 0;
      EXPECT_TRUE(inside) << door.args << " wrote " << p << (door.may_write.empty() ? " (it may write nothing)" : " outside " + door.may_write);
    }
  }
  // the figure the render door drew is not the run's: the run's own files are as they were
  for (const auto& [p, text] : tree(finished_run())) EXPECT_EQ(slurp(root / "run" / p), text) << p;
}

}  // namespace
