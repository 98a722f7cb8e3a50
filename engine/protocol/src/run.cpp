#include <charconv>
#include "ovallab/protocol/run.h"
#include "ovallab/files/run_files.h"

#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "ovallab/engine/error.h"
#include "ovallab/protocol/resume_policy.h"

namespace ovallab {

namespace fs = std::filesystem;

namespace {

// an id to tell runs apart (not part of any result: the checkpoint and series do not hold it)
std::string new_run_id() {
  std::random_device rd;
  const std::uint64_t v = (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^
                          static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

bool holds_run(const std::string& dir) { return fs::exists(dir + "/series.csv") || fs::exists(dir + "/checkpoint.bin"); }

// scene.toml of a run: the resolved scene, after the changes made on resume (if any)
std::string scene_file_text(const Scene& scene, const std::vector<RecordedChange>& changes) {
  std::string head;
  for (const auto& c : changes)
    head += "# changed on resume at step " + std::to_string(c.step) + ": " + c.key + " " + c.from + " -> " + c.to + "\n";
  return head + scene_to_toml(scene);
}

}  // namespace

Run::Run(const Scene& scene, const std::string& dir) : Run(scene, dir, true) {}

Run::Run(const Scene& scene, const std::string& dir, bool fresh)
    : scene_(std::make_unique<Scene>(scene)), dir_(dir) {
  // a relative import path stays valid from a run directory's copy of the scene
  if (!scene_->import_csv.empty() && fs::path(scene_->import_csv).is_relative())
    scene_->import_csv = fs::absolute(fs::path(scene_->path).parent_path() / scene_->import_csv).string();
  if (!dir_.empty()) {
    fs::create_directories(dir_);
    lock_ = std::make_unique<RunLock>(dir_);
    if (fresh && holds_run(dir_))
      throw Error("'" + dir_ + "' already holds a run; continue it with ovallab run --resume " + dir_ +
                  ", or choose another --out (nothing was overwritten)");
  }
  sim_ = std::make_unique<Simulation>(build_simulation(*scene_));
  protocol_ = std::make_unique<Protocol>(*scene_, *sim_);
  if (fresh) record_.id = new_run_id();
  if (fresh && !dir_.empty()) {
    write_file_atomic(dir_ + "/scene.toml", scene_to_toml(*scene_));
    write_manifest(dir_, *scene_, *sim_, record_);
    writer_ = std::make_unique<SeriesWriter>(dir_ + "/series.csv");
  }
}

Run::~Run() = default;

std::unique_ptr<Run> Run::resume(const std::string& dir, const ResumeOptions& options) {
  const std::string scene_path = dir + "/scene.toml";
  if (!fs::exists(scene_path))
    throw Error("'" + dir + "' holds no run to resume (scene.toml is missing); start one with ovallab run SCENE --out " + dir);
  // the scene the checkpoint was written with, against scene.toml as it is now
  Checkpoint c = read_checkpoint(dir);
  const std::string cpath = dir + "/checkpoint.bin";
  const Scene saved = parse_scene(c.scene_toml, cpath + " (the scene it was written with)");
  const Scene file = load_scene(scene_path);
  std::string edits;
  for (const auto& ch : scene_changes(saved, file))
    if (ch.key != "threads") edits += "\n  " + change_text(ch);
  if (!edits.empty())
    throw Error(scene_path + " was edited after the run's checkpoint was written; a run continues with the scene it "
                "was written with, and these keys differ (checkpoint -> scene.toml):" + edits +
                "\n  restore them (the scene is also in " + dir + "/manifest.json), or start a new run from the edited scene "
                "(ovallab run " + scene_path + " --out NEW); what may change on resume goes through --set (docs/running.md, Resuming)");
  Scene scene = options.overrides.empty() ? file : load_scene(scene_path, options.overrides);
  // the thread count is free (the checkpoint keeps none: any count gives the same bits)
  std::vector<SceneChange> changes;
  for (auto& ch : scene_changes(saved, scene))
    if (ch.key != "threads") changes.push_back(std::move(ch));
  if (options.write) {
    std::string refused;
    if (c.protocol.done && !changes.empty())
      throw Error(dir + " holds a finished run: nothing of it changes any more (--set refused; nothing was written)");
    for (const auto& ch : changes)
      if (const std::string why = resume_refusal(ch, saved, c.protocol, c.engine.step); !why.empty())
        refused += "\n  " + change_text(ch) + ": " + why;
    if (!refused.empty()) throw Error("--set on resuming " + dir + " refused:" + refused);
  }
  if (options.threads > 0) scene.threads = options.threads;
  const RunRecord record = read_run_record(dir);
  std::unique_ptr<Run> run(new Run(scene, options.write ? dir : std::string(), false));
  check_checkpoint_fits(c, dir, run->sim_->particles(), run->scene_.get());
  // what a killed run was writing when it died: the files themselves are intact
  if (options.write)
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.path().extension() == ".tmp") fs::remove(e.path());
  run->sim_->restore(c.engine);
  run->protocol_->resume(c.protocol, std::move(c.restart));
  run->frames_ = c.frames_written;
  run->first_step_ = c.engine.step;
  // the rows up to the checkpoint, as the checkpoint counted them; rows written after it are taken again
  const std::string path = dir + "/series.csv";
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_size < c.series_bytes)
    throw Error(path + " is missing or shorter than its checkpoint expects (" + std::to_string(c.series_bytes) +
                " bytes, the file has " + std::to_string(::stat(path.c_str(), &st) == 0 ? st.st_size : 0) +
                "); the run cannot be resumed from " + dir);
  std::ifstream in(path, std::ios::binary);
  std::string text(static_cast<std::size_t>(c.series_bytes), '\0');
  if (!in || !in.read(text.data(), static_cast<std::streamsize>(text.size())))
    throw Error("cannot read " + path + ": check its permissions");
  if (crc32_update(0, text) != c.series_crc32)
    throw Error(path + " was changed before the checkpoint's last row: its first " + std::to_string(c.series_bytes) +
                " bytes are not those the checkpoint counted (CRC32); restore the file, or start the run again");
  SeriesCheck check;
  check.scene = run->scene_.get();
  run->series_ = parse_series(text, path, check).rows;
  if (!run->series_.empty()) run->last_row_step_ = run->series_.back().step;
  // the record of the run: its id, and what was changed on resume
  run->record_.id = record.id.empty() ? new_run_id() : record.id;
  run->record_.changes = record.changes;
  run->record_.forked_from = record.forked_from;
  for (const auto& ch : changes)  // (overridden is the label of these changes, not one of its own)
    if (ch.key != "overridden") run->record_.changes.push_back({c.engine.step, ch.key, ch.from, ch.to});
  if (options.write) {
    run->writer_ = std::make_unique<SeriesWriter>(path, true, c.series_bytes, c.series_crc32);
    if (!changes.empty()) {
      // the new scene in scene.toml, the manifest and a checkpoint of this same state, so that
      // the three agree from now on
      write_file_atomic(scene_path, scene_file_text(*run->scene_, run->record_.changes));
      write_manifest(dir, *run->scene_, *run->sim_, run->record_);
      run->write_checkpoint();
    }
  }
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
  if (scene_->output.energy_budget && std::fabs(r.energy_residual) > kEnergyResidualLimit) {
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
  // a step that raised left the engine and protocol part way through it (a trial, a stage
  // check, a row): nothing stepped from there is the run the scene describes
  if (!failed_.empty())
    throw Error("this run stopped at step " + std::to_string(failed_step_) + " with an error and steps no further from "
                "the state the error left: " + failed_ + "\n  continue from a saved state instead: resume its last "
                "checkpoint (ovallab run --resume DIR, or ovallab.Run.resume(DIR)), or start a new Run");
  try {
    step_once();
  } catch (const std::exception& e) {
    failed_ = e.what();
    failed_step_ = sim_->step_count();
    throw;
  }
}

void Run::step_once() {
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
      std::size_t keep = 0;
      while (keep < series_.size() && series_[keep].step <= from) ++keep;
      const auto [bytes, crc] = series_prefix(keep);
      series_.resize(keep);
      last_row_step_ = keep ? series_.back().step : -1;
      if (writer_) writer_->truncate(bytes, crc);
    }
    const bool end = e.kind == ProtocolEvent::Kind::Reversal || e.kind == ProtocolEvent::Kind::StageEnd ||
                     e.kind == ProtocolEvent::Kind::Reported;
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
    RunRecord r = record_;
    r.ended = true;
    r.steps = sim_->step_count() - first_step_;
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    r.finished = done();
    // what the test stages found (N_L, ...), for info, the sweep's summary and Python
    write_results(dir_, stage_results_of(*scene_, series_));
    write_manifest(dir_, *scene_, *sim_, r);
  }
}

