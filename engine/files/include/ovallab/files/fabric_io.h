// The fabric of a snapshot: fabric.json beside its cell.json, and the fabric recomputed from a
// snapshot's own files (contacts.csv, particles.csv, cell.json) with the engine's one
// definition (fabric.h), for `ovallab info DIR`, the roses of saved runs and Python.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ovallab/engine/fabric.h"
#include "ovallab/files/csv.h"

namespace ovallab {

// the normalisation, said once wherever the fabric is written
extern const char* const kFabricNote;

// fabric.json: every network's tensors, magnitudes and directions, the grains' orientation
// fabric and the roses (36 bins of 5 degrees)
std::string fabric_json(const Fabric& fabric, const Rose& rose, long long step);

// A snapshot's cell.json, checked: the cell H_m finite with a positive determinant, the step a
// whole number >= 0, the time finite and >= 0, the phase loading, unloading or empty and the
// cycle >= 0. Throws ovallab::Error naming cell.json (and its line, for broken JSON) and the key.
struct SnapshotCell {
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  std::int64_t step = 0;
  double time_s = 0;
  std::string stage, phase;
  int cycle = 0;
};
SnapshotCell read_snapshot_cell(const std::string& snapshot_dir);

// A snapshot's particles.csv or contacts.csv through the one CSV reader: there, whole (a
// snapshot is written at once: a partial row is damage), every cell a finite number.
CsvTable read_snapshot_table(const std::string& path);
// a contact's grain index (column i or j of contacts.csv), one of the particles.csv's grains
std::size_t snapshot_grain(const CsvTable& contacts, std::size_t row, std::size_t column, const CsvTable& particles);
// the largest image shift (in cells) a snapshot's contact may name
constexpr std::int64_t kSnapshotMaxImage = 8;

// The contacts and grains of a snapshot directory (snapshots/<step>/), the branch vectors from
// the wrapped positions and the image shifts; the grain indices in range, the image shifts
// whole, the normals unit vectors. Throws ovallab::Error naming the file and line.
struct SnapshotFabricInput {
  std::vector<FabricContact> contacts;
  std::vector<FabricGrain> grains;
};
SnapshotFabricInput read_snapshot_fabric_input(const std::string& snapshot_dir);

}  // namespace ovallab
