// The ovallab binary as a user runs it: resume bit-exactly, SIGINT, frames change nothing,
// bad input exits non-zero with a message.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include <vector>
#include "../common/test_files.h"
#include "run_binary.h"

namespace {

namespace fs = std::filesystem;
using namespace ovallab::test;

int sh(const std::string& cmd) {
  const int rc = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

fs::path fresh(const std::string& name) {
  return ovallab::test::scratch("cli_" + name);
}

// waits until a running run has written its first series row: by then it holds its
// directory's lock and its SIGINT handler (a fixed sleep can come before either on a machine
// busy with its first run, the flaky first `ctest -j2`)
bool wait_for_rows(const fs::path& series, int rows = 1) {
  for (int k = 0; k < 12000; ++k) {
    const std::string s = slurp(series);
    if (std::count(s.begin(), s.end(), '\n') >= rows + 1) return true;  // the header, then the rows
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// a whole reference run, made once
const fs::path& reference_run() {
  static const fs::path d = [] {
    const fs::path r = fresh("reference");
    EXPECT_EQ(sh(bin() + " run " + tiny() + " --out " + r.string() + " --no-figures --quiet"), 0);
    return r;
  }();
  return d;
}

TEST(Cli, RunThenResumeGivesIdenticalSeriesAndState) {
  const fs::path ref = reference_run();
  const fs::path d = fresh("resume");
  // stop halfway through the compression, then mid-shear, then finish
  ASSERT_EQ(sh(bin() + " run " + tiny() + " --out " + d.string() + " --no-figures --quiet --stop-after 20000"), 0);
  ASSERT_TRUE(fs::exists(d / "checkpoint.bin"));
  // a stop at or before the run's step steps nothing and rewrites nothing (it stepped one more
  // step at every call: 20000 -> 20001 -> 20002)
  const std::string at_stop = slurp(d / "checkpoint.bin"), series_at_stop = slurp(d / "series.csv");
  for (const char* stop : {"20000", "100", "0"}) {
    ASSERT_EQ(sh(bin() + " run --resume " + d.string() + " --no-figures --quiet --stop-after " + stop), 0) << stop;
    EXPECT_EQ(slurp(d / "checkpoint.bin"), at_stop) << stop;
    EXPECT_EQ(slurp(d / "series.csv"), series_at_stop) << stop;
  }
  ASSERT_EQ(sh(bin() + " run --resume " + d.string() + " --no-figures --quiet --stop-after 41000"), 0);
  ASSERT_EQ(sh(bin() + " run --resume " + d.string() + " --no-figures --quiet"), 0);
  EXPECT_EQ(slurp(d / "series.csv"), slurp(ref / "series.csv"));
  EXPECT_EQ(slurp(d / "checkpoint.bin"), slurp(ref / "checkpoint.bin"));
  // the series header names the columns
  const std::string s = slurp(d / "series.csv");
  EXPECT_EQ(s.substr(0, s.find('\n')).rfind("step,time_s,stage,cycle,phase,eps_1,eps_2,eps_v,gamma,", 0), 0u);
}

TEST(Cli, SigintLeavesAResumableCheckpoint) {
  // a long run (many cycles), interrupted, resumed, and compared with an uninterrupted run
  // stopped at the same step
  const fs::path d = fresh("sigint");
  fs::create_directories(d);
  std::string text = slurp(tiny());
  text.replace(text.find("cycles = 1"), 10, "cycles = 200");
  std::ofstream(d / "long.toml") << text;
  const std::string scene = (d / "long.toml").string(), stop = " --stop-after 200000";
  ASSERT_EQ(sh(bin() + " run " + scene + " --out " + (d / "ref").string() + " --no-figures --quiet" + stop), 0);
  const fs::path run = d / "run";
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string out = run.string();
    execl(OVALLAB_BIN, "ovallab", "run", scene.c_str(), "--out", out.c_str(), "--no-figures", "--quiet", nullptr);
    _exit(127);
  }
  // signal once the run is stepping (its first row is written after the handler is set):
  // a fixed 700 ms could come before the handler on a machine busy with its first run
  ASSERT_TRUE(wait_for_rows(run / "series.csv")) << "the run wrote no row in 120 s";
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 130);  // interrupted and checkpointed, not crashed
  ASSERT_TRUE(fs::exists(run / "checkpoint.bin"));
  ASSERT_EQ(sh(bin() + " run --resume " + run.string() + " --no-figures --quiet" + stop), 0);
  EXPECT_EQ(slurp(run / "series.csv"), slurp(d / "ref/series.csv"));
  EXPECT_EQ(slurp(run / "checkpoint.bin"), slurp(d / "ref/checkpoint.bin"));
}

TEST(Cli, FramesDoNotChangeTheSimulation) {
  const fs::path ref = reference_run();
  const fs::path d = fresh("frames");
  fs::create_directories(d);
  // the same scene with frames every 2000 steps
  std::string text = slurp(tiny());
  text.replace(text.find("checkpoint_every"), 0, "frame_every = 2000\nframe_width = 640\nframe_height = 360\n");
  std::ofstream(d / "with_frames.toml") << text;
  const fs::path out = d / "run";
  ASSERT_EQ(sh(bin() + " run " + (d / "with_frames.toml").string() + " --out " + out.string() + " --quiet"), 0);
  EXPECT_EQ(slurp(out / "series.csv"), slurp(ref / "series.csv"));
  if (!OVALLAB_HAS_RENDER) GTEST_SKIP() << "built without the renderer (-DOVALLAB_RENDER=OFF): no frames to check";
  EXPECT_TRUE(fs::exists(out / "frames/frame_00000.png"));
  EXPECT_TRUE(fs::exists(out / "figures/figs2-5.png"));
  // and the snapshots re-render without re-running
  EXPECT_EQ(sh(bin() + " render " + out.string() + " --layout scene --width 320 --height 640"), 0);
  EXPECT_TRUE(fs::exists(out / "rendered/frame_00000.png"));
  EXPECT_EQ(sh(bin() + " figure " + out.string() + " " + ref.string() + " --out " + (d / "fig.png").string()), 0);
  EXPECT_TRUE(fs::exists(d / "fig.png"));
}

TEST(Cli, BadInputExitsNonZeroAndKeepsWhatWasWritten) {
  EXPECT_NE(sh(bin() + " run /nonexistent.toml --out " + fresh("bad").string()), 0);
  EXPECT_NE(sh(bin() + " run --resume " + fresh("nothing").string()), 0);
  // a second run into a finished run's directory is refused and overwrites nothing
  const fs::path ref = reference_run();
  const std::string before = slurp(ref / "series.csv");
  EXPECT_NE(sh(bin() + " run " + tiny() + " --out " + ref.string()), 0);
  EXPECT_EQ(slurp(ref / "series.csv"), before);
  // an unstable time step is refused with the critical step
  const fs::path d = fresh("unstable");
  fs::create_directories(d);
  std::string text = slurp(tiny());
  text.replace(text.find("[[stage]]"), 0, "[time]\ndt_s = 1e-3\n\n");
  std::ofstream(d / "s.toml") << text;
  const Output o = capture(bin() + " run " + (d / "s.toml").string() + " --out " + (d / "o").string());
  EXPECT_NE(o.code, 0);
  EXPECT_NE(o.text.find("critical step"), std::string::npos) << o.text;
}

// every line of a series ends with a newline and holds the header's number of values
void expect_whole_rows(const fs::path& series) {
  const std::string s = slurp(series);
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(s.back(), '\n') << series << " ends mid-row";
  std::stringstream ss(s);
  std::string line;
  std::getline(ss, line);
  const auto fields = std::count(line.begin(), line.end(), ',');
  int n = 1;
  while (std::getline(ss, line)) {
    ++n;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), fields) << series << ":" << n;
  }
}

