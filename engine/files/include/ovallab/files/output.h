// What a run writes: series.csv, snapshots/<step>/ (particles.csv, contacts.csv, cell.json,
// the VTK files), snapshots.pvd, checkpoint.bin and manifest.json.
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

// The snapshots' files for ParaView ([output] vtk and vtk_format): none; VTK XML with appended
// raw binary data (grains.vtu, contacts.vtu, cell.vtu and the run's snapshots.pvd), the same
// with zlib-compressed data, or the legacy ASCII grains.vtk
enum class VtkForm { None, Xml, XmlZlib, Legacy };
VtkForm vtk_form(const OutputSpec& output);

// snapshots/<step>/ with particles.csv, contacts.csv, cell.json, fabric.json and the files of
// `vtk`, all of one instant, labelled with the step's stage, phase and cycle
void write_snapshot(const std::string& run_dir, const Simulation& sim, const Protocol& protocol, VtkForm vtk);
// the two CSV files alone, and the VTK files alone, of snapshots/<step>/ (the bench times them)
void write_snapshot_csv(const std::string& run_dir, const Simulation& sim);
void write_snapshot_vtk(const std::string& run_dir, const Simulation& sim, VtkForm form);

// The process's own record for manifests: the command line (set once by main) and the start.
void set_invocation(int argc, char** argv);
// a key changed when the run was resumed (resume_policy.h)
struct RecordedChange {
  std::int64_t step = 0;
  std::string key, from, to;
};
// what a manifest records of the run beyond its scene
struct RunRecord {
  std::string id;                       // the run's identity (a save replaces only its own run)
  std::vector<RecordedChange> changes;  // keys changed on resume, in order
  std::string forked_from;              // the run and step a fork was made from ("" for none)
  bool ended = false;                   // the run ended in this process: the fields below are set
  std::int64_t steps = 0;               // steps taken by this process
  double wall_s = 0;                    // its wall time
  bool finished = false;                // the protocol is done
};
// manifest.json: the resolved scene, seed, version, commit, compiler, host, date, command line,
// the step it was written at, the run's id and changes and, at its end, what the run took
void write_manifest(const std::string& run_dir, const Scene& scene, const Simulation& sim, const RunRecord& record);
// the id, changes and end of the run in run_dir's manifest.json (an empty id when there is none);
// throws ovallab::Error for a manifest that is not JSON
RunRecord read_run_record(const std::string& run_dir, std::int64_t* step = nullptr);

struct Checkpoint {
  Data engine;
  std::string law;        // the contact law whose history the states keep (its name, laws.h)
  RestartPoints restart;  // where the next preparation trial would start from
  ProtocolState protocol;
  std::int64_t series_bytes = 0;  // length of series.csv when it was taken
  std::uint32_t series_crc32 = 0; // and the CRC32 of those bytes
  std::int64_t frames_written = 0;
  std::string scene_toml;         // the resolved scene it was written with (threads = 1)
  std::uint64_t grains = 0, fingerprint = 0;  // from the header (read only)
};

// checkpoint.bin in the run directory (atomic), with a header of format, sizes, the grains'
// fingerprint, the step and a CRC32 of those fields and the payload
void write_checkpoint(const std::string& run_dir, const Checkpoint& c, const ParticleTable& particles);
// Reads and checks checkpoint.bin: the header and checksum, then every count and index. Throws
// ovallab::Error naming what is wrong.
Checkpoint read_checkpoint(const std::string& run_dir);
// that a checkpoint belongs to these grains and (when given) its protocol state to this scene
void check_checkpoint_fits(const Checkpoint& c, const std::string& run_dir, const ParticleTable& particles,
                           const Scene* scene);
// both of the above
Checkpoint read_checkpoint(const std::string& run_dir, const ParticleTable& particles, const Scene* scene);
// zlib's CRC32 of bytes, continued from crc (0 to start)
std::uint32_t crc32_update(std::uint32_t crc, const std::string& bytes);

// A fingerprint of the grains (shapes and masses): a checkpoint resumes only the sample it was
// written from.
std::uint64_t particle_fingerprint(const ParticleTable& particles);

// series.csv, appended one row per write
class SeriesWriter {
 public:
  // a fresh series: writes the header
  explicit SeriesWriter(const std::string& path);
  ~SeriesWriter();
  SeriesWriter(const SeriesWriter&) = delete;
  SeriesWriter& operator=(const SeriesWriter&) = delete;
  // resume: keep_crc32 is the CRC32 of the kept bytes
  SeriesWriter(const std::string& path, bool resume, std::int64_t keep_bytes, std::uint32_t keep_crc32);
  void append(const SeriesRow& row);
  // drops every row after the first `bytes`, whose CRC32 is crc32 (a discarded preparation trial)
  void truncate(std::int64_t bytes, std::uint32_t crc32);
  std::int64_t bytes() const { return bytes_; }
  std::uint32_t crc32() const { return crc_; }  // of the bytes written
  void sync();  // on disk, before a checkpoint names its length
 private:
  void write_all(const std::string& text);
  int fd_ = -1;
  std::string path_;
  std::int64_t bytes_ = 0;
  std::uint32_t crc_ = 0;
};

// a word for a POSIX shell (a script, or a command for std::system): single-quoted, each '
// written as '\''
std::string shell_quote(const std::string& word);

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
