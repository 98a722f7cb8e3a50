#include "ovallab/protocol/run.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ovallab/engine/error.h"

namespace ovallab {

namespace fs = std::filesystem;

Run::Run(const Scene& scene, const std::string& dir) : Run(scene, dir, true) {}

Run::Run(const Scene& scene, const std::string& dir, bool fresh)
    : scene_(std::make_unique<Scene>(scene)), dir_(dir) {
  // a relative import path stays valid from a run directory's copy of the scene
  if (!scene_->import_csv.empty() && fs::path(scene_->import_csv).is_relative())
    scene_->import_csv = fs::absolute(fs::path(scene_->path).parent_path() / scene_->import_csv).string();
  if (!dir_.empty()) {
    fs::create_directories(dir_);
    lock_ = std::make_unique<RunLock>(dir_);
    if (fresh && (fs::exists(dir_ + "/series.csv") || fs::exists(dir_ + "/checkpoint.bin")))
      throw Error("'" + dir_ + "' already holds a run; continue it with ovallab run --resume " + dir_ +
                  ", or choose another --out (nothing was overwritten)");
  }
  sim_ = std::make_unique<Simulation>(build_simulation(*scene_));
  protocol_ = std::make_unique<Protocol>(*scene_, *sim_);
  if (fresh && !dir_.empty()) {
    write_file_atomic(dir_ + "/scene.toml", scene_to_toml(*scene_));
    write_manifest(dir_, *scene_, *sim_);
    writer_ = std::make_unique<SeriesWriter>(dir_ + "/series.csv", false, 0);
  }
}

Run::~Run() = default;

std::unique_ptr<Run> Run::resume(const std::string& dir, const ResumeOptions& options) {
  if (!fs::exists(dir + "/scene.toml"))
    throw Error("'" + dir + "' holds no run to resume (scene.toml is missing); start one with ovallab run SCENE --out " + dir);
  Scene scene = load_scene(dir + "/scene.toml", options.overrides);
  if (options.threads > 0) scene.threads = options.threads;
  std::unique_ptr<Run> run(new Run(scene, options.write ? dir : std::string(), false));
  // what a killed run was writing when it died: the files themselves are intact
  if (options.write)
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.path().extension() == ".tmp") fs::remove(e.path());
  Checkpoint c = read_checkpoint(dir, run->sim_->particles(), run->scene_.get());
  run->sim_->restore(c.engine);
  run->protocol_->resume(c.protocol, std::move(c.restart));
  run->frames_ = c.frames_written;
  run->first_step_ = c.engine.step;
  // the rows up to the checkpoint; rows written after it are taken again
  const std::string path = dir + "/series.csv";
  std::ifstream in(path, std::ios::binary);
  std::string text(static_cast<std::size_t>(c.series_bytes), '\0');
  if (!in || !in.read(text.data(), static_cast<std::streamsize>(text.size())))
    throw Error(path + " is missing or shorter than its checkpoint expects (" + std::to_string(c.series_bytes) +
                " bytes); the run cannot be resumed from " + dir);
  std::stringstream lines(text);
  std::string line;
  std::getline(lines, line);
  if (line != series_header()) throw Error(path + " does not start with the series header of this version");
  int row = 1;
  while (std::getline(lines, line)) {
    SeriesRow r;
    ++row;
    if (!parse_series_line(line, r))
      throw Error(path + ":" + std::to_string(row) + ": a damaged row before the checkpoint; the run cannot be resumed");
    run->series_.push_back(r);
  }
  if (!run->series_.empty()) run->last_row_step_ = run->series_.back().step;
  if (options.write) run->writer_ = std::make_unique<SeriesWriter>(path, true, c.series_bytes);
  return run;
}

// |work - stored - kinetic - dissipated| / (energy put in) beyond which a run stops
constexpr double kEnergyResidualLimit = 0.25;

