// Hertz-Mindlin, as LAMMPS's `pair granular hertz/material E eta nu tangential mindlin_rescale`:
// a normal force (4/3) E* sqrt(R*) delta^(3/2) from Young's modulus E and Poisson's ratio nu
// (E* = E / (2 (1 - nu^2)) for two grains of one material, R* = R_i R_j / (R_i + R_j) from each
// grain's radius sqrt(a b), the disk of the same area for an ellipse; LAMMPS takes the
// particles' radii too. The radii of the arcs that touch would make an oval's flat side stiffer,
// but the force would jump where its arcs meet, and a frictionless packing without damping
// lost 1.2 % of its energy in 10^4 steps at AR 1.43 (under 1e-4 with sqrt(a b), a test));
// Mindlin's tangential stiffness 8 G* a growing with the contact radius
// a = sqrt(R* delta) (G* = E / (4 (2 - nu) (1 + nu))), an incremental tangential force capped
// at mu fn, rescaled by a / a_old as the contact unloads (a shrinking contact cannot hold the
// force it held: without it the spring would give back energy it never stored). The 3D
// sphere's formulas on a 2D grain of thickness t, as DEM codes use them for disks.
//
// Damping: with damping = "dashpot" a viscoelastic normal force 2 zeta sqrt(m_eff kn) vn on the
// current normal stiffness kn = 2 E* a (Tsuji et al. 1992's form: the restitution depends on
// zeta alone). History: the tangential force and the contact radius of the last evaluation.
// Energy: (2/5) fn delta + ft^2 / (2 kt) stored; the cap times the plastic slip, the spring
// energy a change of the contact's radius lets go and released springs as friction; the
// dashpot's force fe - fn, whose work the pass counts.
//
// Defaults: E = 3.2e12 Pa, nu = 0.2 give the linear law's mean overlap (kn = 1e8 N/m) at the
// paper's 100 kPa on the quick scene (docs/engine.md, measured): contacts this small on a grain
// of unit thickness carry p d t; quartz (E = 95 GPa, nu = 0.08) would let them overlap about ten
// times as much.
#ifndef OVALLAB_ENGINE_LAWS_HERTZ_MINDLIN_H_
#define OVALLAB_ENGINE_LAWS_HERTZ_MINDLIN_H_

#include <algorithm>
#include <cmath>

#include "ovallab/engine/law_api.h"

namespace ovallab {

struct HertzMindlin {
  static constexpr const char* kName = "hertz_mindlin";
  static constexpr const char* kDescription =
      "Hertz normal force and Mindlin tangential stiffness from E and nu, Coulomb cap (LAMMPS hertz/material, mindlin_rescale)";
  struct Params {
    double youngs_modulus_Pa = 3.2e12;  // E
    double poisson_ratio = 0.2;        // nu
    // the overlap, over the grain's half-width, whose stiffness sets the critical step
    double critical_overlap = 0.01;
  };
  static constexpr LawKey<Params> kKeys[] = {
      {"youngs_modulus_Pa", &Params::youngs_modulus_Pa, 1e3, 1e13, "Pa",
       "hertz_mindlin: Young's modulus E of the grains (normal force 4/3 E* sqrt(R*) delta^1.5)"},
      {"poisson_ratio", &Params::poisson_ratio, 0.0, 0.49, "", "hertz_mindlin: Poisson's ratio nu"},
      {"critical_overlap", &Params::critical_overlap, 1e-6, 0.5, "",
       "hertz_mindlin: the overlap, over the grain's half-width a, whose stiffness sets the critical step"},
  };
  static constexpr HistorySlot kSlots[] = {{"ft", +1, "N"}, {"a", +1, "m"}};
  static constexpr unsigned kChannels = kFriction | kDashpot;

  static double e_star(const Params& p) { return p.youngs_modulus_Pa / (2.0 * (1.0 - p.poisson_ratio * p.poisson_ratio)); }
  static double g_star(const Params& p) {
    return p.youngs_modulus_Pa / (4.0 * (2.0 - p.poisson_ratio) * (1.0 + p.poisson_ratio));
  }
  // a grain's radius for R*: sqrt(a b) (the side arc's centre sits at b - R)
  static double grain_radius(const GrainGeometry& g) { return std::sqrt(g.bounding_radius * (g.offset[1] + g.radius[1])); }
  // at an overlap of critical_overlap a against a grain of its own size (R* = R / 2)
  static LawStiffness stiffness(const MaterialBase&, const Params& p, const GrainGeometry& g) {
    const double a = g.bounding_radius;
    const double contact_radius = std::sqrt(0.5 * grain_radius(g) * p.critical_overlap * a);
    const double kn = 2.0 * e_star(p) * contact_radius, kt = 8.0 * g_star(p) * contact_radius;
    const double k = std::max(kn, kt);
    return {kn, k, k * a * a};
  }
};
template <> struct LawSlot<2> { using type = HertzMindlin; };

}  // namespace ovallab
#endif  // OVALLAB_ENGINE_LAWS_HERTZ_MINDLIN_H_

