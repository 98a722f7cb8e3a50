// The kernels of a step: the scalar geometry of one pair (contact_pass.cpp and the vector
// kernel's fallback), the AVX2 kernel of the linear law's pair pass (pair_kernel_avx2.cpp)
// and of the grain pass (grain_kernel_avx2.cpp). A kernel computes four pairs or grains at
// once with the scalar loop's operations in its order, lane by lane, and adds the chunk's
// sums in the scalar loop's order, so that both give the same bits.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ovallab/engine/contact.h"
#include "ovallab/engine/contact_law.h"
#include "ovallab/engine/measures.h"

namespace ovallab::detail {

// The branch vector of a pair and its contact: grain i at (sxi, syi) with orientation ci, si,
// grain j's image shifted by whole cells (kx, ky); H's off-diagonal terms dropped when kRect.
template <bool kRect>
[[gnu::always_inline]] inline ContactGeometry pair_geometry(double sxi, double syi, double ci, double si,
                                                            double sxj, double syj, double cj, double sj,
                                                            const GrainGeometry& gi, const GrainGeometry& gj,
                                                            std::int32_t kx, std::int32_t ky, double h00, double h01,
                                                            double h10, double h11, std::uint8_t* arc_hint,
                                                            double& lx, double& ly) {
  const double dsx = sxj + kx - sxi;
  const double dsy = syj + ky - syi;
  lx = kRect ? h00 * dsx : h00 * dsx + h01 * dsy;
  ly = kRect ? h11 * dsy : h10 * dsx + h11 * dsy;
  const double reach = gi.bounding_radius + gj.bounding_radius;
  ContactGeometry g;
  g.overlap = -1.0;
  if (lx * lx + ly * ly < reach * reach) g = shape_contact(gi, ci, si, gj, cj, sj, lx, ly, arc_hint);
  return g;
}

// What the vector kernel reads and writes: the pair pass's arrays and constants.
struct PairKernelArgs {
  const std::int32_t *pi, *pj, *pkx, *pky;
  std::uint8_t *arcs, *touching, *sliding;
  double* ft;  // the pair's geometry and normal force are not stored: Simulation::pairs() computes them again
  double* force;             // 4 per pair: fx, fy on j, torques on i and j
  const double* hot;         // 8 per grain: sx, sy, cos, sin, vx, vy, omega, mass
  const GrainGeometry* geometry;
  double h00, h01, h10, h11, l00, l01, l10, l11;  // the cell's H and L
  LinearSpringSlider law;     // without a dashpot
  double dt, half_inv_kt, inv_kt;
  bool disks;  // every grain a disk (else every grain an oval)
};

// the processor runs AVX2 (the kernel is compiled for it alone and called only then)
bool avx2_kernels_run();

// Pairs [e0, e1) of a chunk, four at a time, all ovals or all disks; adds to the chunk's sums in pair
// order. kRect: the terms in H's and L's off-diagonal entries dropped (zeros), as the scalar
// loop drops them. Returns the first pair it left (fewer than four remain).
template <bool kRect, bool kEnergy>
std::size_t avx2_pairs(const PairKernelArgs& a, std::size_t e0, std::size_t e1, StressSum& stress,
                       ContactEnergy& energy, std::int32_t& deep);

// A grain's net force and torque from its pairs' forces (4 per pair: fx, fy on j, torques on
// i and j): the pairs where it is j, then those where it is i, each in increasing pair order,
// so that the sum has the same bits for any thread count and in either pass that does it.
// Returns how many of those pairs are in contact.
[[gnu::always_inline]] inline std::int32_t net_force(std::size_t p, const std::int32_t* i_start,
                                                     const std::int32_t* j_start, const std::int32_t* j_pairs,
                                                     const double* force, const std::uint8_t* touching,
                                                     double& fx, double& fy, double& tq) {
  // a pair out of contact holds a zero force: no test, only a count of those in contact
  double sx = 0.0, sy = 0.0, st = 0.0;
  std::int32_t count = 0;
  for (std::int32_t k = j_start[p], k1 = j_start[p + 1]; k < k1; ++k) {
    const std::int32_t e = j_pairs[k];
    const double* f = force + 4 * static_cast<std::size_t>(e);
    count += touching[e];
    sx += f[0];
    sy += f[1];
    st += f[3];
  }
  for (std::int32_t e = i_start[p], e1 = i_start[p + 1]; e < e1; ++e) {
    const double* f = force + 4 * static_cast<std::size_t>(e);
    count += touching[e];
    sx -= f[0];
    sy -= f[1];
    st += f[2];
  }
  fx = sx;
  fy = sy;
  tq = st;
  return count;
}

// What the grain pass's kernel reads and writes (Simulation::integrate). The grain's state
// comes from and goes to its row of 8 (as PairKernelArgs::hot: sx, sy, cos, sin, vx, vy,
// omega, mass), one cache line, instead of seven arrays: the arrays of ParticleState follow
// when the state is read (Simulation::state()).
struct GrainKernelArgs {
  double* theta;
  double* hot;  // 8 per grain
  // the net force: summed here from the pairs' forces (kSum), or read from these arrays
  const double *fx, *fy, *tq;
  const std::int32_t *i_start, *j_start, *j_pairs;
  const double* force;  // 4 per pair, as PairKernelArgs::force
  const std::uint8_t* touching;
  double *disp_x, *disp_y;
  const double *inv_mass, *inv_inertia, *runaway2;
  double h00, h01, h10, h11;  // the deformed cell's H^-1
  double dt, alpha;  // alpha: the local damping (0: none); no global damping
};

// Grains [p0, p1) of a chunk, four at a time (kRect as for avx2_pairs): the net force (kSum),
// local damping, kick, drift, turn and watch, as Simulation::integrate's loop. worst and
// damped go on as the loop's; suspect is set when a lane may have blown up (the loop's search
// of the chunk then decides). Returns the first grain it left (fewer than four remain).
template <bool kRect, bool kEnergy, bool kSum>
std::size_t avx2_grains(const GrainKernelArgs& a, std::size_t p0, std::size_t p1, double& worst, double& damped,
                        bool& suspect);

}  // namespace ovallab::detail
