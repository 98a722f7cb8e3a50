// The worker/window exchange of ovallab-gui: the engine thread publishes snapshots while
// readers take them and send commands. Built twice: plainly (gui_tests) and with
// -fsanitize=thread (gui_worker_tsan_test), where any data race fails the run.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <functional>
#include <string>
#include <thread>

#include <unistd.h>

#include "worker.h"
#include "ovallab/protocol/scene.h"
#include "../common/scratch.h"
#include "process.h"
#include "worker_waits.h"

using namespace ovallab::gui;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

#ifdef OVALLAB_TSAN_BUILD
constexpr auto slow = 10;  // TSan runs the engine about ten times slower
#else
constexpr auto slow = 1;
#endif

using ovallab::gui::test::cmd;
using ovallab::gui::test::wait_for;

bool has_message(const Snapshot& s, const std::string& start) {
  for (const auto& m : s.messages)
    if (m.rfind(start, 0) == 0) return true;
  return false;
}

// one directory per process: ctest runs gui_tests and gui_worker_tsan_test at the same time,
// and each deleted the other's fixed directories before it wrote its own
std::string temp_dir(const std::string& name) { return ovallab::test::scratch("gui_" + name).string(); }

}  // namespace

TEST(GuiWorker, StepCountIsExactAndPublished) {
  Worker w(OVALLAB_QUICK_SCENE);
  EXPECT_FALSE(w.latest()->panel.running);
  ASSERT_EQ(w.latest()->frame->particles.size(), 512u);
  w.send(cmd(Command::Kind::Step, 0, 300));
  const auto s = wait_for(w, [](const Snapshot& s) { return s.panel.row.step == 300 && !s.panel.running; });
  EXPECT_EQ(s->panel.row.step, 300);
  EXPECT_EQ(s->frame->step, 300);
  EXPECT_FALSE(s->panel.running);
  EXPECT_EQ(w.steps_done(), 300);
  EXPECT_GT(s->panel.dt_critical_s, s->panel.dt_s);
}

// a scene large enough that the engine's pool splits its loops over both threads: under
// ThreadSanitizer this is the run that checks the engine's threads, not only the worker's
TEST(GuiWorker, EngineThreadsSplitTheWorkWhileTheWindowReads) {
  Worker w(OVALLAB_SPLIT_SCENE);
  std::atomic<bool> stop{false};
  std::thread reader([&] {
    while (!stop.load()) {
      const auto s = w.latest();
      double sum = 0;
      for (const auto& p : s->frame->particles) sum += p.x + p.fn_sum_N;
      EXPECT_TRUE(sum == sum);
      std::this_thread::sleep_for(1ms);
    }
  });
  w.send(cmd(Command::Kind::Step, 0, 200));
  const auto s = wait_for(w, [](const Snapshot& s) { return s.panel.row.step == 200 && !s.panel.running; }, 60s);
  stop = true;
  reader.join();
  ASSERT_EQ(s->panel.row.step, 200);
  EXPECT_EQ(s->panel.threads, 2);
  EXPECT_GT(s->panel.split_loops, 200u);  // both passes of every step
  EXPECT_EQ(s->panel.threads_used, 2);
  EXPECT_GT(s->panel.row.n_contacts, 50);  // the contact law runs too
}

