// The pair loop of a step: narrow phase, contact law and the stress, in one pass. The law is a
// compile-time policy (contact_law.h): one loop per law, no call per pair.
#include <algorithm>
#include <sstream>
#include <type_traits>

#include "ovallab/engine/error.h"

#include "ovallab/engine/simulation.h"
#include "kernels.h"
#include "pass_flags.h"

namespace ovallab {

void Simulation::gather_hot() {
  pool_->parallel_for(particles_.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t p = b; p < e; ++p) {
      hot_[p] = {state_.sx[p], state_.sy[p], state_.cos_theta[p], state_.sin_theta[p], state_.vx[p],
                 state_.vy[p], state_.omega[p], particles_.mass_kg[p]};
    }
  }, ThreadPool::kMinItems);
  hot_stale_ = false;
}

namespace {
constexpr std::size_t kBlock = 64;  // pairs per block of the two loops below (L1-resident)
}

// the rolling radius of a grain at a contact: the radius of the arc that touches (a disk's
// radius; the end arc before any arc pair is known)
inline double arc_radius(const GrainGeometry& g, int arc) { return g.radius[arc & 1]; }

void Simulation::contact_pass() {
  if (law_.kind == ContactLawKind::RollingResistance) contact_pass_with(law_.law);
  else contact_pass_with(static_cast<const LinearSpringSlider&>(law_.law));
}

