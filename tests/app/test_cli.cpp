// The ovallab binary as a user runs it: resume bit-exactly, SIGINT, frames change nothing,
// bad input exits non-zero with a message.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int sh(const std::string& cmd) {
  const int rc = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string bin() { return OVALLAB_BIN; }
std::string tiny() { return std::string(OVALLAB_TESTDATA) + "/tiny.toml"; }

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ovallab_cli_" + name);
  fs::remove_all(d);
  return d;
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
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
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
  const std::string cmd = bin() + " run " + (d / "s.toml").string() + " --out " + (d / "o").string() + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string msg;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) msg += buf;
  EXPECT_NE(pclose(p), 0);
  EXPECT_NE(msg.find("critical step"), std::string::npos) << msg;
}

}  // namespace