std::string long_scene(const fs::path& d) {
  fs::create_directories(d);
  std::string text = slurp(tiny());
  text.replace(text.find("cycles = 1"), 10, "cycles = 200");
  std::ofstream(d / "long.toml") << text;
  return (d / "long.toml").string();
}

pid_t start(const std::string& scene, const fs::path& out) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string o = out.string();
    execl(OVALLAB_BIN, "ovallab", "run", scene.c_str(), "--out", o.c_str(), "--no-figures", "--quiet", nullptr);
    _exit(127);
  }
  return pid;
}

// SIGKILL: no whole-row guarantee can come from a handler, so it comes from how rows are
// written; the run resumes to the same bits
TEST(Cli, SigkillLeavesWholeRowsAndAResumableRun) {
  const fs::path d = fresh("sigkill");
  // the kills come well before the step both runs stop at
  const std::string scene = long_scene(d), stop = " --stop-after 300000";
  ASSERT_EQ(sh(bin() + " run " + scene + " --out " + (d / "ref").string() + " --no-figures --quiet" + stop), 0);
  for (int k = 0; k < 3; ++k) {  // three kills at different moments
    const fs::path run = d / ("run" + std::to_string(k));
    const pid_t pid = start(scene, run);
    // after the first checkpoint (a sanitizer build takes longer to reach it), then a while
    for (int wait = 0; wait < 600 && !fs::exists(run / "checkpoint.bin"); ++wait)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    std::this_thread::sleep_for(std::chrono::milliseconds(100 + 250 * k));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    expect_whole_rows(run / "series.csv");
    ASSERT_TRUE(fs::exists(run / "checkpoint.bin"));
    ASSERT_EQ(sh(bin() + " run --resume " + run.string() + " --no-figures --quiet" + stop), 0);
    // a kill during a write leaves at most a .tmp beside the intact file; resume removes it
    for (const auto& e : fs::recursive_directory_iterator(run)) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
    EXPECT_EQ(slurp(run / "series.csv"), slurp(d / "ref/series.csv"));
    EXPECT_EQ(slurp(run / "checkpoint.bin"), slurp(d / "ref/checkpoint.bin"));
  }
}

