// What a run writes: series.csv, snapshots/<step>/ (particles.csv, contacts.csv, cell.json,
// grains.vtk), checkpoint.bin and manifest.json.
// - Every file but the series is written to a temporary name, synced and renamed, so a crash
//   or a kill never leaves a truncated file.
// - The series is appended one whole row per write: a killed run's series ends with a whole
//   row; resume cuts it back to the checkpoint.
// - Every write is checked: a full disk stops the run with the file and the cause, and the last
//   checkpoint stays good.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ovallab/protocol/protocol.h"

namespace ovallab {

// writes `text` to path atomically (path.tmp, fsync, rename); throws ovallab::Error naming
// the file and the cause
void write_file_atomic(const std::string& path, const std::string& text);

// snapshots/<step>/ with particles.csv, contacts.csv, cell.json and (optionally) grains.vtk,
// all of one instant, labelled with the step's stage, phase and cycle
void write_snapshot(const std::string& run_dir, const Simulation& sim, const Protocol& protocol, bool vtk);

// The process's own record for manifests: the command line (set once by main) and the start.
void set_invocation(int argc, char** argv);
struct RunRecord {
  std::int64_t steps = 0;   // steps taken by this process
  double wall_s = 0;        // its wall time
  bool finished = false;
};
// manifest.json: the resolved scene, seed, version, commit, compiler, host, date, command line
// and, when given, what the run took
void write_manifest(const std::string& run_dir, const Scene& scene, const Simulation& sim,
                    const RunRecord* record = nullptr);

struct Checkpoint {
  Simulation::Snapshot engine;
  RestartPoints restart;  // where the next preparation trial would start from
  ProtocolState protocol;
  std::int64_t series_bytes = 0;  // length of series.csv when it was taken
  std::int64_t frames_written = 0;
};

// checkpoint.bin in the run directory (atomic), with a header of format, sizes, the grains'
// fingerprint and a CRC32 of the payload
void write_checkpoint(const std::string& run_dir, const Checkpoint& c, const ParticleTable& particles);
// Reads and checks checkpoint.bin: the header and checksum, then every count and index, and
// that it belongs to these grains and (when given) this scene. Throws ovallab::Error naming what
// is wrong.
Checkpoint read_checkpoint(const std::string& run_dir, const ParticleTable& particles, const Scene* scene);

// A fingerprint of the grains (shapes and masses): a checkpoint resumes only the sample it was
// written from.
std::uint64_t particle_fingerprint(const ParticleTable& particles);

// series.csv, appended one row per write
class SeriesWriter {
 public:
  // fresh: writes the header; resume: cuts the file back to `keep_bytes`
  SeriesWriter(const std::string& path, bool resume, std::int64_t keep_bytes);
  ~SeriesWriter();
  SeriesWriter(const SeriesWriter&) = delete;
  SeriesWriter& operator=(const SeriesWriter&) = delete;
  void append(const SeriesRow& row);
  // drops every row after the first `bytes` (a discarded preparation trial)
  void truncate(std::int64_t bytes);
  std::int64_t bytes() const { return bytes_; }
  void sync();  // on disk, before a checkpoint names its length
 private:
  void write_all(const std::string& text);
  int fd_ = -1;
  std::string path_;
  std::int64_t bytes_ = 0;
};

// An exclusive lock on a run directory for the life of the run: a second run into the same
// directory is refused instead of mixing its files with the first one's.
class RunLock {
 public:
  explicit RunLock(const std::string& dir);  // throws ovallab::Error when another run holds it
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;
 private:
  int fd_ = -1;
};

const char* ovallab_version();
const char* ovallab_build_type();
const char* ovallab_commit();

}  // namespace ovallab
