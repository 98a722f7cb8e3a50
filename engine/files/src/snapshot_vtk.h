// The snapshot files for ParaView (snapshot_vtk.cpp), called by write_snapshot.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "ovallab/files/output.h"

namespace ovallab {

// the image shift of j as seen from i, for grains wrapped into the cell
Eigen::Vector2i image_of(const PairList& pr, std::size_t e, const ParticleState& st);

// snapshots/<step>/ in `dir`: grains.vtu, contacts.vtu and cell.vtu (then run_dir/snapshots.pvd
// anew), or grains.vtk; x are the grains' wrapped centres
void write_snapshot_vtk(const std::string& run_dir, const std::string& dir, const Simulation& sim,
                        const std::vector<Eigen::Vector2d>& x, VtkForm form);
void write_pvd(const std::string& run_dir);

}  // namespace ovallab
