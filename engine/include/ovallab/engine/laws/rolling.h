// The linear spring-slider with rolling resistance, the elastic-plastic spring-dashpot model
// (Iwashita & Oda 1998; Jiang et al. 2005; Ai et al. 2011, "type C", as LIGGGHTS' epsd2): a
// rolling spring of stiffness kr = 2.25 kn mu_r^2 R_r^2 on the relative rotation of the grains,
// its moment capped at mu_r R_r fn (then it rolls plastically), with a viscous rolling dashpot
// eta_r 2 sqrt(I_r kr) while it is elastic (none in full mobilisation, Ai's f = 0).
// R_r = R_i R_j / (R_i + R_j) from the radii of the two arcs that touch (a disk's radius);
// I_r = 1 / (1 / (I_i + m_i r_i^2) + 1 / (I_j + m_j r_j^2)) with r the distance from each centre
// to the contact point. Rolling resistance acts where friction does: a frictionless stage (a
// preparation) keeps no rolling spring and releases what it held. The couples do not enter
// the Love-Weber stress. History: the tangential force, the rolling spring's moment on i and the
// rolling dashpot's (its work is counted against the mid-step spin: half with the moment's own
// evaluation, half at the next). Energy: the rolling spring's mr^2 / (2 kr) is stored; the cap
// times the plastic rotation, the dashpot and released springs go to rolling_J.
#ifndef OVALLAB_ENGINE_LAWS_ROLLING_H_
#define OVALLAB_ENGINE_LAWS_ROLLING_H_

#include "ovallab/engine/laws/linear.h"

namespace ovallab {

struct RollingResistance {
  static constexpr const char* kName = "rolling";
  static constexpr const char* kDescription =
      "linear spring-slider with elastic-plastic rolling resistance and rolling damping (Ai et al. 2011, type C)";
  struct Params {
    double rolling_friction = 0.0;  // mu_r (dimensionless: the moment cap over R_r fn)
    double rolling_damping = 0.0;   // eta_r, of the critical rolling damping
  };
  static constexpr LawKey<Params> kKeys[] = {
      {"rolling_friction", &Params::rolling_friction, 0.0, 1.0, "",
       "rolling law: mu_r, the rolling moment's cap over R_r fn (rolling stiffness 2.25 kn mu_r^2 R_r^2)"},
      {"rolling_damping", &Params::rolling_damping, 0.0, 1.0, "",
       "rolling law: eta_r, the rolling dashpot as a fraction of its critical damping"},
  };
  static constexpr HistorySlot kSlots[] = {{"ft", +1, "N"}, {"mr", -1, "N m"}, {"md", -1, "N m"}};
  static constexpr unsigned kChannels = kFriction | kDashpot | kRolling;
  // the rolling spring at the tip of a grain of bounding radius a (R_r <= a) shortens the
  // rotation's critical step: k a^2 + 2.25 kn mu_r^2 a^2
  static LawStiffness stiffness(const MaterialBase& m, const Params& p, const GrainGeometry& g) {
    LawStiffness s = LinearSpringSlider::stiffness(m, {}, g);
    const double a = g.bounding_radius;
    s.rotation_N_m_rad += 2.25 * m.kn_N_m * p.rolling_friction * p.rolling_friction * a * a;
    return s;
  }
};
template <> struct LawSlot<1> { using type = RollingResistance; };

}  // namespace ovallab
#endif  // OVALLAB_ENGINE_LAWS_ROLLING_H_