// a full disk stops the run with the file and the cause; the last checkpoint stays good and
// --resume (with space again) repairs the series to the same bits as a run that never failed
TEST(Cli, FullDiskStopsWithTheCauseAndResumeRepairs) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root to mount a small tmpfs";
  const fs::path d = fresh("full"), mnt = d / "mnt";
  fs::create_directories(mnt);
  if (sh("mount -t tmpfs -o size=96k tmpfs " + mnt.string()) != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (a container without CAP_SYS_ADMIN?)";
  const Output o = capture(bin() + " run " + tiny() + " --out " + (mnt / "run").string() + " --no-figures --quiet");
  ASSERT_EQ(sh("cp -a " + (mnt / "run").string() + " " + (d / "run").string()), 0);
  ASSERT_EQ(sh("umount " + mnt.string()), 0);
  EXPECT_EQ(o.code, 1) << o.text;
  EXPECT_NE(o.text.find("No space left on device"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find(mnt.string() + "/run/"), std::string::npos) << "names no file: " << o.text;
  ASSERT_TRUE(fs::exists(d / "run/checkpoint.bin")) << o.text;
  expect_whole_rows(d / "run/series.csv");
  ASSERT_EQ(sh(bin() + " run --resume " + (d / "run").string() + " --no-figures --quiet"), 0);
  EXPECT_EQ(slurp(d / "run/series.csv"), slurp(reference_run() / "series.csv"));
  EXPECT_EQ(slurp(d / "run/checkpoint.bin"), slurp(reference_run() / "checkpoint.bin"));
}

// a series write that fails while the checkpoints still fit (a file-size limit: writes past
// it fail with EFBIG): the run stops naming series.csv, instead of losing rows and exiting 0
TEST(Cli, FailedSeriesWriteStopsTheRunAndResumeRepairs) {
  const fs::path d = fresh("fsize");
  fs::create_directories(d);
  const pid_t pid = fork();
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{40000, 40000};  // the checkpoints (~28 kB) fit, the series outgrows it
    setrlimit(RLIMIT_FSIZE, &limit);
    const std::string out = (d / "run").string(), log = (d / "log.txt").string();
    if (!freopen(log.c_str(), "w", stderr)) _exit(126);
    execl(OVALLAB_BIN, "ovallab", "run", tiny().c_str(), "--out", out.c_str(), "--no-figures", "--quiet", nullptr);
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  const std::string log = slurp(d / "log.txt");
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1) << log;
  EXPECT_NE(log.find("series.csv"), std::string::npos) << log;
  EXPECT_NE(log.find("File too large"), std::string::npos) << log;
  expect_whole_rows(d / "run/series.csv");
  ASSERT_EQ(sh(bin() + " run --resume " + (d / "run").string() + " --no-figures --quiet"), 0);
  EXPECT_EQ(slurp(d / "run/series.csv"), slurp(reference_run() / "series.csv"));
}

