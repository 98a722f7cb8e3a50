// The fabric of a snapshot: fabric.json beside its cell.json, and the fabric recomputed from a
// snapshot's own files (contacts.csv, particles.csv, cell.json) with the engine's one
// definition (fabric.h), for `ovallab info DIR`, the roses of saved runs and Python.
#pragma once

#include <string>
#include <vector>

#include "ovallab/engine/fabric.h"

namespace ovallab {

// the normalisation, said once wherever the fabric is written
extern const char* const kFabricNote;

// fabric.json: every network's tensors, magnitudes and directions, the grains' orientation
// fabric and the roses (36 bins of 5 degrees)
std::string fabric_json(const Fabric& fabric, const Rose& rose, long long step);

// The contacts and grains of a snapshot directory (snapshots/<step>/), the branch vectors from
// the wrapped positions and the image shifts. Throws ovallab::Error naming the file and line.
struct SnapshotFabricInput {
  std::vector<FabricContact> contacts;
  std::vector<FabricGrain> grains;
};
SnapshotFabricInput read_snapshot_fabric_input(const std::string& snapshot_dir);

}  // namespace ovallab
