// The DEM engine: grains in a deformable periodic cell, advanced by leapfrog steps.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ovallab/engine/cell.h"
#include "ovallab/engine/contact.h"
#include "ovallab/engine/contact_law.h"
#include "ovallab/engine/control.h"
#include "ovallab/engine/damping.h"
#include "ovallab/engine/energy.h"
#include "ovallab/engine/error.h"
#include "ovallab/engine/measures.h"
#include "ovallab/engine/neighbours.h"
#include "ovallab/engine/pairs.h"
#include "ovallab/engine/particles.h"
#include "ovallab/engine/thread_pool.h"

namespace ovallab {

struct Material {
  double kn_N_m = 1e8;             // normal contact stiffness
  double kt_N_m = 1e8;             // tangential contact stiffness
  double friction = 0.5;           // Coulomb coefficient mu
  double density_kg_m3 = 2650.0;
  double thickness_m = 1.0;        // out-of-plane thickness t
  DampingMode damping = DampingMode::Local;  // see damping.h
  double damping_coefficient = 0.05;  // alpha (local) or zeta (dashpot, global)
  ContactLawKind contact_law = ContactLawKind::LinearSpringSlider;  // see contact_law.h
  double rolling_friction = 0.0;   // mu_r of the rolling law: moment cap mu_r R_r fn
  double rolling_damping = 0.0;    // eta_r of the rolling law: of its critical damping
};

// the contact law a material names, with its parameters
ContactLawParams contact_law_of(const Material& material);

struct EngineOptions {
  double dt_s = 1e-6;
  bool force_unstable_dt = false;  // run with dt above the critical step anyway
  int threads = 1;
  double skin_fraction = 0.3;      // Verlet skin as a fraction of the mean bounding radius
  // the shortcuts the engine takes when a scene allows them: the disk-disk contact, and the
  // rectangular cell's terms dropped in the contact pass and the drift. Off: every pair goes
  // through the four-arc contact and every cell through the general terms (tests, bench)
  bool fast_paths = true;
  // the energy budget's sums in the contact and grain passes (friction, damping, stored energy):
  // about 8 % of a step (docs/speed.md). Off: the trajectory has the same bits, the budget holds
  // only the boundary work and the kinetic energy
  bool energy_budget = true;
  // the AVX2 kernels where the processor has AVX2: the pair pass of the linear law (ovals), the
  // grain pass (no global damping), four at a time with the scalar loops' bits (a test); off:
  // the scalar loops alone (the side-by-side bench)
  bool vector_kernels = true;
};

// Critical time step of the leapfrog: min over grains of sqrt(m / k) (translation) and
// sqrt(I / k_rot) (rotation: a contact force at the tip of the grain, k_rot = k a^2, plus a
// rolling law's rolling spring), k = max(kn, kt): the stiffnesses the material's law gives.
struct CriticalStep {
  double dt_s = 0;
  double translation_s = 0, rotation_s = 0;
  std::int32_t grain = -1;  // the grain that sets it
};
CriticalStep critical_time_step(const ParticleTable& particles, const Material& material);

// the processor runs the AVX2 kernels (EngineOptions::vector_kernels)
bool vector_kernels_run();

// Accumulated natural strains of the cell, sum of dL/L, compression positive.
struct CellStrains {
  double eps_xx = 0, eps_yy = 0;
  double rate_xx = 0, rate_yy = 0;  // of the last step (1/s)
};

class Simulation {
 public:
  // Throws ovallab::Error for an unstable dt (unless forced) or a cell too small.
  Simulation(ParticleTable particles, ParticleState state, const PeriodicCell& cell,
             const Material& material, const EngineOptions& options);

  // One leapfrog step: the grains move with the forces of their current positions, the cell
  // deforms, then contacts, forces and stress are evaluated at the new positions, so that
  // everything the engine shows after a step is of one instant (velocities are the leapfrog's,
  // half a step behind). Throws ovallab::Error on a NaN or a runaway grain, naming both.
  void step();
  void run(std::int64_t steps);

  // edits applied between steps; the servo and damping act in the next step, the friction
  // from the next evaluation of the contacts (the end of the next step)
  void set_control(const BoundaryControl& control) { control_ = control; }
  void set_friction(double mu);
  void set_damping(DampingMode mode, double coefficient);
  // throws ovallab::Error for a dt above the critical step unless forced
  void set_time_step(double dt_s, bool force_unstable = false);