// a reader thread takes snapshots and sends commands while this thread sends its own
TEST(GuiWorker, ReadersAndCommandsWhileRunning) {
  Worker w(OVALLAB_QUICK_SCENE, /*play=*/true);
  std::atomic<bool> stop{false};
  std::atomic<int> taken{0};
  std::thread reader([&] {
    std::uint64_t last = 0;
    std::int64_t last_step = -1;
    int k = 0;
    while (!stop.load()) {
      const auto s = w.latest();
      EXPECT_GE(s->serial, last);
      last = s->serial;
      ASSERT_TRUE(s->frame);
      EXPECT_EQ(s->frame->particles.size(), 512u);
      EXPECT_GE(s->panel.row.step, last_step);  // no restart in this test: steps only grow
      last_step = s->panel.row.step;
      // touch what the window draws: every grain and contact of the frame
      double sum = 0;
      for (const auto& p : s->frame->particles) sum += p.x + p.fn_sum_N;
      for (const auto& c : s->frame->contacts) sum += c.fn_N;
      EXPECT_TRUE(sum == sum);
      if (++k % 7 == 0) w.send(cmd(Command::Kind::Speed, 0, (k / 7) % 2 ? 20 : 0));
      if (k % 150 == 0) w.send(cmd(Command::Kind::SetStageKey, 1e5, 0, "lateral_stress_Pa"));  // few: messages are a ring
      ++taken;
      std::this_thread::sleep_for(1ms);
    }
  });
  w.send(cmd(Command::Kind::SetStageKey, 0.003, 0, "amplitude"));
  w.send(cmd(Command::Kind::SetStageKey, 3e-7, 0, "strain_increment"));
  w.send(cmd(Command::Kind::SetStageKey, 0.5, 0, "friction"));  // not live: it changes the contacts' history
  w.send(cmd(Command::Kind::SetGrainCount, 1000));
  w.send(cmd(Command::Kind::SetStiffness, 1e9));
  w.send(cmd(Command::Kind::SetTimeStep, 1.0));
  std::this_thread::sleep_for(300ms);
  w.send(cmd(Command::Kind::Pause));
  w.send(cmd(Command::Kind::Step, 0, 50));
  std::this_thread::sleep_for(200ms);
  w.send(cmd(Command::Kind::Play));
  std::this_thread::sleep_for(500ms);
  stop = true;
  reader.join();
  const auto s = w.latest();
  EXPECT_GT(taken.load(), 10);
  EXPECT_GT(w.steps_done(), 50);
  EXPECT_TRUE(has_message(*s, "set amplitude"));
  EXPECT_TRUE(has_message(*s, "set strain_increment"));
  EXPECT_TRUE(has_message(*s, "refused: friction is not a live key of cyclic_shear stages"));
  EXPECT_TRUE(has_message(*s, "refused: the grain count"));
  EXPECT_TRUE(has_message(*s, "refused: kn and kt"));
  EXPECT_TRUE(has_message(*s, "refused: dt = 1 s"));
  EXPECT_EQ(s->panel.live_kind, "cyclic_shear");
  EXPECT_DOUBLE_EQ(s->panel.live_value("amplitude"), 0.003);
  EXPECT_DOUBLE_EQ(s->panel.live_value("strain_increment"), 3e-7);
  w.stop();
  w.stop();  // idempotent
}