// ---- the kernel ----
#if defined(OVALLAB_LAW_KERNELS)
#if defined(OVALLAB_ENGINE_LAWS_ROLLING_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef OVALLAB_ENGINE_LAWS_ROLLING_KERNEL_
#undef OVALLAB_ENGINE_LAWS_ROLLING_KERNEL_
#else
#define OVALLAB_ENGINE_LAWS_ROLLING_KERNEL_
#endif
HWY_BEFORE_NAMESPACE();
namespace ovallab::HWY_NAMESPACE {

template <class L> struct LawKernel<L, RollingResistance> {
  using V = typename L::V;
  using Linear = LawKernel<L, LinearSpringSlider>;
  static constexpr bool kUsesMass = true, kUsesSpin = true, kUsesArcRadii = true, kUsesInertia = true;
  static constexpr bool kUsesGrainRadii = false;
  static constexpr bool kMoment = true;
  Linear linear;
  V c225kn, mu_r, neg_2eta, dt, half, zero;
  bool friction, damped;

  explicit LawKernel(const LawConstants& c)
      : linear(c), c225kn(L::set(2.25 * c.material->kn_N_m)),
        mu_r(L::set(static_cast<const RollingResistance::Params*>(c.params)->rolling_friction)),
        neg_2eta(L::set(-static_cast<const RollingResistance::Params*>(c.params)->rolling_damping * 2.0)),
        dt(L::set(c.dt)), half(L::set(0.5)), zero(L::zero()), friction(c.material->friction > 0.0),
        damped(static_cast<const RollingResistance::Params*>(c.params)->rolling_damping > 0.0) {}
  bool uses_mass() const { return linear.uses_mass(); }

  HWY_INLINE V rolling_radius(const ContactIn<L>& in) const { return in.r_i * in.r_j / (in.r_i + in.r_j); }
  HWY_INLINE V stiffness(V R_r) const { return c225kn * mu_r * mu_r * R_r * R_r; }

  // the rolling dashpot's moment md of the last evaluation acted in the kick since: the other half
  // of its work, against this evaluation's spin (omega_i - omega_j, the kick's new one)
  HWY_INLINE V dashpot_rest(const ContactIn<L>& in, V md) const { return L::neg(half * dt * in.spin * md); }

  // hist[0]: the tangential force, hist[1]: the rolling spring's moment on i, hist[2]: the rolling
  // dashpot's moment on i
  template <bool kAdvance, bool kEnergy>
  HWY_INLINE void contact(const ContactIn<L>& in, V* hist, ContactOut<L>& out) const {
    linear.template contact<kAdvance, kEnergy>(in, hist, out);
    const V R_r = rolling_radius(in);
    const V kr = stiffness(R_r);
    const V mr = hist[1], md_old = hist[2];
    const auto stiff = L::gt(kr, zero);
    if (!friction) {
      // no rolling spring where there is no tangential one: what it held is released
      if constexpr (kEnergy) out.rolling = L::zero_unless(stiff, half * mr * mr / kr) + dashpot_rest(in, md_old);
      hist[1] = zero;
      hist[2] = zero;
      out.moment = zero;
      return;
    }
    const V dtheta = in.spin * dt;  // this step's relative rotation (held: the one it would be)
    const V trial = kAdvance ? mr - kr * dtheta : mr;
    const V cap = mu_r * R_r * out.fn;
    // elastic below the cap; a held spring at its cap stays plastic (it was)
    const auto elastic = kAdvance ? L::le(L::abs(trial), cap) : L::lt(L::abs(trial), cap);
    const V held = L::select(elastic, trial, L::select(L::gt(trial, zero), cap, L::neg(cap)));
    // viscous while elastic (a velocity's moment, so a held evaluation has it too); in full
    // mobilisation the moment is the cap alone
    // (no square root for an undamped spring: the default)
    V damping = zero;
    if (damped) {
      const V I_r = in.I_i * in.I_j / (in.I_i + in.I_j);
      damping = L::zero_unless(elastic, neg_2eta * L::sqrt(I_r * kr) * (dtheta / dt));
    }
    const V m_new = L::zero_unless(stiff, held), md = L::zero_unless(stiff, damping);
    hist[1] = m_new;
    hist[2] = md;
    out.moment = L::zero_unless(stiff, m_new + damping);
    if constexpr (kEnergy) {
      // the plastic rotation's work, and the dashpot's against the mid-step spin
      const V cr = L::zero_unless(stiff, L::set(1.0) / kr);  // the compliance both terms share
      const V plastic = L::zero_unless(L::not_(elastic), (L::abs(trial) - cap) * cap * cr);
      out.rolling = plastic + dashpot_rest(in, md_old) + dashpot_rest(in, md);
      out.elastic = out.elastic + half * m_new * m_new * cr;
    }
  }
  // a contact that opens releases both springs
  HWY_INLINE void released(const ContactIn<L>& in, const V* stored, ContactOut<L>& out) const {
    linear.released(in, stored, out);
    const V kr = stiffness(rolling_radius(in));
    out.rolling = L::zero_unless(L::gt(kr, zero), half * stored[1] * stored[1] / kr) + dashpot_rest(in, stored[2]);
  }
};

}  // namespace ovallab::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif  // toggle
#endif  // OVALLAB_LAW_KERNELS
