// Damping: the paper's "damping coefficient 0.05" has three standard readings, and each lives
// here with its scene name, its per-grain or per-contact term and its energy loss. A new mode
// is an enum value, a row of kDampingModes and its term below.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <string_view>

namespace ovallab {

enum class DampingMode {
  None,
  Local,    // Cundall non-viscous: F -= alpha |F| sign(v), per component, on force and torque
  Dashpot,  // viscous normal dashpot at each contact, damping ratio zeta
  Global,   // mass-proportional: F -= c m v with c = 2 zeta sqrt(kn / m_mean)
};

struct DampingModeInfo {
  DampingMode mode;
  const char* name;         // in scene files
  const char* description;  // for ovallab info and the docs
};

inline constexpr DampingModeInfo kDampingModes[] = {
    {DampingMode::Local, "local", "local (Cundall), alpha on force and torque"},
    {DampingMode::Dashpot, "dashpot", "contact dashpot, damping ratio zeta"},
    {DampingMode::Global, "global", "global (mass-proportional), ratio zeta"},
    {DampingMode::None, "none", "none"},
};

inline const DampingModeInfo& damping_info(DampingMode m) {
  for (const auto& d : kDampingModes)
    if (d.mode == m) return d;
  return kDampingModes[0];
}
inline const char* damping_name(DampingMode m) { return damping_info(m).name; }
inline std::optional<DampingMode> damping_from_name(std::string_view name) {
  for (const auto& d : kDampingModes)
    if (name == d.name) return d.mode;
  return std::nullopt;
}

// The damping of a run, resolved into the terms the force loop and the grain pass apply.
struct DampingTerms {
  double local_alpha = 0;    // Local: alpha
  double dashpot_ratio = 0;  // Dashpot: zeta
  double global_rate = 0;    // Global: c (1/s)

  // mean_mass: the mean grain mass (kg), kn: the normal stiffness (N/m)
  static DampingTerms of(DampingMode mode, double coefficient, double kn, double mean_mass) {
    DampingTerms t;
    if (mode == DampingMode::Local) t.local_alpha = coefficient;
    if (mode == DampingMode::Dashpot) t.dashpot_ratio = coefficient;
    if (mode == DampingMode::Global) t.global_rate = 2.0 * coefficient * std::sqrt(kn / mean_mass);
    return t;
  }
};

namespace damping {

// branch-free: velocities change sign at random from grain to grain
inline double sign(double v) { return static_cast<double>((v > 0.0) - (v < 0.0)); }

// Local: the force component f opposed with its own magnitude, against the velocity v
inline double local(double f, double v, double alpha) { return f - alpha * std::fabs(f) * sign(v); }

// Dashpot: the viscous normal force 2 zeta sqrt(m_eff kn) vn (vn > 0 separating), subtracted
// from the spring's kn delta
inline double dashpot(double zeta, double m_eff, double kn, double vn) {
  return 2.0 * zeta * std::sqrt(m_eff * kn) * vn;
}

}  // namespace damping
}  // namespace ovallab
