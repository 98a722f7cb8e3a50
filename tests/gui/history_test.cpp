// The window's timeline without a window: the history's keyframes, going back and on again
// to the same bits, a replayed run directory that is never written, and branches from either
// that the CLI resumes bit-exactly.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <thread>

#include "../common/scratch.h"
#include "history.h"
#include "process.h"
#include "worker_waits.h"
#include "worker.h"

using namespace ovallab::gui;
using namespace std::chrono_literals;
namespace fs = std::filesystem;
using ovallab::test::slurp_file;

namespace {

using ovallab::gui::test::cmd;
using ovallab::gui::test::wait_for;

bool has_message(const Snapshot& s, const std::string& part) {
  for (const auto& m : s.messages)
    if (m.find(part) != std::string::npos) return true;
  return false;
}

// stepped to `step` and paused (a Step command's end, or a seek's)
bool paused_at(const Snapshot& s, std::int64_t step) {
  return s.panel.row.step == step && !s.panel.running && s.timeline.seeking_to < 0;
}

std::string temp_dir(const std::string& name) { return ovallab::test::scratch("hist_" + name).string(); }

int cli(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> argv{OVALLAB_BIN};
  argv.insert(argv.end(), args.begin(), args.end());
  for (const char* a : {"--no-figures", "--no-frames", "--quiet"}) argv.emplace_back(a);
  return ovallab::test::run_program(argv, log).code;
}

WorkerSettings every(std::int64_t steps) {
  WorkerSettings s;
  s.history_every = steps;
  return s;
}

// every file of a directory with its bytes and modification time
std::map<std::string, std::string> listing(const std::string& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const auto t = fs::last_write_time(e.path()).time_since_epoch().count();
    out[fs::relative(e.path(), dir).string()] =
        (e.is_regular_file() ? slurp_file(e.path().string()) : std::string("<dir>")) + "|" + std::to_string(t);
  }
  return out;
}

}  // namespace

// the ring keeps exact states within its budget, the oldest going first
TEST(GuiHistory, RingKeepsItsBudgetAndFindsTheKeyframeBefore) {
  ovallab::Run run(ovallab::load_scene(OVALLAB_QUICK_SCENE));
  History h(1024, 100);
  h.add(run);
  for (int k = 0; k < 400; ++k) {
    run.step();
    if (h.due(run.sim().step_count())) h.add(run);
  }
  ASSERT_EQ(h.size(), 5u);  // steps 0, 100, ..., 400
  EXPECT_EQ(h.at_or_before(250)->step(), 200);
  EXPECT_EQ(h.at_or_before(400)->step(), 400);
  const double per_grain = double(h.bytes()) / double(h.size()) / 512.0;
  std::printf("a kept state of 512 grains: %.0f bytes a grain\n", per_grain);
  EXPECT_GT(per_grain, 64.0);  // at least the grains' rows
  EXPECT_LT(per_grain, 2000.0);
  // a budget a byte short of what they hold: the oldest goes
  h.set_budget_mb((double(h.bytes()) - 1) / 1048576.0);
  EXPECT_EQ(h.size(), 4u);
  EXPECT_EQ(h.first_step(), 100);
  EXPECT_EQ(h.at_or_before(50), nullptr);
  h.drop_after(300);
  EXPECT_EQ(h.last_step(), 300);
  // the newest stays whatever the budget
  h.set_budget_mb(1e-6);
  EXPECT_EQ(h.size(), 1u);
  EXPECT_EQ(h.first_step(), 300);
}

