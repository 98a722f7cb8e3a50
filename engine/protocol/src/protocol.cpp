#include "ovallab/protocol/protocol.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "ovallab/engine/error.h"
#include "ovallab/engine/fabric.h"

namespace ovallab {
namespace {
// e rises by about 0.7 per unit of preparation friction near 0 (measured on the paper's three
// samples: 0.68 for AR 1.43, 0.71 for AR 1.67), and the paper's samples need 0.004 to 0.008:
// the first trial is at 0.005 above the stage's friction, since a frictionless trial is the
// slowest of all (1.8e5 steps against 7e4 for AR 1.43: a frictionless packing creeps)
constexpr double kVoidRatioPerFriction = 0.7;
constexpr double kFirstPreparationFriction = 0.005;
}  // namespace

const Stage* Protocol::stage() const {
  if (state_.stage >= static_cast<int>(scene_.stages.size())) return nullptr;
  return &scene_.stages[static_cast<std::size_t>(state_.stage)];
}

std::string Protocol::stage_label() const {
  const Stage* s = stage();
  if (!s) return "done";
  if (const auto* c = s->as<CompressionStage>()) {
    char buf[128];
    const auto& p = c->pressures_Pa;
    std::snprintf(buf, sizeof buf, "%s %g kPa", s->name.c_str(),
                  p[std::min<std::size_t>(static_cast<std::size_t>(state_.level), p.size() - 1)] / 1e3);
    return buf;
  }
  return s->name;
}

std::string Protocol::phase_label() const {
  const Stage* s = stage();
  if (!s || !s->is<CyclicShearStage>()) return "";
  return state_.phase == 0 ? "loading" : "unloading";
}

int Protocol::cycle_number() const {
  // after the last stage the rows still belong to it
  const auto last = static_cast<std::int32_t>(scene_.stages.size()) - 1;
  const Stage& s = scene_.stages[static_cast<std::size_t>(std::min(state_.stage, last))];
  return s.is<CyclicShearStage>() ? state_.cycle + (done() ? 0 : 1) : 0;
}

StepLabels Protocol::current_labels() const {
  StepLabels l;
  // after the last stage the rows still belong to it
  l.stage = std::min<int>(state_.stage, static_cast<int>(scene_.stages.size()) - 1);
  l.stage_label = stage() ? stage_label() : scene_.stages.back().name;
  l.phase = phase_label();
  l.cycle = cycle_number();
  l.eps0_xx = state_.eps0_xx;
  l.eps0_yy = state_.eps0_yy;
  return l;
}

SeriesRow Protocol::measure() const {
  SeriesRow r;
  const ContactStress& st = sim_.stress();
  r.step = sim_.step_count();
  r.time_s = sim_.time_s();
  r.stage = labels_.stage;
  r.cycle = labels_.cycle;
  r.phase = labels_.phase;
  r.eps_1 = sim_.strains().eps_yy - labels_.eps0_yy;
  r.eps_2 = sim_.strains().eps_xx - labels_.eps0_xx;
  r.eps_v = r.eps_1 + r.eps_2;
  r.gamma = r.eps_1 - r.eps_2;
  r.sxx_Pa = st.sigma(0, 0);
  r.syy_Pa = st.sigma(1, 1);
  r.sxy_Pa = 0.5 * (st.sigma(0, 1) + st.sigma(1, 0));
  r.p_Pa = mean_stress_p(st.sigma);
  r.q_Pa = deviator_q(st.sigma);
  r.q_over_p = r.p_Pa > 0 ? r.q_Pa / r.p_Pa : 0.0;
  r.void_ratio = void_ratio(sim_.cell(), sim_.particles());
  const Coordination z = coordination(sim_.state(), st.n_contacts);
  r.Z = z.Z;
  r.Z_mech = z.Z_mech;
  r.n_contacts = st.n_contacts;
  r.n_sliding = st.n_sliding;
  const EnergyBudget energy = sim_.energy();
  r.ke_J = energy.kinetic_J;
  r.unbalanced = unbalanced_force_ratio(sim_.state(), st);
  // inertial number I = rate d sqrt(rho / p), rate the larger of the shear and volume rates
  const auto& e = sim_.strains();
  const double rate = std::max(std::fabs(e.rate_yy - e.rate_xx), std::fabs(e.rate_yy + e.rate_xx));
  double d = 0;
  for (const auto& s : sim_.particles().shape) d += s.a + s.b;  // mean of 2 (a + b)/2
  d /= static_cast<double>(sim_.particles().size());
  r.inertial_number = r.p_Pa > 0 ? rate * d * std::sqrt(sim_.material().density_kg_m3 / r.p_Pa) : 0.0;
  r.dt_s = sim_.dt();
  r.work_J = energy.boundary_work_J;
  r.elastic_J = energy.elastic_J;
  r.friction_J = energy.friction_J;
  r.local_damping_J = energy.local_damping_J;
  r.dashpot_J = energy.dashpot_J;
  r.global_damping_J = energy.global_damping_J;
  r.energy_residual = energy.residual_fraction();
  // measured here, when a row is taken, never in the step: the fabric feeds nothing back
  set_fabric_columns(r, fabric_of(sim_.pairs(), sim_.particles(), sim_.state()));
  return r;
}

std::string Protocol::summary() const {
  const SeriesRow r = measure();
  char buf[256];
  std::snprintf(buf, sizeof buf, "e = %.4f, Z = %.3f, Z_mech = %.3f, q/p = %+.4f, p = %.1f kPa, eps_1 = %+.4f%%",
                r.void_ratio, r.Z, r.Z_mech, r.q_over_p, r.p_Pa / 1e3, 100 * r.eps_1);
  return buf;
}

bool Protocol::gas_now() const {
  const Stage* s = stage();
  const auto* c = s ? s->as<CompressionStage>() : nullptr;
  if (!c || (!(c->gas_strain_increment > c->max_strain_increment) && c->gas_damping_coefficient < 0)) return false;
  const double P = c->pressures_Pa[static_cast<std::size_t>(std::min<std::size_t>(static_cast<std::size_t>(state_.level),
                                                                                   c->pressures_Pa.size() - 1))];
  // a gas: fewer contacts than one per grain, or a stress below 1 % of the target
  const double Z = 2.0 * static_cast<double>(sim_.stress().n_contacts) / static_cast<double>(sim_.particles().size());
  return Z < 1.0 || mean_stress_p(sim_.stress().sigma) < 0.01 * P;
}

void Protocol::apply_compression_level() {
  const auto& c = *stage()->as<CompressionStage>();
  const double P = c.pressures_Pa[static_cast<std::size_t>(state_.level)];
  const double cap = gas_ && c.gas_strain_increment > c.max_strain_increment ? c.gas_strain_increment : c.max_strain_increment;
  BoundaryControl bc;
  bc.x = AxisControl::stress(P, cap, c.servo_gain);
  bc.y = AxisControl::stress(P, cap, c.servo_gain);
  sim_.set_control(bc);
  state_.level_start_step = sim_.step_count();
}

void Protocol::apply_stage_settings() {
  const Stage* s = stage();
  gas_ = gas_now();  // from the state as it is: a resumed or restarted run takes the same cap
  double alpha = s->damping_coefficient >= 0 ? s->damping_coefficient : scene_.material.damping_coefficient;
  if (const auto* c = s->as<CompressionStage>(); c && gas_ && c->gas_damping_coefficient >= 0) alpha = c->gas_damping_coefficient;
  sim_.set_damping(scene_.material.damping, alpha);
  std::visit([&](const auto& k) { apply(k); }, s->params);
}

void Protocol::apply(const CompressionStage& c) {
  sim_.set_friction(c.target_void_ratio > 0 ? state_.trial_friction : c.friction);
  apply_compression_level();
}

void Protocol::apply(const CyclicShearStage& c) {
  // friction on, x held at the lateral stress, y strained in the current phase's sense
  sim_.set_friction(c.friction);
  BoundaryControl bc;
  bc.x = AxisControl::stress(c.lateral_stress_Pa, c.max_strain_increment, c.servo_gain);
  bc.y = AxisControl::strain(state_.phase == 0 ? c.strain_increment : -c.strain_increment);
  sim_.set_control(bc);
}

void Protocol::begin_stage(std::vector<ProtocolEvent>& events) {
  state_.started = 1;
  state_.level = 0;
  state_.cycle = 0;
  state_.phase = 0;
  state_.eps0_xx = sim_.strains().eps_xx;
  state_.eps0_yy = sim_.strains().eps_yy;
  state_.trial = 0;
  if (const auto* c = stage()->as<CompressionStage>()) {
    state_.trial_friction =
        c->target_void_ratio > 0 ? std::min(c->max_preparation_friction, c->friction + kFirstPreparationFriction) : c->friction;
    state_.mu_lo = state_.e_lo = state_.mu_hi = state_.e_hi = state_.slope = 0;
    state_.last_moved = 0;
  }
  apply_stage_settings();
  state_.level_start_step = sim_.step_count();
  events.push_back({ProtocolEvent::Kind::StageStart, "start " + stage_label()});
}

void Protocol::end_stage(std::vector<ProtocolEvent>& events) {
  events.push_back({ProtocolEvent::Kind::StageEnd, "end of " + stage()->name + ": " + summary()});
  ++state_.stage;
  state_.started = 0;
  if (!stage()) {
    state_.done = 1;
    events.push_back({ProtocolEvent::Kind::Done, "protocol complete"});
    return;
  }
  // the next stage starts now, so that a row taken at this step already belongs to it
  begin_stage(events);
}

void Protocol::check(const CompressionStage& c, std::vector<ProtocolEvent>& events) {
  // a target-void-ratio stage keeps the last state no contact has touched yet (every velocity
  // still zero): its trials restart from there
  if (c.target_void_ratio > 0 && state_.trial == 0 && sim_.stress().n_contacts == 0 && sim_.energy().kinetic_J == 0.0)
    restart_.before_contact = sim_.save();
  // a gas state of the first trial, every 500 steps until the network forms
  if (c.target_void_ratio > 0 && c.restart == "network" && state_.trial == 0 && state_.level == 0 && gas_ &&
      sim_.step_count() % 500 == 0)
    restart_.before_network = sim_.save();
  if (gas_now() != gas_) {
    // into or out of the gas: its cap and damping, or the stage's
    const std::int64_t start = state_.level_start_step;
    apply_stage_settings();
    state_.level_start_step = start;
  }
  const double P = c.pressures_Pa[static_cast<std::size_t>(state_.level)];
  const auto& st = sim_.stress();
  const bool at_stress = std::fabs(st.sigma(0, 0) / P - 1.0) < c.stress_tolerance &&
                         std::fabs(st.sigma(1, 1) / P - 1.0) < c.stress_tolerance;
  // the unbalanced force is an O(N) sum: only look when the stress is there
  const bool last = state_.level + 1 == static_cast<int>(c.pressures_Pa.size());
  const bool balance = last || c.equilibrium == "each";
  if (at_stress && sim_.step_count() % 20 == 0 &&
      (!balance || unbalanced_force_ratio(sim_.state(), st) < c.unbalanced_tolerance)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g kPa reached: ", P / 1e3);
    events.push_back({ProtocolEvent::Kind::LevelReached, buf + summary()});
    if (++state_.level >= static_cast<int>(c.pressures_Pa.size())) {
      if (c.target_void_ratio > 0 && next_trial(events)) return;
      end_stage(events);
      return;
    }
    apply_compression_level();
    return;
  }
  if (sim_.step_count() - state_.level_start_step > c.max_steps) {
    std::ostringstream m;
    m << "compression to " << P / 1e3 << " kPa did not reach equilibrium in " << c.max_steps
      << " steps (sxx = " << st.sigma(0, 0) / 1e3 << " kPa, syy = " << st.sigma(1, 1) / 1e3
      << " kPa, unbalanced = " << unbalanced_force_ratio(sim_.state(), st)
      << "); raise max_steps or stress_tolerance / unbalanced_tolerance in the stage";
    throw Error(m.str());
  }
}

namespace {


// the friction at which the chord through (mu_lo, e_lo) and (mu_hi, e_hi) meets the target
double secant(double mu_lo, double e_lo, double mu_hi, double e_hi, double target) {
  if (!(e_hi > e_lo)) return 0.5 * (mu_lo + mu_hi);
  const double t = std::clamp((target - e_lo) / (e_hi - e_lo), 0.02, 0.98);
  return mu_lo + t * (mu_hi - mu_lo);
}

}  // namespace

bool Protocol::next_trial(std::vector<ProtocolEvent>& events) {
  const auto& c = *stage()->as<CompressionStage>();
  const double e = void_ratio(sim_.cell(), sim_.particles());
  const double target = c.target_void_ratio, tol = c.void_ratio_tolerance;
  char buf[256];
  std::snprintf(buf, sizeof buf, "trial %d, preparation friction %.4f: e = %.5f (target %.5f)", state_.trial + 1,
                state_.trial_friction, e, target);
  events.push_back({ProtocolEvent::Kind::LevelReached, buf});
  const auto accept = [&] {
    std::snprintf(buf, sizeof buf, "target void ratio %.5f reached: e = %.5f with preparation friction %.4f (%d trials)",
                  target, e, state_.trial_friction, state_.trial + 1);
    events.push_back({ProtocolEvent::Kind::LevelReached, buf});
    return false;
  };
  if (std::fabs(e - target) <= tol) return accept();
  // the bracket: lo (e below the target) and hi (e above), each known once e_lo / e_hi > 0
  const double mu = state_.trial_friction, mu_min = c.friction;
  if (e > target) {
    if (mu <= mu_min && c.unreachable == "closest") {
      std::snprintf(buf, sizeof buf, "target void ratio %.5f out of reach: the packing with the least friction %.4f, e = %.5f, "
                    "is the closest (unreachable = \"closest\")", target, mu, e);
      events.push_back({ProtocolEvent::Kind::LevelReached, buf});
      return false;
    }
    if (mu <= mu_min) {
      std::ostringstream m;
      m << "target void ratio " << target << " is out of reach: the packing prepared with friction " << mu
        << " is already looser (e = " << e << ", " << summary()
        << ") and friction only loosens it; reachable e >= " << e
        << ". Lower target_void_ratio, or change the sample (size distribution, aspect ratio)";
      throw Error(m.str());
    }
    if (state_.e_lo > 0 && state_.last_moved == 1) state_.e_lo = target - 0.5 * (target - state_.e_lo);  // Illinois
    state_.mu_hi = mu;
    state_.e_hi = e;
    state_.last_moved = 1;
  } else {
    if (mu >= c.max_preparation_friction && c.unreachable == "closest") {
      std::snprintf(buf, sizeof buf, "target void ratio %.5f out of reach: the packing with the most friction %.4f, e = %.5f, "
                    "is the closest (unreachable = \"closest\")", target, mu, e);
      events.push_back({ProtocolEvent::Kind::LevelReached, buf});
      return false;
    }
    if (mu >= c.max_preparation_friction) {
      std::ostringstream m;
      m << "target void ratio " << target << " is out of reach: preparation friction " << mu_min << " .. "
        << c.max_preparation_friction << " gives e up to " << e
        << ". Raise max_preparation_friction or lower target_void_ratio";
      throw Error(m.str());
    }
    if (state_.e_hi > 0 && state_.last_moved == -1) state_.e_hi = target + 0.5 * (state_.e_hi - target);  // Illinois
    const double mu0 = state_.mu_lo, e0 = state_.e_lo;
    state_.mu_lo = mu;
    state_.e_lo = e;
    state_.last_moved = -1;
    if (e0 > 0 && e > e0 && mu > mu0) state_.slope = (e - e0) / (mu - mu0);
  }
  const double slope = state_.slope > 0 ? state_.slope : kVoidRatioPerFriction;
  double next;
  if (state_.e_lo > 0 && state_.e_hi > 0) {
    // bracketed: e grows with the friction, steeply near 0; secant steps that keep the bracket
    next = secant(state_.mu_lo, state_.e_lo, state_.mu_hi, state_.e_hi, target);
  } else if (state_.e_lo > 0) {
    // still denser than the target: up along the slope, at most three times as far
    next = std::min({c.max_preparation_friction, mu + (target - e) / slope, mu_min + 3.0 * (mu - mu_min) + 1e-3});
  } else {
    // looser than the target: down along the slope, to the frictionless packing at the least
    next = std::max(mu_min, mu - (e - target) / slope);
  }
  if (state_.trial + 1 >= c.max_trials) {
    std::ostringstream m;
    m << "target void ratio " << target << " not reached within " << c.max_trials << " trials (last e = " << e
      << ", bracket e " << state_.e_lo << " .. " << state_.e_hi << "); raise max_trials or void_ratio_tolerance";
    throw Error(m.str());
  }
  // start again with the next friction, from the last state before the first contact: up to
  // there friction plays no part, so the trial has the bits of one run from the initial sample
  ProtocolState keep = state_;
  sim_.restore(restart_.before_network ? *restart_.before_network : restart_.before_contact ? *restart_.before_contact : initial_);
  restart_step_ = sim_.step_count();
  state_ = keep;
  ++state_.trial;
  state_.trial_friction = next;
  state_.level = 0;
  state_.level_start_step = restart_step_;
  apply_stage_settings();
  std::snprintf(buf, sizeof buf, "restart from step %lld (%s) with preparation friction %.4f",
                static_cast<long long>(restart_step_),
                restart_.before_network ? "a gas state before the contact network formed" : "before the first contact", next);
  events.push_back({ProtocolEvent::Kind::Restart, buf});
  return true;
}

void Protocol::check(const CyclicShearStage& c, std::vector<ProtocolEvent>& events) {
  // only the cheap measures here: this runs every step
  const Eigen::Matrix2d& sigma = sim_.stress().sigma;
  const double p = mean_stress_p(sigma);
  const double q_over_p = p > 0 ? deviator_q(sigma) / p : 0.0;
  const double e1 = eps_1();
  bool reverse;
  if (c.amplitude > 0) reverse = state_.phase == 0 ? e1 >= c.amplitude : e1 <= -c.amplitude;
  else reverse = state_.phase == 0 ? q_over_p >= c.q_over_p_limit : q_over_p <= -c.q_over_p_limit;
  if (!reverse && std::fabs(e1) > 0.5) {
    std::ostringstream m;
    m << "cyclic shear: q/p = " << q_over_p << " never reached the reversal limit "
      << c.q_over_p_limit << " within 50% axial strain; lower q_over_p_limit or use amplitude";
    throw Error(m.str());
  }
  if (!reverse) return;
  const char* what = state_.phase == 0 ? "end of loading" : "end of unloading";
  char head[96];
  std::snprintf(head, sizeof head, "cycle %d %s: ", state_.cycle + 1, what);
  events.push_back({ProtocolEvent::Kind::Reversal, head + summary()});
  BoundaryControl bc = sim_.control();
  if (state_.phase == 0) {
    state_.phase = 1;
    bc.y = AxisControl::strain(-c.strain_increment);
  } else {
    state_.phase = 0;
    ++state_.cycle;
    bc.y = AxisControl::strain(c.strain_increment);
    events.push_back({ProtocolEvent::Kind::CycleEnd, "cycle " + std::to_string(state_.cycle) + " done"});
    if (state_.cycle >= c.cycles) {
      end_stage(events);
      return;
    }
  }
  sim_.set_control(bc);
}

void Protocol::resume(const ProtocolState& s, RestartPoints restart) {
  state_ = s;
  restart_ = std::move(restart);
  labels_ = current_labels();
  const Stage* st = stage();
  if (!st || !state_.started) return;
  const std::int64_t level_start = state_.level_start_step;
  apply_stage_settings();
  state_.level_start_step = level_start;
}

void Protocol::step(std::vector<ProtocolEvent>& events) {
  if (done()) return;
  if (!state_.started) begin_stage(events);
  labels_ = current_labels();
  sim_.step();
  std::visit([&](const auto& k) { check(k, events); }, stage()->params);
}

}  // namespace ovallab
