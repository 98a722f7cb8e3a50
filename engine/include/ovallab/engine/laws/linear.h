// The linear spring-slider (Cundall-Strack), the paper's law: a linear normal spring without
// tension, an incremental tangential spring kept as a scalar along the current tangent and
// capped at mu fn. Of the damping modes only the dashpot acts here (a viscous normal force
// 2 zeta sqrt(m_eff kn) vn); the local and global modes act on the grains (damping.h).
// History: the tangential force. Energy: the springs' kn delta^2 / 2 + ft^2 / (2 kt); the cap
// times the plastic slip (|ft*| - cap) / kt as friction (as Yade counts it; a frictionless
// contact releases its spring instead); the dashpot's force kn delta - fn, whose work the pass counts.
#ifndef OVALLAB_ENGINE_LAWS_LINEAR_H_
#define OVALLAB_ENGINE_LAWS_LINEAR_H_

#include <algorithm>
#include <array>

#include "ovallab/engine/law_api.h"

namespace ovallab {

struct LinearSpringSlider {
  static constexpr const char* kName = "linear";
  static constexpr const char* kDescription = "linear spring and Coulomb slider (Cundall-Strack)";
  struct Params {};  // kn_N_m, kt_N_m and friction are the material's
  static constexpr std::array<LawKey<Params>, 0> kKeys{};
  static constexpr HistorySlot kSlots[] = {{"ft", +1, "N"}};
  static constexpr unsigned kChannels = kFriction | kDashpot;
  static LawStiffness stiffness(const MaterialBase& m, const Params&, const GrainGeometry& g) {
    const double k = std::max(m.kn_N_m, m.kt_N_m), a = g.bounding_radius;
    return {m.kn_N_m, k, k * a * a};
  }
};
template <> struct LawSlot<0> { using type = LinearSpringSlider; };

}  // namespace ovallab
#endif  // OVALLAB_ENGINE_LAWS_LINEAR_H_

// ---- the kernel (compiled per lane width by the engine's kernels.cpp) ----
#if defined(OVALLAB_LAW_KERNELS)
#if defined(OVALLAB_ENGINE_LAWS_LINEAR_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef OVALLAB_ENGINE_LAWS_LINEAR_KERNEL_
#undef OVALLAB_ENGINE_LAWS_LINEAR_KERNEL_
#else
#define OVALLAB_ENGINE_LAWS_LINEAR_KERNEL_
#endif
HWY_BEFORE_NAMESPACE();
namespace ovallab::HWY_NAMESPACE {

template <class L> struct LawKernel<L, LinearSpringSlider> {
  using V = typename L::V;
  static constexpr bool kUsesMass = true, kUsesSpin = false, kUsesArcRadii = false, kUsesInertia = false;
  static constexpr bool kUsesGrainRadii = false;
  static constexpr bool kMoment = false;
  V kn, kt, mu, dt, inv_dt, half_kn, half_inv_kt, inv_kt, two_zeta, zero;
  bool friction, dashpot;

  explicit LawKernel(const LawConstants& c)
      : kn(L::set(c.material->kn_N_m)), kt(L::set(c.material->kt_N_m)), mu(L::set(c.material->friction)),
        dt(L::set(c.dt)), inv_dt(L::set(1.0 / c.dt)), half_kn(L::set(0.5 * c.material->kn_N_m)),
        half_inv_kt(L::set(0.5 * (c.material->kt_N_m > 0.0 ? 1.0 / c.material->kt_N_m : 0.0))),
        inv_kt(L::set(c.material->kt_N_m > 0.0 ? 1.0 / c.material->kt_N_m : 0.0)),
        two_zeta(L::set(2.0 * c.damping.dashpot_ratio)), zero(L::zero()), friction(c.material->friction > 0.0),
        dashpot(c.damping.dashpot_ratio > 0.0) {}
  // the reduced mass only for the dashpot: a division per contact saved otherwise
  bool uses_mass() const { return dashpot; }

  // hist[0]: the tangential force of the last evaluation (0 for a new contact), updated
  template <bool kAdvance, bool kEnergy>
  HWY_INLINE void contact(const ContactIn<L>& in, V* hist, ContactOut<L>& out) const {
    V fn = kn * in.overlap;
    out.stiffness = kn;
    if (dashpot) {
      const Dashpot<L> d = normal_dashpot<L>(fn, kn, two_zeta, inv_dt, in);
      fn = d.fn;
      out.stiffness = d.stiffness;
    }
    out.fn = L::select(L::gt(fn, zero), fn, zero);
    const V ft_old = hist[0];
    const Slider<L> slid = coulomb_slider<L, kAdvance>(friction, ft_old, kt, in.vt, dt, mu, out.fn);
    const V ft = slid.ft, trial = slid.trial;
    out.sliding = slid.sliding;
    out.ft = ft;
    hist[0] = ft;
    if constexpr (kEnergy) {
      out.elastic = half_kn * in.overlap * in.overlap + ft * ft * half_inv_kt;
      const V held = L::abs(ft);
      out.friction = friction ? L::max(zero, L::abs(trial) - held) * held * inv_kt : ft_old * ft_old * half_inv_kt;
      out.rolling = zero;
    }
    out.damping_force = dashpot ? kn * in.overlap - out.fn : zero;
  }
  // a contact that opens: its tangential spring is released (stored: the history as kept)
  HWY_INLINE void released(const ContactIn<L>&, const V* stored, ContactOut<L>& out) const {
    out.friction = stored[0] * stored[0] * half_inv_kt;
    out.rolling = zero;
  }
};

}  // namespace ovallab::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif  // toggle
#endif  // OVALLAB_LAW_KERNELS
