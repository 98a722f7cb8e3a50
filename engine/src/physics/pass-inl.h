// The two passes of a step, written once over the lanes (lanes-inl.h) and the contact law
// (law_kernel-inl.h): the pair pass (narrow phase, the law, the forces and torques, the
// Love-Weber stress and the energy sums) and the grain pass (net force, damping, kick, drift,
// turn and the blow-up watch). A block is N pairs or grains; the last block of a chunk runs
// with its lanes past the end repeating the first and masked out of every store and sum. Sums
// go in pair (grain) order, so every width gives the scalar loop's bits. Per-target code.
#if defined(OVALLAB_PHYSICS_PASS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef OVALLAB_PHYSICS_PASS_INL_H_
#undef OVALLAB_PHYSICS_PASS_INL_H_
#else
#define OVALLAB_PHYSICS_PASS_INL_H_
#endif

#include <algorithm>
#include <cmath>

#include "hwy/cache_control.h"
#include "kernels.h"

HWY_BEFORE_NAMESPACE();
namespace ovallab::HWY_NAMESPACE {

using detail::GrainChunkOut;
using detail::GrainPassArgs;
using detail::net_force;
using detail::PairChunkSums;
using detail::PairPassArgs;
using detail::PairResults;
using detail::PassMode;

// Grain j's rows are prefetched this many pairs ahead, both cache lines of each (a row of 64
// bytes mostly spans two): at a million grains a pair's j is often a row of the packing or a
// tile away in memory, beyond the hardware's stream prefetchers (docs/speed.md). i runs
// through memory in order.
constexpr std::size_t kAhead = 32;

// N pair or grain indices of a block: the first `lanes` from `first`, the rest repeat the last
template <class L> HWY_INLINE void block_indices(const std::int32_t* list, const Block<L>& b, std::int32_t* out) {
  for (std::size_t k = 0; k < L::N; ++k) out[k] = list[b.first + std::min(k, b.lanes - 1)];
}

// Fields of GrainGeometry as doubles (particles.h: 64 bytes, one cache line)
enum GeometryField { kBound = 0, kEndR, kSideR, kEndOffset, kSideOffset, kEndCosHalf, kSideCosHalf };
// Fields of a grain's row (kernels.h: GrainRow)
enum RowField { kSx = 0, kSy, kCos, kSin, kVx, kVy, kOmega, kMass };

template <class L, class Law, bool kRect, bool kEnergy, bool kDisks, PassMode kMode>
HWY_NOINLINE void pair_chunk(const PairPassArgs& a, const LawKernel<L, Law>& law, std::size_t e0, std::size_t e1,
                             PairChunkSums& out) {
  using V = typename L::V;
  using M = typename L::M;
  constexpr std::size_t N = L::N;
  constexpr bool kAdvance = kMode == PassMode::Advance;
  constexpr bool kStore = kMode != PassMode::Export;  // export: nothing of the state is written
  constexpr bool kSums = kMode != PassMode::Export;
  constexpr bool kChannels = kEnergy && kAdvance;    // dissipation is what a step does
  constexpr int H = static_cast<int>(sizeof(Law::kSlots) / sizeof(Law::kSlots[0]));
  constexpr std::size_t kChannelSums = N > 4 ? N : 4;
  const V zero = L::zero(), half = L::set(0.5), minus_one = L::set(-1.0);
  const V h00 = L::set(a.h[0]), h01 = L::set(a.h[1]), h10 = L::set(a.h[2]), h11 = L::set(a.h[3]);
  const V l00 = L::set(a.l[0]), l01 = L::set(a.l[1]), l10 = L::set(a.l[2]), l11 = L::set(a.l[3]);
  const auto* geometry = reinterpret_cast<const double*>(a.geometry);
  OrderedSums<L, 8> stress(out.sums);  // sxx sxy syx syy kxx kyy sum_fn elastic
  OrderedSums<L, kChannelSums> channels(out.sums + 8);  // friction dashpot rolling
  for (std::size_t e = e0; e < e1; e += N) {
    const Block<L> blk{e, std::min(N, e1 - e)};
    const M valid = L::first_lanes(blk.lanes);
    std::int32_t i[N], j[N];
    block_indices<L>(a.pi, blk, i);
    block_indices<L>(a.pj, blk, j);
    if (e + kAhead + N <= e1) {  // within the chunk: no read past the list's end
      for (std::size_t k = 0; k < N; ++k) {
        const auto jf = static_cast<std::size_t>(a.pj[e + kAhead + k]);
        hwy::Prefetch(a.rows + 8 * jf);
        hwy::Prefetch(a.rows + 8 * jf + 7);
        hwy::Prefetch(geometry + 8 * jf);
        hwy::Prefetch(geometry + 8 * jf + 7);
      }
    }
    V gi[8], gj[8], A[8], B[8];
    load_rows<L, 8>(a.rows, i, gi);
    load_rows<L, 8>(a.rows, j, gj);
    load_rows<L, 8>(geometry, i, A);
    load_rows<L, 8>(geometry, j, B);
    const V kx = load_as_double<L>(a.pkx + e, blk), ky = load_as_double<L>(a.pky + e, blk);
    V lx, ly;
    branch_vector<L, kRect>(gi[kSx], gi[kSy], gj[kSx], gj[kSy], kx, ky, h00, h01, h10, h11, lx, ly);

    // the contact from the lanes: two disks, or the arcs the pair touched with at the last
    // evaluation (nearly every contact from one step to the next)
    ArcPairLanes<L> c;
    M found;
    if constexpr (kDisks) {
      c = disk_pair<L>(A[kEndR], B[kEndR], lx, ly);
      found = c.ok;
    } else {
      // the hint h = 4 ia + ib (255: none), as doubles: exact
      const V h = load_as_double<L>(a.arcs + e, blk), one = L::set(1.0), three = L::set(3.0);
      const V ia = L::floor(h * L::set(0.25)), ib = h - L::set(4.0) * ia;
      const M hinted = L::ne(h, L::set(kNoArcs));
      const M odd_a = L::or_(L::eq(ia, one), L::eq(ia, three)), odd_b = L::or_(L::eq(ib, one), L::eq(ib, three));
      ArcLanes<L> arc_a, arc_b;
      arc_axis_of<L>(ia, arc_a.ax, arc_a.ay);
      arc_axis_of<L>(ib, arc_b.ax, arc_b.ay);
      arc_a.offset = L::select(odd_a, A[kSideOffset], A[kEndOffset]);
      arc_a.radius = L::select(odd_a, A[kSideR], A[kEndR]);
      arc_a.cos_half = L::select(odd_a, A[kSideCosHalf], A[kEndCosHalf]);
      arc_b.offset = L::select(odd_b, B[kSideOffset], B[kEndOffset]);
      arc_b.radius = L::select(odd_b, B[kSideR], B[kEndR]);
      arc_b.cos_half = L::select(odd_b, B[kSideCosHalf], B[kEndCosHalf]);
      c = arc_pair<L>(gi[kCos], gi[kSin], arc_a, gj[kCos], gj[kSin], arc_b, lx, ly);
      found = L::and_(L::and_(hinted, c.ok), L::le(c.overlap, A[kEndR] + B[kEndR]));
      // a mixed sample's disk pairs: a disk's end arc has no half-angle (cos_half < 0)
      const M disks = L::and_(L::lt(A[kEndCosHalf], zero), L::lt(B[kEndCosHalf], zero));
      if (a.disk_shortcut && L::any(disks)) {
        const ArcPairLanes<L> d = disk_pair<L>(A[kEndR], B[kEndR], lx, ly);
        c.overlap = L::select(disks, d.overlap, c.overlap);
        c.nx = L::select(disks, d.nx, c.nx);
        c.ny = L::select(disks, d.ny, c.ny);
        c.cx = L::select(disks, d.cx, c.cx);
        c.cy = L::select(disks, d.cy, c.cy);
        found = L::or_(L::and_(disks, d.ok), L::andnot(disks, found));
      }
    }
    const V reach = A[kBound] + B[kBound];
    const M in_reach = L::lt(lx * lx + ly * ly, reach * reach);
    // out of reach: overlap -1 and a zero normal
    V overlap = L::select(in_reach, c.overlap, minus_one);
    V nx = L::zero_unless(in_reach, c.nx), ny = L::zero_unless(in_reach, c.ny);
    V cx = L::zero_unless(in_reach, c.cx), cy = L::zero_unless(in_reach, c.cy);
    // in reach without a contact from the lanes: the full search, one lane at a time
    if (const std::uint64_t search = L::bits(L::and_(valid, L::andnot(found, in_reach)))) {
      alignas(64) double ov[N], gx[N], gy[N], px[N], py[N];
      L::store(overlap, ov), L::store(nx, gx), L::store(ny, gy), L::store(cx, px), L::store(cy, py);
      for (std::size_t k = 0; k < N; ++k) {
        if (!(search >> k & 1u)) continue;
        std::uint8_t hint = a.arcs[e + k];
        double plx, ply;
        const ContactGeometry g =
            pair_geometry<kRect>(a.rows + 8 * static_cast<std::size_t>(i[k]), a.rows + 8 * static_cast<std::size_t>(j[k]),
                                 a.geometry[i[k]], a.geometry[j[k]], a.pkx[e + k], a.pky[e + k], a.h, &hint, plx, ply);
        if constexpr (kStore) a.arcs[e + k] = hint;
        ov[k] = g.overlap, gx[k] = g.nx, gy[k] = g.ny, px[k] = g.cx, py[k] = g.cy;
      }
      overlap = L::load(ov), nx = L::load(gx), ny = L::load(gy), cx = L::load(px), cy = L::load(py);
    }
    // beyond half the smaller end radius the four-arc contact loses its meaning
    if (kStore && out.deep < 0) {
      const std::uint64_t deep = L::bits(L::and_(valid, L::gt(overlap, half * L::min(B[kEndR], A[kEndR]))));
      if (deep) out.deep = static_cast<std::int32_t>(e + static_cast<std::size_t>(__builtin_ctzll(deep)));
    }

    // the law, on every lane; lanes out of contact are masked out of what is kept
    const M touch = L::and_(valid, L::gt(overlap, zero));
    const M was = load_flags<L>(a.touching + e, blk);
    ContactIn<L> in{};
    in.overlap = overlap;
    // velocity of j's material point relative to i's: fluctuations, spins and the affine
    // field across the branch vector
    const V rjx = cx - lx, rjy = cy - ly;  // the contact point from the centre of j
    const V vrx = gj[kVx] - gj[kOmega] * rjy - gi[kVx] + gi[kOmega] * cy + (kRect ? l00 * lx : l00 * lx + l01 * ly);
    const V vry = gj[kVy] + gj[kOmega] * rjx - gi[kVy] - gi[kOmega] * cx + (kRect ? l11 * ly : l10 * lx + l11 * ly);
    in.vn = vrx * nx + vry * ny;
    in.vt = L::neg(vrx) * ny + vry * nx;
    if constexpr (LawKernel<L, Law>::kUsesSpin) in.spin = gi[kOmega] - gj[kOmega];
    if constexpr (LawKernel<L, Law>::kUsesMass)
      if (law.uses_mass()) in.m_eff = gi[kMass] * gj[kMass] / (gi[kMass] + gj[kMass]);
    if constexpr (LawKernel<L, Law>::kUsesArcRadii) {
      // the arcs that touch now (the search may have changed them); a pair without: end arcs
      if constexpr (kDisks) {
        in.r_i = A[kEndR], in.r_j = B[kEndR];
      } else {
        alignas(64) double oa[N], ob[N];
        for (std::size_t k = 0; k < N; ++k) {
          const std::uint8_t h = a.arcs[e + std::min(k, blk.lanes - 1)];
          oa[k] = h != kNoArcs && (h >> 2 & 1) ? 1.0 : 0.0;
          ob[k] = h != kNoArcs && (h & 1) ? 1.0 : 0.0;
        }
        const V one = L::set(1.0);
        in.r_i = L::select(L::eq(L::load(oa), one), A[kSideR], A[kEndR]);
        in.r_j = L::select(L::eq(L::load(ob), one), B[kSideR], B[kEndR]);
      }
    }
    if constexpr (LawKernel<L, Law>::kUsesGrainRadii) {  // sqrt(a b), b the side arc's offset plus its radius
      in.R_i = L::sqrt(A[kBound] * (A[kSideOffset] + A[kSideR]));
      in.R_j = L::sqrt(B[kBound] * (B[kSideOffset] + B[kSideR]));
    }
    if constexpr (LawKernel<L, Law>::kUsesInertia) {
      alignas(64) double Ii[N], Ij[N];
      for (std::size_t k = 0; k < N; ++k) Ii[k] = a.inertia[i[k]], Ij[k] = a.inertia[j[k]];
      in.I_i = L::load(Ii) + gi[kMass] * (cx * cx + cy * cy);
      in.I_j = L::load(Ij) + gj[kMass] * (rjx * rjx + rjy * rjy);
    }
    V hist[H], stored[H];
    for (int s = 0; s < H; ++s) {
      stored[s] = load_block<L>(a.history + static_cast<std::size_t>(s) * a.stride + e, blk);
      hist[s] = L::zero_unless(was, stored[s]);
    }
    double* const dashpot_slot = a.dashpot_slot >= 0 ? a.history + static_cast<std::size_t>(a.dashpot_slot) * a.stride : nullptr;
    const V fd_old = dashpot_slot ? L::zero_unless(was, load_block<L>(dashpot_slot + e, blk)) : zero;
    ContactOut<L> f;
    law.template contact<kAdvance, kEnergy || kMode == PassMode::Hold>(in, hist, f);
    // force on j; forces act at the contact point, so normal forces turn ovals
    const V fx = f.fn * nx - f.ft * ny, fy = f.fn * ny + f.ft * nx;
    V tq_i = L::neg(cx * fy - cy * fx), tq_j = rjx * fy - rjy * fx;
    if constexpr (LawKernel<L, Law>::kMoment) tq_i = tq_i + f.moment, tq_j = tq_j - f.moment;
    // a step's evaluation slides where the cap bites; a held one keeps the contacts that slid
    M slides = L::and_(touch, f.sliding);
    if constexpr (kMode != PassMode::Advance) slides = L::or_(slides, L::and_(L::and_(touch, was), load_flags<L>(a.sliding + e, blk)));

    if constexpr (kMode == PassMode::Export) {
      const PairResults& r = *a.results;
      store_block<L>(overlap, r.overlap + e, blk);
      store_block<L>(nx, r.nx + e, blk), store_block<L>(ny, r.ny + e, blk);
      store_block<L>(cx, r.cx + e, blk), store_block<L>(cy, r.cy + e, blk);
      store_block<L>(lx, r.lx + e, blk), store_block<L>(ly, r.ly + e, blk);
      store_block<L>(L::zero_unless(touch, f.fn), r.fn + e, blk);
      store_block<L>(L::zero_unless(touch, f.ft), r.ft + e, blk);
      continue;
    }
    // what a contact keeps: its history, its flags and the forces it gives its grains
    for (int s = 0; s < H; ++s) store_block<L>(L::zero_unless(touch, hist[s]), a.history + static_cast<std::size_t>(s) * a.stride + e, blk);
    if (dashpot_slot) store_block<L>(L::zero_unless(touch, f.damping_force), dashpot_slot + e, blk);
    store_flags<L>(touch, a.touching + e, blk);
    store_flags<L>(slides, a.sliding + e, blk);
    store_force_rows<L>(L::zero_unless(touch, fx), L::zero_unless(touch, fy), L::zero_unless(touch, tq_i),
                        L::zero_unless(touch, tq_j), a.force + 4 * e, blk);
    if constexpr (kSums) {
      const V nl = nx * lx, ml = ny * ly;
      V terms[8] = {fx * lx, fx * ly, fy * lx, fy * ly, f.stiffness * nl * nl, f.stiffness * ml * ml, f.fn,
                    (kEnergy || kMode == PassMode::Hold) ? f.elastic : zero};
      for (V& t : terms) t = L::zero_unless(touch, t);
      stress.add(terms);
      out.n_contacts += L::count(touch);
      out.n_sliding += L::count(slides);
    }
    if constexpr (kChannels) {
      // a contact that opens releases what its springs held (the history as stored)
      const M opened = L::and_(valid, L::andnot(touch, was));
      ContactOut<L> r;
      r.friction = r.rolling = zero;
      if (L::any(opened)) law.released(in, stored, r);
      V terms[kChannelSums];
      for (V& t : terms) t = zero;
      terms[0] = L::select(touch, f.friction, L::zero_unless(opened, r.friction));
      // the dashpot's force against the mid-step normal velocity of the kick it acted in: the
      // last evaluation's second half and this one's first, both with this evaluation's vn
      if (dashpot_slot) terms[1] = L::set(0.5 * a.dt) * in.vn * (fd_old + L::zero_unless(touch, f.damping_force));
      terms[2] = L::select(touch, f.rolling, L::zero_unless(opened, r.rolling));
      channels.add(terms);
    }
  }
  if constexpr (kSums) stress.finish(out.sums);
  if constexpr (kChannels) channels.finish(out.sums + 8);
}

// damping::sign: +1, -1, or +0 (and +0 for a NaN)
template <class L> HWY_INLINE typename L::V sign_of(typename L::V v) {
  const auto zero = L::zero();
  return L::select(L::gt(v, zero), L::set(1.0), L::select(L::lt(v, zero), L::set(-1.0), zero));
}

// Grains [p0, p1) of a chunk: each grain's net force (the pairs' forces summed in pair
// order), damping, kick, drift and turn into the cell of inverse h, and the watch.
template <class L, bool kRect, bool kEnergy>
HWY_NOINLINE void grain_chunk(const GrainPassArgs& a, std::size_t p0, std::size_t p1, GrainChunkOut& out) {
  using V = typename L::V;
  using M = typename L::M;
  constexpr std::size_t N = L::N;
  const V zero = L::zero(), one = L::set(1.0), half = L::set(0.5), three_halves = L::set(1.5);
  const V dt = L::set(a.dt), half_dt = L::set(0.5 * a.dt), alpha = L::set(a.alpha);
  const V one_minus = L::set(1.0 - a.c_half), k_global = L::set(1.0 / (1.0 + a.c_half));
  const V global = L::set(a.global_rate * a.dt);
  const V h00 = L::set(a.h[0]), h01 = L::set(a.h[1]), h10 = L::set(a.h[2]), h11 = L::set(a.h[3]);
  const V small = L::set(1e-3), c24 = L::set(1.0 / 24.0), c6 = L::set(1.0 / 6.0), c120 = L::set(1.0 / 120.0);
  const bool damp = a.alpha > 0.0, viscous = a.c_half > 0.0;
  V worst = zero, all = zero, jump = L::set(-1.0);
  double damped = out.damped;
  for (std::size_t p = p0; p < p1; p += N) {
    const Block<L> blk{p, std::min(N, p1 - p)};
    const M valid = L::first_lanes(blk.lanes);
    std::int32_t idx[N];
    for (std::size_t k = 0; k < N; ++k) idx[k] = static_cast<std::int32_t>(p + std::min(k, blk.lanes - 1));
    V r[8];
    load_rows<L, 8>(a.rows, idx, r);
    alignas(64) double f[3][N] = {};
    for (std::size_t k = 0; k < blk.lanes; ++k)
      net_force(p + k, a.i_start, a.j_start, a.j_pairs, a.force, a.touching, f[0][k], f[1][k], f[2][k]);
    V fx = L::load(f[0]), fy = L::load(f[1]), tq = L::load(f[2]);
    const V vx0 = r[kVx], vy0 = r[kVy], w0 = r[kOmega];
    const V fx0 = fx, fy0 = fy, tq0 = tq;
    if (damp) {  // local: each component opposed with its own magnitude against the motion
      fx = fx - alpha * L::abs(fx) * sign_of<L>(vx0);
      fy = fy - alpha * L::abs(fy) * sign_of<L>(vy0);
      tq = tq - alpha * L::abs(tq) * sign_of<L>(w0);
    }
    // kick: the velocities from t - dt/2 to t + dt/2; the global mode damps them time-centred
    const V im = load_block<L>(a.inv_mass + p, blk), ii = load_block<L>(a.inv_inertia + p, blk);
    V vx, vy, w;
    if (viscous) {
      vx = (vx0 * one_minus + fx * im * dt) * k_global;
      vy = (vy0 * one_minus + fy * im * dt) * k_global;
      w = (w0 * one_minus + tq * ii * dt) * k_global;
    } else {
      vx = vx0 + fx * im * dt;
      vy = vy0 + fy * im * dt;
      w = w0 + tq * ii * dt;
    }
    if constexpr (kEnergy) {  // the energy the damping took: its force against the mid-step velocity
      V d = zero;
      if (damp) d = half_dt * ((fx0 - fx) * (vx0 + vx) + (fy0 - fy) * (vy0 + vy) + (tq0 - tq) * (w0 + w));
      if (viscous) {
        const V mx = half * (vx0 + vx), my = half * (vy0 + vy), mw = half * (w0 + w);
        d = global * (r[kMass] * (mx * mx + my * my) + mw * mw / ii);
      }
      if (damp || viscous) {
        alignas(64) double dk[N];
        L::store(d, dk);
        for (std::size_t k = 0; k < blk.lanes; ++k) damped += dk[k];
      }
    }
    // drift and turn, in the deformed cell's fractional coordinates
    const V dx = vx * dt, dy = vy * dt;
    const V x = r[kSx] + (kRect ? h00 * dx : h00 * dx + h01 * dy);
    const V y = r[kSy] + (kRect ? h11 * dy : h10 * dx + h11 * dy);
    const V angle = w * dt;
    store_block<L>(load_block<L>(a.theta + p, blk) + angle, a.theta + p, blk);
    // the orientation's cos and sin turned by the step's rotation: a Taylor series to round-off
    // for the small angles of quasi-static steps, sincos otherwise; a Newton step keeps it a
    // unit vector
    const V t2 = angle * angle;
    V ct = one - t2 * (half - t2 * c24);
    V st = angle * (one - t2 * (c6 - t2 * c120));
    if (const std::uint64_t wide = L::bits(L::and_(valid, L::not_(L::lt(L::abs(angle), small))))) {
      alignas(64) double an[N], cs[N], sn[N];
      L::store(angle, an), L::store(ct, cs), L::store(st, sn);
      for (std::size_t k = 0; k < N; ++k)
        if (wide >> k & 1u) sincos(an[k], &sn[k], &cs[k]);
      ct = L::load(cs), st = L::load(sn);
    }
    const V cn = r[kCos] * ct - r[kSin] * st, sn = r[kSin] * ct + r[kCos] * st;
    const V kk = three_halves - half * (cn * cn + sn * sn);
    const V row[8] = {x, y, cn * kk, sn * kk, vx, vy, w, r[kMass]};
    store_rows<L, 8>(row, a.rows, p, blk.lanes);
    // watch: the displacement since the last build, and signs of a blow-up
    const V ux = load_block<L>(a.disp_x + p, blk) + dx, uy = load_block<L>(a.disp_y + p, blk) + dy;
    store_block<L>(ux, a.disp_x + p, blk);
    store_block<L>(uy, a.disp_y + p, blk);
    worst = L::max(worst, L::zero_unless(valid, ux * ux + uy * uy));
    all = all + L::zero_unless(valid, vx + vy + w + x + y);
    jump = L::max(jump, L::select(valid, dx * dx + dy * dy - load_block<L>(a.runaway2 + p, blk), L::set(-1.0)));
  }
  alignas(64) double wk[N], ak[N], jk[N];
  L::store(worst, wk), L::store(all, ak), L::store(jump, jk);
  out.damped = damped;
  // a non-finite value or a jump in any lane: the caller searches the chunk
  for (std::size_t k = 0; k < N; ++k) {
    out.worst = std::max(out.worst, wk[k]);
    if (!(ak[k] - ak[k] == 0.0) || !(jk[k] <= 0.0)) out.suspect = true;
  }
}

}  // namespace ovallab::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // include guard toggle
