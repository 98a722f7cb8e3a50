// The pair pass of the linear law, four pairs at a time in AVX2 registers (a rectangular cell
// with H's and L's off-diagonal terms dropped, as the scalar loop drops them, or a general one). Each lane does the
// scalar loop's operations in its order (no fused multiply-add: the target is avx2 alone), so
// every force, torque and stored value has the scalar code's bits; the chunk's stress and
// energy sums are then added lane by lane in pair order, as the scalar loop adds them. A pair
// whose remembered arcs no longer give its contact (a new contact, a change of arcs: a few
// per cent) takes the scalar geometry, and the vector law then goes on with it.
#include <bit>

#include "avx2.h"
#include "kernels.h"

namespace ovallab::detail {

bool avx2_kernels_run() { return __builtin_cpu_supports("avx2"); }

namespace {

using namespace avx2;

// Grain j's rows are prefetched this many pairs ahead, both cache lines of each (a row of 64
// bytes in a vector aligned to 16 mostly spans two). Past the caches (a million grains) a pair's
// j is often a row of the packing or a tile away in memory, where the hardware's stream
// prefetchers do not reach: 1.1-1.25x at 991 232 grains, nothing at 8 192 (docs/speed.md); the
// bits are untouched. i runs through memory in order and needs none.
constexpr std::size_t kAhead = 32;

// a mask of four lanes as four bytes 0 or 1 (lane k in byte k)
constexpr std::uint32_t lane_bytes(int m) {
  return static_cast<std::uint32_t>((m & 1) | (m >> 1 & 1) << 8 | (m >> 2 & 1) << 16 | (m >> 3 & 1) << 24);
}
constexpr std::uint32_t kLaneBytes[16] = {lane_bytes(0),  lane_bytes(1),  lane_bytes(2),  lane_bytes(3),
                                          lane_bytes(4),  lane_bytes(5),  lane_bytes(6),  lane_bytes(7),
                                          lane_bytes(8),  lane_bytes(9),  lane_bytes(10), lane_bytes(11),
                                          lane_bytes(12), lane_bytes(13), lane_bytes(14), lane_bytes(15)};
static_assert(std::endian::native == std::endian::little);

// the unit axis (ux, uy) of arc ia of a grain at orientation c, s, as detail::kept_arc_contact
// computes it: c * X[ia] - s * Y[ia], s * X[ia] + c * Y[ia] with X = (1, 0, -1, 0), Y = (0, 1, 0, -1)
OVALLAB_AVX2 void arc_axis(__m256i ia, V c, V s, V& ux, V& uy) {
  const V one = _mm256_set1_pd(1.0), minus = _mm256_set1_pd(-1.0), zero = _mm256_setzero_pd();
  const V ax = pick(pick(zero, one, eq(ia, 0)), minus, eq(ia, 2));
  const V ay = pick(pick(zero, one, eq(ia, 1)), minus, eq(ia, 3));
  ux = _mm256_sub_pd(_mm256_mul_pd(c, ax), _mm256_mul_pd(s, ay));
  uy = _mm256_add_pd(_mm256_mul_pd(s, ax), _mm256_mul_pd(c, ay));
}

// one grain's arc data of a lane group: columns of GrainGeometry {a, r0, r1, o0 | o1, ch0, ch1, kind}
struct ArcsOf {
  V bounding, r_end, radius, offset, cos_half;
};
OVALLAB_AVX2 ArcsOf arcs_of(const GrainGeometry* g, const int* idx, V odd) {
  static_assert(sizeof(GrainGeometry) == 64 && offsetof(GrainGeometry, cos_half) == 40);
  const auto* p0 = reinterpret_cast<const double*>(g + idx[0]);
  const auto* p1 = reinterpret_cast<const double*>(g + idx[1]);
  const auto* p2 = reinterpret_cast<const double*>(g + idx[2]);
  const auto* p3 = reinterpret_cast<const double*>(g + idx[3]);
  V a, r0, r1, o0, o1, ch0, ch1, kind;
  gather4(p0, p1, p2, p3, a, r0, r1, o0);
  gather4(p0 + 4, p1 + 4, p2 + 4, p3 + 4, o1, ch0, ch1, kind);
  return {a, r0, pick(r0, r1, odd), pick(o0, o1, odd), pick(ch0, ch1, odd)};
}

// the angle test of detail::inside_range: ch < 0, or du >= 0 and du^2 >= (ch^2 - slack) D2
OVALLAB_AVX2 V in_range(V ch, V du, V D2) {
  const V slack = _mm256_set1_pd(1e-12), zero = _mm256_setzero_pd();
  const V wide = lt(ch, zero);
  const V cone = _mm256_and_pd(ge(du, zero), ge(_mm256_mul_pd(du, du), _mm256_mul_pd(_mm256_sub_pd(_mm256_mul_pd(ch, ch), slack), D2)));
  return _mm256_or_pd(wide, cone);
}

// the bounding and end radii of four grains: the first half of each GrainGeometry row
OVALLAB_AVX2 void disk_radii(const GrainGeometry* g, const int* idx, V& bound, V& end) {
  const auto* g0 = reinterpret_cast<const double*>(g);
  V r1, o0;
  gather4(g0 + 8 * idx[0], g0 + 8 * idx[1], g0 + 8 * idx[2], g0 + 8 * idx[3], bound, end, r1, o0);
}

// The contact of four pairs, as the scalar narrow phase gives it where `found` (the other
// lanes take the scalar narrow phase). Ovals: the remembered arc pair (kept_arc_contact),
// which holds for nearly every contact from one step to the next. Disks: disk_contact.
struct LaneContact {
  V overlap, nx, ny, cx, cy, found;
  V bound_a, bound_b, end_a, end_b;  // bounding and end radii of the two grains
};
template <bool kDisks>
OVALLAB_AVX2 LaneContact lane_contact(const PairKernelArgs& a, const int* i, const int* j, V lx, V ly, V ci, V si,
                                      V cj, V sj, __m256i hint) {
  const V zero = _mm256_setzero_pd(), half = _mm256_set1_pd(0.5);
  LaneContact g;
  if constexpr (kDisks) {
    disk_radii(a.geometry, i, g.bound_a, g.end_a);
    disk_radii(a.geometry, j, g.bound_b, g.end_b);
    const V l = _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(lx, lx), _mm256_mul_pd(ly, ly)));
    g.found = _mm256_cmp_pd(l, zero, _CMP_NEQ_UQ);
    g.nx = _mm256_div_pd(lx, l);
    g.ny = _mm256_div_pd(ly, l);
    g.overlap = _mm256_sub_pd(_mm256_add_pd(g.end_a, g.end_b), l);
    const V s = _mm256_mul_pd(half, _mm256_sub_pd(_mm256_add_pd(g.end_a, l), g.end_b));
    g.cx = _mm256_mul_pd(s, g.nx);
    g.cy = _mm256_mul_pd(s, g.ny);
  } else {
      const __m256i ia = _mm256_srli_epi64(hint, 2), ib = _mm256_and_si256(hint, _mm256_set1_epi64x(3));
      const V hinted = _mm256_xor_pd(eq(hint, kNoArcs), all_ones());
      const ArcsOf A = arcs_of(a.geometry, i, eq(_mm256_and_si256(ia, _mm256_set1_epi64x(1)), 1));
      const ArcsOf B = arcs_of(a.geometry, j, eq(_mm256_and_si256(ib, _mm256_set1_epi64x(1)), 1));
      V uax, uay, ubx, uby;
      arc_axis(ia, ci, si, uax, uay);
      arc_axis(ib, cj, sj, ubx, uby);
      const V acx = _mm256_add_pd(zero, _mm256_mul_pd(A.offset, uax)), acy = _mm256_add_pd(zero, _mm256_mul_pd(A.offset, uay));
      const V bcx = _mm256_add_pd(lx, _mm256_mul_pd(B.offset, ubx)), bcy = _mm256_add_pd(ly, _mm256_mul_pd(B.offset, uby));
      const V Dx = _mm256_sub_pd(bcx, acx), Dy = _mm256_sub_pd(bcy, acy);
      const V D2 = _mm256_add_pd(_mm256_mul_pd(Dx, Dx), _mm256_mul_pd(Dy, Dy));
      const V dua = _mm256_add_pd(_mm256_mul_pd(Dx, uax), _mm256_mul_pd(Dy, uay));
      const V dub = _mm256_add_pd(_mm256_mul_pd(neg(Dx), ubx), _mm256_mul_pd(neg(Dy), uby));
      const V dist = _mm256_sqrt_pd(D2);
      const V kept_overlap = _mm256_sub_pd(_mm256_add_pd(A.radius, B.radius), dist);
      V kept = _mm256_and_pd(hinted, gt(D2, zero));
      kept = _mm256_and_pd(kept, _mm256_and_pd(in_range(A.cos_half, dua, D2), in_range(B.cos_half, dub, D2)));
      kept = _mm256_and_pd(kept, le(kept_overlap, _mm256_add_pd(A.r_end, B.r_end)));
      const V knx = _mm256_div_pd(Dx, dist), kny = _mm256_div_pd(Dy, dist);
      const V s = _mm256_mul_pd(half, _mm256_sub_pd(_mm256_add_pd(A.radius, dist), B.radius));
    g.overlap = kept_overlap;
    g.nx = knx;
    g.ny = kny;
    g.cx = _mm256_add_pd(acx, _mm256_mul_pd(s, knx));
    g.cy = _mm256_add_pd(acy, _mm256_mul_pd(s, kny));
    g.found = kept;
    g.bound_a = A.bounding;
    g.bound_b = B.bounding;
    g.end_a = A.r_end;
    g.end_b = B.r_end;
  }
  return g;
}

