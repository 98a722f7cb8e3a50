// The DEM engine: grains in a deformable periodic cell, advanced by leapfrog steps. It holds a
// Model (model.h: what stays fixed while it steps) and the Data (data.h: the state, one owner
// of it). Reading never writes: the getters return the data as it is, and a reader who wants
// the familiar arrays asks for a copy (state(), contacts()).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ovallab/engine/cell.h"
#include "ovallab/engine/contact.h"
#include "ovallab/engine/control.h"
#include "ovallab/engine/damping.h"
#include "ovallab/engine/data.h"
#include "ovallab/engine/energy.h"
#include "ovallab/engine/error.h"
#include "ovallab/engine/measures.h"
#include "ovallab/engine/model.h"
#include "ovallab/engine/neighbours.h"
#include "ovallab/engine/pairs.h"
#include "ovallab/engine/particles.h"
#include "ovallab/engine/thread_pool.h"

namespace ovallab {

namespace detail {
struct KernelSet;
}

// The lane widths this build and processor run: "scalar" and the Highway targets, best first
std::vector<std::string> lane_targets();

class Simulation {
 public:
  // Throws ovallab::Error for an unstable dt (unless forced), a cell too small, or lanes
  // that are none of lane_targets().
  Simulation(ParticleTable particles, ParticleState state, const PeriodicCell& cell,
             const Material& material, const EngineOptions& options);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  // One leapfrog step: the grains move with the forces of their current positions, the cell
  // deforms, then contacts, forces and stress are evaluated at the new positions, so that
  // everything the engine shows after a step is of one instant (velocities are the leapfrog's,
  // half a step behind). Throws ovallab::Error on a NaN or a runaway grain, naming both.
  void step();
  void run(std::int64_t steps);

  // edits of the model between steps; the servo and damping act in the next step, the friction
  // from the next evaluation of the contacts (the end of the next step)
  void set_control(const BoundaryControl& control) { data_.control = control; }
  void set_friction(double mu);
  void set_damping(DampingMode mode, double coefficient);
  // throws ovallab::Error for a dt above the critical step unless forced
  void set_time_step(double dt_s, bool force_unstable = false);

  const Model& model() const { return model_; }
  const Data& data() const { return data_; }
  const ParticleTable& particles() const { return model_.particles; }
  const Material& material() const { return model_.material; }
  const PeriodicCell& cell() const { return data_.cell; }
  const BoundaryControl& control() const { return data_.control; }
  const CellStrains& strains() const { return data_.strains; }
  const ContactStress& stress() const { return data_.stress; }  // at the current positions
  const NeighbourStats& neighbour_stats() const { return data_.neighbours; }
  const CriticalStep& critical_step() const { return model_.critical; }
  double dt() const { return model_.dt; }
  std::int64_t step_count() const { return data_.step; }
  double time_s() const { return data_.time; }
  bool energy_budget() const { return model_.options.energy_budget; }
  int threads() const { return pool_->size(); }
  // the lanes the passes run on ("avx2", "scalar", ...) and how many
  const char* lane_target() const;
  std::size_t lanes() const;
  // the energy budget so far, with the elastic and kinetic energy of the current state
  EnergyBudget energy() const;

  // The grains' state as arrays: positions, orientations, velocities, and each grain's net
  // contact force, torque and contact count summed from its pairs (a copy)
  ParticleState state() const;
  void export_state(ParticleState& out) const;
  // The pairs with their evaluation: the contact geometry, branch vectors and forces of the last
  // evaluation computed again from the state (the same functions on the same inputs: the
  // evaluation's bits), beside the identity, history and flags (a copy)
  PairList contacts() const;
  void export_contacts(PairList& out) const;