// Scrub back K steps (between two keyframes, so the state is re-stepped), play forward, and
// the checkpoint is the uninterrupted run's, byte for byte
TEST(GuiHistory, ScrubBackThenPlayIsTheUninterruptedRun) {
  const std::string back = temp_dir("back"), straight = temp_dir("straight");
  {
    Worker w(Start::scene(OVALLAB_QUICK_SCENE), every(250));
    w.send(cmd(Command::Kind::Step, 0, 1000));
    ASSERT_TRUE(paused_at(*wait_for(w, [](const Snapshot& s) { return paused_at(s, 1000); }), 1000));
    w.send(cmd(Command::Kind::Seek, 1, 640));  // K = 360 steps back, 140 past the keyframe at 500
    auto s = wait_for(w, [](const Snapshot& s) { return paused_at(s, 640); });
    ASSERT_EQ(s->panel.row.step, 640);
    EXPECT_FALSE(s->timeline.at_head);
    EXPECT_EQ(s->timeline.last, 1000);           // the newest state stays on the timeline
    EXPECT_EQ(s->timeline.last_seek_steps, 140);  // re-stepped from the keyframe at 500
    EXPECT_EQ(s->frame->step, 640);
    EXPECT_TRUE(has_message(*s, "at step 640 (exact: re-stepped 140 steps"));
    w.send(cmd(Command::Kind::Step, 0, 960));
    s = wait_for(w, [](const Snapshot& s) { return paused_at(s, 1600) && s.timeline.at_head; });
    ASSERT_EQ(s->panel.row.step, 1600);
    w.send(cmd(Command::Kind::SaveCheckpoint, 0, 0, back));
  }
  {
    Worker w(OVALLAB_QUICK_SCENE);
    w.send(cmd(Command::Kind::Step, 0, 1600));
    wait_for(w, [](const Snapshot& s) { return paused_at(s, 1600); });
    w.send(cmd(Command::Kind::SaveCheckpoint, 0, 0, straight));
  }
  ASSERT_TRUE(fs::exists(back + "/checkpoint.bin"));
  ASSERT_TRUE(fs::exists(straight + "/checkpoint.bin"));
  EXPECT_EQ(slurp_file(back + "/checkpoint.bin"), slurp_file(straight + "/checkpoint.bin"));
  EXPECT_EQ(slurp_file(back + "/series.csv"), slurp_file(straight + "/series.csv"));
}

// an edit is part of the history: going back before it undoes it (the run goes on as if it was
// never made), going back after it keeps it (the run goes on as the edited one)
TEST(GuiHistory, GoingBackAcrossAnEditUndoesIt) {
  const std::string undone = temp_dir("undone"), kept = temp_dir("kept"), plain = temp_dir("plain"),
                    edited = temp_dir("edited");
  const auto edit = cmd(Command::Kind::SetTimeStep, 8e-7);
  {
    Worker w(Start::scene(OVALLAB_QUICK_SCENE), every(300));
    w.send(cmd(Command::Kind::Step, 0, 1000));
    wait_for(w, [](const Snapshot& s) { return paused_at(s, 1000); });
    w.send(edit);
    w.send(cmd(Command::Kind::Step, 0, 400));
    wait_for(w, [](const Snapshot& s) { return paused_at(s, 1400); });
    w.send(cmd(Command::Kind::Seek, 1, 1200));  // after the edit: from the keyframe the edit made at 1000
    auto s = wait_for(w, [](const Snapshot& s) { return paused_at(s, 1200); });
    EXPECT_DOUBLE_EQ(s->panel.dt_s, 8e-7);
    w.send(cmd(Command::Kind::Step, 0, 400));
    wait_for(w, [](const Snapshot& s) { return paused_at(s, 1600); });
    w.send(cmd(Command::Kind::SaveCheckpoint, 0, 0, kept));
    w.send(cmd(Command::Kind::Seek, 1, 700));  // before it: the scene and dt of step 700
    s = wait_for(w, [](const Snapshot& s) { return paused_at(s, 700); });
    EXPECT_DOUBLE_EQ(s->panel.dt_s, 1e-6);
    EXPECT_EQ(s->panel.scene_name, "quick");
    w.send(cmd(Command::Kind::Step, 0, 900));
    wait_for(w, [](const Snapshot& s) { return paused_at(s, 1600); });
    w.send(cmd(Command::Kind::SaveCheckpoint, 0, 0, undone));
  }
  for (const bool with_edit : {false, true}) {
    Worker w(OVALLAB_QUICK_SCENE);
    w.send(cmd(Command::Kind::Step, 0, 1000));
    wait_for(w, [](const Snapshot& s) { return paused_at(s, 1000); });
    if (with_edit) w.send(edit);
    w.send(cmd(Command::Kind::Step, 0, 600));
    wait_for(w, [](const Snapshot& s) { return paused_at(s, 1600); });
    w.send(cmd(Command::Kind::SaveCheckpoint, 0, 0, with_edit ? edited : plain));
  }
  EXPECT_EQ(slurp_file(undone + "/checkpoint.bin"), slurp_file(plain + "/checkpoint.bin"));
  EXPECT_EQ(slurp_file(kept + "/checkpoint.bin"), slurp_file(edited + "/checkpoint.bin"));
  EXPECT_NE(slurp_file(kept + "/checkpoint.bin"), slurp_file(plain + "/checkpoint.bin"));
}

