#include "ovallab/engine/measures.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "ovallab/engine/thread_pool.h"

namespace ovallab {
ContactStress total_stress(const StressSum* chunks, std::size_t count, const PeriodicCell& cell) {
  ContactStress total;
  for (std::size_t c = 0; c < count; ++c) {
    const StressSum& s = chunks[c];
    total.sigma(0, 0) += s.sxx;
    total.sigma(0, 1) += s.sxy;
    total.sigma(1, 0) += s.syx;
    total.sigma(1, 1) += s.syy;
    total.stiffness_xx += s.kxx;
    total.stiffness_yy += s.kyy;
    total.sum_fn += s.sum_fn;
    total.n_contacts += s.n_contacts;
    total.n_sliding += s.n_sliding;
  }
  const double volume = cell.area() * cell.thickness_m;
  total.sigma /= volume;
  total.stiffness_xx /= volume;
  total.stiffness_yy /= volume;
  return total;
}

ContactStress love_weber_stress(const PairList& pairs, const PeriodicCell& cell, double kn,
                                ThreadPool* pool) {
  const std::size_t m = pairs.size();
  const std::size_t chunks = (m + kStressChunk - 1) / kStressChunk;
  std::vector<StressSum> part(chunks);
  auto body = [&](std::size_t c0, std::size_t c1) {
    for (std::size_t c = c0; c < c1; ++c) {
      StressSum s;
      const std::size_t e1 = std::min(m, (c + 1) * kStressChunk);
      for (std::size_t e = c * kStressChunk; e < e1; ++e) {
        if (pairs.touching[e])
          s.add(pairs.fn[e], pairs.ft[e], pairs.nx[e], pairs.ny[e], pairs.lx[e], pairs.ly[e],
                pairs.sliding[e] != 0, kn);
      }
      part[c] = s;
    }
  };
  // fewer than two chunks per thread are cheaper summed inline
  if (pool) pool->parallel_for(chunks, body, 2);
  else body(0, chunks);
  return total_stress(part.data(), chunks, cell);
}

Coordination coordination(const ParticleState& state, std::int64_t n_contacts) {
  Coordination c;
  const double np = static_cast<double>(state.size());
  if (np == 0) return c;
  c.Z = 2.0 * static_cast<double>(n_contacts) / np;
  std::int64_t n0 = 0, n1 = 0;
  for (auto k : state.n_contacts) {
    n0 += (k == 0);
    n1 += (k == 1);
  }
  const double active = np - static_cast<double>(n0 + n1);
  c.Z_mech = active > 0 ? (2.0 * static_cast<double>(n_contacts) - static_cast<double>(n1)) / active : 0.0;
  return c;
}

double void_ratio(const PeriodicCell& cell, const ParticleTable& particles) {
  const double solid = particles.total_area();
  return (cell.area() - solid) / solid;
}

double kinetic_energy(const ParticleTable& particles, const ParticleState& state) {
  double e = 0.0;
  for (std::size_t p = 0; p < state.size(); ++p) {
    e += 0.5 * particles.mass_kg[p] * (state.vx[p] * state.vx[p] + state.vy[p] * state.vy[p]);
    e += 0.5 * particles.inertia_kg_m2[p] * state.omega[p] * state.omega[p];
  }
  return e;
}

double unbalanced_force_ratio(const ParticleState& state, const ContactStress& stress) {
  if (stress.n_contacts == 0 || stress.sum_fn <= 0.0) return 0.0;
  double net = 0.0;
  for (std::size_t p = 0; p < state.size(); ++p) net += std::hypot(state.fx[p], state.fy[p]);
  const double mean_net = net / static_cast<double>(state.size());
  const double mean_contact = stress.sum_fn / static_cast<double>(stress.n_contacts);
  return mean_net / mean_contact;
}

double elastic_energy(const PairList& pairs, double kn, double kt) {
  double e = 0.0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!pairs.touching[k]) continue;
    e += 0.5 * kn * pairs.overlap[k] * pairs.overlap[k];
    if (kt > 0) e += 0.5 * pairs.ft[k] * pairs.ft[k] / kt;
  }
  return e;
}

}  // namespace ovallab