template <class Law> void Simulation::contact_pass_with(const Law& law_in) {
  if (hot_stale_) gather_hot();
  const Eigen::Matrix2d H = cell_.H, L = cell_.L;
  const std::size_t m = pairs_.size();
  pair_force_.resize(m);
  const std::size_t chunks = (m + kStressChunk - 1) / kStressChunk;
  stress_chunks_.assign(chunks, StressSum{});
  const Law law = law_in;
  const double dt = dt_, kn = law.normal_stiffness();
  const double inv_kt = law.inv_kt(), half_inv_kt = 0.5 * inv_kt;
  contact_energy_.assign(chunks, ContactEnergy{});
  chunk_deep_.assign(chunks, -1);
  // raw pointers: a store through a byte pointer (touching, sliding) may alias anything, so
  // without them the compiler reloads every array's address after each such store
  const std::int32_t* __restrict pi = pairs_.i.data();
  const std::int32_t* __restrict pj = pairs_.j.data();
  const std::int32_t* __restrict pkx = pairs_.kx.data();
  const std::int32_t* __restrict pky = pairs_.ky.data();
  std::uint8_t* __restrict arcs = pairs_.arcs.data();
  std::uint8_t* __restrict touching = pairs_.touching.data();
  std::uint8_t* __restrict sliding = pairs_.sliding.data();
  double* __restrict ft_of = pairs_.ft.data();
  double* __restrict mr_of = Law::kRolling ? pairs_.mr.data() : nullptr;
  const double* __restrict mass_of = particles_.mass_kg.data();
  const double* __restrict inertia_of = particles_.inertia_kg_m2.data();
  double* __restrict fn_of = pairs_.fn.data();
  double* __restrict overlap_of = pairs_.overlap.data();
  double* __restrict nx_of = pairs_.nx.data();
  double* __restrict ny_of = pairs_.ny.data();
  double* __restrict cx_of = pairs_.cx.data();
  double* __restrict cy_of = pairs_.cy.data();
  double* __restrict lx_of = pairs_.lx.data();
  double* __restrict ly_of = pairs_.ly.data();
  PairForce* __restrict force_of = pair_force_.data();
  const GrainHot* __restrict hot = hot_.data();
  const GrainGeometry* __restrict geometry = particles_.geometry.data();
  const double h00 = H(0, 0), h01 = H(0, 1), h10 = H(1, 0), h11 = H(1, 1);
  const double l00 = L(0, 0), l01 = L(0, 1), l10 = L(1, 0), l11 = L(1, 1);
  // the biaxial protocol keeps the cell rectangular: its terms in h01, h10, l01, l10 are
  // zeros, and dropping them changes no bit
  const bool rectangular = fast_paths_ && h01 == 0.0 && h10 == 0.0 && l01 == 0.0 && l10 == 0.0;
  ++(rectangular ? path_counts_.rectangular_passes : path_counts_.general_passes);
  const bool vector = vector_kernels_ && (all_ovals_ || all_disks_) && !Law::kRolling && law.dashpot_ratio == 0.0;
  path_counts_.vector_pair_passes += vector;
  detail::PairKernelArgs kernel{};
  if (vector) {
    static_assert(sizeof(GrainHot) == 8 * sizeof(double) && sizeof(PairForce) == 4 * sizeof(double));
    kernel = {pi, pj, pkx, pky, arcs, touching, sliding, ft_of, reinterpret_cast<double*>(force_of),
              reinterpret_cast<const double*>(hot), geometry, h00, h01, h10, h11, l00, l01, l10, l11, law, dt,
              half_inv_kt, inv_kt, all_disks_};
  }
  // pairs are independent; each chunk of pairs adds its contacts' stress in pair order
  const auto chunk = [&](auto rectangular_cell, auto energy_budget, std::size_t c) {
    constexpr bool kRect = decltype(rectangular_cell)::value;
    // the energy budget's sums only when the scene asks for them: they change no force
    constexpr bool kEnergy = decltype(energy_budget)::value;
    StressSum stress;
    ContactEnergy energy, unbudgeted;  // unbudgeted: where a law's sums go when no budget is kept
    std::int32_t deep = -1;  // the first pair of the chunk that overlaps beyond the guard
    const std::size_t e_end = std::min(m, (c + 1) * kStressChunk);
    std::size_t e_start = c * kStressChunk;
    // the linear law, a sample of one shape: four pairs at a time, the same bits
    if constexpr (!Law::kRolling)
      if (vector) e_start = detail::avx2_pairs<kRect, kEnergy>(kernel, e_start, e_end, stress, energy, deep);
    // two loops over each block of pairs: the geometry, then the contact law. Each pair's
    // work is one long chain (sqrt, division, then the law); split in two, each loop is
    // short enough that the processor overlaps the chains of several pairs
    for (std::size_t e0 = e_start; e0 < e_end; e0 += kBlock) {
      const std::size_t e1 = std::min(e_end, e0 + kBlock);
      for (std::size_t e = e0; e < e1; ++e) {
        const int i = pi[e], j = pj[e];
        const GrainHot& hi = hot[i];
        const GrainHot& hj = hot[j];
        const GrainGeometry& gi = geometry[i];
        const GrainGeometry& gj = geometry[j];
        double lx, ly;
        const ContactGeometry g = detail::pair_geometry<kRect>(hi.sx, hi.sy, hi.cos_t, hi.sin_t, hj.sx, hj.sy, hj.cos_t, hj.sin_t,
                                                               gi, gj, pkx[e], pky[e], h00, h01, h10, h11, &arcs[e], lx, ly);
        // beyond half the smaller end radius the four-arc contact loses its meaning
        if (g.overlap > 0.5 * std::min(gi.radius[0], gj.radius[0]) && deep < 0) deep = static_cast<std::int32_t>(e);
        lx_of[e] = lx;
        ly_of[e] = ly;
        overlap_of[e] = g.overlap;
        nx_of[e] = g.nx;
        ny_of[e] = g.ny;
        cx_of[e] = g.cx;
        cy_of[e] = g.cy;
      }
      for (std::size_t e = e0; e < e1; ++e) {
        const double overlap = overlap_of[e];
        if (!(overlap > 0.0)) {
          // an open contact forgets its history; a spring still loaded is released
          if (kEnergy && touching[e]) {
            law.released(energy, ft_of[e], half_inv_kt);
            if constexpr (Law::kRolling) {
              const int ia = arcs[e] == kNoArcs ? 0 : arcs[e] >> 2, ib = arcs[e] == kNoArcs ? 0 : arcs[e] & 3;
              const double ri = arc_radius(geometry[pi[e]], ia), rj = arc_radius(geometry[pj[e]], ib);
              law.released_rolling(energy, mr_of[e], ri * rj / (ri + rj));
            }
          }
          if constexpr (Law::kRolling) mr_of[e] = 0.0;
          touching[e] = 0;
          sliding[e] = 0;
          ft_of[e] = 0.0;
          fn_of[e] = 0.0;
          force_of[e] = {0.0, 0.0, 0.0, 0.0};
          continue;
        }
        const GrainHot& hi = hot[pi[e]];
        const GrainHot& hj = hot[pj[e]];
        const double lx = lx_of[e], ly = ly_of[e];
        const double nx = nx_of[e], ny = ny_of[e], cx = cx_of[e], cy = cy_of[e];
        // velocity of j's material point relative to i's: fluctuations, spins and the
        // affine field across the branch vector
        const double rjx = cx - lx, rjy = cy - ly;  // contact point from the centre of j
        const double vrx = hj.vx - hj.omega * rjy - hi.vx + hi.omega * cy +
                           (kRect ? l00 * lx : l00 * lx + l01 * ly);
        const double vry = hj.vy + hj.omega * rjx - hi.vy - hi.omega * cx +
                           (kRect ? l11 * ly : l10 * lx + l11 * ly);
        const double vn = vrx * nx + vry * ny;
        const double vt = -vrx * ny + vry * nx;
        // the reduced mass only for the dashpot: a division per contact saved otherwise
        double m_eff = 0.0;
        if (law.dashpot_ratio > 0.0) m_eff = hi.mass * hj.mass / (hi.mass + hj.mass);
        const double ft_old = touching[e] ? ft_of[e] : 0.0;
        const ContactForce f = law.force(overlap, vn, vt, ft_old, m_eff, dt);
        if constexpr (kEnergy) law.account(energy, overlap, f, ft_old, vn, dt, half_inv_kt, inv_kt);
        // a law's moment between the grains (on i; on j minus it)
        double moment = 0.0;
        if constexpr (Law::kRolling) {
          const int i = pi[e], j = pj[e];
          const int ia = arcs[e] == kNoArcs ? 0 : arcs[e] >> 2, ib = arcs[e] == kNoArcs ? 0 : arcs[e] & 3;
          const double ri = arc_radius(geometry[i], ia), rj = arc_radius(geometry[j], ib);
          const double Ii = inertia_of[i] + mass_of[i] * (cx * cx + cy * cy);
          const double Ij = inertia_of[j] + mass_of[j] * (rjx * rjx + rjy * rjy);
          double mr = touching[e] ? mr_of[e] : 0.0;
          moment = law.rolling_moment(f.fn, (hi.omega - hj.omega) * dt, dt, ri * rj / (ri + rj), Ii * Ij / (Ii + Ij), mr, kEnergy ? energy : unbudgeted);
          mr_of[e] = mr;
        }
        touching[e] = 1;
        sliding[e] = f.sliding ? 1 : 0;
        fn_of[e] = f.fn;
        ft_of[e] = f.ft;
        stress.add(f.fn, f.ft, nx, ny, lx, ly, f.sliding, kn);
        // force on j; forces act at the contact point, so normal forces turn ovals
        const double fx = f.fn * nx - f.ft * ny, fy = f.fn * ny + f.ft * nx;
        if constexpr (Law::kRolling) force_of[e] = {fx, fy, -(cx * fy - cy * fx) + moment, rjx * fy - rjy * fx - moment};
        else force_of[e] = {fx, fy, -(cx * fy - cy * fx), rjx * fy - rjy * fx};
      }
    }
    stress_chunks_[c] = stress;
    contact_energy_[c] = energy;
    chunk_deep_[c] = deep;
  };
  pool_->parallel_for(chunks, [&](std::size_t c0, std::size_t c1) {
    for (std::size_t c = c0; c < c1; ++c) {
      detail::with_pass_flags(rectangular, energy_budget_, c, chunk);
    }
  }, 2);
  // the kernel kept the geometry in registers: pairs() computes it again when it is read
  pair_geometry_stale_ = vector;
  pair_geometry_rect_ = rectangular;
  pair_geometry_H_ = H;
  pair_geometry_kn_ = kn;
  for (std::size_t c = 0; c < chunks; ++c) {
    if (chunk_deep_[c] < 0) continue;
    if (pair_geometry_stale_) refresh_pair_geometry();
    const auto e = static_cast<std::size_t>(chunk_deep_[c]);
    const auto i = static_cast<std::size_t>(pi[e]), j = static_cast<std::size_t>(pj[e]);
    const double r = std::min(geometry[i].radius[0], geometry[j].radius[0]);
    std::ostringstream m;
    m << "at step " << step_ << " grains " << i << " and " << j << " overlap by " << overlap_of[e] << " m, "
      << overlap_of[e] / r << " of the smaller end radius " << r
      << " m: beyond half of it the four-arc contact loses its meaning. The contacts are too soft for this "
         "stress (overlaps are about p d / kn): raise kn_N_m or lower the stress; a blow-up looks the same: "
         "reduce dt or the strain rate";
    throw Error(m.str());
  }
  stress_ = total_stress(stress_chunks_.data(), chunks, cell_);
  // the chunks in chunk order: the same bits for any thread count
  double elastic = 0.0;
  for (const ContactEnergy& ce : contact_energy_) {
    elastic += ce.elastic;
    energy_.friction_J += ce.friction;
    energy_.dashpot_J += ce.dashpot;
    if constexpr (Law::kRolling) energy_.rolling_J += ce.rolling;
  }
  energy_.elastic_J = elastic;
}