  // An edit of positions, orientations or velocities by a user (Python's Run.set_state, the
  // trade's perturbation, tests): `edit` changes a copy of state(); it is checked (finite
  // values, no grain moving beyond the blow-up watch in one step, no two grains at one point),
  // applied, and the contacts, forces and stress are evaluated with the springs held (no step
  // led to it), all or nothing: a refused edit leaves the engine as it was. Only what changed
  // is applied, so an edit that changes nothing leaves every bit; the energy it puts in counts
  // as energy put in. The net forces and contact counts are the engine's: editing them is refused.
  template <class Edit> void edit_state(Edit&& edit) {
    const ParticleState before = state();
    ParticleState after = before;
    edit(after);
    apply_edit(before, after);
  }

  // which branch the passes took (diagnostics: the tests of the fast paths assert that the
  // general one really ran); not part of the state
  struct PathCounts {
    std::int64_t rectangular_passes = 0, general_passes = 0;
  };
  const PathCounts& path_counts() const { return path_counts_; }
  ThreadPool::Stats pool_stats() const { return pool_->stats(); }

  // While no two grains touch, the affine field moves them all at once and no grain feels it:
  // the largest strain increment that closes no candidate pair's gap by more than half in one
  // step (the gap along the branch, |l| minus both grains' support distances, is a lower bound
  // of the true gap), at most 0.02. New contacts then form at the servo's own cap, since every
  // gap that closes slows the cell as it shrinks. 0 while any contact exists.
  double sparse_strain_increment() const;

  // evaluates contacts, forces and stress at the current positions if that is not done yet
  // (a new engine, or a restored state saved before its first evaluation), the springs held
  void evaluate();

  // the state, for checkpoints: restoring it continues bit-exactly. restore() throws
  // ovallab::Error for a state of another sample or law
  const Data& save() const { return data_; }
  void restore(const Data& d);

  // KX x KY copies of `tile` in a cell KX times as wide and KY times as high (tiling.cpp):
  // every grain and contact history copied and evaluated with the springs held, so the large
  // packing goes on as the tile does (to round-off: its positions are scaled). For the scaling
  // bench: a million-grain sheared state in seconds. Throws ovallab::Error for a count below 1,
  // a sample too large to index, or one this machine cannot hold (naming the memory it needs).
  static Simulation tiled(const Simulation& tile, std::int64_t kx, std::int64_t ky, const EngineOptions& options);
  static Simulation tiled(const Simulation& tile, std::int64_t k, const EngineOptions& options) {
    return tiled(tile, k, k, options);
  }
  // the bytes a K x K tiling of `tile` takes (the engine's arrays), before it is made
  static double tiled_bytes(const Simulation& tile, std::int64_t kx, std::int64_t ky);
  // The same state with its grains in another order: grain g of the result is grain order[g]
  // of `from` (order a permutation of 0 .. N-1), every contact history carried (tiling.cpp).
  // The physics is the same; the sums over pairs run in another order, so the bits are the
  // same only to round-off. Throws ovallab::Error when order is not a permutation.
  static Simulation reordered(const Simulation& from, const std::vector<std::int32_t>& order, const EngineOptions& options);
  // bytes held by the engine's arrays (grains, pairs and scratch, by capacity)
  std::size_t memory_bytes() const;

 private:
  template <class ToOld> static void carry_history(const Simulation& from, Simulation& to, ToOld to_old);
  void apply_edit(const ParticleState& before, const ParticleState& after);
  void refuse_coincident(const ParticleState& before, const ParticleState& after) const;
  void rebuild_if_needed();
  // contacts, forces and stress at the current positions (detail::PassMode)
  void evaluate_as(int mode);
  // the grain pass into the cell of inverse H_new_inv; returns the largest squared
  // displacement since the last build
  double integrate(const Eigen::Matrix2d& H_new_inv);
  // the error of a chunk's first grain that blew up
  [[noreturn]] void blow_up(std::size_t p) const;

  Model model_;
  Data data_;
  const detail::KernelSet* kernels_ = nullptr;
  std::unique_ptr<ThreadPool> pool_;
  // the passes' sums, one entry per chunk: scratch, not state
  struct Scratch;
  std::unique_ptr<Scratch> scratch_;
  PathCounts path_counts_;
};

}  // namespace ovallab
