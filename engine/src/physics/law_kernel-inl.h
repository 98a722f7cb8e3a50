// What the pair pass gives a contact law and takes from it, per lane: the seam between the
// pass (pass-inl.h, never edited for a new law) and a law's kernel (its own file, laws/*.h:
// template <class L> struct LawKernel<L, TheLaw>). Per-target code, after lanes-inl.h.
#if defined(OVALLAB_PHYSICS_LAW_KERNEL_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef OVALLAB_PHYSICS_LAW_KERNEL_INL_H_
#undef OVALLAB_PHYSICS_LAW_KERNEL_INL_H_
#else
#define OVALLAB_PHYSICS_LAW_KERNEL_INL_H_
#endif

#include "physics/law_constants.h"

HWY_BEFORE_NAMESPACE();
namespace ovallab::HWY_NAMESPACE {

// A contact of the pass, per lane. The pass fills what the law asks for (its kUses* flags).
template <class L> struct ContactIn {
  using V = typename L::V;
  V overlap;        // delta > 0 where in contact (m)
  V vn, vt;         // velocity of j's contact point relative to i's, along n and t (m/s)
  V spin;           // omega_i - omega_j (rad/s): kUsesSpin
  V m_eff;          // reduced mass m_i m_j / (m_i + m_j) (kg): kUsesMass (and only when the law says so at run time)
  V r_i, r_j;       // radii of the two arcs that touch, a disk's radius (m): kUsesArcRadii
  V R_i, R_j;       // the grains' radii sqrt(a b) (a disk's radius) (m): kUsesGrainRadii
  V I_i, I_j;       // moments of inertia about the contact point, I + m |r|^2 (kg m^2): kUsesInertia
};

// What the law gives back, per lane. Energy terms are this evaluation's (J): the elastic
// energy the contact stores, and what its friction and rolling channels took (EnergyChannel).
// A viscous force's energy is the pass's or the law's to count against the mid-step velocity
// of the kick it acts in (half now, half at the next evaluation): counted with the velocity
// it was made of, half a step old, it is first-order wrong in dt.
template <class L> struct ContactOut {
  using V = typename L::V;
  V fn, ft;         // normal (>= 0) and tangential force on j along n and t = (-ny, nx) (N)
  V moment;         // the law's moment on i (on j minus it) (N m): kMoment
  V stiffness;      // normal stiffness d fn / d delta, for the servo's gain (N/m)
  V damping_force;  // the normal force the dashpot took off the spring's, clamp included (N)
  typename L::M sliding;
  V elastic, friction, rolling;
};

// The step's evaluation advances the history by the step's relative motion (kAdvance); an
// evaluation of a state that no step led to (a new engine, an edit, a tiling) holds it.
template <class L, class Law> struct LawKernel;

// The Coulomb slider of an incremental tangential spring, the laws' common part: the trial
// force ft_old - kt vt dt (held: ft_old), capped at mu fn as a clamp, not a branch (which
// contacts slide is not predictable); no friction: no tangential force.
template <class L> struct Slider {
  typename L::V ft, trial;
  typename L::M sliding;
};
template <class L, bool kAdvance>
HWY_INLINE Slider<L> coulomb_slider(bool friction, typename L::V ft_old, typename L::V kt, typename L::V vt,
                                    typename L::V dt, typename L::V mu, typename L::V fn) {
  Slider<L> s{L::zero(), L::zero(), L::none()};
  if (!friction) return s;
  s.trial = kAdvance ? ft_old - kt * vt * dt : ft_old;
  const typename L::V cap = mu * fn;
  s.sliding = L::gt(L::abs(s.trial), cap);
  s.ft = L::min(L::max(s.trial, L::neg(cap)), cap);
  return s;
}

// The normal dashpot 2 zeta sqrt(m_eff k) on a spring's force fe, the laws' other common part:
// the force it leaves (before the clamp at 0) and the servo's gain, k + c / dt: a strain step
// moves the dashpot's force by c / dt per unit of normal displacement, far more than the
// spring's k at a large zeta (0.3: 11 kn at the paper's dt).
template <class L> struct Dashpot {
  typename L::V fn, stiffness;
};
template <class L>
HWY_INLINE Dashpot<L> normal_dashpot(typename L::V fe, typename L::V k, typename L::V two_zeta, typename L::V inv_dt,
                                     const ContactIn<L>& in) {
  const typename L::V c = two_zeta * L::sqrt(in.m_eff * k);
  return {fe - c * in.vn, k + c * inv_dt};
}

}  // namespace ovallab::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // include guard toggle