// a branch is a run directory of its own that the CLI resumes to the uninterrupted run's bits;
// a second branch into it is refused
TEST(GuiHistory, BranchHereIsResumedBitExactly) {
  const std::string fork = temp_dir("fork"), ref = temp_dir("fork_ref"), log = temp_dir("fork.log");
  {
    Worker w(Start::scene(OVALLAB_QUICK_SCENE), every(250));
    w.send(cmd(Command::Kind::Step, 0, 1200));
    wait_for(w, [](const Snapshot& s) { return paused_at(s, 1200); });
    w.send(cmd(Command::Kind::Seek, 1, 830));
    wait_for(w, [](const Snapshot& s) { return paused_at(s, 830); });
    w.send(cmd(Command::Kind::Fork, 0, 0, fork));
    w.send(cmd(Command::Kind::Fork, 0, 0, fork));
    const auto s = wait_for(w, [](const Snapshot& s) { return has_message(s, "exists and is not empty"); });
    EXPECT_TRUE(has_message(*s, "branched at step 830 into " + fork));
    EXPECT_TRUE(has_message(*s, "exists and is not empty"));
  }
  const std::string manifest = slurp_file(fork + "/manifest.json");
  EXPECT_NE(manifest.find("\"forked_from\": \"" + std::string(OVALLAB_QUICK_SCENE) + " at step 830\""), std::string::npos)
      << manifest;
  ASSERT_EQ(cli({"run", "--resume", fork, "--stop-after", "1800"}, log), 0) << slurp_file(log);
  ASSERT_EQ(cli({"run", OVALLAB_QUICK_SCENE, "--out", ref, "--stop-after", "1800"}, log), 0) << slurp_file(log);
  EXPECT_EQ(slurp_file(fork + "/checkpoint.bin"), slurp_file(ref + "/checkpoint.bin"));
  EXPECT_EQ(slurp_file(fork + "/series.csv"), slurp_file(ref + "/series.csv"));
}

// a run directory replayed: the snapshots from their files, exact states re-stepped (from the
// scene, a kept state or the checkpoint) that agree with its series, a branch from one that
// the CLI resumes bit-exactly, and not one byte of the directory written
TEST(GuiReplay, ReadOnlyWithExactStatesAndBranches) {
  const std::string run = temp_dir("replayed"), fork = temp_dir("replay_fork"), ref = temp_dir("replay_ref"),
                    log = temp_dir("replay.log");
  const std::vector<std::string> set{"--set", "output.snapshot_every=1000"};
  std::vector<std::string> args{"run", OVALLAB_QUICK_SCENE, "--out", run, "--stop-after", "4000"};
  args.insert(args.end(), set.begin(), set.end());
  ASSERT_EQ(cli(args, log), 0) << slurp_file(log);
  const auto before = listing(run);
  {
    Worker w(Start::replay_of(run), WorkerSettings{});
    auto s = w.latest();
    EXPECT_TRUE(s->timeline.replay);
    EXPECT_FALSE(s->timeline.exact);
    EXPECT_EQ(s->timeline.last, 4000);
    EXPECT_EQ(s->timeline.checkpoint_step, 4000);
    EXPECT_EQ(s->timeline.snapshots.size(), 4u);  // 1000 .. 4000
    EXPECT_EQ(s->frame->step, 4000);              // the last snapshot, drawn from its files
    EXPECT_EQ(s->frame->particles.size(), 512u);
    w.send(cmd(Command::Kind::Seek, 0, 2400));  // the nearest snapshot, the row before the cursor
    s = wait_for(w, [](const Snapshot& s) { return s.timeline.cursor == 2400; });
    EXPECT_EQ(s->frame->step, 2000);
    EXPECT_EQ(s->panel.row.step, 2250);
    EXPECT_EQ(s->frame->series.size(), static_cast<std::size_t>(s->frame->series.size()));
    w.send(cmd(Command::Kind::Seek, 1, 2500));  // exact: re-stepped from the scene at step 0
    s = wait_for(w, [](const Snapshot& s) { return s.timeline.exact && s.timeline.cursor == 2500; });
    ASSERT_TRUE(s->timeline.exact);
    EXPECT_TRUE(has_message(*s, "at step 2500 (exact: re-stepped 2500 steps")) ;
    EXPECT_TRUE(has_message(*s, "its measures are series.csv's row, to the last digit"));
    w.send(cmd(Command::Kind::Seek, 1, 1700));  // from the state kept at 1000 on the way
    s = wait_for(w, [](const Snapshot& s) { return s.timeline.exact && s.timeline.cursor == 1700; });
    EXPECT_EQ(s->timeline.last_seek_steps, 700);
    w.send(cmd(Command::Kind::SetTimeStep, 8e-7));                 // the replayed run stays as it was
    w.send(cmd(Command::Kind::Fork, 0, 0, run + "/snapshots/x"));  // and is never written
    w.send(cmd(Command::Kind::Fork, 0, 0, fork));
    s = wait_for(w, [](const Snapshot& s) { return has_message(s, "branched at step 1700"); });
    EXPECT_TRUE(has_message(*s, "refused: a live edit in a replay"));
    EXPECT_TRUE(has_message(*s, "lies inside the replayed run"));
    w.send(cmd(Command::Kind::Seek, 1, 4000));  // the checkpoint's own state
    s = wait_for(w, [](const Snapshot& s) { return s.timeline.exact && s.timeline.cursor == 4000; });
    EXPECT_TRUE(has_message(*s, "exact state from " + run + "/checkpoint.bin at step 4000"));
    EXPECT_EQ(s->timeline.last_seek_steps, 0);
  }
  EXPECT_EQ(listing(run), before) << "the replayed run directory was written";
  args = {"run", OVALLAB_QUICK_SCENE, "--out", ref, "--stop-after", "2600"};
  args.insert(args.end(), set.begin(), set.end());
  ASSERT_EQ(cli({"run", "--resume", fork, "--stop-after", "2600"}, log), 0) << slurp_file(log);
  ASSERT_EQ(cli(args, log), 0) << slurp_file(log);
  EXPECT_EQ(slurp_file(fork + "/checkpoint.bin"), slurp_file(ref + "/checkpoint.bin"));
  EXPECT_EQ(slurp_file(fork + "/series.csv"), slurp_file(ref + "/series.csv"));
}

