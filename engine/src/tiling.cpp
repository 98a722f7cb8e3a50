// KX x KY copies of a periodic state (the scaling bench's large packings, made in seconds from a
// prepared one instead of hours of preparation), and a state with its grains in another order
// (the bench's grain orders). A periodic packing tiles without a seam: grain p of tile (tx, ty)
// sits at ((tx + sx_p) / KX, (ty + sy_p) / KY) in the large cell, every pair of the tile is a
// pair of each copy (its j in the tile the image shift points to), and each keeps the tile's
// contact history. The copy is then evaluated with the springs held, as the tile was, so the
// large state goes on as the tile does: to round-off, since its positions are scaled.
#include <array>
#include <map>
#include <sstream>
#include <string>
#include <tuple>

#include "ovallab/engine/error.h"
#include "ovallab/engine/memory.h"
#include "ovallab/engine/simulation.h"

namespace ovallab {

// The contact history of `from` given to the pairs of `to` (just built): each pair (i, j, image
// shift of j) of `to` is named in `from` by to_old(i, j, kx, ky) -> {i, j, kx, ky}, with the
// shifts in wrapped coordinates, and takes that pair's history, seen from its other grain when
// the old pair runs the other way: each slot times its law's sign for that (law_api.h:
// HistorySlot::swap_sign: a tangential force keeps its sign, a moment on i changes it).
template <class ToOld> void Simulation::carry_history(const Simulation& from, Simulation& to, ToOld to_old) {
  using PairKey = std::tuple<std::int32_t, std::int32_t, std::int32_t, std::int32_t>;
  std::map<PairKey, PairHistory> history;
  const PairList& pr = from.data_.pairs;
  const std::vector<GrainRow>& g = from.data_.grains;
  for (std::size_t e = 0; e < pr.size(); ++e) {
    if (!pr.touching[e]) continue;
    const auto i = static_cast<std::size_t>(pr.i[e]), j = static_cast<std::size_t>(pr.j[e]);
    const auto kx = static_cast<std::int32_t>(pr.kx[e] + image_index(g[j].sx) - image_index(g[i].sx));
    const auto ky = static_cast<std::int32_t>(pr.ky[e] + image_index(g[j].sy) - image_index(g[i].sy));
    history[{pr.i[e], pr.j[e], kx, ky}] = pr.get_history(e);
  }
  to.rebuild_if_needed();
  PairList& bp = to.data_.pairs;
  const std::vector<int>& signs = to.model_.history.swap_signs;
  for (std::size_t e = 0; e < bp.size(); ++e) {
    const auto [pi, pj, dx, dy] = to_old(bp.i[e], bp.j[e], bp.kx[e], bp.ky[e]);
    if (auto it = history.find({pi, pj, dx, dy}); it != history.end()) {
      bp.set_history(e, it->second);
    } else if (auto it2 = history.find({pj, pi, -dx, -dy}); it2 != history.end()) {
      // the pair seen from its other grain: the normal and the tangent turn round, the arcs swap
      PairHistory h = it2->second;
      for (int s = 0; s < bp.slots; ++s) h.h[s] *= signs[static_cast<std::size_t>(s)];
      if (h.arcs != kNoArcs) h.arcs = static_cast<std::uint8_t>((h.arcs & 3) << 2 | h.arcs >> 2);
      bp.set_history(e, h);
    }
  }
}


double Simulation::tiled_bytes(const Simulation& tile, std::int64_t kx, std::int64_t ky) {
  // the engine's arrays per grain of the tile, and what making the copy holds at once besides
  // them: the state as arrays, the new neighbour list beside the one it replaces, the history map
  const double per_grain = static_cast<double>(tile.memory_bytes()) / static_cast<double>(tile.particles().size());
  return 2.5 * per_grain * static_cast<double>(tile.particles().size()) * static_cast<double>(kx) * static_cast<double>(ky);
}

Simulation Simulation::tiled(const Simulation& tile, std::int64_t kx, std::int64_t ky, const EngineOptions& options) {
  if (kx < 1 || ky < 1)
    throw Error("tiling: give at least one copy along each side (got " + std::to_string(kx) + " x " + std::to_string(ky) + ")");
  const auto n = static_cast<std::int64_t>(tile.particles().size());
  constexpr std::int64_t kMaxGrains = (std::int64_t{1} << 31) - 1;
  if (kx > kMaxGrains / n || ky > kMaxGrains / (n * kx))
    throw Error("tiling: " + std::to_string(kx) + " x " + std::to_string(ky) + " copies of " + std::to_string(n) +
                " grains are more grains than a pair index can hold (2^31 - 1)");
  check_memory(tiled_bytes(tile, kx, ky),
               "tiling: " + std::to_string(kx) + " x " + std::to_string(ky) + " copies of " + std::to_string(n) + " grains (" +
                   std::to_string(n * kx * ky) + ")",
               "give fewer copies");
  const auto un = static_cast<std::size_t>(n), kk = static_cast<std::size_t>(kx * ky);
  const ParticleTable& tp = tile.model_.particles;
  ParticleTable particles;
  for (auto* v : {&particles.mass_kg, &particles.inv_mass, &particles.inertia_kg_m2, &particles.inv_inertia}) v->reserve(un * kk);
  ParticleState state;
  state.resize(un * kk);
  const std::vector<GrainRow>& g = tile.data_.grains;
  // tile-major order: a tile's grains keep their order, so a grain's neighbours stay near it in
  // memory except across the tiles' edges
  for (std::size_t t = 0; t < kk; ++t) {
    const double tx = static_cast<double>(t % static_cast<std::size_t>(kx)), ty = static_cast<double>(t / static_cast<std::size_t>(kx));
    particles.shape.insert(particles.shape.end(), tp.shape.begin(), tp.shape.end());
    particles.geometry.insert(particles.geometry.end(), tp.geometry.begin(), tp.geometry.end());
    particles.mass_kg.insert(particles.mass_kg.end(), tp.mass_kg.begin(), tp.mass_kg.end());
    particles.inv_mass.insert(particles.inv_mass.end(), tp.inv_mass.begin(), tp.inv_mass.end());
    particles.inertia_kg_m2.insert(particles.inertia_kg_m2.end(), tp.inertia_kg_m2.begin(), tp.inertia_kg_m2.end());
    particles.inv_inertia.insert(particles.inv_inertia.end(), tp.inv_inertia.begin(), tp.inv_inertia.end());
    for (std::size_t p = 0; p < un; ++p) {
      const std::size_t q = t * un + p;
      state.sx[q] = (tx + wrap_unit(g[p].sx)) / static_cast<double>(kx);
      state.sy[q] = (ty + wrap_unit(g[p].sy)) / static_cast<double>(ky);
      state.theta[q] = tile.data_.theta[p];
      state.vx[q] = g[p].vx;
      state.vy[q] = g[p].vy;
      state.omega[q] = g[p].omega;
    }
  }
  PeriodicCell cell = tile.data_.cell;
  Eigen::Matrix2d H = cell.H;
  H.col(0) *= static_cast<double>(kx);
  H.col(1) *= static_cast<double>(ky);
  cell.set(H);
  EngineOptions o = options;
  o.dt_s = tile.model_.dt;
  o.force_unstable_dt = true;  // the tile's dt was checked against the same grains
  o.fast_paths = tile.model_.options.fast_paths;
  Simulation big(std::move(particles), std::move(state), cell, tile.model_.material, o);
  // the orientations as turned step by step, not recomputed from theta
  for (std::size_t q = 0; q < un * kk; ++q) {
    big.data_.grains[q].cos_t = g[q % un].cos_t;
    big.data_.grains[q].sin_t = g[q % un].sin_t;
  }
  big.data_.control = tile.data_.control;
  big.data_.cell.L = tile.data_.cell.L;
  big.data_.strains = tile.data_.strains;
  big.data_.step = tile.data_.step;  // the copies go on from the tile's step and time
  big.data_.time = tile.data_.time;

  const auto kxi = static_cast<std::int32_t>(kx), kyi = static_cast<std::int32_t>(ky);
  const auto ni = static_cast<std::int32_t>(n);
  carry_history(tile, big, [&](std::int32_t gi, std::int32_t gj, std::int32_t sx, std::int32_t sy) {
    // the two grains in their tiles, and the shift of j's copy in tiles
    const std::int32_t ti = gi / ni, tj = gj / ni;
    // tile steps from i's tile to j's copy: (tile of j) + K (image shift) - (tile of i)
    return std::array<std::int32_t, 4>{gi % ni, gj % ni, (tj % kxi) + kxi * sx - (ti % kxi), (tj / kxi) + kyi * sy - (ti / kxi)};
  });
  big.evaluate();  // as the tile was: the springs held
  return big;
}

Simulation Simulation::reordered(const Simulation& from, const std::vector<std::int32_t>& order, const EngineOptions& options) {
  const std::size_t n = from.particles().size();
  std::vector<std::int32_t> new_of(n, -1);  // old grain -> new
  if (order.size() != n)
    throw Error("reordering: the order names " + std::to_string(order.size()) + " grains, the state has " + std::to_string(n));
  for (std::size_t q = 0; q < n; ++q) {
    const std::int32_t old = order[q];
    if (old < 0 || static_cast<std::size_t>(old) >= n || new_of[static_cast<std::size_t>(old)] >= 0)
      throw Error("reordering: the order is not a permutation of the grains (grain " + std::to_string(old) + ")");
    new_of[static_cast<std::size_t>(old)] = static_cast<std::int32_t>(q);
  }
  const ParticleTable& pt = from.model_.particles;
  const std::vector<GrainRow>& g = from.data_.grains;
  ParticleTable particles;
  ParticleState state;
  state.resize(n);
  for (std::size_t q = 0; q < n; ++q) {
    const auto p = static_cast<std::size_t>(order[q]);
    particles.shape.push_back(pt.shape[p]);
    particles.geometry.push_back(pt.geometry[p]);
    particles.mass_kg.push_back(pt.mass_kg[p]);
    particles.inv_mass.push_back(pt.inv_mass[p]);
    particles.inertia_kg_m2.push_back(pt.inertia_kg_m2[p]);
    particles.inv_inertia.push_back(pt.inv_inertia[p]);
    // wrapped, as the neighbour build would leave them; the shifts of the history are taken so
    state.sx[q] = wrap_unit(g[p].sx);
    state.sy[q] = wrap_unit(g[p].sy);
    state.theta[q] = from.data_.theta[p];
    state.vx[q] = g[p].vx;
    state.vy[q] = g[p].vy;
    state.omega[q] = g[p].omega;
  }
  EngineOptions o = options;
  o.dt_s = from.model_.dt;
  o.force_unstable_dt = true;  // the same grains, the same dt
  o.fast_paths = from.model_.options.fast_paths;
  Simulation r(std::move(particles), std::move(state), from.data_.cell, from.model_.material, o);
  // the orientations as turned step by step, not recomputed from theta: only the sums' order differs
  for (std::size_t q = 0; q < n; ++q) {
    r.data_.grains[q].cos_t = g[static_cast<std::size_t>(order[q])].cos_t;
    r.data_.grains[q].sin_t = g[static_cast<std::size_t>(order[q])].sin_t;
  }
  r.data_.control = from.data_.control;
  r.data_.cell.L = from.data_.cell.L;
  r.data_.strains = from.data_.strains;
  r.data_.step = from.data_.step;
  r.data_.time = from.data_.time;
  carry_history(from, r, [&](std::int32_t gi, std::int32_t gj, std::int32_t kx, std::int32_t ky) {
    return std::array<std::int32_t, 4>{order[static_cast<std::size_t>(gi)], order[static_cast<std::size_t>(gj)], kx, ky};
  });
  r.evaluate();  // as the original was: the springs held
  return r;
}

}  // namespace ovallab