// two runs into one directory: the second is refused, and the first's files stay its own
TEST(Cli, SecondRunIntoALockedDirectoryIsRefused) {
  const fs::path d = fresh("locked");
  const std::string scene = long_scene(d);
  const pid_t first = start(scene, d / "run");
  ASSERT_TRUE(wait_for_rows(d / "run/series.csv")) << "the first run wrote no row in 120 s";
  std::string other = slurp(scene);
  other.replace(other.find("seed = 3"), 8, "seed = 4");
  std::ofstream(d / "other.toml") << other;
  const Output second = capture(bin() + " run " + (d / "other.toml").string() + " --out " + (d / "run").string());
  const Output resume = capture(bin() + " run --resume " + (d / "run").string());
  kill(first, SIGINT);
  int status = 0;
  waitpid(first, &status, 0);
  EXPECT_NE(second.code, 0);
  EXPECT_NE(second.text.find("another ovallab run"), std::string::npos) << second.text;
  EXPECT_NE(resume.code, 0);
  EXPECT_NE(resume.text.find("another ovallab run"), std::string::npos) << resume.text;
  EXPECT_NE(slurp(d / "run/scene.toml").find("seed = 3"), std::string::npos);
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_EQ(sh(bin() + " run --resume " + (d / "run").string() + " --no-figures --quiet --stop-after 30000"), 0);
}

TEST(Cli, CommandLineMistakesAreNamed) {
  Output o = capture(bin() + " foo");
  EXPECT_NE(o.code, 0);
  EXPECT_NE(o.text.find("unknown command 'foo'"), std::string::npos) << o.text;
  o = capture(bin() + " --version");
  EXPECT_EQ(o.code, 0);
  EXPECT_NE(o.text.find("ovallab 0.2.0 (commit "), std::string::npos) << o.text;
  for (const char* args : {" bench TINY --repeats 0", " bench TINY --steps -5"}) {
    std::string a = args;
    a.replace(a.find("TINY"), 4, tiny());
    o = capture(bin() + a);
    EXPECT_GT(o.code, 0) << a << ": " << o.text;  // refused, not a crash (-1)
  }
  const fs::path ref = reference_run();
  o = capture(bin() + " figure " + ref.string() + " --out " + (fresh("jpg") / "fig.jpg").string());
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.text.find(".png, .pdf or .svg"), std::string::npos) << o.text;
  o = capture(bin() + " render " + ref.string() + " --layout foo");
  EXPECT_GT(o.code, 0);
  EXPECT_NE(o.text.find("foo"), std::string::npos) << o.text;
  o = capture(bin() + " render " + ref.string() + " --width 20000");
  EXPECT_GT(o.code, 0);
}

