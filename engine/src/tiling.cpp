// KX x KY copies of a periodic state (the scaling bench's large packings, made in seconds from a
// prepared one instead of hours of preparation), and a state with its grains in another order
// (the bench's grain orders). A periodic packing tiles without a seam: grain
// p of tile (tx, ty) sits at ((tx + sx_p) / KX, (ty + sy_p) / KY) in the large cell, every pair of the tile is a pair
// of each copy (its j in the tile the image shift points to), and each keeps the tile's contact
// history, so the large state goes on as the tile does.
#include <array>
#include <map>
#include <tuple>

#include "ovallab/engine/error.h"
#include "ovallab/engine/simulation.h"

namespace ovallab {

// The contact history of `from` given to the pairs of `to` (just built): each pair (i, j, image
// shift of j) of `to` is named in `from` by to_old(i, j, kx, ky) -> {i, j, kx, ky}, with the
// shifts in wrapped coordinates (a state's positions are wrapped before it is copied), and takes
// that pair's history, seen from its other grain when the old pair runs the other way.
template <class ToOld> void Simulation::carry_history(const Simulation& from, Simulation& to, ToOld to_old) {
  using PairKey = std::tuple<std::int32_t, std::int32_t, std::int32_t, std::int32_t>;
  std::map<PairKey, PairHistory> history;
  const PairList& pr = from.pairs_;
  const ParticleState& s = from.state();
  for (std::size_t e = 0; e < pr.size(); ++e) {
    if (!pr.touching[e]) continue;
    const auto i = static_cast<std::size_t>(pr.i[e]), j = static_cast<std::size_t>(pr.j[e]);
    const auto kx = static_cast<std::int32_t>(pr.kx[e] + image_index(s.sx[j]) - image_index(s.sx[i]));
    const auto ky = static_cast<std::int32_t>(pr.ky[e] + image_index(s.sy[j]) - image_index(s.sy[i]));
    history[{pr.i[e], pr.j[e], kx, ky}] = pr.history(e);
  }
  to.rebuild_if_needed();
  PairList& bp = to.pairs_;
  for (std::size_t e = 0; e < bp.size(); ++e) {
    const auto [pi, pj, dx, dy] = to_old(bp.i[e], bp.j[e], bp.kx[e], bp.ky[e]);
    if (auto it = history.find({pi, pj, dx, dy}); it != history.end()) {
      bp.set_history(e, it->second);
    } else if (auto it2 = history.find({pj, pi, -dx, -dy}); it2 != history.end()) {
      // the pair seen from its other grain: the same tangential force (both the normal and
      // the tangent turn round), the arcs swapped
      PairHistory h = it2->second;
      if (h.arcs != kNoArcs) h.arcs = static_cast<std::uint8_t>((h.arcs & 3) << 2 | h.arcs >> 2);
      bp.set_history(e, h);
    }
  }
}

Simulation Simulation::tiled(const Simulation& tile, int kx, int ky, const EngineOptions& options) {
  if (kx < 1 || kx > 1024 || ky < 1 || ky > 1024) throw Error("tiling: give 1 .. 1024 copies along each side");
  const std::size_t n = tile.particles_.size(), kk = static_cast<std::size_t>(kx) * static_cast<std::size_t>(ky);
  if (n * kk > (std::size_t{1} << 31) - 1) throw Error("tiling: more grains than a pair index can hold (2^31)");
  ParticleTable particles;
  for (auto* v : {&particles.mass_kg, &particles.inv_mass, &particles.inertia_kg_m2, &particles.inv_inertia}) v->reserve(n * kk);
  ParticleState state;
  state.resize(n * kk);
  const ParticleState& s = tile.state();
  // tile-major order: a tile's grains keep their order, so a grain's neighbours stay near it in
  // memory except across the tiles' edges
  for (std::size_t t = 0; t < kk; ++t) {
    const double tx = static_cast<double>(t % static_cast<std::size_t>(kx)), ty = static_cast<double>(t / static_cast<std::size_t>(kx));
    particles.shape.insert(particles.shape.end(), tile.particles_.shape.begin(), tile.particles_.shape.end());
    particles.geometry.insert(particles.geometry.end(), tile.particles_.geometry.begin(), tile.particles_.geometry.end());
    particles.mass_kg.insert(particles.mass_kg.end(), tile.particles_.mass_kg.begin(), tile.particles_.mass_kg.end());
    particles.inv_mass.insert(particles.inv_mass.end(), tile.particles_.inv_mass.begin(), tile.particles_.inv_mass.end());
    particles.inertia_kg_m2.insert(particles.inertia_kg_m2.end(), tile.particles_.inertia_kg_m2.begin(),
                                   tile.particles_.inertia_kg_m2.end());
    particles.inv_inertia.insert(particles.inv_inertia.end(), tile.particles_.inv_inertia.begin(), tile.particles_.inv_inertia.end());
    for (std::size_t p = 0; p < n; ++p) {
      const std::size_t g = t * n + p;
      state.sx[g] = (tx + wrap_unit(s.sx[p])) / kx;
      state.sy[g] = (ty + wrap_unit(s.sy[p])) / ky;
      state.theta[g] = s.theta[p];
      state.vx[g] = s.vx[p];
      state.vy[g] = s.vy[p];
      state.omega[g] = s.omega[p];
    }
  }
  PeriodicCell cell = tile.cell_;
  Eigen::Matrix2d H = tile.cell_.H;
  H.col(0) *= static_cast<double>(kx);
  H.col(1) *= static_cast<double>(ky);
  cell.set(H);
  EngineOptions o = options;
  o.dt_s = tile.dt_;
  o.force_unstable_dt = true;  // the tile's dt was checked against the same grains
  Simulation big(std::move(particles), std::move(state), cell, tile.material_, o);
  big.control_ = tile.control_;
  big.fast_paths_ = tile.fast_paths_;
  big.cell_.L = tile.cell_.L;
  big.strains_ = tile.strains_;
  big.step_ = tile.step_;  // the copies go on from the tile's step and time
  big.time_ = tile.time_;

  const auto kxi = static_cast<std::int32_t>(kx), kyi = static_cast<std::int32_t>(ky);
  carry_history(tile, big, [&](std::int32_t gi, std::int32_t gj, std::int32_t sx, std::int32_t sy) {
    // the two grains in their tiles, and the shift of j's copy in tiles
    const std::int32_t ti = gi / static_cast<std::int32_t>(n), tj = gj / static_cast<std::int32_t>(n);
    // tile steps from i's tile to j's copy: (tile of j) + K (image shift) - (tile of i)
    return std::array<std::int32_t, 4>{gi % static_cast<std::int32_t>(n), gj % static_cast<std::int32_t>(n),
                                       (tj % kxi) + kxi * sx - (ti % kxi), (tj / kxi) + kyi * sy - (ti / kxi)};
  });
  big.evaluated_ = false;
  big.energy_started_ = false;
  return big;
}

Simulation Simulation::reordered(const Simulation& from, const std::vector<std::int32_t>& order, const EngineOptions& options) {
  const std::size_t n = from.particles_.size();
  std::vector<std::int32_t> new_of(n, -1);  // old grain -> new
  if (order.size() != n) throw Error("reordering: the order names " + std::to_string(order.size()) + " grains, the state has " + std::to_string(n));
  for (std::size_t g = 0; g < n; ++g) {
    const std::int32_t old = order[g];
    if (old < 0 || static_cast<std::size_t>(old) >= n || new_of[static_cast<std::size_t>(old)] >= 0)
      throw Error("reordering: the order is not a permutation of the grains (grain " + std::to_string(old) + ")");
    new_of[static_cast<std::size_t>(old)] = static_cast<std::int32_t>(g);
  }
  const ParticleTable& pt = from.particles_;
  const ParticleState& s = from.state();
  ParticleTable particles;
  ParticleState state;
  state.resize(n);
  for (std::size_t g = 0; g < n; ++g) {
    const auto p = static_cast<std::size_t>(order[g]);
    particles.shape.push_back(pt.shape[p]);
    particles.geometry.push_back(pt.geometry[p]);
    particles.mass_kg.push_back(pt.mass_kg[p]);
    particles.inv_mass.push_back(pt.inv_mass[p]);
    particles.inertia_kg_m2.push_back(pt.inertia_kg_m2[p]);
    particles.inv_inertia.push_back(pt.inv_inertia[p]);
    // wrapped, as the neighbour build would leave them; the shifts of the history are taken so
    state.sx[g] = wrap_unit(s.sx[p]);
    state.sy[g] = wrap_unit(s.sy[p]);
    state.theta[g] = s.theta[p];
    state.vx[g] = s.vx[p];
    state.vy[g] = s.vy[p];
    state.omega[g] = s.omega[p];
  }
  EngineOptions o = options;
  o.dt_s = from.dt_;
  o.force_unstable_dt = true;  // the same grains, the same dt
  Simulation r(std::move(particles), std::move(state), from.cell_, from.material_, o);
  // the orientations as turned step by step, not recomputed from theta: only the sums' order differs
  for (std::size_t g = 0; g < n; ++g) {
    r.state_.cos_theta[g] = s.cos_theta[static_cast<std::size_t>(order[g])];
    r.state_.sin_theta[g] = s.sin_theta[static_cast<std::size_t>(order[g])];
  }
  r.control_ = from.control_;
  r.fast_paths_ = from.fast_paths_;
  r.cell_.L = from.cell_.L;
  r.strains_ = from.strains_;
  r.step_ = from.step_;
  r.time_ = from.time_;
  carry_history(from, r, [&](std::int32_t gi, std::int32_t gj, std::int32_t kx, std::int32_t ky) {
    return std::array<std::int32_t, 4>{order[static_cast<std::size_t>(gi)], order[static_cast<std::size_t>(gj)], kx, ky};
  });
  r.hot_stale_ = true;
  r.evaluated_ = false;
  r.energy_started_ = false;
  return r;
}

}  // namespace ovallab

