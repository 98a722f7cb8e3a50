// A run: a scene's engine and protocol with the output schedule (series rows, snapshots,
// frames, checkpoints) and the restarts of preparation trials. The CLI, the GUI, the trade
// command and the Python module all drive runs through this one class, so a GUI checkpoint is
// a run directory the CLI resumes, and the other way round.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ovallab/files/output.h"
#include "ovallab/protocol/protocol.h"

namespace ovallab {

// "K" or "KXxKY" as tile counts along x and y, 1 .. 1024 (--tile of ovallab bench and
// ovallab-gui); anything else throws Error naming the text
std::pair<int, int> tile_counts(const std::string& text);

class Run {
 public:
  // A new run of the scene. With a directory, the run writes its files there as it goes
  // (refusing a directory that already holds a run); without, it keeps its series in memory
  // and writes only what save() is asked for.
  explicit Run(const Scene& scene, const std::string& dir = {});
  ~Run();
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  struct ResumeOptions {
    int threads = 0;               // 0: the scene's
    bool write = true;             // go on writing into the directory (else in memory)
    // scene keys changed from the saved scene (see load_scene); a run that writes may change
    // only what resume_policy.h allows, and records each change
    std::vector<std::string> overrides;
  };
  // The run in `dir` continued from its checkpoint, with the same bits as if never stopped.
  // Refuses a scene.toml edited since the checkpoint (naming the keys), a series.csv changed
  // before it, and a checkpoint that is damaged or of another scene.
  static std::unique_ptr<Run> resume(const std::string& dir, const ResumeOptions& options);
  static std::unique_ptr<Run> resume(const std::string& dir) { return resume(dir, ResumeOptions{}); }

  // One protocol step, then what the output schedule asks for at that step: a series row
  // every series_every steps and at every reversal, stage end and snapshot; snapshots; frames;
  // checkpoints. A step that throws ends the run: every later step throws Error naming the
  // first error and what to do (resume a checkpoint, or a new Run).
  void step();
  const std::vector<ProtocolEvent>& events() const { return events_; }  // of the last step
  bool done() const { return protocol_->done(); }

  // KX x KY copies of the run's state in one cell, the protocol going on where it was
  // (Simulation::tiled): a large sample to look at and time (ovallab-gui --tile). Its grains
  // are no scene's, so a tiled run writes no checkpoint and cannot be saved (Error).
  void tile(int kx, int ky);
  bool tiled() const { return tiled_; }
  // the end of a finished run: the last checkpoint and snapshot, and the manifest with what
  // the run took
  void finish();
  void write_checkpoint();  // into the run directory, now
  void write_snapshot();    // snapshots/<step>/ in the run directory, now
  // the whole run as a directory the CLI resumes: scene.toml, manifest.json, series.csv and
  // checkpoint.bin of the current state (the GUI's "save checkpoint"). Refuses a directory
  // that holds another run (it replaces only an earlier save of this same run) and an empty
  // name; into the run's own directory it writes the checkpoint of this state there.
  void save(const std::string& dir) const;
  // The same files as a new run of its own (the GUI's "branch here"): a fresh run id, and
  // `origin` (e.g. "quick at step 1200") in its manifest's forked_from. Refuses a directory
  // that exists and is not empty, so nothing already there is touched.
  void fork(const std::string& dir, const std::string& origin) const;

  // Everything that evolves in a run held in memory (the GUI's history): restoring a Moment
  // continues with the same bits as the run it was taken from. The series is the caller's to
  // keep (only its length is here): a Moment of a long run costs its engine state alone.
  struct Moment {
    Data engine;
    Scene scene;                                  // with the live edits made so far
    ProtocolState protocol;
    StepLabels labels;                            // of the step that led to it
    std::shared_ptr<const RestartPoints> restart; // shared between moments while unchanged
    std::size_t series_rows = 0;
    std::int64_t last_row_step = -1;
    // what the protocol and the live edits set in the model
    double dt_s = 0, friction = 0, damping_coefficient = 0;
    DampingMode damping = DampingMode::Local;
    std::int64_t step() const { return engine.step; }
    std::size_t bytes() const;  // of the engine state (the restart points not counted)
  };
  // `previous`: a moment whose restart points are shared when they are the same
  Moment moment(const Moment* previous = nullptr) const;
  // back (or forward) to a moment of this run; `series` holds at least its rows, of which the
  // first series_rows are kept. A run that writes into a directory cannot go back (Error).
  void go_to(const Moment& m, const std::vector<SeriesRow>& series);

  // called with each frame due (every frame_every steps); set by those that render
  std::function<void(const Run&)> on_frame;

  const Scene& scene() const { return *scene_; }
  // the scene the protocol reads: live edits of the shear stages change it between steps
  Scene& live_scene() { return *scene_; }
  Simulation& sim() { return *sim_; }
  const Simulation& sim() const { return *sim_; }
  Protocol& protocol() { return *protocol_; }
  const Protocol& protocol() const { return *protocol_; }
  // the rows of this run so far (of the accepted preparation trial and after)
  const std::vector<SeriesRow>& series() const { return series_; }
  const std::string& dir() const { return dir_; }
  std::int64_t frames_written() const { return frames_; }
  const RunRecord& record() const { return record_; }  // id and changes

 private:
  Run(const Scene& scene, const std::string& dir, bool fresh);
  Checkpoint checkpoint_now() const;
  void step_once();
  // scene.toml, manifest.json (of `record`), series.csv and checkpoint.bin into dir
  void write_files(const std::string& dir, const RunRecord& record) const;
  void add_row();
  // the length and CRC32 of series.csv holding the header and the first `rows` rows
  std::pair<std::int64_t, std::uint32_t> series_prefix(std::size_t rows) const;

  std::unique_ptr<RunLock> lock_;  // with a directory: no second run writes into it
  std::unique_ptr<Scene> scene_;  // held by pointer: the protocol keeps a reference
  std::unique_ptr<Simulation> sim_;
  std::unique_ptr<Protocol> protocol_;
  std::string dir_;
  std::unique_ptr<SeriesWriter> writer_;  // with a directory
  std::vector<SeriesRow> series_;
  std::vector<ProtocolEvent> events_;
  std::int64_t frames_ = 0;
  bool tiled_ = false;
  std::int64_t last_row_step_ = -1;
  std::int64_t first_step_ = 0;  // of this process, for the manifest
  std::string failed_;           // the error a step threw (then no step follows)
  std::int64_t failed_step_ = 0;
  RunRecord record_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

}  // namespace ovallab