// damaged run directories: errors that name the file and line, from the command that met them
TEST(Cli, DamagedRunFilesAreNamed) {
  const fs::path ref = reference_run();
  const fs::path d = fresh("damaged");
  ASSERT_EQ(sh("cp -a " + ref.string() + " " + d.string()), 0);
  // a row with a negative stage
  std::string s = slurp(d / "series.csv");
  const auto line2 = s.find('\n') + 1;
  const auto comma = s.find(',', s.find(',', line2) + 1);
  s.replace(comma + 1, 1, "-1");
  std::ofstream(d / "series.csv") << s;
  Output o = capture(bin() + " figure " + d.string() + " --out " + (d / "f.png").string());
  EXPECT_EQ(o.code, 1) << o.text;
  EXPECT_NE(o.text.find("series.csv:2"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("ovallab figure: error"), std::string::npos) << o.text;
  // a particles.csv cut short
  fs::path snap;
  for (const auto& e : fs::directory_iterator(d / "snapshots")) snap = e.path();
  std::string p = slurp(snap / "particles.csv");
  std::ofstream(snap / "particles.csv") << p.substr(0, p.size() / 2);
  std::ofstream(d / "series.csv") << slurp(ref / "series.csv");
  o = capture(bin() + " render " + d.string() + " --width 320 --height 240");
  EXPECT_EQ(o.code, 1) << o.text;
  EXPECT_NE(o.text.find("particles.csv:"), std::string::npos) << o.text;
}

// trade.csv's rows after its header, cell by cell (its cells hold no commas)
std::vector<std::vector<std::string>> trade_rows(const fs::path& path) {
  std::stringstream csv(slurp(path));
  std::string line;
  std::getline(csv, line);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

// ovallab trade on the tiny scene: the reference, the noise floor, a seed, a shear variant
// resumed from the prepared packing and a full variant with its own preparation
TEST(Cli, TradeMeasuresVariantsAgainstTheFloorAndTheScatter) {
  const fs::path d = fresh("trade");
  const Output o = capture(bin() + " trade " + tiny() + " --vary stage.2.strain_increment=2e-6 --vary material.kn_N_m=5e7" +
                           " --seeds 1 --out " + d.string() + " --quiet");
  ASSERT_EQ(o.code, 0) << o.text;
  for (const char* f : {"trade.csv", "trade.md", "prepared/checkpoint.bin", "runs/reference.csv", "runs/noise floor.csv"})
    EXPECT_TRUE(fs::exists(d / f)) << f;
  if (OVALLAB_HAS_RENDER) {
    EXPECT_TRUE(fs::exists(d / "trade.png"));
  }
  const auto rows = trade_rows(d / "trade.csv");
  ASSERT_EQ(rows.size(), 5u);  // reference, floor, one seed, two variants
  EXPECT_EQ(rows[0][1], "reference");
  EXPECT_EQ(rows[1][1], "noise floor");
  EXPECT_EQ(rows[3][1], "shear variant");
  EXPECT_EQ(rows[4][1], "full variant");
  const auto qp = [&](int r) { return std::stod(rows[static_cast<std::size_t>(r)][9]); };
  EXPECT_GT(qp(1), 0.0);                              // the chaos floor is not zero...
  EXPECT_LT(qp(1), qp(2));                            // ...and well below another sample's difference
  EXPECT_GT(qp(3), 0.0);                              // a variant differs from the reference
  EXPECT_TRUE(rows[3][19].empty());                   // a shear variant keeps the reference's packing
  EXPECT_FALSE(rows[4][19].empty());                  // a full variant prepares its own
  EXPECT_NE(o.text.find("| noise floor |"), std::string::npos) << o.text;
  // a bad key is refused before anything runs
  const Output bad = capture(bin() + " trade " + tiny() + " --vary material.stiffness=1 --out " + (d / "bad").string());
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.text.find("not a known key of [material]"), std::string::npos) << bad.text;
  EXPECT_FALSE(fs::exists(d / "bad/prepared"));
}

// --variant sets several keys as one run (disks with the rolling law are three keys): a full
// variant, named as asked, with its own preparation; a variant of shear keys only resumes the
// reference's packing; malformed variants are refused before anything runs
TEST(Cli, TradeVariantSetsSeveralKeysAsOneRun) {
  const fs::path d = fresh("trade_variant");
  const Output o = capture(bin() + " trade " + tiny() +
                           " --variant 'disks: sample.aspect_ratio=1.0; material.contact_law=\"rolling\";"
                           "material.rolling_friction=0.1'"
                           " --variant 'stage.2.strain_increment=2e-6;stage.2.damping_coefficient=0.1'"
                           " --out " + d.string() + " --quiet");
  ASSERT_EQ(o.code, 0) << o.text;
  const auto rows = trade_rows(d / "trade.csv");
  ASSERT_EQ(rows.size(), 4u);  // reference, floor, two variants
  EXPECT_EQ(rows[2][0], "disks");
  EXPECT_EQ(rows[2][1], "full variant");
  EXPECT_EQ(rows[2][2], "sample.aspect_ratio;material.contact_law;material.rolling_friction");
  ASSERT_FALSE(rows[2][21].empty());  // its own preparation...
  // ...of disks: another packing than the reference's ovals
  EXPECT_NE(std::stod(rows[2][21]), std::stod(rows[0][21]));
  EXPECT_GT(std::stod(rows[2][9]), 0.0);
  EXPECT_EQ(rows[3][0], "stage.2.strain_increment=2e-6; stage.2.damping_coefficient=0.1");
  EXPECT_EQ(rows[3][1], "shear variant");
  EXPECT_TRUE(rows[3][19].empty());  // the reference's packing
  EXPECT_TRUE(fs::exists(d / "runs/disks.csv"));
  // refused before anything runs, each with what to give instead
  const std::pair<std::string, std::string> bad[] = {
      {"--variant 'x: '", "sets no key"},
      {"--variant ': seed=2'", "the name before ':' is empty"},
      {"--variant 'seed=2;seed=3'", "sets seed twice"},
      {"--variant 'seed'", "is not KEY=VALUE"},
      {"--variant 'material.stiffness=1'", "not a known key of [material]"},
      {"--variant 'a: seed=2' --variant 'a: seed=3'", "given twice"},
      {"", "nothing to trade"}};
  for (const auto& [args, why] : bad) {
    const fs::path b = d / "bad";
    const Output r = capture(bin() + " trade " + tiny() + " " + args + " --out " + b.string());
    EXPECT_EQ(r.code, 1) << args << ": " << r.text;
    EXPECT_NE(r.text.find(why), std::string::npos) << args << ": " << r.text;
    EXPECT_FALSE(fs::exists(b)) << args;
  }
}

// the cells of bench's table rows that start with `prefix` (e.g. "| 3x3 |"), in order
std::vector<std::vector<std::string>> table_rows(const std::string& text, const std::string& prefix) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix, 0) != 0) continue;
    std::vector<std::string> cells;
    std::istringstream cs(line.substr(1));
    for (std::string c; std::getline(cs, c, '|');) cells.push_back(c.substr(1, c.size() - 2));
    rows.push_back(cells);
  }
  return rows;
}