template <bool kRect, bool kEnergy, bool kDisks>
__attribute__((target("avx2"))) std::size_t pairs_avx2(const PairKernelArgs& a, std::size_t e0, std::size_t e1,
                                                       StressSum& stress, ContactEnergy& energy,
                                                       std::int32_t& deep) {
  const V zero = _mm256_setzero_pd(), half = _mm256_set1_pd(0.5), minus_one = _mm256_set1_pd(-1.0);
  const V h00 = _mm256_set1_pd(a.h00), h01 = _mm256_set1_pd(a.h01), h10 = _mm256_set1_pd(a.h10), h11 = _mm256_set1_pd(a.h11);
  const V l00 = _mm256_set1_pd(a.l00), l01 = _mm256_set1_pd(a.l01), l10 = _mm256_set1_pd(a.l10), l11 = _mm256_set1_pd(a.l11);
  const double kn_s = a.law.kn;
  const V kn = _mm256_set1_pd(kn_s), half_kn = _mm256_set1_pd(0.5 * kn_s), kt = _mm256_set1_pd(a.law.kt);
  const V mu = _mm256_set1_pd(a.law.friction), dt = _mm256_set1_pd(a.dt);
  const V half_inv_kt = _mm256_set1_pd(a.half_inv_kt), inv_kt = _mm256_set1_pd(a.inv_kt);
  const bool friction = a.law.friction > 0.0;
  const double* hot = a.hot;
  // the sums go on from the chunk's: sxx, sxy, syx, syy | kxx, kyy, sum fn, elastic energy
  V sum_a = _mm256_setr_pd(stress.sxx, stress.sxy, stress.syx, stress.syy);
  V sum_b = _mm256_setr_pd(stress.kxx, stress.kyy, stress.sum_fn, energy.elastic);
  double friction_sum = energy.friction;
  std::size_t e = e0;
  for (; e + 4 <= e1; e += 4) {
    const int i[4] = {a.pi[e], a.pi[e + 1], a.pi[e + 2], a.pi[e + 3]};
    const int j[4] = {a.pj[e], a.pj[e + 1], a.pj[e + 2], a.pj[e + 3]};
    if (e + kAhead + 4 <= e1) {  // within the chunk: no read past the list's end
      for (int k = 0; k < 4; ++k) {
        const int jf = a.pj[e + kAhead + k];
        _mm_prefetch(reinterpret_cast<const char*>(hot + 8 * jf), _MM_HINT_T0);
        _mm_prefetch(reinterpret_cast<const char*>(hot + 8 * jf + 7), _MM_HINT_T0);
        _mm_prefetch(reinterpret_cast<const char*>(a.geometry + jf), _MM_HINT_T0);
        _mm_prefetch(reinterpret_cast<const char*>(a.geometry + jf) + 63, _MM_HINT_T0);
      }
    }
    V sxi, syi, ci, si, sxj, syj, cj, sj;
    gather4(hot + 8 * i[0], hot + 8 * i[1], hot + 8 * i[2], hot + 8 * i[3], sxi, syi, ci, si);
    gather4(hot + 8 * j[0], hot + 8 * j[1], hot + 8 * j[2], hot + 8 * j[3], sxj, syj, cj, sj);
    // the geometry: the branch vector, the reach test, then the remembered arcs (kept_arc_contact)
    const V kx = _mm256_cvtepi32_pd(_mm_loadu_si128(reinterpret_cast<const __m128i*>(a.pkx + e)));
    const V ky = _mm256_cvtepi32_pd(_mm_loadu_si128(reinterpret_cast<const __m128i*>(a.pky + e)));
    const V dsx = _mm256_sub_pd(_mm256_add_pd(sxj, kx), sxi), dsy = _mm256_sub_pd(_mm256_add_pd(syj, ky), syi);
    const V lx = kRect ? _mm256_mul_pd(h00, dsx) : _mm256_add_pd(_mm256_mul_pd(h00, dsx), _mm256_mul_pd(h01, dsy));
    const V ly = kRect ? _mm256_mul_pd(h11, dsy) : _mm256_add_pd(_mm256_mul_pd(h10, dsx), _mm256_mul_pd(h11, dsy));
    const LaneContact g = lane_contact<kDisks>(a, i, j, lx, ly, ci, si, cj, sj, bytes4(a.arcs + e));
    const V reach = _mm256_add_pd(g.bound_a, g.bound_b);
    const V in_reach = lt(_mm256_add_pd(_mm256_mul_pd(lx, lx), _mm256_mul_pd(ly, ly)), _mm256_mul_pd(reach, reach));
    // out of reach: overlap -1 and a zero normal, as the scalar loop leaves them
    V overlap = pick(minus_one, g.overlap, in_reach);
    V nx = _mm256_and_pd(g.nx, in_reach), ny = _mm256_and_pd(g.ny, in_reach);
    V cx = _mm256_and_pd(g.cx, in_reach), cy = _mm256_and_pd(g.cy, in_reach);
    // in reach without a contact from the lanes: the scalar narrow phase, then the vector law
    if (const int search = _mm256_movemask_pd(_mm256_andnot_pd(g.found, in_reach))) {
      alignas(32) double ov[4], gx[4], gy[4], px[4], py[4];
      _mm256_store_pd(ov, overlap);
      _mm256_store_pd(gx, nx);
      _mm256_store_pd(gy, ny);
      _mm256_store_pd(px, cx);
      _mm256_store_pd(py, cy);
      for (int k = 0; k < 4; ++k) {
        if (!(search >> k & 1)) continue;
        const double* hi = hot + 8 * i[k];
        const double* hj = hot + 8 * j[k];
        double plx, ply;
        const ContactGeometry c = pair_geometry<kRect>(hi[0], hi[1], hi[2], hi[3], hj[0], hj[1], hj[2], hj[3],
                                                      a.geometry[i[k]], a.geometry[j[k]], a.pkx[e + k], a.pky[e + k],
                                                      a.h00, a.h01, a.h10, a.h11, &a.arcs[e + k], plx, ply);
        ov[k] = c.overlap;
        gx[k] = c.nx;
        gy[k] = c.ny;
        px[k] = c.cx;
        py[k] = c.cy;
      }
      overlap = _mm256_load_pd(ov);
      nx = _mm256_load_pd(gx);
      ny = _mm256_load_pd(gy);
      cx = _mm256_load_pd(px);
      cy = _mm256_load_pd(py);
    }
    // the geometry stays in registers: Simulation::pairs() computes it again when it is read
    // beyond half the smaller end radius the four-arc contact loses its meaning
    if (deep < 0) {
      const int too_deep = _mm256_movemask_pd(gt(overlap, _mm256_mul_pd(half, _mm256_min_pd(g.end_b, g.end_a))));
      if (too_deep) deep = static_cast<std::int32_t>(e) + std::countr_zero(static_cast<unsigned>(too_deep));
    }

    // the law (LinearSpringSlider::force without a dashpot), on every lane; open lanes masked
    V vxi, vyi, wi, mi, vxj, vyj, wj, mj;
    gather4(hot + 8 * i[0] + 4, hot + 8 * i[1] + 4, hot + 8 * i[2] + 4, hot + 8 * i[3] + 4, vxi, vyi, wi, mi);
    gather4(hot + 8 * j[0] + 4, hot + 8 * j[1] + 4, hot + 8 * j[2] + 4, hot + 8 * j[3] + 4, vxj, vyj, wj, mj);
    const V touch = gt(overlap, zero);
    const V was_touching = _mm256_xor_pd(eq(bytes4(a.touching + e), 0), all_ones());
    const V ft_stored = _mm256_loadu_pd(a.ft + e);
    const V ft_old = _mm256_and_pd(ft_stored, was_touching);
    const V rjx = _mm256_sub_pd(cx, lx), rjy = _mm256_sub_pd(cy, ly);
    const V vrx = _mm256_add_pd(_mm256_add_pd(_mm256_sub_pd(_mm256_sub_pd(vxj, _mm256_mul_pd(wj, rjy)), vxi), _mm256_mul_pd(wi, cy)), kRect ? _mm256_mul_pd(l00, lx) : _mm256_add_pd(_mm256_mul_pd(l00, lx), _mm256_mul_pd(l01, ly)));
    const V vry = _mm256_add_pd(_mm256_sub_pd(_mm256_sub_pd(_mm256_add_pd(vyj, _mm256_mul_pd(wj, rjx)), vyi), _mm256_mul_pd(wi, cx)), kRect ? _mm256_mul_pd(l11, ly) : _mm256_add_pd(_mm256_mul_pd(l10, lx), _mm256_mul_pd(l11, ly)));
    const V vt = _mm256_add_pd(_mm256_mul_pd(neg(vrx), ny), _mm256_mul_pd(vry, nx));
    const V fn_spring = _mm256_mul_pd(kn, overlap);
    const V fn = _mm256_and_pd(fn_spring, gt(fn_spring, zero));
    V ft = zero, ft_trial = zero, slides = zero;
    if (friction) {
      ft_trial = _mm256_sub_pd(ft_old, _mm256_mul_pd(_mm256_mul_pd(kt, vt), dt));
      const V cap = _mm256_mul_pd(mu, fn);
      slides = gt(absv(ft_trial), cap);
      // std::min(std::max(ft, -cap), cap), operand for operand
      ft = _mm256_min_pd(cap, _mm256_max_pd(neg(cap), ft_trial));
    }
    const V fx = _mm256_sub_pd(_mm256_mul_pd(fn, nx), _mm256_mul_pd(ft, ny));
    const V fy = _mm256_add_pd(_mm256_mul_pd(fn, ny), _mm256_mul_pd(ft, nx));
    V f0 = _mm256_and_pd(fx, touch), f1 = _mm256_and_pd(fy, touch);
    V f2 = _mm256_and_pd(neg(_mm256_sub_pd(_mm256_mul_pd(cx, fy), _mm256_mul_pd(cy, fx))), touch);
    V f3 = _mm256_and_pd(_mm256_sub_pd(_mm256_mul_pd(rjx, fy), _mm256_mul_pd(rjy, fx)), touch);
    _mm256_storeu_pd(a.ft + e, _mm256_and_pd(ft, touch));
    transpose(f0, f1, f2, f3);
    _mm256_storeu_pd(a.force + 4 * e, f0);
    _mm256_storeu_pd(a.force + 4 * e + 4, f1);
    _mm256_storeu_pd(a.force + 4 * e + 8, f2);
    _mm256_storeu_pd(a.force + 4 * e + 12, f3);
    const int touching = _mm256_movemask_pd(touch), sliding = touching & _mm256_movemask_pd(slides);
    std::memcpy(a.touching + e, &kLaneBytes[touching], 4);
    std::memcpy(a.sliding + e, &kLaneBytes[sliding], 4);
    // the chunk's sums (StressSum::add, the law's account), in pair order: a lane out of
    // contact adds +0, which leaves a sum that starts at +0 as it is
    V p0 = _mm256_and_pd(_mm256_mul_pd(fx, lx), touch), p1 = _mm256_and_pd(_mm256_mul_pd(fx, ly), touch);
    V p2 = _mm256_and_pd(_mm256_mul_pd(fy, lx), touch), p3 = _mm256_and_pd(_mm256_mul_pd(fy, ly), touch);
    const V nl = _mm256_mul_pd(nx, lx), ml = _mm256_mul_pd(ny, ly);
    V q0 = _mm256_and_pd(_mm256_mul_pd(_mm256_mul_pd(kn, nl), nl), touch);
    V q1 = _mm256_and_pd(_mm256_mul_pd(_mm256_mul_pd(kn, ml), ml), touch);
    V q2 = _mm256_and_pd(fn, touch), q3 = zero;
    if constexpr (kEnergy) {
      q3 = _mm256_and_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_mul_pd(half_kn, overlap), overlap),
                                       _mm256_mul_pd(_mm256_mul_pd(ft, ft), half_inv_kt)), touch);
      const V held = absv(ft);
      const V slip = friction ? _mm256_mul_pd(_mm256_mul_pd(_mm256_max_pd(_mm256_sub_pd(absv(ft_trial), held), zero), held), inv_kt)
                              : _mm256_mul_pd(_mm256_mul_pd(ft_old, ft_old), half_inv_kt);
      // a contact that opens releases its spring (LinearSpringSlider::released)
      const V released = _mm256_andnot_pd(touch, was_touching);
      const V release = _mm256_and_pd(_mm256_mul_pd(_mm256_mul_pd(ft_stored, ft_stored), half_inv_kt), released);
      alignas(32) double fr[4];
      _mm256_store_pd(fr, pick(release, slip, touch));
      friction_sum += fr[0];
      friction_sum += fr[1];
      friction_sum += fr[2];
      friction_sum += fr[3];
    }
    // lane k's terms as one vector per lane: each vector add is four sums' step, in pair order
    transpose(p0, p1, p2, p3);
    transpose(q0, q1, q2, q3);
    sum_a = _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(_mm256_add_pd(sum_a, p0), p1), p2), p3);
    sum_b = _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(_mm256_add_pd(sum_b, q0), q1), q2), q3);
    stress.n_contacts += std::popcount(static_cast<unsigned>(touching));
    stress.n_sliding += std::popcount(static_cast<unsigned>(sliding));
  }
  alignas(32) double sa[4], sb[4];
  _mm256_store_pd(sa, sum_a);
  _mm256_store_pd(sb, sum_b);
  stress.sxx = sa[0];
  stress.sxy = sa[1];
  stress.syx = sa[2];
  stress.syy = sa[3];
  stress.kxx = sb[0];
  stress.kyy = sb[1];
  stress.sum_fn = sb[2];
  if constexpr (kEnergy) {
    energy.elastic = sb[3];
    energy.friction = friction_sum;
  }
  return e;
}

}  // namespace

// the entry points are compiled for the baseline processor: a caller checks avx2_kernels_run()
template <bool kRect, bool kEnergy>
std::size_t avx2_pairs(const PairKernelArgs& a, std::size_t e0, std::size_t e1, StressSum& stress,
                       ContactEnergy& energy, std::int32_t& deep) {
  return a.disks ? pairs_avx2<kRect, kEnergy, true>(a, e0, e1, stress, energy, deep)
                 : pairs_avx2<kRect, kEnergy, false>(a, e0, e1, stress, energy, deep);
}
#define OVALLAB_PAIRS(R, E) \
  template std::size_t avx2_pairs<R, E>(const PairKernelArgs&, std::size_t, std::size_t, StressSum&, ContactEnergy&, std::int32_t&);
OVALLAB_PAIRS(true, true)
OVALLAB_PAIRS(true, false)
OVALLAB_PAIRS(false, true)
OVALLAB_PAIRS(false, false)
#undef OVALLAB_PAIRS

}  // namespace ovallab::detail