namespace ovallab {
namespace {
template <class T> std::size_t bytes_of(const std::vector<T>& v) { return v.capacity() * sizeof(T); }
}  // namespace

std::size_t Simulation::memory_bytes() const {
  std::size_t b = bytes_of(particles_.shape) + bytes_of(particles_.geometry) + bytes_of(particles_.mass_kg) +
                  bytes_of(particles_.inv_mass) + bytes_of(particles_.inertia_kg_m2) + bytes_of(particles_.inv_inertia);
  const ParticleState& s = state_;
  for (const auto* v : {&s.sx, &s.sy, &s.theta, &s.cos_theta, &s.sin_theta, &s.vx, &s.vy, &s.omega, &s.fx, &s.fy, &s.torque})
    b += bytes_of(*v);
  b += bytes_of(s.n_contacts);
  PairList::for_each_index_array(pairs_, [&](const auto& v) { b += bytes_of(v); });
  PairList::for_each_history_array(pairs_, [&](const auto& v, auto) { b += bytes_of(v); });
  PairList::for_each_result_array(pairs_, [&](const auto& v) { b += bytes_of(v); });
  b += bytes_of(hot_) + bytes_of(pair_force_) + bytes_of(stress_chunks_) + bytes_of(contact_energy_) +
       bytes_of(chunk_damping_) + bytes_of(chunk_deep_) + bytes_of(runaway2_) + bytes_of(chunk_max_disp_) +
       bytes_of(chunk_bad_) + bytes_of(disp_x_) + bytes_of(disp_y_);
  return b;
}

}  // namespace ovallab