TEST(GuiWorker, CheckpointRoundTripAndRestart) {
  const std::string dir = temp_dir("checkpoint");
  Worker w(OVALLAB_QUICK_SCENE);
  w.send(cmd(Command::Kind::Step, 0, 600));
  auto s = wait_for(w, [](const Snapshot& s) { return s.panel.row.step == 600 && !s.panel.running; });
  ASSERT_EQ(s->panel.row.step, 600);
  const double e600 = s->panel.row.void_ratio;
  w.send(cmd(Command::Kind::SaveCheckpoint, 0, 0, dir));
  w.send(cmd(Command::Kind::Step, 0, 400));
  s = wait_for(w, [](const Snapshot& s) { return s.panel.row.step == 1000 && !s.panel.running; });
  ASSERT_EQ(s->panel.row.step, 1000);
  EXPECT_TRUE(fs::exists(dir + "/checkpoint.bin"));
  EXPECT_TRUE(fs::exists(dir + "/series.csv"));
  w.send(cmd(Command::Kind::OpenCheckpoint, 0, 0, dir));
  s = wait_for(w, [](const Snapshot& s) { return s.panel.row.step == 600; });
  ASSERT_EQ(s->panel.row.step, 600);
  EXPECT_DOUBLE_EQ(s->panel.row.void_ratio, e600);  // the restored state, bit for bit
  EXPECT_EQ(s->frame->series.size(), 2u);           // rows at 250 and 500 (series_every 250)
  w.send(cmd(Command::Kind::OpenCheckpoint, 0, 0, dir + "/missing"));
  w.send(cmd(Command::Kind::Restart));
  s = wait_for(w, [](const Snapshot& s) { return s.panel.row.step == 0 && has_message(s, "restarted"); });
  EXPECT_EQ(s->panel.row.step, 0);
  EXPECT_TRUE(has_message(*s, "failed: "));  // the missing checkpoint, named
  EXPECT_TRUE(s->frame->series.empty());
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// the CLI with an argv (no shell: no path is pasted into a command line)
int cli(std::vector<std::string> args) {
  args.insert(args.begin(), OVALLAB_BIN);
  for (const char* a : {"--no-figures", "--no-frames", "--quiet"}) args.emplace_back(a);
  return ovallab::test::run_program(args, temp_dir("cli.log")).code;
}

// a checkpoint saved in the window is a run directory that `ovallab run --resume` continues,
// to the same bits as a headless run of the scene
TEST(GuiWorker, GuiCheckpointIsResumedByTheCli) {
  const std::string gui = temp_dir("gui_to_cli"), ref = temp_dir("gui_to_cli_ref");
  {
    Worker w(OVALLAB_QUICK_SCENE);
    w.send(cmd(Command::Kind::Step, 0, 600));
    wait_for(w, [](const Snapshot& s) { return s.panel.row.step == 600 && !s.panel.running; });
    w.send(cmd(Command::Kind::SaveCheckpoint, 0, 0, gui));
  }
  ASSERT_TRUE(fs::exists(gui + "/scene.toml"));
  ASSERT_EQ(cli({"run", "--resume", gui, "--stop-after", "1600"}), 0);
  ASSERT_EQ(cli({"run", OVALLAB_QUICK_SCENE, "--out", ref, "--stop-after", "1600"}), 0);
  EXPECT_EQ(slurp(gui + "/series.csv"), slurp(ref + "/series.csv"));
  EXPECT_EQ(slurp(gui + "/checkpoint.bin"), slurp(ref + "/checkpoint.bin"));
}

// a live key edited to the value it has, and dt to the run's own, change no bit: the window's run
// goes on as the CLI's (an edit used to be recorded and rebuild the stage's control)
TEST(GuiWorker, AnEditToTheValueItHasLeavesEveryBit) {
  const std::string gui = temp_dir("same_value"), ref = temp_dir("same_value_ref");
  const ovallab::Scene quick = ovallab::load_scene(OVALLAB_QUICK_SCENE);
  const auto& shear = std::get<ovallab::CyclicShearStage>(quick.stages[1].params);
  {
    Worker w(OVALLAB_QUICK_SCENE);
    w.send(cmd(Command::Kind::Step, 0, 72000));  // into the cyclic shear (it starts near 70 160)
    auto s = wait_for(w, [](const Snapshot& s) { return s.panel.row.step == 72000 && !s.panel.running; }, 60s * slow);
    ASSERT_EQ(s->panel.stage_index, 1) << "not shearing at step 72000";
    w.send(cmd(Command::Kind::SetStageKey, shear.strain_increment, 0, "strain_increment"));
    w.send(cmd(Command::Kind::SetStageKey, shear.lateral_stress_Pa, 0, "lateral_stress_Pa"));
    w.send(cmd(Command::Kind::SetStageKey, shear.amplitude, 0, "amplitude"));
    w.send(cmd(Command::Kind::SetTimeStep, s->panel.dt_s));
    w.send(cmd(Command::Kind::Step, 0, 1000));
    s = wait_for(w, [](const Snapshot& s) { return s.panel.row.step == 73000 && !s.panel.running; }, 60s * slow);
    EXPECT_TRUE(has_message(*s, "strain_increment = ")) << "the edit was not taken";
    w.send(cmd(Command::Kind::SaveCheckpoint, 0, 0, gui));
  }
  ASSERT_EQ(cli({"run", OVALLAB_QUICK_SCENE, "--out", ref, "--stop-after", "73000"}), 0);
  EXPECT_EQ(slurp(gui + "/series.csv"), slurp(ref + "/series.csv"));
  EXPECT_EQ(slurp(gui + "/checkpoint.bin"), slurp(ref + "/checkpoint.bin"));
  EXPECT_NE(slurp(gui + "/scene.toml").find("overridden = \"\""), std::string::npos) << slurp(gui + "/scene.toml");
}

// a time step edited in the window is the run's: its checkpoint resumes at the edited dt, and
// the CLI goes on to the same bits as the window (it once resumed at the scene file's dt)
TEST(GuiWorker, EditedTimeStepReachesTheCheckpoint) {
  const std::string gui = temp_dir("dt_edit"), later = temp_dir("dt_edit_later");
  Worker w(OVALLAB_QUICK_SCENE);
  w.send(cmd(Command::Kind::Step, 0, 300));
  wait_for(w, [](const Snapshot& s) { return s.panel.row.step == 300 && !s.panel.running; });
  w.send(cmd(Command::Kind::SetTimeStep, 2e-6));
  w.send(cmd(Command::Kind::Step, 0, 300));
  auto s = wait_for(w, [](const Snapshot& s) { return s.panel.row.step == 600 && !s.panel.running; });
  ASSERT_DOUBLE_EQ(s->panel.dt_s, 2e-6) << "the edit was refused";
  w.send(cmd(Command::Kind::SaveCheckpoint, 0, 0, gui));
  w.send(cmd(Command::Kind::Step, 0, 400));
  s = wait_for(w, [](const Snapshot& s) { return s.panel.row.step == 1000 && !s.panel.running; });
  w.send(cmd(Command::Kind::SaveCheckpoint, 0, 0, later));
  w.stop();
  ASSERT_TRUE(fs::exists(later + "/checkpoint.bin"));
  EXPECT_NE(slurp(gui + "/scene.toml").find("dt_s = 2e-06"), std::string::npos) << slurp(gui + "/scene.toml");
  ASSERT_EQ(cli({"run", "--resume", gui, "--stop-after", "1000"}), 0);
  EXPECT_EQ(slurp(gui + "/series.csv"), slurp(later + "/series.csv"));
  EXPECT_EQ(slurp(gui + "/checkpoint.bin"), slurp(later + "/checkpoint.bin"));
}

// and a headless run opens in the window and goes on from its checkpoint, to the same bits
TEST(GuiWorker, CliRunOpensInTheGui) {
  const std::string run = temp_dir("cli_to_gui"), ref = temp_dir("cli_to_gui_ref");
  ASSERT_EQ(cli({"run", OVALLAB_QUICK_SCENE, "--out", run, "--stop-after", "600"}), 0);
  ASSERT_EQ(cli({"run", OVALLAB_QUICK_SCENE, "--out", ref, "--stop-after", "1000"}), 0);
  Worker w(OVALLAB_SPLIT_SCENE);  // another scene: opening a run brings its own
  w.send(cmd(Command::Kind::OpenCheckpoint, 0, 0, run));
  auto s = wait_for(w, [](const Snapshot& s) { return s.panel.row.step == 600; });
  ASSERT_EQ(s->panel.row.step, 600);
  EXPECT_EQ(s->frame->particles.size(), 512u);
  w.send(cmd(Command::Kind::Step, 0, 400));
  s = wait_for(w, [](const Snapshot& s) { return s.panel.row.step == 1000 && !s.panel.running; });
  ASSERT_EQ(s->panel.row.step, 1000);
  // the window's measures at step 1000 are the headless run's row at step 1000
  const std::string csv = slurp(ref + "/series.csv");
  EXPECT_NE(csv.find(ovallab::series_line(s->panel.row)), std::string::npos) << ovallab::series_line(s->panel.row);
}

// closing the window while running: what was queued before the close is still carried out
TEST(GuiWorker, StopAppliesQueuedCommands) {
  const std::string dir = temp_dir("on_close");
  {
    Worker w(OVALLAB_QUICK_SCENE, /*play=*/true);
    std::this_thread::sleep_for(std::chrono::milliseconds(50 * slow));
    w.send(cmd(Command::Kind::SaveCheckpoint, 0, 0, dir));
  }  // the destructor stops and joins
  EXPECT_TRUE(fs::exists(dir + "/checkpoint.bin"));
  EXPECT_TRUE(fs::exists(dir + "/manifest.json"));
}