// bench --order: the same copies in the tiles' order, along a Hilbert curve and shuffled, one
// row each, the same pairs and contacts; the shuffled pairs lie far apart in memory
TEST(Cli, BenchTimesEachGrainOrder) {
  const Output o = capture(bin() + " bench " + tiny() +
                           " --steps 20 --repeats 1 --threads 1 --tile 3 --order as-is --order hilbert --order shuffled");
  ASSERT_EQ(o.code, 0) << o.text;
  std::map<std::string, std::vector<std::string>> rows;  // by order
  for (const auto& cells : table_rows(o.text, "| 3x3 |")) {
    ASSERT_EQ(cells.size(), 14u) << o.text;
    EXPECT_FALSE(cells[13].empty()) << o.text;  // the lanes the row was timed on
    rows[cells[11]] = cells;
  }
  ASSERT_EQ(rows.size(), 3u) << o.text;
  for (const char* order : {"hilbert", "shuffled"}) {
    EXPECT_EQ(rows[order][1], rows["as-is"][1]) << order;  // grains
    EXPECT_EQ(rows[order][3], rows["as-is"][3]) << order;  // contacts
  }
  EXPECT_GT(std::stod(rows["shuffled"][12]), 5 * std::stod(rows["hilbert"][12])) << o.text;
  // --lanes: a row per width asked for, named, with the same contacts (the same bits)
  const Output lanes = capture(bin() + " bench " + tiny() + " --steps 20 --repeats 1 --threads 1 --lanes scalar --lanes best");
  ASSERT_EQ(lanes.code, 0) << lanes.text;
  const auto lane_rows = table_rows(lanes.text, "| 1x1 |");
  ASSERT_EQ(lane_rows.size(), 2u) << lanes.text;
  EXPECT_EQ(lane_rows[0][13], "scalar") << lanes.text;
  EXPECT_EQ(lane_rows[0][3], lane_rows[1][3]) << lanes.text;
  const Output bad_lanes = capture(bin() + " bench " + tiny() + " --lanes avx9");
  EXPECT_NE(bad_lanes.code, 0);
  EXPECT_NE(bad_lanes.text.find("--lanes"), std::string::npos) << bad_lanes.text;
  const Output bad = capture(bin() + " bench " + tiny() + " --order random");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.text.find("--order"), std::string::npos) << bad.text;
}

