// The fabric of the assembly: how the contact normals, the contact forces, the branch vectors
// and the grains' long axes line up. One definition, used by the series, the snapshots, the
// Python module, `ovallab info`, the roses and the tests (as StressSum is for the stress).
//
// 2D definitions (Satake 1982; Rothenburg & Bathurst 1989, Geotechnique 39:601; the tensor
// estimators of Ouadfel & Rothenburg 2001 written for 2D, without the 3D factors such as the
// 15/2 of LAMMPS's compute fabric). With n the unit contact normal (from i to j), t = (-n_y,
// n_x), f = f_n n + f_t t the force on j and l the branch vector from i to the image of j:
//   phi   = (1/Nc) sum n (x) n                        trace 1
//   a^c   = 4 dev(phi)                                 contact-normal anisotropy
//   w     = 1 / (1 + a^c : n (x) n)                    1 / (2 pi E(n)), E the fitted density
//   N     = (1/Nc) sum w f_n n (x) n,  f0 = tr N       a^n = 4 dev(N) / f0
//   T     = (1/Nc) sum w f_t sym(t (x) n)              a^t = 4 T / f0
//   L     = (1/Nc) sum w sym(l (x) n), l0 = tr L       a^l = 4 dev(L) / l0
//   phi_p = (1/Np) sum m (x) m, m the long axis       a^p = 4 dev(phi_p)
// Each a^k is a symmetric traceless tensor a_k [cos 2t_k, sin 2t_k; sin 2t_k, -cos 2t_k]: the
// magnitude a_k is the amplitude of the Rothenburg-Bathurst fit (E(t) = (1 + a_c cos 2(t -
// t_c)) / 2 pi, f_n(t) = f0 (1 + a_n cos 2(t - t_n)), f_t(t) = -f0 a_t sin 2(t - t_t), and l_n
// and l_t likewise), and a_k = 2 (lambda_1 - lambda_2) of the tensor it comes from. The one
// normalisation: a single chain along x has phi = diag(1, 0), a_c = 2; a square lattice phi =
// I/2, a_c = 0; ovals all aligned a_p = 2. To first order in the a's,
//   sigma = p (I + (a^c + a^n + a^t + a^l) / 2),  so  q/p = (a^c + a^n + a^t + a^l)_yy / 2,
// exact where the a's are small; the exact identity is sigma = (1/V) sum f (x) l (measures.h).
// For ovals the branch is not along the normal: a^l holds both its normal and its tangential
// parts (the sym(l (x) n) of a disk packing has a^l = 0 up to the overlaps).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "ovallab/engine/cell.h"
#include "ovallab/engine/pairs.h"
#include "ovallab/engine/particles.h"

namespace ovallab {

// a symmetric traceless anisotropy tensor, its magnitude and its major principal direction
struct Anisotropy {
  Eigen::Matrix2d tensor = Eigen::Matrix2d::Zero();
  double a = 0;          // magnitude, the amplitude of the Fourier fit (0 .. 2 for a^c, a^p)
  double theta_deg = 0;  // major direction, counter-clockwise from x, in [0, 180)
  // the component along the loading axis y (signed: negative when the major direction is x)
  double along_y() const { return tensor(1, 1); }
};
// from a symmetric traceless tensor
Anisotropy anisotropy_of(const Eigen::Matrix2d& deviator);

// the fabric of one set of contacts (all, strong or weak)
struct NetworkFabric {
  std::int64_t contacts = 0;
  Eigen::Matrix2d phi = Eigen::Matrix2d::Zero();  // (1/Nc) sum n (x) n
  Anisotropy c, n, t, l;
  double mean_fn = 0;  // (N)
  double f0 = 0;       // tr N, the fitted mean normal force (N)
  double l0 = 0;       // tr L, the fitted mean normal branch length (m)
  // (a^c + a^n + a^t + a^l)_yy / 2: the stress ratio q/p the fabric predicts to first order
  double qp_fabric() const { return 0.5 * (c.along_y() + n.along_y() + t.along_y() + l.along_y()); }
};

struct Fabric {
  NetworkFabric all;
  NetworkFabric strong;  // contacts with f_n above the mean f_n of all contacts
  NetworkFabric weak;    // the others
  Eigen::Matrix2d phi_p = Eigen::Matrix2d::Zero();  // (1/Np) sum m (x) m over non-circular grains
  Anisotropy p;          // particle orientations (long axes); 0 when every grain is a disk
  std::int64_t oriented_grains = 0;
};

// One contact as the fabric reads it: the normal, the forces on j, the branch vector.
struct FabricContact {
  double nx, ny, fn, ft, lx, ly;
};
// One grain: its long axis angle, and whether it has one (a disk has none).
struct FabricGrain {
  double theta;
  bool oriented;
};

// The fabric of a set of contacts and grains, summed in their order (the same bits whatever
// the thread count). Contacts with f_n <= 0 count as contacts (they touch) but carry no force.
Fabric fabric_of(const std::vector<FabricContact>& contacts, const std::vector<FabricGrain>& grains);

// The engine's touching pairs and grains in the fabric's form, in pair order.
std::vector<FabricContact> fabric_contacts(const PairList& pairs);
std::vector<FabricGrain> fabric_grains(const ParticleTable& particles, const ParticleState& state);
Fabric fabric_of(const PairList& pairs, const ParticleTable& particles, const ParticleState& state);

// Rose diagrams: histograms over directions in [0, 180 deg) (n and -n, an axis and its reverse
// fall in one bin), each normalised to a mean of 1 over the bins, so that a bin reads as 2 pi
// E(theta) and an isotropic fabric is a circle of radius 1.
struct Rose {
  int bins = 0;
  std::vector<double> count;        // contact normals by count: 2 pi E(theta)
  std::vector<double> mean_fn;      // mean f_n of the bin over the mean f_n (0 where empty)
  std::vector<double> orientation;  // long axes of the non-circular grains, by count
  // the fits drawn over them: contact normals, normal forces, orientations
  Anisotropy c, n, p;
};
Rose rose_of(const std::vector<FabricContact>& contacts, const std::vector<FabricGrain>& grains, int bins = 36);

}  // namespace ovallab