void Run::add_row() {
  const std::int64_t step = sim_->step_count();
  if (step == last_row_step_) return;  // one row per step
  series_.push_back(protocol_->measure());
  last_row_step_ = step;
  if (writer_) writer_->append(series_.back());
  // the energy watch: healthy runs stay within a few percent (0.07 at the worst, in the first
  // rows of a gas; bench/extremes.sh), an unstable step gains energy without bound and may
  // never move a grain far enough in one step to trip the blow-up check
  const SeriesRow& r = series_.back();
  if (std::fabs(r.energy_residual) > kEnergyResidualLimit) {
    std::ostringstream m;
    m << "at step " << step << " the energy balance is off by " << r.energy_residual
      << " of the energy put in (boundary work " << r.work_J << " J against what the springs hold, the kinetic energy "
      << r.ke_J << " J and what friction and damping took): the leapfrog is unstable (dt = "
      << sim_->dt() / sim_->critical_step().dt_s << " of the critical step"
      << (scene_->force_unstable_dt ? ", forced" : "") << "), the contacts too soft, or nothing damps the grains and the "
      << "contact law's small drift has added up (docs/trade.md, stability); reduce dt (dt_fraction 0.3 or less) or the strain "
      << "rate, or give some damping. The row is in the series";
    throw Error(m.str());
  }
}

void Run::step() {
  events_.clear();
  protocol_->step(events_);
  const std::int64_t step = sim_->step_count();
  const OutputSpec& out = scene_->output;
  bool row = step % out.series_every == 0, snapshot = out.snapshot_every > 0 && step % out.snapshot_every == 0;
  for (const auto& e : events_) {
    if (e.kind == ProtocolEvent::Kind::Restart) {
      // a target-void-ratio trial starts again from an earlier step (first stage only): the
      // rows up to it are those of every trial, the rows after it belonged to the last one
      const std::int64_t from = protocol_->restart_step();
      std::int64_t bytes = static_cast<std::int64_t>(series_header().size() + 1);
      std::size_t keep = 0;
      while (keep < series_.size() && series_[keep].step <= from)
        bytes += static_cast<std::int64_t>(series_line(series_[keep++]).size() + 1);
      series_.resize(keep);
      last_row_step_ = keep ? series_.back().step : -1;
      if (writer_) writer_->truncate(bytes);
    }
    const bool end = e.kind == ProtocolEvent::Kind::Reversal || e.kind == ProtocolEvent::Kind::StageEnd;
    row = row || end;
    snapshot = snapshot || (out.snapshot_every == 0 && end);
  }
  // every reversal, stage end and snapshot has its row
  if (row || snapshot) add_row();
  if (snapshot) write_snapshot();
  if (on_frame && out.frame_every > 0 && step % out.frame_every == 0) {
    on_frame(*this);
    ++frames_;
  }
  if (step % out.checkpoint_every == 0) write_checkpoint();
}

void Run::finish() {
  add_row();  // the run's end has its row (the last stage end wrote it already)
  write_checkpoint();
  write_snapshot();
  if (!dir_.empty()) {
    RunRecord r;
    r.steps = sim_->step_count() - first_step_;
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    r.finished = done();
    write_manifest(dir_, *scene_, *sim_, &r);
  }
}

Checkpoint Run::checkpoint_now() const {
  Checkpoint c;
  c.engine = sim_->save();
  c.restart = protocol_->restart_points();
  c.protocol = protocol_->state();
  c.frames_written = frames_;
  if (writer_) {
    c.series_bytes = writer_->bytes();
  } else {
    std::int64_t bytes = static_cast<std::int64_t>(series_header().size() + 1);
    for (const auto& r : series_) bytes += static_cast<std::int64_t>(series_line(r).size() + 1);
    c.series_bytes = bytes;
  }
  return c;
}

void Run::write_checkpoint() {
  if (dir_.empty()) return;
  if (writer_) writer_->sync();  // the rows the checkpoint counts are on disk before it names them
  ovallab::write_checkpoint(dir_, checkpoint_now(), sim_->particles());
}

void Run::write_snapshot() {
  if (dir_.empty()) return;
  ovallab::write_snapshot(dir_, *sim_, *protocol_, scene_->output.vtk);
}

void Run::save(const std::string& dir) const {
  fs::create_directories(dir);
  const RunLock lock(dir);
  write_file_atomic(dir + "/scene.toml", scene_to_toml(*scene_));
  write_manifest(dir, *scene_, *sim_);
  std::string csv = series_header() + "\n";
  for (const auto& r : series_) csv += series_line(r) + "\n";
  write_file_atomic(dir + "/series.csv", csv);
  Checkpoint c = checkpoint_now();
  c.series_bytes = static_cast<std::int64_t>(csv.size());
  ovallab::write_checkpoint(dir, c, sim_->particles());
}

}  // namespace ovallab
