#include "ovallab/engine/fabric.h"

#include <algorithm>
#include <cmath>

namespace ovallab {
namespace {

constexpr double kPi = 3.14159265358979323846;

// the deviator of a symmetric 2x2 tensor
Eigen::Matrix2d deviator(const Eigen::Matrix2d& s) {
  const double h = 0.5 * (s(0, 0) + s(1, 1));
  Eigen::Matrix2d d = s;
  d(0, 0) -= h;
  d(1, 1) -= h;
  return d;
}

// The fitted density of normals is 1 + a^c : n n over 2 pi; past a_c = 1 it goes negative in
// the minor direction, where the second-order fit no longer describes the fabric. The weight
// is kept finite there (it only acts on fabrics with a_c above 0.9).
constexpr double kMinDensity = 0.1;

template <class Keep>
NetworkFabric network(const std::vector<FabricContact>& contacts, Keep keep) {
  NetworkFabric f;
  double sum_fn = 0;
  for (const auto& c : contacts) {
    if (!keep(c)) continue;
    ++f.contacts;
    f.phi(0, 0) += c.nx * c.nx;
    f.phi(0, 1) += c.nx * c.ny;
    f.phi(1, 1) += c.ny * c.ny;
    sum_fn += c.fn;
  }
  if (f.contacts == 0) return f;
  const double inv = 1.0 / static_cast<double>(f.contacts);
  f.phi(0, 0) *= inv;
  f.phi(0, 1) *= inv;
  f.phi(1, 1) *= inv;
  f.phi(1, 0) = f.phi(0, 1);
  f.mean_fn = sum_fn * inv;
  const Eigen::Matrix2d ac = 4.0 * deviator(f.phi);
  f.c = anisotropy_of(ac);
  // the force and branch sums, each contact weighted by 1 / (2 pi E(n)) of the fitted density
  Eigen::Matrix2d N = Eigen::Matrix2d::Zero(), T = Eigen::Matrix2d::Zero(), L = Eigen::Matrix2d::Zero();
  for (const auto& c : contacts) {
    if (!keep(c)) continue;
    const double nn_xx = c.nx * c.nx, nn_xy = c.nx * c.ny, nn_yy = c.ny * c.ny;
    const double density = 1.0 + ac(0, 0) * nn_xx + 2.0 * ac(0, 1) * nn_xy + ac(1, 1) * nn_yy;
    const double w = 1.0 / std::max(density, kMinDensity);
    N(0, 0) += w * c.fn * nn_xx;
    N(0, 1) += w * c.fn * nn_xy;
    N(1, 1) += w * c.fn * nn_yy;
    // sym(t (x) n), t = (-n_y, n_x): [-n_x n_y, (n_x^2 - n_y^2)/2; ., n_x n_y]
    T(0, 0) -= w * c.ft * nn_xy;
    T(0, 1) += w * c.ft * 0.5 * (nn_xx - nn_yy);
    T(1, 1) += w * c.ft * nn_xy;
    // sym(l (x) n)
    L(0, 0) += w * c.lx * c.nx;
    L(0, 1) += w * 0.5 * (c.lx * c.ny + c.ly * c.nx);
    L(1, 1) += w * c.ly * c.ny;
  }
  N(1, 0) = N(0, 1);
  T(1, 0) = T(0, 1);
  L(1, 0) = L(0, 1);
  N *= inv;
  T *= inv;
  L *= inv;
  f.f0 = N.trace();
  f.l0 = L.trace();
  if (f.f0 > 0) {
    f.n = anisotropy_of(4.0 * deviator(N) / f.f0);
    f.t = anisotropy_of(4.0 * deviator(T) / f.f0);
  }
  if (f.l0 > 0) f.l = anisotropy_of(4.0 * deviator(L) / f.l0);
  return f;
}

// the bin of an axis at angle t (rad), taken modulo pi
int bin_of(double t, int bins) {
  double u = std::fmod(t, kPi);
  if (u < 0) u += kPi;
  return std::min(bins - 1, static_cast<int>(u / kPi * bins));
}

}  // namespace

Anisotropy anisotropy_of(const Eigen::Matrix2d& d) {
  Anisotropy a;
  a.tensor = d;
  // [a cos 2t, a sin 2t; a sin 2t, -a cos 2t]
  const double c = 0.5 * (d(0, 0) - d(1, 1)), s = 0.5 * (d(0, 1) + d(1, 0));
  a.a = std::hypot(c, s);
  if (a.a > 0) {
    double deg = 0.5 * std::atan2(s, c) * 180.0 / kPi;
    if (deg < 0) deg += 180.0;
    a.theta_deg = deg >= 180.0 ? 0.0 : deg;
  }
  return a;
}

Fabric fabric_of(const std::vector<FabricContact>& contacts, const std::vector<FabricGrain>& grains) {
  Fabric f;
  f.all = network(contacts, [](const FabricContact&) { return true; });
  const double mean = f.all.mean_fn;
  f.strong = network(contacts, [mean](const FabricContact& c) { return c.fn > mean; });
  f.weak = network(contacts, [mean](const FabricContact& c) { return !(c.fn > mean); });
  for (const auto& g : grains) {
    if (!g.oriented) continue;
    const double mx = std::cos(g.theta), my = std::sin(g.theta);
    f.phi_p(0, 0) += mx * mx;
    f.phi_p(0, 1) += mx * my;
    f.phi_p(1, 1) += my * my;
    ++f.oriented_grains;
  }
  if (f.oriented_grains > 0) {
    f.phi_p /= static_cast<double>(f.oriented_grains);
    f.phi_p(1, 0) = f.phi_p(0, 1);
    f.p = anisotropy_of(4.0 * deviator(f.phi_p));
  }
  return f;
}

std::vector<FabricContact> fabric_contacts(const PairList& pairs) {
  std::vector<FabricContact> out;
  for (std::size_t e = 0; e < pairs.size(); ++e)
    if (pairs.touching[e])
      out.push_back({pairs.nx[e], pairs.ny[e], pairs.fn[e], pairs.ft[e], pairs.lx[e], pairs.ly[e]});
  return out;
}

std::vector<FabricGrain> fabric_grains(const ParticleTable& particles, const ParticleState& state) {
  std::vector<FabricGrain> out(particles.size());
  for (std::size_t p = 0; p < particles.size(); ++p) out[p] = {state.theta[p], !particles.shape[p].disk};
  return out;
}

Fabric fabric_of(const PairList& pairs, const ParticleTable& particles, const ParticleState& state) {
  return fabric_of(fabric_contacts(pairs), fabric_grains(particles, state));
}

Rose rose_of(const std::vector<FabricContact>& contacts, const std::vector<FabricGrain>& grains, int bins) {
  Rose r;
  r.bins = std::max(1, bins);
  r.count.assign(static_cast<std::size_t>(r.bins), 0.0);
  r.mean_fn.assign(static_cast<std::size_t>(r.bins), 0.0);
  r.orientation.assign(static_cast<std::size_t>(r.bins), 0.0);
  double sum_fn = 0;
  for (const auto& c : contacts) {
    const auto k = static_cast<std::size_t>(bin_of(std::atan2(c.ny, c.nx), r.bins));
    r.count[k] += 1.0;
    r.mean_fn[k] += c.fn;
    sum_fn += c.fn;
  }
  const double mean_fn = contacts.empty() ? 0.0 : sum_fn / static_cast<double>(contacts.size());
  for (std::size_t k = 0; k < r.count.size(); ++k) {
    r.mean_fn[k] = r.count[k] > 0 && mean_fn > 0 ? r.mean_fn[k] / r.count[k] / mean_fn : 0.0;
    r.count[k] = contacts.empty() ? 0.0 : r.count[k] * r.bins / static_cast<double>(contacts.size());
  }
  std::int64_t oriented = 0;
  for (const auto& g : grains)
    if (g.oriented) {
      r.orientation[static_cast<std::size_t>(bin_of(g.theta, r.bins))] += 1.0;
      ++oriented;
    }
  for (auto& v : r.orientation) v = oriented ? v * r.bins / static_cast<double>(oriented) : 0.0;
  const Fabric f = fabric_of(contacts, grains);
  r.c = f.all.c;
  r.n = f.all.n;
  r.p = f.p;
  return r;
}

}  // namespace ovallab