std::pair<std::int64_t, std::uint32_t> Run::series_prefix(std::size_t rows) const {
  std::string text = series_header() + "\n";
  std::uint32_t crc = crc32_update(0, text);
  std::int64_t bytes = static_cast<std::int64_t>(text.size());
  for (std::size_t k = 0; k < rows; ++k) {
    text = series_line(series_[k]) + "\n";
    crc = crc32_update(crc, text);
    bytes += static_cast<std::int64_t>(text.size());
  }
  return {bytes, crc};
}

Checkpoint Run::checkpoint_now() const {
  Checkpoint c;
  c.engine = sim_->save();
  c.law = sim_->material().contact_law;
  c.restart = protocol_->restart_points();
  c.protocol = protocol_->state();
  c.frames_written = frames_;
  if (writer_) {
    c.series_bytes = writer_->bytes();
    c.series_crc32 = writer_->crc32();
  } else {
    std::tie(c.series_bytes, c.series_crc32) = series_prefix(series_.size());
  }
  // the scene without its thread count: a checkpoint has the same bits whatever the count
  Scene s = *scene_;
  s.threads = 1;
  c.scene_toml = scene_to_toml(s);
  return c;
}

std::pair<int, int> tile_counts(const std::string& text) {
  // whole numbers read as 64 bits, every character used: "3x", "2x3x4", "abc" and counts past 32
  // bits are refused, never wrapped
  const auto whole = [](std::string_view t, std::int64_t& v) {
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    return !t.empty() && r.ec == std::errc() && r.ptr == t.data() + t.size();
  };
  std::int64_t kx = 0, ky = 0;
  const std::string_view t(text);
  const auto x = t.find('x');
  bool ok = x == std::string_view::npos ? whole(t, kx) && whole(t, ky) : whole(t.substr(0, x), kx) && whole(t.substr(x + 1), ky);
  ok = ok && kx >= 1 && kx <= 1024 && ky >= 1 && ky <= 1024;
  if (!ok) throw Error("--tile '" + text + "': give K or KXxKY with whole counts 1 .. 1024 (e.g. --tile 8 or --tile 42x12)");
  return {static_cast<int>(kx), static_cast<int>(ky)};
}