  const ParticleTable& particles() const { return particles_; }
  // the grain pass may keep the newest positions, orientations and velocities in its rows and
  // leave the net forces to the next pass: they are brought to the arrays here, with the bits
  // an eager copy would have (a reference or a view of these arrays follows the run only
  // when state() is called again after stepping)
  const ParticleState& state() const {
    if (rows_ahead_) scatter_rows();
    if (forces_unsummed_) sum_grain_forces();
    return state_;
  }
  // for edits by hand between steps (tests, the trade's noise floor): call it before each
  // batch of edits, since the engine re-reads the state it returns at the next evaluation.
  // Reading the state goes through state(): a call here is an edit, even if nothing changes
  ParticleState& mutable_state() {
    state();
    hot_stale_ = true;
    evaluated_ = false;
    return state_;
  }
  // An edit of positions, orientations or velocities by a user (Python's Run.set_state):
  // `edit` changes the state; then cos and sin follow theta, the neighbour list is rebuilt
  // (a grain may have moved anywhere) and contacts, forces and stress are evaluated at once,
  // which advances the tangential springs by the current velocities as a step would.
  template <class Edit> void edit_state(Edit&& edit) {
    ParticleState& st = mutable_state();
    edit(st);
    if (st.size() != particles_.size()) throw Error("internal: an edit changed the number of grains");
    for (std::size_t p = 0; p < st.size(); ++p) sincos(st.theta[p], &st.sin_theta[p], &st.cos_theta[p]);
    need_build_ = true;
    evaluate();
  }
  const PeriodicCell& cell() const { return cell_; }
  // the pairs of the last contact pass; their geometry (branch vectors, normals, contact
  // points, overlaps) and normal forces are computed again here when the pass kept them in registers
  const PairList& pairs() const {
    if (pair_geometry_stale_) refresh_pair_geometry();
    return pairs_;
  }
  const Material& material() const { return material_; }
  const BoundaryControl& control() const { return control_; }
  const CellStrains& strains() const { return strains_; }
  const ContactStress& stress() const { return stress_; }  // at the current positions
  const NeighbourStats& neighbour_stats() const { return neighbour_stats_; }
  const CriticalStep& critical_step() const { return critical_; }
  // the energy budget so far, with the elastic and kinetic energy of the current state
  EnergyBudget energy() const;
  bool energy_budget() const { return energy_budget_; }
  double dt() const { return dt_; }
  std::int64_t step_count() const { return step_; }
  double time_s() const { return time_; }
  int threads() const { return pool_->size(); }
  // which branch the contact and grain passes took (diagnostics: the tests of the fast paths
  // assert that the general one really ran); not part of the state
  struct PathCounts {
    std::int64_t rectangular_passes = 0, general_passes = 0;
    // by the AVX2 kernels: contact passes, grain passes
    std::int64_t vector_pair_passes = 0, vector_grain_passes = 0;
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
  // (a new engine, or after an edit); an evaluation after an edit advances the tangential
  // springs by the current velocities as a step would
  void evaluate();

  // the full mutable state, for checkpoints: restoring it continues bit-exactly
  struct Snapshot {
    ParticleState state;
    PeriodicCell cell;
    PairList pairs;
    CellStrains strains;
    ContactStress stress;
    std::vector<double> disp_x, disp_y;
    Eigen::Matrix2d H_build;
    std::int64_t step = 0, builds = 0;
    double time = 0;
    bool need_build = true;
    bool evaluated = false;
    EnergyBudget energy;
  };
  Snapshot save() const;
  void restore(const Snapshot& s);

  // KX x KY copies of `tile` in a cell KX times as wide and KY times as high (tiling.cpp):
  // every grain and contact history copied, so the large packing goes on as the tile does. For
  // the scaling bench: a million-grain sheared state in seconds. Throws ovallab::Error for a
  // count below 1 or a sample too large to index.
  static Simulation tiled(const Simulation& tile, int kx, int ky, const EngineOptions& options);
  static Simulation tiled(const Simulation& tile, int k, const EngineOptions& options) {
    return tiled(tile, k, k, options);
  }
  // The same state with its grains in another order: grain g of the result is grain order[g]
  // of `from` (order a permutation of 0 .. N-1), every contact history carried (tiling.cpp).
  // The physics is the same; the sums over pairs run in another order, so the bits are the
  // same only to round-off. For the bench's grain orders and the tests of them. Throws
  // ovallab::Error when order is not a permutation.
  static Simulation reordered(const Simulation& from, const std::vector<std::int32_t>& order, const EngineOptions& options);
  // bytes held by the engine's arrays (grains, pairs and scratch, by capacity)
  std::size_t memory_bytes() const;