// ---- the kernel ----
#if defined(OVALLAB_LAW_KERNELS)
#if defined(OVALLAB_ENGINE_LAWS_HERTZ_MINDLIN_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef OVALLAB_ENGINE_LAWS_HERTZ_MINDLIN_KERNEL_
#undef OVALLAB_ENGINE_LAWS_HERTZ_MINDLIN_KERNEL_
#else
#define OVALLAB_ENGINE_LAWS_HERTZ_MINDLIN_KERNEL_
#endif
HWY_BEFORE_NAMESPACE();
namespace ovallab::HWY_NAMESPACE {

template <class L> struct LawKernel<L, HertzMindlin> {
  using V = typename L::V;
  static constexpr bool kUsesMass = true, kUsesSpin = false, kUsesArcRadii = false, kUsesInertia = false;
  static constexpr bool kUsesGrainRadii = true;
  static constexpr bool kMoment = false;
  V four_thirds_e, two_e, eight_g, mu, dt, inv_dt, two_zeta, two_fifths, half, zero;
  bool friction, dashpot;

  explicit LawKernel(const LawConstants& c)
      : four_thirds_e(L::set(4.0 / 3.0 * HertzMindlin::e_star(*static_cast<const HertzMindlin::Params*>(c.params)))),
        two_e(L::set(2.0 * HertzMindlin::e_star(*static_cast<const HertzMindlin::Params*>(c.params)))),
        eight_g(L::set(8.0 * HertzMindlin::g_star(*static_cast<const HertzMindlin::Params*>(c.params)))),
        mu(L::set(c.material->friction)), dt(L::set(c.dt)), inv_dt(L::set(1.0 / c.dt)), two_zeta(L::set(2.0 * c.damping.dashpot_ratio)),
        two_fifths(L::set(0.4)), half(L::set(0.5)), zero(L::zero()), friction(c.material->friction > 0.0),
        dashpot(c.damping.dashpot_ratio > 0.0) {}
  bool uses_mass() const { return dashpot; }

  // the spring energy ft^2 / (2 kt), 0 for a contact of no area
  HWY_INLINE V spring_energy(V ft, V kt) const { return L::zero_unless(L::gt(kt, zero), half * ft * ft / kt); }
  // 1 / kt, 0 for a contact of no area: the energy terms share it (a division costs as much as
  // the rest of a term)
  HWY_INLINE V compliance(V kt) const { return L::zero_unless(L::gt(kt, zero), L::set(1.0) / kt); }

  // hist[0]: the tangential force, hist[1]: the contact radius of the last evaluation
  template <bool kAdvance, bool kEnergy>
  HWY_INLINE void contact(const ContactIn<L>& in, V* hist, ContactOut<L>& out) const {
    const V delta = L::max(in.overlap, zero);
    const V R = in.R_i * in.R_j / (in.R_i + in.R_j);
    const V a = L::sqrt(R * delta);
    const V fe = four_thirds_e * a * delta;  // (4/3) E* sqrt(R*) delta^(3/2)
    const V kn = two_e * a;                   // d fe / d delta
    V fn = fe;
    out.stiffness = kn;
    if (dashpot) {
      const Dashpot<L> d = normal_dashpot<L>(fe, kn, two_zeta, inv_dt, in);
      fn = d.fn;
      out.stiffness = d.stiffness;
    }
    out.fn = L::select(L::gt(fn, zero), fn, zero);
    const V kt = eight_g * a, a_old = hist[1], kt_old = eight_g * a_old;
    // a contact that shrinks scales its tangential force with its radius
    const auto shrinks = L::lt(a, a_old);
    const V ft_stored = hist[0];
    const V ft_old = L::select(shrinks, ft_stored * (a / a_old), ft_stored);
    const Slider<L> slid = coulomb_slider<L, kAdvance>(friction, ft_old, kt, in.vt, dt, mu, out.fn);
    const V ft = slid.ft, trial = slid.trial;
    out.sliding = slid.sliding;
    out.ft = ft;
    hist[0] = ft;
    hist[1] = a;
    out.moment = zero;
    if constexpr (kEnergy) {
      const V ct = compliance(kt), ct_old = compliance(kt_old);
      out.elastic = two_fifths * fe * delta + half * ft * ft * ct;
      // what the contact's change of radius lets go before this step's increment: the spring's
      // energy ft^2 / (2 kt) with the last radius less with this one. A shrinking contact scales
      // its force with a (so its energy with a); a growing one stiffens with the force held (its
      // energy falls as 1 / a): Mindlin-Deresiewicz's microslip, counted as friction. Without it
      // the budget of the quick scene missed 1.1 % of the energy put in
      const V let_go = half * ft_stored * ft_stored * ct_old - half * ft_old * ft_old * ct;
      const V held = L::abs(ft);
      const V slip = friction ? L::max(zero, L::abs(trial) - held) * held * ct : half * ft_old * ft_old * ct;
      out.friction = slip + let_go;
      out.rolling = zero;
    }
    out.damping_force = dashpot ? fe - out.fn : zero;
  }
  // a contact that opens releases its tangential spring
  HWY_INLINE void released(const ContactIn<L>&, const V* stored, ContactOut<L>& out) const {
    out.friction = spring_energy(stored[0], eight_g * stored[1]);
    out.rolling = zero;
  }
};

}  // namespace ovallab::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif  // toggle
#endif  // OVALLAB_LAW_KERNELS