void Run::tile(int kx, int ky) {
  if (!dir_.empty()) throw Error("a run that writes into '" + dir_ + "' cannot be tiled: tile a run held in memory");
  EngineOptions o;
  o.threads = scene_->threads;
  auto big = std::make_unique<Simulation>(Simulation::tiled(*sim_, kx, ky, o));
  ProtocolState state = protocol_->state();
  // the stage's cell at its start, tiled as the cell is (its columns times the copies), so that
  // the shear and the strain axes counted from it (H H0^-1) are the tile's
  Eigen::Map<Eigen::Matrix2d> H0(state.H0);
  H0.col(0) *= static_cast<double>(kx);
  H0.col(1) *= static_cast<double>(ky);
  RestartPoints restart = protocol_->restart_points();
  sim_ = std::move(big);
  protocol_ = std::make_unique<Protocol>(*scene_, *sim_);
  protocol_->resume(state, std::move(restart));
  record_override(*scene_, "tiled=" + std::to_string(kx) + "x" + std::to_string(ky));
  tiled_ = true;
}

void Run::write_checkpoint() {
  if (dir_.empty()) return;
  if (writer_) writer_->sync();  // the rows the checkpoint counts are on disk before it names them
  ovallab::write_checkpoint(dir_, checkpoint_now(), sim_->particles());
}

void Run::write_snapshot() {
  if (dir_.empty()) return;
  ovallab::write_snapshot(dir_, *sim_, *protocol_, vtk_form(scene_->output));
}

void Run::save(const std::string& dir) const {
  if (dir.empty())
    throw Error("save: the directory name is empty; give the directory to save the run into, e.g. save(\"prepared\") "
                "(nothing was written)");
  if (tiled_)
    throw Error("a tiled run cannot be saved to '" + dir + "': its " + std::to_string(sim_->particles().size()) +
                " grains are copies, no scene builds them (save the run before tiling it)");
  if (!dir_.empty() && fs::exists(dir) && fs::equivalent(dir, dir_)) {
    // the run's own directory: it holds the lock and appends its series there, so a save is a
    // checkpoint of this state beside that series (what --resume continues)
    if (writer_) writer_->sync();
    ovallab::write_checkpoint(dir_, checkpoint_now(), sim_->particles());
    return;
  }
  fs::create_directories(dir);
  const RunLock lock(dir);
  // a directory that holds a run: only an earlier save of this run is replaced
  if (holds_run(dir)) {
    const RunRecord there = read_run_record(dir);
    if (there.id.empty() || there.id != record_.id)
      throw Error("'" + dir + "' already holds another run" + (there.ended && there.finished ? " (a finished one)" : "") +
                  "; save into a new directory (nothing was overwritten)");
  }
  write_files(dir, record_);
}