 private:
  template <class ToOld> static void carry_history(const Simulation& from, Simulation& to, ToOld to_old);
  void rebuild_if_needed();
  void gather_hot();        // hot_ from the state, after a build or an edit
  void contact_pass();      // every pair's contact and force, and the stress, at time t, by the law
  template <class Law> void contact_pass_with(const Law& law);  // contact_pass.cpp
  void sum_grain_forces() const;  // each grain's net force and torque, from the pair forces
  void scatter_rows() const;      // the arrays of the state from the grain pass's rows
  // grain p's pairs summed in increasing pair order: the same bits for any thread count
  void net_force(std::size_t p, double& fx, double& fy, double& tq, std::int32_t& touching) const;
  // the grain pass: each grain's damping, kick, drift and turn into the cell of inverse
  // H_new_inv, and the blow-up watch; returns the largest squared displacement since the
  // last build
  double integrate(const Eigen::Matrix2d& H_new_inv);

  ParticleTable particles_;
  mutable ParticleState state_;  // mutable: state() brings it up to date
  mutable bool rows_ahead_ = false;       // hot_ holds newer sx, sy, cos, sin, vx, vy, omega
  mutable bool forces_unsummed_ = false;  // fx, fy, torque, n_contacts not yet summed from pair_force_
  PeriodicCell cell_;
  Material material_;
  ContactLawParams law_;
  BoundaryControl control_;
  // mutable: pairs() fills in the geometry and normal forces the AVX2 pair kernel does not store (the pass's
  // inputs are unchanged until the next step, so it has the pass's bits)
  mutable PairList pairs_;
  mutable bool pair_geometry_stale_ = false;
  bool pair_geometry_rect_ = false;  // the last pass dropped the cell's off-diagonal terms
  Eigen::Matrix2d pair_geometry_H_ = Eigen::Matrix2d::Identity();  // and its cell
  double pair_geometry_kn_ = 0;  // and its normal stiffness (the normal forces follow the geometry)
  void refresh_pair_geometry() const;  // contact_pass.cpp
  NeighbourStats neighbour_stats_;
  std::unique_ptr<ThreadPool> pool_;
  CriticalStep critical_;
  CellStrains strains_;
  ContactStress stress_;
  double dt_ = 1e-6;
  double skin_ = 0;          // of the last neighbour build: the wanted skin, or less in a narrow cell
  double wanted_skin_ = 0;   // EngineOptions::skin_fraction of the mean bounding radius
  double H0_width_ = 0;      // the cell's smaller width when the engine was built (m)
  DampingTerms damping_;
  // a grain in one cache line: what the pair loop reads of it, and the vector grain pass's
  // state (newer than the arrays while rows_ahead_)
  struct GrainHot {
    double sx, sy, cos_t, sin_t, vx, vy, omega, mass;
  };
  static_assert(sizeof(GrainHot) == 64);
  std::vector<GrainHot> hot_;
  bool hot_stale_ = true;
  // what a pair gives its grains, read by the sum over each grain's pairs
  struct PairForce {
    double fx, fy;  // force on j (on i: minus it) (N)
    double tq[2];   // torques on i and on j (N m)
  };
  std::vector<PairForce> pair_force_;
  std::vector<StressSum> stress_chunks_;
  std::vector<ContactEnergy> contact_energy_;  // the contact pass's, per chunk
  std::vector<double> chunk_damping_;          // the grain pass's, per chunk
  std::vector<std::int32_t> chunk_deep_;       // the contact pass's first too deep contact, per chunk
  EnergyBudget energy_;
  bool energy_started_ = false;
  double max_radius_ = 0;          // largest bounding radius (m)
  std::vector<double> runaway2_;   // squared step displacement that counts as a blow-up (m^2)
  std::vector<double> chunk_max_disp_;       // integrate's per-chunk results
  std::vector<std::int32_t> chunk_bad_;
  std::vector<double> disp_x_, disp_y_;  // fluctuating displacement since the last build
  Eigen::Matrix2d H_build_ = Eigen::Matrix2d::Identity();
  bool need_build_ = true;
  bool fast_paths_ = true;  // EngineOptions::fast_paths
  bool vector_kernels_ = false;  // EngineOptions::vector_kernels, and the processor runs them
  bool all_ovals_ = false, all_disks_ = false;  // the pair kernel's shapes
  bool energy_budget_ = true;  // EngineOptions::energy_budget
  PathCounts path_counts_;
  bool evaluated_ = false;  // contacts, forces and stress are those of the current positions
  std::int64_t step_ = 0;
  double time_ = 0;
};

}  // namespace ovallab
