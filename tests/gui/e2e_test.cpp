// ovallab-gui end to end under Xvfb, driven by xdotool's synthetic mouse and keys as a user
// drives it: play and pause, pick a grain, drag the timeline back, branch, record, replay.
// Each test asserts on what it produced (the log, the files, the pixels, the movie's frames).
// Without Xvfb (no display to run in) each skips, saying so; xdotool and ffmpeg are test
// dependencies like GoogleTest (bash tools/install-deps.sh --test), so without them a test
// fails, naming the package, rather than passing untested. The window prints where
// its widgets are (OVALLAB_GUI_TEST=1) and every message it logs, so the test knows where to
// click and what happened.
#include <gtest/gtest.h>
#include <stb_image.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "../common/scratch.h"
#include "process.h"
#include "xsession.h"

namespace fs = std::filesystem;
using namespace ovallab::test;

namespace {

std::string scratch_path(const std::string& name) { return ovallab::test::scratch("e2e_" + name).string(); }

void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

class GuiE2E : public ::testing::Test {
 protected:
  void SetUp() override {
    if (which("Xvfb").empty()) GTEST_SKIP() << "Xvfb is not installed: no display to drive the window in (apt-get install xvfb)";
    ASSERT_FALSE(which("xdotool").empty()) << "xdotool is not installed (apt-get install xdotool, or bash tools/install-deps.sh --test)";
    x_ = std::make_unique<XServer>();
    dir_ = scratch_path(::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  // the window in the test's own directory (its Output folder, ovallab-gui-out, lands there)
  Child& open(std::vector<std::string> args) {
    args.insert(args.begin(), OVALLAB_GUI_EXE);
    std::vector<std::string> env = x_->env();
    env.emplace_back("OVALLAB_GUI_TEST=1");
    env.emplace_back("ASAN_OPTIONS=detect_leaks=0");  // the GL driver's leaks, see screenshot_test.cpp
    gui_ = std::make_unique<Child>(args, dir_ + "/gui.log", env, dir_);
    EXPECT_TRUE(gui_->wait_for_output("ovallab-gui: rect timeline", 60)) << gui_->output();
    sleep_s(0.3);
    return *gui_;
  }
  bool xdo(const std::vector<std::string>& args) { return x_->xdotool(args, dir_ + "/xdotool.log"); }
  std::array<int, 4> rect(const std::string& name) { return window_rect(gui_->output(), name); }
  void click(const std::string& name) {
    const auto r = rect(name);
    ASSERT_GE(r[0], 0) << name << " is not on the screen:\n" << gui_->output();
    ASSERT_TRUE(xdo({"mousemove", std::to_string((r[0] + r[2]) / 2), std::to_string((r[1] + r[3]) / 2)}));
    sleep_s(0.15);
    ASSERT_TRUE(xdo({"click", "1"}));
  }
  // a key to the window: the pointer over it gives it the focus (no window manager)
  void key(const std::string& k) {
    const auto r = rect("cell");
    xdo({"mousemove", std::to_string(r[2] + 5), std::to_string(r[1] + 5)});
    ASSERT_TRUE(xdo({"key", k}));
  }
  // the cursor dragged along the timeline from its right end to `fraction` of its length
  void drag_timeline(double fraction) {
    const auto r = rect("timeline");
    const int y = (r[1] + r[3]) / 2;
    ASSERT_TRUE(xdo({"mousemove", std::to_string(r[2] - 4), std::to_string(y)}));
    sleep_s(0.2);
    ASSERT_TRUE(xdo({"mousedown", "1"}));
    for (int k = 1; k <= 4; ++k) {  // in a few moves, as a hand drags (a redraw sees each)
      const double f = 1.0 - (1.0 - fraction) * k / 4.0;
      sleep_s(0.15);
      ASSERT_TRUE(xdo({"mousemove", std::to_string(int(r[0] + f * (r[2] - r[0]))), std::to_string(y)}));
    }
    sleep_s(0.2);
    ASSERT_TRUE(xdo({"mouseup", "1"}));
  }
  int quit() {
    key("ctrl+q");
    return gui_->wait(60);
  }
  std::string log() const { return gui_->output(); }
  // the seek the window reports after a drag: the step it landed on
  long long scrubbed_step() {
    EXPECT_TRUE(gui_->wait_for_output("(exact: ", 60)) << log();
    return number_after(log(), "ovallab-gui: at step ");
  }

  std::unique_ptr<XServer> x_;
  std::unique_ptr<Child> gui_;
  std::string dir_;
};

struct Png {
  int w = 0, h = 0;
  std::vector<unsigned char> px;
  explicit Png(const std::string& path) {
    int n = 0;
    unsigned char* p = stbi_load(path.c_str(), &w, &h, &n, 3);
    if (p) px.assign(p, p + static_cast<std::size_t>(w) * h * 3);
    stbi_image_free(p);
  }
  // the pixels of a rectangle, to compare two pictures' parts
  std::vector<unsigned char> crop(int x0, int y0, int x1, int y1) const {
    std::vector<unsigned char> out;
    for (int y = std::max(0, y0); y < std::min(h, y1); ++y)
      out.insert(out.end(), px.begin() + 3 * (static_cast<std::size_t>(y) * w + std::max(0, x0)),
                 px.begin() + 3 * (static_cast<std::size_t>(y) * w + std::min(w, x1)));
    return out;
  }
};

int cli(std::vector<std::string> args, const std::string& log) {
  args.insert(args.begin(), OVALLAB_BIN);
  for (const char* a : {"--no-figures", "--no-frames", "--quiet"}) args.emplace_back(a);
  return run_program(args, log).code;
}

}  // namespace

// Play with the mouse, pause with the space bar, pick the grain under a click
TEST_F(GuiE2E, PlayPauseAndPickAGrain) {
  open({OVALLAB_QUICK_SCENE, "--paused"});
  click("play");
  ASSERT_TRUE(gui_->wait_for_output("playing from step 0")) << log();
  sleep_s(0.8);
  key("space");
  ASSERT_TRUE(gui_->wait_for_output("paused at step")) << log();
  const long long paused = number_after(log(), "paused at step ");
  EXPECT_GT(paused, 0);
  // a click at the middle of the cell picks the grain whose outline holds it
  const auto cell = rect("cell");
  ASSERT_TRUE(xdo({"mousemove", std::to_string((cell[0] + cell[2]) / 2), std::to_string((cell[1] + cell[3]) / 2)}));
  sleep_s(0.2);
  ASSERT_TRUE(xdo({"click", "1"}));
  ASSERT_TRUE(gui_->wait_for_output("picked ")) << log();
  const std::string l = log();
  const auto at = l.rfind("picked grain ");
  ASSERT_NE(at, std::string::npos) << l;
  int id = -1;
  double x = 0, y = 0, a = 0, cx = 0, cy = 0;
  ASSERT_EQ(std::sscanf(l.c_str() + at, "picked grain %d at (%lf, %lf) mm, a = %lf mm (clicked at (%lf, %lf) mm)", &id, &x, &y, &a,
                        &cx, &cy), 6)
      << l.substr(at, 200);
  EXPECT_GE(id, 0);
  EXPECT_LT(id, 512);
  EXPECT_LE(std::hypot(x - cx, y - cy), a + 1e-3) << "the grain picked is not under the click";
  EXPECT_EQ(quit(), 0) << log();
  EXPECT_NE(log().find(std::to_string(paused) + " steps of 512 grains"), std::string::npos) << log();
}

// Drag the timeline back: the window shows the older step, and its header and grains are
// pixel for pixel those of a window that stepped straight there
TEST_F(GuiE2E, DragTheTimelineBackShowsTheOlderStep) {
  open({OVALLAB_QUICK_SCENE, "--after-steps", "1500", "--history-every", "250"});
  ASSERT_TRUE(gui_->wait_for_output("paused at step 1500")) << log();
  sleep_s(0.3);
  drag_timeline(0.4);
  const long long step = scrubbed_step();
  ASSERT_GT(step, 0);
  ASSERT_LT(step, 1500);
  key("s");
  const std::string shot = "ovallab-gui-out/screenshot_" + std::to_string(step) + ".png";
  ASSERT_TRUE(gui_->wait_for_output("screenshot " + shot)) << log();
  const auto cell = rect("cell");
  EXPECT_EQ(quit(), 0) << log();
  // the same step, stepped to without a history
  const std::string ref = dir_ + "/ref.png";
  const auto r = run_program({OVALLAB_GUI_EXE, OVALLAB_QUICK_SCENE, "--after-steps", std::to_string(step), "--screenshot", ref,
                              "--quit"},
                             dir_ + "/ref.log", 120, x_->env());
  ASSERT_EQ(r.code, 0) << r.text;
  const Png a(dir_ + "/" + shot), b(ref);
  ASSERT_EQ(a.w, 1600);
  ASSERT_EQ(b.w, 1600);
  // the header over the scene view ("quick  step N  t = ..."), and the grains in the cell
  EXPECT_TRUE(a.crop(cell[0], 20, 1600, cell[1] - 4) == b.crop(cell[0], 20, 1600, cell[1] - 4)) << "the headers differ";
  EXPECT_TRUE(a.crop(cell[0], cell[1], cell[2], cell[3]) == b.crop(cell[0], cell[1], cell[2], cell[3])) << "the grains differ";
  // and the header is not that of the newest step
  const auto head = run_program({OVALLAB_GUI_EXE, OVALLAB_QUICK_SCENE, "--after-steps", "1500", "--screenshot", dir_ + "/head.png",
                                 "--quit"},
                                dir_ + "/head.log", 120, x_->env());
  ASSERT_EQ(head.code, 0) << head.text;
  EXPECT_FALSE(Png(dir_ + "/head.png").crop(cell[0], 20, 1600, cell[1] - 4) == a.crop(cell[0], 20, 1600, cell[1] - 4));
}

// Drag back, branch with B: the branch resumes with the CLI to the uninterrupted run's bits
TEST_F(GuiE2E, BranchFromTheTimelineResumesBitExactly) {
  open({OVALLAB_QUICK_SCENE, "--after-steps", "1200", "--history-every", "250"});
  ASSERT_TRUE(gui_->wait_for_output("paused at step 1200")) << log();
  sleep_s(0.3);
  drag_timeline(0.5);
  const long long step = scrubbed_step();
  ASSERT_GT(step, 0);
  key("b");
  const std::string fork = dir_ + "/ovallab-gui-out/fork_" + std::to_string(step);
  ASSERT_TRUE(gui_->wait_for_output("branched at step " + std::to_string(step))) << log();
  key("b");  // again: the directory is there now
  ASSERT_TRUE(gui_->wait_for_output("exists and is not empty")) << log();
  EXPECT_EQ(quit(), 0) << log();
  const std::string ref = dir_ + "/ref";
  ASSERT_EQ(cli({"run", "--resume", fork, "--stop-after", "2000"}, dir_ + "/resume.log"), 0) << slurp_file(dir_ + "/resume.log");
  ASSERT_EQ(cli({"run", OVALLAB_QUICK_SCENE, "--out", ref, "--stop-after", "2000"}, dir_ + "/ref.log"), 0);
  EXPECT_EQ(slurp_file(fork + "/checkpoint.bin"), slurp_file(ref + "/checkpoint.bin"));
  EXPECT_EQ(slurp_file(fork + "/series.csv"), slurp_file(ref + "/series.csv"));
}

// Record two seconds with the Record button: the movie has the frames the window says it wrote
TEST_F(GuiE2E, RecordTwoSeconds) {
  ASSERT_FALSE(which("ffmpeg").empty() || which("ffprobe").empty())
      << "ffmpeg is not installed (apt-get install ffmpeg, or bash tools/install-deps.sh --test)";
  open({OVALLAB_QUICK_SCENE});  // playing
  click("record");
  ASSERT_TRUE(gui_->wait_for_output("ovallab-gui: recording ")) << log();
  sleep_s(2.0);
  click("record");
  ASSERT_TRUE(gui_->wait_for_output("ovallab-gui: recorded ")) << log();
  EXPECT_EQ(quit(), 0) << log();
  const std::string l = log();
  long long frames = 0;
  int w = 0, h = 0;
  char path[512] = {};
  ASSERT_EQ(std::sscanf(l.c_str() + l.rfind("recorded "), "recorded %lld frames (%d x %d) to %511s", &frames, &w, &h, path), 4)
      << l;
  EXPECT_GE(frames, 3) << "two seconds of a 512-grain run are more than a few frames of 500 steps";
  const std::string movie = dir_ + "/" + path;
  EXPECT_FALSE(fs::exists(movie + ".part"));
  const auto probe = run_program({"ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                                  "stream=nb_read_frames,width,height", "-of", "csv=p=0", movie},
                                 dir_ + "/probe.log");
  ASSERT_EQ(probe.code, 0) << probe.text;
  EXPECT_EQ(probe.text, std::to_string(w) + "," + std::to_string(h) + "," + std::to_string(frames) + "\n");
}

// --record with --quit: a frame every --record-every steps from the start, no more, no fewer
TEST_F(GuiE2E, RecordOptionKeepsTheFixedFrameStep) {
  ASSERT_FALSE(which("ffmpeg").empty() || which("ffprobe").empty())
      << "ffmpeg is not installed (apt-get install ffmpeg, or bash tools/install-deps.sh --test)";
  const std::string movie = dir_ + "/run.mp4";
  const auto r = run_program({OVALLAB_GUI_EXE, OVALLAB_QUICK_SCENE, "--record", movie, "--record-every", "200", "--after-steps",
                              "2000", "--quit", "--size", "801x601"},
                             dir_ + "/rec.log", 120, x_->env());
  ASSERT_EQ(r.code, 0) << r.text;
  EXPECT_NE(r.text.find("recorded 11 frames (800 x 600) to " + movie), std::string::npos) << r.text;  // steps 0, 200 .. 2000
  const auto probe = run_program({"ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                                  "stream=nb_read_frames,width,height", "-of", "csv=p=0", movie},
                                 dir_ + "/probe.log");
  EXPECT_EQ(probe.text, "800,600,11\n");
  // and a second recording into the same file is refused before any window
  const auto again = run_program({OVALLAB_GUI_EXE, OVALLAB_QUICK_SCENE, "--record", movie, "--quit"}, dir_ + "/again.log", 60,
                                 x_->env());
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.text.find("--record"), std::string::npos) << again.text;
}

// Replay a run: drag to a snapshot, ask for the exact state (E), branch it (B), take a
// screenshot (S); the run directory is the same, byte for byte and date for date, afterwards
TEST_F(GuiE2E, ReplayWritesNothingIntoTheRun) {
  const std::string run = dir_ + "/run";
  ASSERT_EQ(cli({"run", OVALLAB_QUICK_SCENE, "--out", run, "--stop-after", "3000", "--set", "output.snapshot_every=1000"},
                dir_ + "/run.log"),
            0);
  std::map<std::string, std::string> before;
  const auto listing = [&] {
    std::map<std::string, std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(run))
      out[fs::relative(e.path(), run).string()] = (e.is_regular_file() ? slurp_file(e.path().string()) : "<dir>") + "|" +
                                                   std::to_string(fs::last_write_time(e.path()).time_since_epoch().count());
    return out;
  };
  before = listing();
  open({"--replay", run});
  drag_timeline(0.45);
  sleep_s(0.4);
  key("Left");  // to the snapshot before the cursor (1000), a step with its own series row
  sleep_s(0.4);
  key("e");
  const long long step = scrubbed_step();
  ASSERT_EQ(step, 1000) << log();
  EXPECT_NE(log().find("re-stepped 1000 steps"), std::string::npos) << log();
  EXPECT_NE(log().find("its measures are series.csv's row, to the last digit"), std::string::npos) << log();
  key("b");
  ASSERT_TRUE(gui_->wait_for_output("branched at step " + std::to_string(step))) << log();
  key("s");
  ASSERT_TRUE(gui_->wait_for_output("screenshot ")) << log();
  EXPECT_EQ(quit(), 0) << log();
  EXPECT_TRUE(listing() == before) << "the replayed run directory changed";
  EXPECT_TRUE(fs::exists(dir_ + "/ovallab-gui-out/fork_" + std::to_string(step) + "/checkpoint.bin"));
}