// a scene name with quotes and backslashes runs; the manifest records how the run was made
TEST(Cli, ManifestRecordsTheRunAndOddNamesRun) {
  const fs::path d = fresh("manifest");
  fs::create_directories(d);
  std::string text = slurp(tiny());
  text.replace(text.find("name = \"tiny\""), 13, "name = \"a \\\"quoted\\\" \\\\ name\"");
  std::ofstream(d / "s.toml") << text;
  ASSERT_EQ(sh(bin() + " run " + (d / "s.toml").string() + " --out " + (d / "run").string() + " --quiet --stop-after 200"), 0);
  ASSERT_EQ(sh(bin() + " run --resume " + (d / "run").string() + " --quiet --no-figures"), 0);
  const std::string m = slurp(d / "run/manifest.json");
  for (const char* key : {"\"commit\"", "\"compiler\"", "\"host\"", "\"started\"", "\"command_line\"", "\"wall_time_s\""})
    EXPECT_NE(m.find(key), std::string::npos) << key << " in " << m;
  EXPECT_NE(m.find("run --resume"), std::string::npos);
}

// a run with --set says so in its scene.toml, manifest, progress and frames' title, and keeps
// saying so when resumed (a sweep point or an overridden AR once showed the file's name only)
TEST(Cli, OverriddenKeysAreRecordedAndShown) {
  const fs::path d = fresh("overridden");
  const std::string out = (d / "run").string();
  const Output o = capture(bin() + " run " + tiny() + " --out " + out +
                           " --no-figures --stop-after 300 --set sample.aspect_ratio=1.25 --set seed=7 --set threads=1");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("tiny [sample.aspect_ratio=1.25; seed=7]"), std::string::npos) << o.text;
  EXPECT_NE(slurp(d / "run/scene.toml").find("overridden = \"sample.aspect_ratio=1.25; seed=7; threads=1\""),
            std::string::npos);
  ASSERT_EQ(sh(bin() + " run --resume " + out + " --quiet --no-figures --stop-after 600"), 0);
  const std::string m = slurp(d / "run/manifest.json");
  EXPECT_NE(m.find("\"sample.aspect_ratio=1.25\""), std::string::npos) << m;
  EXPECT_NE(m.find("\"seed=7\""), std::string::npos) << m;
  // a run of the run's own scene.toml with one more key: the old ones stay, the same key is replaced
  const Output again = capture(bin() + " run " + out + "/scene.toml --out " + (d / "again").string() +
                               " --no-figures --stop-after 100 --set seed=8");
  ASSERT_EQ(again.code, 0) << again.text;
  EXPECT_NE(again.text.find("tiny [sample.aspect_ratio=1.25; seed=8]"), std::string::npos) << again.text;
}

}  // namespace

