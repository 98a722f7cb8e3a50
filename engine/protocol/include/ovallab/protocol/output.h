// What a run writes: series.csv, snapshots/<step>/ (particles.csv, contacts.csv, cell.json,
// grains.vtk), checkpoints and manifest.json. Every file but the series is written to a
// temporary name and renamed, so a crash never leaves a truncated file; the series is
// appended and cut back to the last checkpoint on resume.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "ovallab/protocol/protocol.h"

namespace ovallab {

// writes `text` to path atomically (path.tmp, then rename)
void write_file_atomic(const std::string& path, const std::string& text);

// snapshots/<step>/ with particles.csv, contacts.csv, cell.json and (optionally) grains.vtk
void write_snapshot(const std::string& run_dir, const Simulation& sim, const Protocol& protocol, bool vtk);

// manifest.json: the resolved scene, seed, version, build type
void write_manifest(const std::string& run_dir, const Scene& scene, const Simulation& sim);

struct Checkpoint {
  Simulation::Snapshot engine;
  ProtocolState protocol;
  std::int64_t series_bytes = 0;  // length of series.csv when it was taken
  std::int64_t frames_written = 0;
};

// checkpoint.bin in the run directory (atomic); read_checkpoint throws ovallab::Error when
// the file is missing or damaged
void write_checkpoint(const std::string& run_dir, const Checkpoint& c);
Checkpoint read_checkpoint(const std::string& run_dir);

class SeriesWriter {
 public:
  // fresh: writes the header; resume: cuts the file back to `keep_bytes`
  SeriesWriter(const std::string& path, bool resume, std::int64_t keep_bytes);
  ~SeriesWriter();
  void append(const SeriesRow& row);
  // drops every row after the first `bytes` (a discarded preparation trial)
  void truncate(std::int64_t bytes);
  std::int64_t bytes();  // flushed length
 private:
  std::FILE* file_ = nullptr;
  std::string path_;
};

const char* ovallab_version();
const char* ovallab_build_type();

}  // namespace ovallab
