#include "ovallab/protocol/protocol.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ovallab/engine/error.h"
#include "ovallab/engine/fabric.h"

namespace ovallab {

StageRun::StageRun(Protocol& p, std::vector<ProtocolEvent>& ev)
    : scene(p.scene_), sim(p.sim_), common(p.state_), events(ev), restart(p.restart_), initial(p.initial_),
      restart_step(p.restart_step_), protocol_(p) {}

std::string StageRun::summary() const { return protocol_.summary(); }

double StageRun::q_over_p0() const { return common.p0_Pa > 0 ? deviator_q(sim.stress().sigma) / common.p0_Pa : 0.0; }

void StageRun::set_damping(double alpha) {
  const Stage& s = scene.stages[static_cast<std::size_t>(common.stage)];
  if (!(alpha >= 0)) alpha = s.damping_coefficient >= 0 ? s.damping_coefficient : scene.material.damping_coefficient;
  sim.set_damping(scene.material.damping, alpha);
}

bool StageRun::reverse(int cycles) {
  char head[96];
  std::snprintf(head, sizeof head, "cycle %d %s: ", common.cycle + 1, common.phase == 0 ? "end of loading" : "end of unloading");
  event(ProtocolEvent::Kind::Reversal, head + summary());
  if (common.phase == 0) {
    common.phase = 1;
    return false;
  }
  common.phase = 0;
  ++common.cycle;
  event(ProtocolEvent::Kind::CycleEnd, "cycle " + std::to_string(common.cycle) + " done");
  if (common.cycle < cycles) return false;
  end_stage();
  return true;
}

Protocol::Protocol(const Scene& scene, Simulation& sim) : scene_(scene), sim_(sim), initial_(sim.save()) {
  if (!scene_.stages.empty()) state_.kind = fresh_stage_state(scene_.stages.front().params);
  labels_ = current_labels();
}

template <class F> void Protocol::with_kind(std::vector<ProtocolEvent>& events, F&& f) {
  const Stage& s = scene_.stages[static_cast<std::size_t>(state_.stage)];
  StageRun run(*this, events);
  std::visit([&](const auto& k) { f(k, state_of<std::decay_t<decltype(k)>>(state_.kind), run); }, s.params);
  if (run.ended()) end_stage(events);
}

const Stage* Protocol::stage() const {
  if (state_.stage >= static_cast<int>(scene_.stages.size())) return nullptr;
  return &scene_.stages[static_cast<std::size_t>(state_.stage)];
}

const StageTraits& Protocol::traits() const {
  const auto last = static_cast<std::int32_t>(scene_.stages.size()) - 1;
  return scene_.stages[static_cast<std::size_t>(std::min(state_.stage, last))].traits();
}

std::string Protocol::stage_label() const {
  const Stage* s = stage();
  if (!s) return "done";
  return std::visit(
      [&](const auto& k) { return k.label(s->name, state_, state_of<std::decay_t<decltype(k)>>(state_.kind)); },
      s->params);
}

std::string Protocol::phase_label() const {
  const Stage* s = stage();
  if (!s || !s->traits().cyclic) return "";
  return state_.phase == 0 ? "loading" : "unloading";
}

int Protocol::cycle_number() const {
  // after the last stage the rows still belong to it
  return traits().cyclic ? state_.cycle + (done() ? 0 : 1) : 0;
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
  l.p0_Pa = state_.p0_Pa;
  l.H0 = state_.cell0();
  l.undrained = traits().undrained;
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
  const ParticleState grains = sim_.state();  // a copy: the engine's rows as arrays
  const Coordination z = coordination(grains, st.n_contacts);
  r.Z = z.Z;
  r.Z_mech = z.Z_mech;
  r.n_contacts = st.n_contacts;
  r.n_sliding = st.n_sliding;
  const EnergyBudget energy = sim_.energy();
  r.ke_J = energy.kinetic_J;
  r.unbalanced = unbalanced_force_ratio(grains, st);
  // inertial number I = rate d sqrt(rho / p), rate the larger of the shear and volume rates
  const auto& e = sim_.strains();
  const double rate = std::max(std::fabs(e.rate_yy - e.rate_xx), std::fabs(e.rate_yy + e.rate_xx));
  double d = 0;
  for (const auto& s : sim_.particles().shape) d += s.a + s.b;  // mean of 2 (a + b)/2
  d /= static_cast<double>(sim_.particles().size());
  r.inertial_number = r.p_Pa > 0 ? rate * d * std::sqrt(sim_.material().density_kg_m3 / r.p_Pa) : 0.0;
  r.dt_s = sim_.dt();
  // a run without the budget ([output] energy_budget = false) writes its columns as 0
  if (sim_.energy_budget()) {
    r.work_J = energy.boundary_work_J;
    r.elastic_J = energy.elastic_J;
    r.friction_J = energy.friction_J;
    r.local_damping_J = energy.local_damping_J;
    r.dashpot_J = energy.dashpot_J;
    r.global_damping_J = energy.global_damping_J;
    r.energy_residual = energy.residual_fraction();
    r.rolling_J = energy.rolling_J;
  }
  // measured here, when a row is taken, never in the step: the fabric feeds nothing back
  set_fabric_columns(r, fabric_of(sim_.contacts(), sim_.particles(), grains));
  // an undrained stage's equivalent pore pressure: the mean stress it lost
  if (labels_.undrained && labels_.p0_Pa > 0) {
    r.du_Pa = labels_.p0_Pa - r.p_Pa;
    r.r_u = r.du_Pa / labels_.p0_Pa;
  }
  const Eigen::Matrix2d& H = sim_.cell().H;
  r.gamma_xy = -(H * labels_.H0.inverse())(0, 1);  // compression positive (StageRun::gamma_xy)
  r.stress_axis_deg = r.n_contacts > 0 ? principal_axis_deg(st.sigma) : 0.0;
  r.strain_axis_deg = strain_axis_deg(H, labels_.H0);
  set_rotation_columns(r, grains.theta, state_.rotation.theta0);
  return r;
}

std::string Protocol::summary() const {
  const SeriesRow r = measure();
  char buf[256];
  std::snprintf(buf, sizeof buf, "e = %.4f, Z = %.3f, Z_mech = %.3f, q/p = %+.4f, p = %.1f kPa, eps_1 = %+.4f%%",
                r.void_ratio, r.Z, r.Z_mech, r.q_over_p, r.p_Pa / 1e3, 100 * r.eps_1);
  std::string s = buf;
  // what the kinds that drive other measures report
  if (labels_.undrained) std::snprintf(buf, sizeof buf, ", r_u = %.3f", r.r_u), s += buf;
  if (r.gamma_xy != 0.0)
    std::snprintf(buf, sizeof buf, ", gamma_xy = %+.4f%%, sxy = %.1f kPa, sigma_1 axis %+.1f deg", 100 * r.gamma_xy, r.sxy_Pa / 1e3,
                  r.stress_axis_deg), s += buf;
  return s;
}

std::vector<StagePlot> Protocol::plots() const {
  const auto last = static_cast<std::int32_t>(scene_.stages.size()) - 1;
  const Stage& s = scene_.stages[static_cast<std::size_t>(std::min(state_.stage, last))];
  if (s.params.index() != state_.kind.index()) return {};
  return std::visit([&](const auto& k) { return k.plots(state_, state_of<std::decay_t<decltype(k)>>(state_.kind)); }, s.params);
}

std::vector<SeriesRow> rows_of_stage(const std::vector<SeriesRow>& rows, int stage) {
  std::vector<SeriesRow> out;
  for (const auto& r : rows)
    if (r.stage == stage) out.push_back(r);
  return out;
}

std::vector<StagePlot> stage_plots(const Scene& scene, int stage, const std::vector<SeriesRow>& rows) {
  const Stage& s = scene.stages[static_cast<std::size_t>(stage)];
  ProtocolCommon c;
  c.stage = stage;
  // an undrained stage's p0 is in every row (du = p0 - p); a drained one's is near its first p
  if (!rows.empty()) c.p0_Pa = rows.front().p_Pa + rows.front().du_Pa;
  const StageState state = fresh_stage_state(s.params);
  return std::visit([&](const auto& k) { return k.plots(c, state_of<std::decay_t<decltype(k)>>(state)); }, s.params);
}

std::vector<std::pair<std::string, double>> stage_results(const Scene& scene, int stage, const std::vector<SeriesRow>& rows) {
  return std::visit([&](const auto& k) { return k.results(rows); }, scene.stages[static_cast<std::size_t>(stage)].params);
}

void Protocol::begin_stage(std::vector<ProtocolEvent>& events) {
  state_.started = 1;
  state_.cycle = 0;
  state_.phase = 0;
  state_.start_step = sim_.step_count();
  state_.eps0_xx = sim_.strains().eps_xx;
  state_.eps0_yy = sim_.strains().eps_yy;
  state_.p0_Pa = mean_stress_p(sim_.stress().sigma);
  Eigen::Map<Eigen::Matrix2d>(state_.H0) = sim_.cell().H;
  state_.kind = fresh_stage_state(stage()->params);
  with_kind(events, [](const auto& k, auto& s, StageRun& run) {
    k.begin(run, s);
    k.apply(run, s);
  });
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

void Protocol::resume(const ProtocolState& s, RestartPoints restart, const StepLabels* labels) {
  state_ = s;
  restart_ = std::move(restart);
  labels_ = labels ? *labels : current_labels();
  if (!stage() || !state_.started) return;
  // the stage's settings again; apply() starts nothing, so the events stay empty
  std::vector<ProtocolEvent> none;
  with_kind(none, [](const auto& k, auto& st, StageRun& run) { k.apply(run, st); });
}

void Protocol::refresh_rotation_reference() {
  RotationReference& ref = state_.rotation;
  const auto& theta = sim_.data().theta;
  if (ref.stage == state_.stage && ref.cycle == state_.cycle && ref.phase == state_.phase && ref.theta0.size() == theta.size())
    return;
  ref.stage = state_.stage;
  ref.cycle = state_.cycle;
  ref.phase = state_.phase;
  ref.theta0 = theta;
}

void Protocol::step(std::vector<ProtocolEvent>& events) {
  if (done()) return;
  if (!state_.started) begin_stage(events);
  labels_ = current_labels();
  // before the step, so that the row of a reversal (taken after its step, which switched the
  // phase) still counts the half cycle it ended
  refresh_rotation_reference();
  sim_.step();
  with_kind(events, [](const auto& k, auto& s, StageRun& run) { k.check(run, s); });
}

}  // namespace ovallab
