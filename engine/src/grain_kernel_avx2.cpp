// The grain pass, four grains at a time in AVX2 registers: Simulation::integrate's loop with
// its operations in its order in every lane (no fused multiply-add), so that every velocity,
// position and orientation has the scalar loop's bits. The damping's energy is added lane by
// lane in grain order; the largest displacement is a maximum, the same in any order. A grain
// that turns by more than 1e-3 rad in a step (not quasi-static) takes the scalar sincos. A
// grain's state is read from and written to its row of 8 doubles, one cache line: at a million
// grains the pass waits on memory, and the rows alone are half the bytes of seven arrays and
// the rows; the net force is summed here (kSum), so the forces make no trip through memory.
#include <cmath>

#include "avx2.h"
#include "kernels.h"

namespace ovallab::detail {

namespace {

using namespace avx2;

// damping::sign: +1, -1, or +0 (and +0 for a NaN)
OVALLAB_AVX2 V sign_of(V v) {
  const V zero = _mm256_setzero_pd();
  return pick(pick(zero, _mm256_set1_pd(-1.0), lt(v, zero)), _mm256_set1_pd(1.0), gt(v, zero));
}

// damping::local: f - alpha |f| sign(v)
OVALLAB_AVX2 V damp_local(V f, V v, V alpha) {
  return _mm256_sub_pd(f, _mm256_mul_pd(_mm256_mul_pd(alpha, absv(f)), sign_of(v)));
}

OVALLAB_AVX2 V finite(V x) { return _mm256_cmp_pd(_mm256_sub_pd(x, x), _mm256_setzero_pd(), _CMP_EQ_OQ); }

template <bool kRect, bool kEnergy, bool kSum>
__attribute__((target("avx2"))) std::size_t grains_avx2(const GrainKernelArgs& a, std::size_t p0, std::size_t p1,
                                                        double& worst_out, double& damped, bool& suspect) {
  const V one = _mm256_set1_pd(1.0), half = _mm256_set1_pd(0.5), three_halves = _mm256_set1_pd(1.5);
  const V dt = _mm256_set1_pd(a.dt), half_dt = _mm256_set1_pd(0.5 * a.dt), alpha = _mm256_set1_pd(a.alpha);
  const V h00 = _mm256_set1_pd(a.h00), h01 = _mm256_set1_pd(a.h01), h10 = _mm256_set1_pd(a.h10), h11 = _mm256_set1_pd(a.h11);
  const V small = _mm256_set1_pd(1e-3);
  const V c24 = _mm256_set1_pd(1.0 / 24.0), c6 = _mm256_set1_pd(1.0 / 6.0), c120 = _mm256_set1_pd(1.0 / 120.0);
  const bool damp = a.alpha > 0.0;
  V worst = _mm256_set1_pd(worst_out), all = _mm256_setzero_pd(), jump = _mm256_set1_pd(-1.0);
  std::size_t p = p0;
  for (; p + 4 <= p1; p += 4) {
    V fx, fy, tq;
    if constexpr (kSum) {
      alignas(32) double f[3][4];
      for (int k = 0; k < 4; ++k)
        net_force(p + k, a.i_start, a.j_start, a.j_pairs, a.force, a.touching, f[0][k], f[1][k], f[2][k]);
      fx = _mm256_load_pd(f[0]);
      fy = _mm256_load_pd(f[1]);
      tq = _mm256_load_pd(f[2]);
    } else {
      fx = _mm256_loadu_pd(a.fx + p);
      fy = _mm256_loadu_pd(a.fy + p);
      tq = _mm256_loadu_pd(a.tq + p);
    }
    // the four rows, as columns: x, y, cos, sin and vx, vy, omega, mass
    double* h = a.hot + 8 * p;
    V x0 = _mm256_loadu_pd(h), y0 = _mm256_loadu_pd(h + 8), c_old = _mm256_loadu_pd(h + 16), s_old = _mm256_loadu_pd(h + 24);
    transpose(x0, y0, c_old, s_old);
    V vx0 = _mm256_loadu_pd(h + 4), vy0 = _mm256_loadu_pd(h + 12), w0 = _mm256_loadu_pd(h + 20), mass = _mm256_loadu_pd(h + 28);
    transpose(vx0, vy0, w0, mass);
    const V fx0 = fx, fy0 = fy, tq0 = tq;
    if (damp) {
      fx = damp_local(fx, vx0, alpha);
      fy = damp_local(fy, vy0, alpha);
      tq = damp_local(tq, w0, alpha);
    }
    // kick: v += f / m dt
    const V im = _mm256_loadu_pd(a.inv_mass + p), ii = _mm256_loadu_pd(a.inv_inertia + p);
    const V vx = _mm256_add_pd(vx0, _mm256_mul_pd(_mm256_mul_pd(fx, im), dt));
    const V vy = _mm256_add_pd(vy0, _mm256_mul_pd(_mm256_mul_pd(fy, im), dt));
    const V w = _mm256_add_pd(w0, _mm256_mul_pd(_mm256_mul_pd(tq, ii), dt));
    if constexpr (kEnergy) {
      if (damp) {
        const V work = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(fx0, fx), _mm256_add_pd(vx0, vx)),
                                                   _mm256_mul_pd(_mm256_sub_pd(fy0, fy), _mm256_add_pd(vy0, vy))),
                                     _mm256_mul_pd(_mm256_sub_pd(tq0, tq), _mm256_add_pd(w0, w)));
        alignas(32) double d[4];
        _mm256_store_pd(d, _mm256_mul_pd(half_dt, work));
        damped += d[0];
        damped += d[1];
        damped += d[2];
        damped += d[3];
      }
    }
    // drift and turn
    const V dx = _mm256_mul_pd(vx, dt), dy = _mm256_mul_pd(vy, dt);
    const V x = _mm256_add_pd(x0, kRect ? _mm256_mul_pd(h00, dx) : _mm256_add_pd(_mm256_mul_pd(h00, dx), _mm256_mul_pd(h01, dy)));
    const V y = _mm256_add_pd(y0, kRect ? _mm256_mul_pd(h11, dy) : _mm256_add_pd(_mm256_mul_pd(h10, dx), _mm256_mul_pd(h11, dy)));
    const V angle = _mm256_mul_pd(w, dt);
    _mm256_storeu_pd(a.theta + p, _mm256_add_pd(_mm256_loadu_pd(a.theta + p), angle));
    const V t2 = _mm256_mul_pd(angle, angle);
    V ct = _mm256_sub_pd(one, _mm256_mul_pd(t2, _mm256_sub_pd(half, _mm256_mul_pd(t2, c24))));
    V st = _mm256_mul_pd(angle, _mm256_sub_pd(one, _mm256_mul_pd(t2, _mm256_sub_pd(c6, _mm256_mul_pd(t2, c120)))));
    if (const int wide = _mm256_movemask_pd(_mm256_xor_pd(lt(absv(angle), small), all_ones()))) {
      alignas(32) double an[4], c[4], s[4];
      _mm256_store_pd(an, angle);
      _mm256_store_pd(c, ct);
      _mm256_store_pd(s, st);
      for (int k = 0; k < 4; ++k)
        if (wide >> k & 1) sincos(an[k], &s[k], &c[k]);
      ct = _mm256_load_pd(c);
      st = _mm256_load_pd(s);
    }
    const V cn = _mm256_sub_pd(_mm256_mul_pd(c_old, ct), _mm256_mul_pd(s_old, st));
    const V sn = _mm256_add_pd(_mm256_mul_pd(s_old, ct), _mm256_mul_pd(c_old, st));
    const V k = _mm256_sub_pd(three_halves, _mm256_mul_pd(half, _mm256_add_pd(_mm256_mul_pd(cn, cn), _mm256_mul_pd(sn, sn))));
    V c = _mm256_mul_pd(cn, k), s = _mm256_mul_pd(sn, k);
    // the next contact pass reads the grain from here: rows of 8
    V x_row = x, y_row = y;
    transpose(x_row, y_row, c, s);
    _mm256_storeu_pd(h, x_row);
    _mm256_storeu_pd(h + 8, y_row);
    _mm256_storeu_pd(h + 16, c);
    _mm256_storeu_pd(h + 24, s);
    V r0 = vx, r1 = vy, r2 = w, r3 = mass;
    transpose(r0, r1, r2, r3);
    _mm256_storeu_pd(h + 4, r0);
    _mm256_storeu_pd(h + 12, r1);
    _mm256_storeu_pd(h + 20, r2);
    _mm256_storeu_pd(h + 28, r3);
    // watch: the displacement since the last build, and signs of a blow-up
    const V ux = _mm256_add_pd(_mm256_loadu_pd(a.disp_x + p), dx), uy = _mm256_add_pd(_mm256_loadu_pd(a.disp_y + p), dy);
    _mm256_storeu_pd(a.disp_x + p, ux);
    _mm256_storeu_pd(a.disp_y + p, uy);
    worst = _mm256_max_pd(_mm256_add_pd(_mm256_mul_pd(ux, ux), _mm256_mul_pd(uy, uy)), worst);
    all = _mm256_add_pd(all, _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(_mm256_add_pd(vx, vy), w), x), y));
    jump = _mm256_max_pd(_mm256_sub_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
                                       _mm256_loadu_pd(a.runaway2 + p)), jump);
  }
  alignas(32) double m[4];
  _mm256_store_pd(m, worst);
  for (double v : m) worst_out = std::max(worst_out, v);
  // a non-finite value or a jump in any lane: the loop's search of the chunk decides
  const V calm = _mm256_and_pd(finite(all), le(jump, _mm256_setzero_pd()));
  if (_mm256_movemask_pd(calm) != 0xF) suspect = true;
  return p;
}

}  // namespace

template <bool kRect, bool kEnergy, bool kSum>
std::size_t avx2_grains(const GrainKernelArgs& a, std::size_t p0, std::size_t p1, double& worst, double& damped,
                        bool& suspect) {
  return grains_avx2<kRect, kEnergy, kSum>(a, p0, p1, worst, damped, suspect);
}
#define OVALLAB_GRAINS(R, E, S) \
  template std::size_t avx2_grains<R, E, S>(const GrainKernelArgs&, std::size_t, std::size_t, double&, double&, bool&);
OVALLAB_GRAINS(true, true, true)
OVALLAB_GRAINS(true, false, true)
OVALLAB_GRAINS(false, true, true)
OVALLAB_GRAINS(false, false, true)
OVALLAB_GRAINS(true, true, false)
OVALLAB_GRAINS(true, false, false)
OVALLAB_GRAINS(false, true, false)
OVALLAB_GRAINS(false, false, false)
#undef OVALLAB_GRAINS

}  // namespace ovallab::detail
