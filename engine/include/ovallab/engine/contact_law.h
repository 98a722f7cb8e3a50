// The contact law as a seam. A law is a small struct of its parameters with inline member
// functions, and a compile-time policy of the contact pass (Simulation::contact_pass_with<Law>),
// so that the pair loop makes no virtual call. A law owns:
// - its force: the normal and tangential forces (`force`) and, for a law with a rolling
//   spring, the moment between the grains (`rolling_moment`);
// - its history: the springs it keeps per pair (kSprings: the tangential force, then its own),
//   carried across neighbour rebuilds and written in checkpoints;
// - its stored and dissipated energy, for the budget (`account`, `released`);
// - its stiffness, for the critical step (`translation_stiffness`, `rotation_stiffness`) and
//   the servo's gain (`normal_stiffness`);
// - its keys, in [material] (schema.cpp): `contact_law` names it, then its parameters.
// As LAMMPS GRANULAR's sub-models (granular_model.h, gran_sub_mod_rolling.cpp), each declares
// its history size and computes its own force and moment. A new law is a struct here, a row of
// kContactLaws and a case in Simulation::contact_pass.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>

#include "ovallab/engine/damping.h"

namespace ovallab {

enum class ContactLawKind { LinearSpringSlider, RollingResistance };

struct ContactLawInfo {
  ContactLawKind kind;
  const char* name;         // in scene files
  const char* description;  // for ovallab info and the docs
};

inline constexpr ContactLawInfo kContactLaws[] = {
    {ContactLawKind::LinearSpringSlider, "linear", "linear spring and Coulomb slider (Cundall-Strack)"},
    {ContactLawKind::RollingResistance, "rolling",
     "linear spring-slider with elastic-plastic rolling resistance and rolling damping (Ai et al. 2011, type C)"},
};

inline const ContactLawInfo& contact_law_info(ContactLawKind k) {
  for (const auto& l : kContactLaws)
    if (l.kind == k) return l;
  return kContactLaws[0];
}
inline std::optional<ContactLawKind> contact_law_from_name(std::string_view name) {
  for (const auto& l : kContactLaws)
    if (name == l.name) return l.kind;
  return std::nullopt;
}

// What a contact pass accumulates for the energy budget (J)
struct ContactEnergy {
  double elastic = 0, friction = 0, dashpot = 0, rolling = 0;
};

struct ContactForce {
  double fn = 0;  // normal force on B, >= 0 (N)
  double ft = 0;  // tangential force on B along t = (-ny, nx) (N)
  double ft_trial = 0;  // the tangential spring's force before the Coulomb cap (N)
  bool sliding = false;
};

// Cundall-Strack: linear normal spring (no tension), incremental tangential spring along the
// current tangent, capped at mu fn. Of the damping modes only the dashpot acts here (the local
// and global modes act on the grains, see damping.h).
struct LinearSpringSlider {
  static constexpr int kSprings = 1;  // the tangential force
  static constexpr bool kRolling = false;
  double kn = 1e8;           // normal stiffness (N/m)
  double kt = 1e8;           // tangential stiffness (N/m)
  double friction = 0.5;     // Coulomb coefficient mu
  double dashpot_ratio = 0;  // normal viscous damping ratio zeta (0 = none)
  // the energy of a tangential spring is ft^2 / (2 kt)
  double inv_kt() const { return kt > 0.0 ? 1.0 / kt : 0.0; }

  double normal_stiffness() const { return kn; }
  double translation_stiffness() const { return std::max(kn, kt); }
  // against a contact force at the tip of a grain of bounding radius a (N m / rad)
  double rotation_stiffness(double a) const { return std::max(kn, kt) * a * a; }