// The geometry of every pair as the last contact pass computed it: its inputs (the grains'
// rows, the cell, the arc pairs it remembered) are unchanged until the next step, and the
// narrow phase is a function of them, so this has the pass's bits (a test).
void Simulation::refresh_pair_geometry() const {
  const GrainHot* hot = hot_.data();
  const GrainGeometry* geometry = particles_.geometry.data();
  const Eigen::Matrix2d& H = pair_geometry_H_;
  pool_->parallel_for(pairs_.size(), [&](std::size_t b, std::size_t e1) {
    for (std::size_t e = b; e < e1; ++e) {
      const int i = pairs_.i[e], j = pairs_.j[e];
      const GrainHot &hi = hot[i], &hj = hot[j];
      const auto narrow = [&](auto rect) {
        double lx, ly;
        const ContactGeometry g = detail::pair_geometry<decltype(rect)::value>(
            hi.sx, hi.sy, hi.cos_t, hi.sin_t, hj.sx, hj.sy, hj.cos_t, hj.sin_t, geometry[i], geometry[j], pairs_.kx[e],
            pairs_.ky[e], H(0, 0), H(0, 1), H(1, 0), H(1, 1), &pairs_.arcs[e], lx, ly);
        pairs_.lx[e] = lx;
        pairs_.ly[e] = ly;
        pairs_.overlap[e] = g.overlap;
        pairs_.nx[e] = g.nx;
        pairs_.ny[e] = g.ny;
        pairs_.cx[e] = g.cx;
        pairs_.cy[e] = g.cy;
        // the linear law's normal force without a dashpot, as the kernel has it in its lanes
        const double fn = pair_geometry_kn_ * g.overlap;
        pairs_.fn[e] = g.overlap > 0.0 && fn > 0.0 ? fn : 0.0;
      };
      if (pair_geometry_rect_) narrow(std::true_type{});
      else narrow(std::false_type{});
    }
  }, ThreadPool::kMinItems);
  pair_geometry_stale_ = false;
}

template void Simulation::contact_pass_with(const LinearSpringSlider&);
template void Simulation::contact_pass_with(const RollingResistance&);

}  // namespace ovallab
