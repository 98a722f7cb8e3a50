// What a researcher reads off the assembly (compression positive, the geomechanics sign).
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "ovallab/engine/cell.h"
#include "ovallab/engine/pairs.h"
#include "ovallab/engine/particles.h"

namespace ovallab {

class ThreadPool;

struct ContactStress {
  // Love-Weber: sigma_ab = 1/(A t) sum_c f_a l_b, f the force on the image grain j,
  // l the branch vector from i to j (Pa); compressive contacts give positive stress
  Eigen::Matrix2d sigma = Eigen::Matrix2d::Zero();
  // the servo's stiffness along x and y: 1/(A t) sum kn (n_a l_a)^2 (Pa)
  double stiffness_xx = 0, stiffness_yy = 0;
  std::int64_t n_contacts = 0, n_sliding = 0;
  double sum_fn = 0;  // (N)
};

// Pairs per chunk of the stress sum: each chunk is summed in pair order, then the chunks in
// chunk order, so the bits do not depend on the thread count.
constexpr std::size_t kStressChunk = 1024;

// The Love-Weber sum over one chunk of contacts. It is the one definition of the stress:
// love_weber_stress adds stored contacts through it, and the engine's force loop adds each
// contact as it computes it (one pass over the pairs instead of two), with the same bits.
struct StressSum {
  double sxx = 0, sxy = 0, syx = 0, syy = 0;
  double kxx = 0, kyy = 0, sum_fn = 0;
  std::int64_t n_contacts = 0, n_sliding = 0;
  // f = fn n + ft t, the force on j; l the branch vector from i to j
  void add(double fn, double ft, double nx, double ny, double lx, double ly, bool sliding,
           double kn) {
    const double fx = fn * nx - ft * ny, fy = fn * ny + ft * nx;
    sxx += fx * lx;
    sxy += fx * ly;
    syx += fy * lx;
    syy += fy * ly;
    kxx += kn * (nx * lx) * (nx * lx);
    kyy += kn * (ny * ly) * (ny * ly);
    sum_fn += fn;
    ++n_contacts;
    n_sliding += sliding;
  }
};
// the chunks summed in order, over the cell's volume
ContactStress total_stress(const StressSum* chunks, std::size_t count, const PeriodicCell& cell);

// The stress of the stored contacts, used by the output and the tests; the engine's servo
// reads the same sum made in its force loop.
ContactStress love_weber_stress(const PairList& pairs, const PeriodicCell& cell, double kn,
                                ThreadPool* pool);

// sigma_1 = sigma_yy (loading axis), sigma_2 = sigma_xx
inline double mean_stress_p(const Eigen::Matrix2d& s) { return 0.5 * (s(1, 1) + s(0, 0)); }
inline double deviator_q(const Eigen::Matrix2d& s) { return 0.5 * (s(1, 1) - s(0, 0)); }

// The axis of the major principal value of a compression-positive 2x2 tensor, as an angle
// from the y axis (deg, counter-clockwise, in (-90, 90]): 0 for a biaxial test loaded along y,
// 90 when x carries the larger value. Its off-diagonal terms are taken symmetrised.
inline double principal_axis_deg(const Eigen::Matrix2d& t) {
  const double txy = 0.5 * (t(0, 1) + t(1, 0));
  double a = 0.5 * std::atan2(-2.0 * txy, t(1, 1) - t(0, 0)) * (180.0 / 3.14159265358979323846);
  return a <= -90.0 ? a + 180.0 : a;
}

// The cell's deformation from H0 to H (x = F x0, F = H H0^-1): the axis of its largest
// compression, the least principal stretch of F F^T, from the y axis as principal_axis_deg
inline double strain_axis_deg(const Eigen::Matrix2d& H, const Eigen::Matrix2d& H0) {
  const Eigen::Matrix2d F = H * H0.inverse();
  return principal_axis_deg(Eigen::Matrix2d::Identity() - F * F.transpose());
}

struct Coordination {
  double Z = 0;       // 2 Nc / Np over all grains
  double Z_mech = 0;  // without rattlers: (2 Nc - N1) / (Np - N0 - N1)
};
Coordination coordination(const ParticleState& state, std::int64_t n_contacts);

// e = (A_cell - sum A_p) / sum A_p
double void_ratio(const PeriodicCell& cell, const ParticleTable& particles);

// kinetic energy of the fluctuating motion, at the half step (J)
double kinetic_energy(const ParticleTable& particles, const ParticleState& state);

// mean net force on a grain over the mean contact normal force: 0 in static equilibrium
double unbalanced_force_ratio(const ParticleState& state, const ContactStress& stress);

// stored elastic energy of the contact springs, kn delta^2/2 + ft^2/(2 kt) (J)
double elastic_energy(const PairList& pairs, double kn, double kt);

}  // namespace ovallab