  // vn, vt: relative velocity of B's material point with respect to A's along n and t;
  // m_eff: reduced mass (for the dashpot)
  ContactForce force(double overlap, double vn, double vt, double ft_old, double m_eff, double dt) const {
    ContactForce f;
    double fn = kn * overlap;
    if (dashpot_ratio > 0.0) fn -= damping::dashpot(dashpot_ratio, m_eff, kn, vn);
    f.fn = fn > 0.0 ? fn : 0.0;
    if (friction > 0.0) {
      const double ft = ft_old - kt * vt * dt;
      f.ft_trial = ft;
      const double cap = friction * f.fn;
      // the cap as a clamp, not a branch: which contacts slide is not predictable
      f.sliding = std::fabs(ft) > cap;
      f.ft = std::min(std::max(ft, -cap), cap);
    }
    return f;
  }
  // what the springs hold; the cap's force times the plastic slip (|ft*| - cap) / kt, as Yade
  // counts it (a frictionless law releases the spring instead); the dashpot's share
  void account(ContactEnergy& e, double overlap, const ContactForce& f, double ft_old, double vn, double dt,
               double half_inv_kt, double inv_kt) const {
    e.elastic += 0.5 * kn * overlap * overlap + f.ft * f.ft * half_inv_kt;
    const double cap = std::fabs(f.ft);
    e.friction += friction > 0.0 ? std::max(0.0, std::fabs(f.ft_trial) - cap) * cap * inv_kt : ft_old * ft_old * half_inv_kt;
    if (dashpot_ratio > 0.0) e.dashpot += (kn * overlap - f.fn) * vn * dt;
  }
  // a contact that opens: its tangential spring is released
  void released(ContactEnergy& e, double ft, double half_inv_kt) const { e.friction += ft * ft * half_inv_kt; }
};

// The linear spring-slider with rolling resistance, the elastic-plastic spring-dashpot model
// (Iwashita & Oda 1998; Jiang et al. 2005; Ai et al. 2011, "type C", as LIGGGHTS' epsd2): a
// rolling spring of stiffness kr = 2.25 kn mu_r^2 R_r^2 on the relative rotation of the grains,
// its moment capped at mu_r R_r fn (then it rolls plastically), with a viscous rolling dashpot
// eta_r 2 sqrt(I_r kr) while it is elastic. R_r = R_i R_j / (R_i + R_j) from the radii of the
// two arcs that touch (a disk's radius); I_r = 1 / (1 / (I_i + m_i r_i^2) + 1 / (I_j + m_j r_j^2))
// with r the distance from each centre to the contact point.
struct RollingResistance : LinearSpringSlider {
  static constexpr int kSprings = 2;  // the tangential force and the rolling moment
  static constexpr bool kRolling = true;
  double rolling_friction = 0.0;  // mu_r (dimensionless: the moment cap over R_r fn)
  double rolling_damping = 0.0;   // eta_r, of the critical rolling damping

  double rolling_stiffness(double R_r) const { return 2.25 * kn * rolling_friction * rolling_friction * R_r * R_r; }
  // the rolling spring at the tip of a grain of bounding radius a: R_r <= a
  double rotation_stiffness(double a) const { return LinearSpringSlider::rotation_stiffness(a) + rolling_stiffness(a); }

  // The moment on grain i (on j: minus it) after this step's relative rotation
  // dtheta = (omega_i - omega_j) dt; mr: the rolling spring's moment on i, updated.
  // Rolling resistance acts where friction does: a frictionless stage (a preparation) keeps
  // no rolling spring, as it keeps no tangential one, and releases what it held.
  double rolling_moment(double fn, double dtheta, double dt, double R_r, double I_r, double& mr, ContactEnergy& e) const {
    const double kr = rolling_stiffness(R_r);
    if (!(kr > 0.0) || !(friction > 0.0)) {
      if (kr > 0.0) e.rolling += 0.5 * mr * mr / kr;
      mr = 0.0;
      return 0.0;
    }
    const double trial = mr - kr * dtheta;
    const double cap = rolling_friction * R_r * fn;
    double damping = 0.0;
    if (std::fabs(trial) <= cap) {
      mr = trial;
      // viscous while elastic; in full mobilisation the moment is the cap alone (Ai's f = 0)
      damping = -rolling_damping * 2.0 * std::sqrt(I_r * kr) * (dtheta / dt);
      e.rolling += -damping * dtheta;
    } else {
      mr = trial > 0.0 ? cap : -cap;
      e.rolling += (std::fabs(trial) - cap) * cap / kr;  // the cap times the plastic rotation
    }
    e.elastic += 0.5 * mr * mr / kr;
    return mr + damping;
  }
  // a contact that opens releases its rolling spring too
  void released_rolling(ContactEnergy& e, double mr, double R_r) const {
    const double kr = rolling_stiffness(R_r);
    if (kr > 0.0) e.rolling += 0.5 * mr * mr / kr;
  }
};

// The law of a material, of either kind (the contact pass takes the one it names).
struct ContactLawParams {
  ContactLawKind kind = ContactLawKind::LinearSpringSlider;
  RollingResistance law;  // every law's parameters: the rolling law extends the linear one
};

}  // namespace ovallab