// ovallab bench --tile KXxKY: the oblong copies are timed as the tile is (twice its grains,
// pairs and contacts), one snapshot of each size is written in every file form and a frame
// drawn; a tile count that is no count is named
TEST(Cli, BenchTimesTiledCopiesAndWritesTheirFiles) {
  const fs::path d = fresh("bench_tile");
  std::string cmd = bin() + " bench " + tiny() + " --steps 20 --repeats 1 --threads 1 --threads 2 --tile 1 --tile 2x1" +
                    " --snapshots " + (d / "s").string();
  if (OVALLAB_HAS_RENDER) cmd += " --frame " + (d / "f").string() + " --frame-width 320 --frame-height 180";
  const Output o = capture(cmd);
  ASSERT_EQ(o.code, 0) << o.text;
  // | tiles | grains | pairs | contacts | ... | threads | ...
  const auto row = [&](const std::string& tiles, const std::string& threads) {
    std::istringstream in(o.text);
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("| " + tiles + " |", 0) != 0) continue;
      std::vector<std::string> cells;
      std::istringstream cs(line.substr(1));
      for (std::string c; std::getline(cs, c, '|');) cells.push_back(c);
      if (cells.size() > 6 && std::stoi(cells[6]) == std::stoi(threads))
        return std::vector<long>{std::stol(cells[1]), std::stol(cells[2]), std::stol(cells[3])};
    }
    ADD_FAILURE() << "no row " << tiles << " on " << threads << " threads in\n" << o.text;
    return std::vector<long>{0, 0, 0};
  };
  const std::vector<long> one = row("1x1", "1"), two = row("2x1", "2");
  ASSERT_GT(one[0], 0);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(two[k], 2 * one[k]) << "column " << k;
  EXPECT_EQ(row("2x1", "1"), two);
  // the snapshot of the 2x1 copies: a CSV row per grain, the XML files, the legacy file
  // (snapshots/<step>: the copies go on from the tile's step, well into the shear)
  std::vector<fs::path> steps;
  for (const auto& e : fs::directory_iterator(d / "s/tiles2x1-csv/snapshots")) steps.push_back(e.path().filename());
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_GT(std::stol(steps[0].string()), 1000);
  const fs::path csv = d / "s/tiles2x1-csv/snapshots" / steps[0] / "particles.csv";
  const std::string text = slurp(csv);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), two[0] + 1) << csv;
  for (const std::string f : {"tiles2x1-xml/snapshots/STEP/grains.vtu", "tiles2x1-xml+zlib/snapshots/STEP/contacts.vtu",
                              "tiles2x1-xml/snapshots.pvd", "tiles2x1-legacy/snapshots/STEP/grains.vtk"}) {
    std::string g = f;
    if (const auto at = g.find("STEP"); at != std::string::npos) g.replace(at, 4, steps[0].string());
    EXPECT_TRUE(fs::exists(d / "s" / g)) << g;
  }
  if (OVALLAB_HAS_RENDER) {
    EXPECT_GT(fs::file_size(d / "f/tiles2x1.png"), 1000u);
  }
  for (const char* bad : {"0", "3y2", "2x", "2x0", "2000"}) {
    const Output b = capture(bin() + " bench " + tiny() + " --tile " + bad);
    EXPECT_GT(b.code, 0) << bad << ": " << b.text;
    EXPECT_NE(b.text.find("--tile '" + std::string(bad) + "'"), std::string::npos) << b.text;
  }
}

namespace ovallab::test {
namespace {

// The lane widths through the command line: the quick scene (ovals) and a mixed sample of ovals
// and disks, run on one lane and on the widest this processor has, give the same series.csv
// and checkpoint.bin, byte for byte (issue 31); a width this build does not have is refused
TEST(Cli, EveryLaneWidthWritesTheSameRun) {
  const Output listed = capture(bin() + " run --help");
  ASSERT_NE(listed.text.find("--lanes"), std::string::npos) << listed.text;
  // the widest: the first target the help lists after "best"
  const auto at = listed.text.find("or one of ");
  ASSERT_NE(at, std::string::npos) << listed.text;
  const std::string widest = listed.text.substr(at + 10, listed.text.find_first_of(", ", at + 10) - (at + 10));
  ASSERT_NE(widest, "scalar") << "a vector target to compare with";
  const fs::path d = fresh("lanes");
  const std::string quick = std::string(OVALLAB_ASSETS) + "/scenes/quick.toml";
  const std::string mixed = " --set 'sample.aspect_ratios=[1.43, 1.0]' --set 'sample.number_fractions=[0.6, 0.4]' --stop-after 60000";
  for (const auto& [name, extra] : {std::pair<std::string, std::string>{"quick", ""}, {"mixed", mixed}}) {
    SCOPED_TRACE(name);
    for (const std::string& lanes : {std::string("scalar"), widest})
      ASSERT_EQ(sh(bin() + " run " + quick + " --out " + (d / (name + "-" + lanes)).string() + " --lanes " + lanes +
                   " --no-figures --no-frames --quiet" + extra),
                0);
    const fs::path one = d / (name + "-scalar"), wide = d / (name + "-" + widest);
    EXPECT_EQ(slurp(one / "series.csv"), slurp(wide / "series.csv"));
    EXPECT_EQ(slurp(one / "checkpoint.bin"), slurp(wide / "checkpoint.bin"));
    EXPECT_GT(slurp(one / "series.csv").size(), 10000u);
  }
  const Output bad = capture(bin() + " run " + quick + " --out " + (d / "bad").string() + " --lanes avx9");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.text.find("--lanes"), std::string::npos) << bad.text;
  EXPECT_FALSE(fs::exists(d / "bad"));
}

}  // namespace
}  // namespace ovallab::test