void Run::fork(const std::string& dir, const std::string& origin) const {
  if (tiled_)
    throw Error("a tiled run cannot be forked into '" + dir + "': its " + std::to_string(sim_->particles().size()) +
                " grains are copies, no scene builds them");
  std::error_code ec;
  if (fs::exists(dir, ec) && !(fs::is_directory(dir, ec) && fs::is_empty(dir, ec)))
    throw Error("'" + dir + "' exists and is not empty: a branch goes into a new (or empty) directory; choose another "
                "(nothing was written)");
  fs::create_directories(dir);
  const RunLock lock(dir);
  RunRecord record = record_;
  record.id = new_run_id();  // a run of its own: a save of the parent never replaces it
  record.forked_from = origin;
  write_files(dir, record);
}

void Run::write_files(const std::string& dir, const RunRecord& base) const {
  write_file_atomic(dir + "/scene.toml", scene_file_text(*scene_, base.changes));
  RunRecord record = base;
  record.ended = record.finished = done();  // a finished run saved is a finished run directory
  write_manifest(dir, *scene_, *sim_, record);
  std::string csv = series_header() + "\n";
  for (const auto& r : series_) csv += series_line(r) + "\n";
  write_file_atomic(dir + "/series.csv", csv);
  Checkpoint c = checkpoint_now();
  c.series_bytes = static_cast<std::int64_t>(csv.size());
  c.series_crc32 = crc32_update(0, csv);
  ovallab::write_checkpoint(dir, c, sim_->particles());
}

std::size_t Run::Moment::bytes() const {
  const auto b = [](const auto& v) { return v.size() * sizeof(v[0]); };
  const Data& d = engine;
  std::size_t n = b(d.grains) + b(d.theta) + b(d.disp_x) + b(d.disp_y) + b(d.pair_force);
  PairList::for_each_index_array(d.pairs, [&](const auto& v) { n += b(v); });
  PairList::for_each_result_array(d.pairs, [&](const auto& v) { n += b(v); });
  return n + b(d.pairs.history) + b(d.pairs.touching) + b(d.pairs.sliding) + b(d.pairs.arcs) + sizeof(Moment);
}

namespace {
// two restart points are one when they hold the same states (compared by step, time and rows)
bool same_state(const std::optional<Data>& a, const std::optional<Data>& b) {
  if (a.has_value() != b.has_value()) return false;
  if (!a) return true;
  return a->step == b->step && a->time == b->time && a->grains.size() == b->grains.size() &&
         std::memcmp(a->grains.data(), b->grains.data(), a->grains.size() * sizeof(GrainRow)) == 0;
}
}  // namespace

Run::Moment Run::moment(const Moment* previous) const {
  Moment m;
  m.engine = sim_->save();
  m.scene = *scene_;
  m.protocol = protocol_->state();
  m.labels = protocol_->step_labels();
  const RestartPoints& r = protocol_->restart_points();
  if (previous && previous->restart && same_state(previous->restart->before_contact, r.before_contact) &&
      same_state(previous->restart->before_network, r.before_network))
    m.restart = previous->restart;
  else
    m.restart = std::make_shared<const RestartPoints>(r);
  m.series_rows = series_.size();
  m.last_row_step = last_row_step_;
  m.dt_s = sim_->dt();
  m.friction = sim_->material().friction;
  m.damping = sim_->material().damping;
  m.damping_coefficient = sim_->material().damping_coefficient;
  return m;
}

void Run::go_to(const Moment& m, const std::vector<SeriesRow>& series) {
  if (!dir_.empty()) throw Error("a run that writes into '" + dir_ + "' cannot go back: its files would disagree");
  if (series.size() < m.series_rows) throw Error("internal: a moment of " + std::to_string(m.series_rows) + " rows given " +
                                                 std::to_string(series.size()));
  // the scene in place: the protocol holds a reference to it
  *scene_ = m.scene;
  // the model as the moment had it, then the state, then the protocol's own settings on top
  sim_->set_time_step(m.dt_s, true);
  sim_->set_friction(m.friction);
  sim_->set_damping(m.damping, m.damping_coefficient);
  sim_->restore(m.engine);
  protocol_->resume(m.protocol, *m.restart, &m.labels);
  series_.assign(series.begin(), series.begin() + static_cast<std::ptrdiff_t>(m.series_rows));
  last_row_step_ = m.last_row_step;
  events_.clear();
}

}  // namespace ovallab