// a branch made after a live edit carries the edit: its scene.toml names it in `overridden`
// and holds the edited value, and the CLI resumes it to the bits of the window that went on
// with the edit (and so not to those of the run without it)
TEST(GuiHistory, BranchAfterAnEditRecordsItAndResumesBitExactly) {
  const std::string fork = temp_dir("edit_fork"), went_on = temp_dir("edit_went_on"), log = temp_dir("edit_fork.log");
  {
    Worker w(Start::scene(OVALLAB_QUICK_SCENE), every(250));
    w.send(cmd(Command::Kind::Step, 0, 600));
    wait_for(w, [](const Snapshot& s) { return paused_at(s, 600); });
    w.send(cmd(Command::Kind::SetTimeStep, 8e-7));
    w.send(cmd(Command::Kind::Step, 0, 400));
    wait_for(w, [](const Snapshot& s) { return paused_at(s, 1000); });
    w.send(cmd(Command::Kind::Seek, 1, 900));  // back, but after the edit
    wait_for(w, [](const Snapshot& s) { return paused_at(s, 900); });
    w.send(cmd(Command::Kind::Fork, 0, 0, fork));
    wait_for(w, [](const Snapshot& s) { return has_message(s, "branched at step 900"); });
    w.send(cmd(Command::Kind::Step, 0, 500));  // the window goes on from the cursor
    wait_for(w, [](const Snapshot& s) { return paused_at(s, 1400); });
    w.send(cmd(Command::Kind::SaveCheckpoint, 0, 0, went_on));
  }
  const std::string scene = slurp_file(fork + "/scene.toml");
  EXPECT_NE(scene.find("time.dt_s=8e-07"), std::string::npos) << scene;  // named in overridden
  EXPECT_NE(scene.find("dt_s = 8e-07"), std::string::npos) << scene;     // and the value the branch runs
  ASSERT_EQ(cli({"run", "--resume", fork, "--stop-after", "1400"}, log), 0) << slurp_file(log);
  EXPECT_EQ(slurp_file(fork + "/checkpoint.bin"), slurp_file(went_on + "/checkpoint.bin"));
  EXPECT_EQ(slurp_file(fork + "/series.csv"), slurp_file(went_on + "/series.csv"));
}
