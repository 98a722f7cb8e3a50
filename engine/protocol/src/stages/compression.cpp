#include "ovallab/protocol/stages/compression.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "ovallab/engine/error.h"
#include "ovallab/protocol/stage_keys.h"

namespace ovallab {
namespace {
// e rises by about 0.7 per unit of preparation friction near 0 (measured on the paper's three
// samples: 0.68 for AR 1.43, 0.71 for AR 1.67), and the paper's samples need 0.004 to 0.008:
// the first trial is at 0.005 above the stage's friction, since a frictionless trial is the
// slowest of all (1.8e5 steps against 7e4 for AR 1.43: a frictionless packing creeps)
constexpr double kVoidRatioPerFriction = 0.7;
constexpr double kFirstPreparationFriction = 0.005;

// the friction at which the chord through (mu_lo, e_lo) and (mu_hi, e_hi) meets the target
double secant(double mu_lo, double e_lo, double mu_hi, double e_hi, double target) {
  if (!(e_hi > e_lo)) return 0.5 * (mu_lo + mu_hi);
  const double t = std::clamp((target - e_lo) / (e_hi - e_lo), 0.02, 0.98);
  return mu_lo + t * (mu_hi - mu_lo);
}
}  // namespace

void CompressionStage::keys(schema::KindKeys<CompressionStage>& k) {
  using C = CompressionStage;
  k.number("pressures_Pa", &C::pressures_Pa, 1.0, 1e9, "Pa", "servo targets, in turn");
  k.number("friction", &C::friction, 0.0, 10.0, "", "Coulomb friction while compressing");
  k.number("stress_tolerance", &C::stress_tolerance, 1e-6, 0.5, "", "equilibrium: relative error of sxx and syy");
  k.number("unbalanced_tolerance", &C::unbalanced_tolerance, 1e-6, 1.0, "", "equilibrium: unbalanced-force ratio");
  k.text("equilibrium", &C::equilibrium, {"each", "last"}, "wait for equilibrium at each pressure, or only at the last one");
  k.number("max_strain_increment", &C::max_strain_increment, 1e-9, 1e-3, "", "servo cap per step");
  k.number("gas_strain_increment", &C::gas_strain_increment, 0.0, 1e-3, "",
           "servo cap in a gas: Z < 1, or the stress below 1 % of the target (0: max_strain_increment)");
  k.number("gas_damping_coefficient", &C::gas_damping_coefficient, -1.0, 0.99, "",
           "damping coefficient in a gas (< 0: the stage's)");
  k.number("servo_gain", &C::servo_gain, 1e-3, 1.0, "", "beta: stress error closed per step");
  k.integer("max_steps", &C::max_steps, 1, std::int64_t{1} << 40, "steps per pressure; reaching it is an error");
  k.number("target_void_ratio", &C::target_void_ratio, 0.0, 10.0, "",
           "first stage only: e reached by a preparation friction (0: off)");
  k.number("void_ratio_tolerance", &C::void_ratio_tolerance, 1e-6, 1.0, "", "of the target");
  k.number("max_preparation_friction", &C::max_preparation_friction, 1e-3, 10.0, "", "the loose end of the search");
  k.integer("max_trials", &C::max_trials, 2, 100, "preparation trials at the most");
  k.text("restart", &C::restart, {"first_contact", "network"},
         "a trial restarts before the first contact (exact) or before the contact network forms");
  k.text("unreachable", &C::unreachable, {"stop", "closest"},
         "a target out of reach stops the run, or takes the closest packing (say, frictionless)");
}

double CompressionStage::level_pressure(const State& s) const {
  return pressures_Pa[std::min<std::size_t>(static_cast<std::size_t>(s.level), pressures_Pa.size() - 1)];
}

std::string CompressionStage::label(const std::string& name, const ProtocolCommon&, const State& s) const {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%s %g kPa", name.c_str(), level_pressure(s) / 1e3);
  return buf;
}

std::string CompressionStage::check_state(const ProtocolCommon&, const State& s) const {
  if (s.level < 0 || s.trial < 0) return "a negative or impossible index";
  if (s.level >= static_cast<std::int32_t>(pressures_Pa.size()))
    return "pressure " + std::to_string(s.level + 1) + " of a stage with " + std::to_string(pressures_Pa.size());
  return {};
}

std::string CompressionStage::describe(const std::string& name) const {
  std::ostringstream o;
  o << name << ": servo to";
  for (double p : pressures_Pa) o << ' ' << p / 1e3;
  o << " kPa, friction " << friction << (friction == 0 ? " (no tangential history carried)" : "");
  return o.str();
}

double CompressionStage::peak_mean_stress_Pa() const {
  double p = 0.0;
  for (double v : pressures_Pa) p = std::max(p, v);
  return p;
}

std::vector<StagePlot> CompressionStage::plots(const ProtocolCommon&, const State& s) const {
  // a preparation reads as p, e and Z against the step, and e against log p, with the target
  // void ratio and the trials so far
  StagePlot p{"mean stress", "step", "p_kPa"}, e{"void ratio", "step", "void_ratio"}, z{"coordination", "step", "Z"};
  StagePlot ep{"compression curve", "p_kPa", "void_ratio"};
  ep.log_x = true;
  for (double P : pressures_Pa) p.levels.push_back({P / 1e3, false, ""});
  if (target_void_ratio > 0) {
    e.levels.push_back({target_void_ratio, false, "target"});
    ep.levels.push_back({target_void_ratio, false, "target"});
    char label[48];
    for (int k = 0; k < std::min(s.trial, State::kMarked); ++k) {
      std::snprintf(label, sizeof label, "trial %d, mu %.4f", k + 1, s.trial_mu[k]);
      ep.marks.push_back({pressures_Pa.back() / 1e3, s.trial_e[k], label});
    }
  }
  return {p, e, z, ep};
}

bool CompressionStage::gas_now(const StageRun& run, const State& s) const {
  if (!(gas_strain_increment > max_strain_increment) && gas_damping_coefficient < 0) return false;
  const double P = level_pressure(s);
  // a gas: fewer contacts than one per grain, or a stress below 1 % of the target
  const double Z = 2.0 * static_cast<double>(run.sim.stress().n_contacts) / static_cast<double>(run.sim.particles().size());
  return Z < 1.0 || mean_stress_p(run.sim.stress().sigma) < 0.01 * P;
}

void CompressionStage::apply_level(StageRun& run, const State& s) const {
  const double P = pressures_Pa[static_cast<std::size_t>(s.level)];
  const double cap = s.gas && gas_strain_increment > max_strain_increment ? gas_strain_increment : max_strain_increment;
  BoundaryControl bc;
  bc.x = AxisControl::stress(P, cap, servo_gain);
  bc.y = AxisControl::stress(P, cap, servo_gain);
  run.sim.set_control(bc);
}

void CompressionStage::begin(StageRun& run, State& s) const {
  s.trial_friction = target_void_ratio > 0 ? std::min(max_preparation_friction, friction + kFirstPreparationFriction) : friction;
  s.level_start_step = run.sim.step_count();
}

void CompressionStage::apply(StageRun& run, State& s) const {
  s.gas = gas_now(run, s);  // from the state as it is: a resumed or restarted run takes the same cap
  run.set_damping(s.gas && gas_damping_coefficient >= 0 ? gas_damping_coefficient : -1.0);
  run.sim.set_friction(target_void_ratio > 0 ? s.trial_friction : friction);
  apply_level(run, s);
}

void CompressionStage::check(StageRun& run, State& s) const {
  Simulation& sim = run.sim;
  // a target-void-ratio stage keeps the last state no contact has touched yet (every velocity
  // still zero): its trials restart from there
  if (target_void_ratio > 0 && s.trial == 0 && sim.stress().n_contacts == 0 && sim.energy().kinetic_J == 0.0)
    run.restart.before_contact = sim.save();
  // a gas state of the first trial, every 500 steps until the network forms
  if (target_void_ratio > 0 && restart == "network" && s.trial == 0 && s.level == 0 && s.gas && sim.step_count() % 500 == 0)
    run.restart.before_network = sim.save();
  // into or out of the gas: its cap and damping, or the stage's
  if (gas_now(run, s) != s.gas) apply(run, s);
  const double P = pressures_Pa[static_cast<std::size_t>(s.level)];
  const auto& st = sim.stress();
  const bool at_stress =
      std::fabs(st.sigma(0, 0) / P - 1.0) < stress_tolerance && std::fabs(st.sigma(1, 1) / P - 1.0) < stress_tolerance;
  // the unbalanced force is an O(N) sum: only look when the stress is there
  const bool last = s.level + 1 == static_cast<int>(pressures_Pa.size());
  const bool balance = last || equilibrium == "each";
  if (at_stress && sim.step_count() % 20 == 0 &&
      (!balance || unbalanced_force_ratio(sim.state(), st) < unbalanced_tolerance)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g kPa reached: ", P / 1e3);
    run.event(ProtocolEvent::Kind::LevelReached, buf + run.summary());
    if (++s.level >= static_cast<int>(pressures_Pa.size())) {
      if (target_void_ratio > 0 && next_trial(run, s)) return;
      run.end_stage();
      return;
    }
    apply_level(run, s);
    s.level_start_step = sim.step_count();
    return;
  }
  if (sim.step_count() - s.level_start_step > max_steps) {
    std::ostringstream m;
    m << "compression to " << P / 1e3 << " kPa did not reach equilibrium in " << max_steps
      << " steps (sxx = " << st.sigma(0, 0) / 1e3 << " kPa, syy = " << st.sigma(1, 1) / 1e3
      << " kPa, unbalanced = " << unbalanced_force_ratio(sim.state(), st)
      << "); raise max_steps or stress_tolerance / unbalanced_tolerance in the stage";
    throw Error(m.str());
  }
}

bool CompressionStage::next_trial(StageRun& run, State& s) const {
  Simulation& sim = run.sim;
  const double e = void_ratio(sim.cell(), sim.particles());
  const double target = target_void_ratio, tol = void_ratio_tolerance;
  char buf[256];
  std::snprintf(buf, sizeof buf, "trial %d, preparation friction %.4f: e = %.5f (target %.5f)", s.trial + 1,
                s.trial_friction, e, target);
  run.event(ProtocolEvent::Kind::LevelReached, buf);
  if (s.trial < State::kMarked) {
    s.trial_mu[s.trial] = s.trial_friction;
    s.trial_e[s.trial] = e;
  }
  const auto accept = [&] {
    std::snprintf(buf, sizeof buf, "target void ratio %.5f reached: e = %.5f with preparation friction %.4f (%d trials)",
                  target, e, s.trial_friction, s.trial + 1);
    run.event(ProtocolEvent::Kind::LevelReached, buf);
    return false;
  };
  if (std::fabs(e - target) <= tol) return accept();
  // the bracket: lo (e below the target) and hi (e above), each known once e_lo / e_hi > 0
  const double mu = s.trial_friction, mu_min = friction;
  if (e > target) {
    if (mu <= mu_min && unreachable == "closest") {
      std::snprintf(buf, sizeof buf, "target void ratio %.5f out of reach: the packing with the least friction %.4f, e = %.5f, "
                    "is the closest (unreachable = \"closest\")", target, mu, e);
      run.event(ProtocolEvent::Kind::LevelReached, buf);
      return false;
    }
    if (mu <= mu_min) {
      std::ostringstream m;
      m << "target void ratio " << target << " is out of reach: the packing prepared with friction " << mu
        << " is already looser (e = " << e << ", " << run.summary()
        << ") and friction only loosens it; reachable e >= " << e
        << ". Lower target_void_ratio, or change the sample (size distribution, aspect ratio)";
      throw Error(m.str());
    }
    if (s.e_lo > 0 && s.last_moved == 1) s.e_lo = target - 0.5 * (target - s.e_lo);  // Illinois
    s.mu_hi = mu;
    s.e_hi = e;
    s.last_moved = 1;
  } else {
    if (mu >= max_preparation_friction && unreachable == "closest") {
      std::snprintf(buf, sizeof buf, "target void ratio %.5f out of reach: the packing with the most friction %.4f, e = %.5f, "
                    "is the closest (unreachable = \"closest\")", target, mu, e);
      run.event(ProtocolEvent::Kind::LevelReached, buf);
      return false;
    }
    if (mu >= max_preparation_friction) {
      std::ostringstream m;
      m << "target void ratio " << target << " is out of reach: preparation friction " << mu_min << " .. "
        << max_preparation_friction << " gives e up to " << e << ". Raise max_preparation_friction or lower target_void_ratio";
      throw Error(m.str());
    }
    if (s.e_hi > 0 && s.last_moved == -1) s.e_hi = target + 0.5 * (s.e_hi - target);  // Illinois
    const double mu0 = s.mu_lo, e0 = s.e_lo;
    s.mu_lo = mu;
    s.e_lo = e;
    s.last_moved = -1;
    if (e0 > 0 && e > e0 && mu > mu0) s.slope = (e - e0) / (mu - mu0);
  }
  const double slope = s.slope > 0 ? s.slope : kVoidRatioPerFriction;
  double next;
  if (s.e_lo > 0 && s.e_hi > 0) {
    // bracketed: e grows with the friction, steeply near 0; secant steps that keep the bracket
    next = secant(s.mu_lo, s.e_lo, s.mu_hi, s.e_hi, target);
  } else if (s.e_lo > 0) {
    // still denser than the target: up along the slope, at most three times as far
    next = std::min({max_preparation_friction, mu + (target - e) / slope, mu_min + 3.0 * (mu - mu_min) + 1e-3});
  } else {
    // looser than the target: down along the slope, to the frictionless packing at the least
    next = std::max(mu_min, mu - (e - target) / slope);
  }
  if (s.trial + 1 >= max_trials) {
    std::ostringstream m;
    m << "target void ratio " << target << " not reached within " << max_trials << " trials (last e = " << e
      << ", bracket e " << s.e_lo << " .. " << s.e_hi << "); raise max_trials or void_ratio_tolerance";
    throw Error(m.str());
  }
  // start again with the next friction, from the last state before the first contact: up to
  // there friction plays no part, so the trial has the bits of one run from the initial sample
  const RestartPoints& r = run.restart;
  sim.restore(r.before_network ? *r.before_network : r.before_contact ? *r.before_contact : run.initial);
  run.restart_step = sim.step_count();
  ++s.trial;
  s.trial_friction = next;
  s.level = 0;
  s.level_start_step = run.restart_step;
  apply(run, s);
  std::snprintf(buf, sizeof buf, "restart from step %lld (%s) with preparation friction %.4f",
                static_cast<long long>(run.restart_step),
                r.before_network ? "a gas state before the contact network formed" : "before the first contact", next);
  run.event(ProtocolEvent::Kind::Restart, buf);
  return true;
}

// Measured on this project's scenes (bench/paper.sh with SCENES for quick and paper_disks, 2
// cores, 2026-12-16; the table of docs/paper.md):
// - a compression from the sparse grid is a gas (Z < 1) down to e ~ 0.25, then jams;
// - after jamming a trial settles for about 17 000 steps to a 5 % unbalanced force when
//   equilibrium is waited for at the last pressure only (ovals; the three paper samples' trials
//   took 11 800 to 55 000), longer to a stricter tolerance (as tol^-0.83: the quick scene's 1 %
//   took 64 000), 2.8 times as long for frictionless disks (paper_disks), and about 35 000 per
//   pressure when waited for at each one;
// - a target void ratio takes 3 trials (2 to 4 seen), the later ones from the first's gas
//   state when restart = "network".
void CompressionStage::estimate_preparation(StageEstimate& est) const {
  constexpr double kGasEndVoidRatio = 0.25;
  constexpr double kSettleLastSteps = 17000, kSettleEachSteps = 35000, kSettleTolerance = 0.05, kSettleExponent = 0.83;
  constexpr double kDiskSettleFactor = 2.8;
  constexpr double kTrials = 3;
  const double e_final = target_void_ratio > 0 ? target_void_ratio : 0.12;
  const double gas_cap = gas_strain_increment > max_strain_increment ? gas_strain_increment : max_strain_increment;
  // natural strain per axis of an isotropic compression from e_a to e_b: ln((1+e_a)/(1+e_b)) / 2
  const auto strain = [](double ea, double eb) { return ea > eb ? 0.5 * std::log((1 + ea) / (1 + eb)) : 0.0; };
  const double gas = strain(est.e0, kGasEndVoidRatio) / gas_cap;
  const double dense = strain(std::min(est.e0, kGasEndVoidRatio), e_final) / max_strain_increment;
  const double strictness =
      std::pow(kSettleTolerance / unbalanced_tolerance, kSettleExponent) * (est.disks ? kDiskSettleFactor : 1.0);
  const double settle =
      strictness * (equilibrium == "last" ? kSettleLastSteps : kSettleEachSteps * static_cast<double>(pressures_Pa.size()));
  const double trial = dense + settle;
  if (target_void_ratio > 0) {
    const double first_gas = gas, later_gas = restart == "network" ? 0.0 : gas;
    est.steps += first_gas + trial + (kTrials - 1) * (later_gas + trial);
    est.low += first_gas + trial + 1 * (later_gas + trial);
    est.high += first_gas + trial + 3 * (later_gas + trial);
    est.trials = kTrials;
  } else {
    est.steps += gas + trial;
    est.low += gas + 0.6 * trial;
    est.high += gas + 2.0 * trial;
  }
  est.e0 = e_final;  // a later compression stage starts dense
}

}  // namespace ovallab
