#include "ovallab/protocol/stages/constant_volume.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "ovallab/engine/error.h"
#include "ovallab/protocol/stage_keys.h"

namespace ovallab {

void ConstantVolumeStage::keys(schema::KindKeys<ConstantVolumeStage>& k) {
  using V = ConstantVolumeStage;
  k.number("friction", &V::friction, 0.0, 10.0, "", "Coulomb friction while shearing");
  k.number("strain_increment", &V::strain_increment, 1e-10, 1e-3, "", "axial (y) strain per step; x by its negative");
  k.number("amplitude", &V::amplitude, 0.0, 0.5, "", "reversal at eps_1 = +-amplitude, or");
  k.number("csr", &V::csr, 0.0, 0.99, "", "at q = +-csr p0, p0 the mean stress at the stage start (exactly one of the two)");
  k.integer("cycles", &V::cycles, 1, 100000, "cycles at the most");
  k.text("liquefaction", &V::liquefaction, {"r_u", "strain", "Z", "none"},
         "criterion: r_u >= r_u_limit, double-amplitude eps_1 >= da_strain_limit, or Z < Z_limit");
  k.number("r_u_limit", &V::r_u_limit, 0.01, 1.0, "", "r_u = (p0 - p) / p0 at liquefaction");
  k.number("da_strain_limit", &V::da_strain_limit, 1e-4, 1.0, "", "double-amplitude axial strain at liquefaction");
  k.number("Z_limit", &V::Z_limit, 0.0, 6.0, "", "coordination number below which the packing has liquefied");
  k.flag("stop_at_liquefaction", &V::stop_at_liquefaction, "end the stage when the criterion is met");
  k.number("max_axial_strain", &V::max_axial_strain, 1e-3, 0.5, "",
           "|eps_1| of a half cycle that has not reversed: flow (in the first loading, a CSR above the packing's strength)");
}

std::string ConstantVolumeStage::label(const std::string& name, const ProtocolCommon&, const State& s) const {
  return s.liquefied ? name + " (liquefied)" : name;
}

std::string ConstantVolumeStage::check_state(const ProtocolCommon& c, const State& s) const {
  if (std::string past = cycle_past_the_last(c, cycles); !past.empty()) return past;
  if (s.liquefied < 0 || s.liquefied > 1) return "an impossible liquefaction flag";
  return {};
}

std::string ConstantVolumeStage::describe(const std::string& name) const {
  std::ostringstream o;
  o << name << ": constant volume (eps_xx = -eps_yy each step), friction " << friction << ", d eps_1 = " << strain_increment
    << " per step, up to " << cycles << " cycles, reversal at "
    << (amplitude > 0 ? "|eps_1| = " + std::to_string(amplitude) : "q = +-" + std::to_string(csr) + " p0");
  o << "; liquefaction: ";
  if (liquefaction == "r_u") o << "r_u >= " << r_u_limit;
  else if (liquefaction == "strain") o << "double-amplitude eps_1 >= " << da_strain_limit;
  else if (liquefaction == "Z") o << "Z < " << Z_limit;
  else o << "not looked for";
  if (liquefaction != "none") o << (stop_at_liquefaction ? ", then stop" : ", reported");
  return o.str();
}

std::int64_t ConstantVolumeStage::estimated_steps() const {
  if (!(amplitude > 0)) return -1;  // a stress reversal: its strains are not known before
  return cyclic_steps(amplitude, cycles, strain_increment);
}

std::int64_t ConstantVolumeStage::half_cycle_steps() const {
  return amplitude > 0 ? static_cast<std::int64_t>(2 * amplitude / strain_increment) : 0;
}

std::vector<std::string> ConstantVolumeStage::live_keys() const {
  return amplitude > 0 ? std::vector<std::string>{"strain_increment", "amplitude"}
                       : std::vector<std::string>{"strain_increment", "csr"};
}

std::vector<StagePlot> ConstantVolumeStage::plots(const ProtocolCommon& c, const State&) const {
  // the stress path (the butterfly of undrained cycles) with the turning stresses, r_u against
  // the cycles with the criterion, the stress-strain loops, and the contact network
  StagePlot path{"stress path", "p_kPa", "q_kPa"};
  if (csr > 0) {
    path.levels.push_back({csr * c.p0_Pa / 1e3, false, "+CSR p0"});
    path.levels.push_back({-csr * c.p0_Pa / 1e3, false, "-CSR p0"});
  }
  StagePlot ru{"pore pressure ratio", "cycles", "r_u"};
  if (liquefaction == "r_u") ru.levels.push_back({r_u_limit, false, "liquefaction"});
  StagePlot z{"contact network", "cycles", "Z"};
  if (liquefaction == "Z") z.levels.push_back({Z_limit, false, "liquefaction"});
  return {path, ru, {"stress-strain", "eps_1", "q_kPa"}, z};
}

namespace {
// the cycles to a row: half-cycle resolution, 0.5 in the first loading
double cycles_at(const SeriesRow& r) { return (r.cycle - 1) + (r.phase == "unloading" ? 1.0 : 0.5); }
}  // namespace

std::vector<std::pair<std::string, double>> ConstantVolumeStage::results(const std::vector<SeriesRow>& rows) const {
  // the first row that meets the criterion (the stage wrote one at the step it was met)
  double N_L = -1, r_u_max = 0, Z_min = 1e9, last_reversal = 0;
  const SeriesRow* fired = nullptr;  // the row the criterion was met at
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const SeriesRow& r = rows[k];
    r_u_max = std::max(r_u_max, r.r_u);
    Z_min = std::min(Z_min, r.Z);
    if (N_L >= 0) continue;
    bool met = std::fabs(r.eps_1) >= max_axial_strain;
    if (liquefaction == "r_u") met = met || r.r_u >= r_u_limit;
    if (liquefaction == "Z") met = met || r.Z < Z_limit;
    // a reversal row ends its half cycle: the next row is of the next phase
    const bool reversal = k + 1 < rows.size() && (rows[k + 1].phase != r.phase || rows[k + 1].cycle != r.cycle);
    if (liquefaction == "strain" && reversal) met = met || std::fabs(r.eps_1 - last_reversal) >= da_strain_limit;
    if (reversal) last_reversal = r.eps_1;
    if (met) N_L = cycles_at(r), fired = &r;
  }
  std::vector<std::pair<std::string, double>> out;
  if (fired) {
    out.emplace_back("N_L", N_L);
    out.emplace_back("N_L_cycle", fired->cycle);  // the cycle (1, 2, ...) and step it fired in
    out.emplace_back("N_L_step", static_cast<double>(fired->step));
    out.emplace_back("N_L_r_u", fired->r_u);
    out.emplace_back("N_L_Z", fired->Z);
  }
  out.emplace_back("r_u_max", r_u_max);
  out.emplace_back("Z_min", Z_min);
  return out;
}

void ConstantVolumeStage::apply(StageRun& run, State&) const {
  // friction on, y strained in the phase's sense and x by exactly its negative
  run.set_damping();
  run.sim.set_friction(friction);
  const double d = run.common.phase == 0 ? strain_increment : -strain_increment;
  BoundaryControl bc;
  bc.x = AxisControl::strain(-d);
  bc.y = AxisControl::strain(d);
  run.sim.set_control(bc);
}

namespace {
// in the first loading, before q reached csr p0: the stress asked is beyond the packing's
// undrained strength (a monotonic flow, not cyclic liquefaction)
[[noreturn]] void beyond_strength(const StageRun& run, double csr, double peak, double max_strain, const std::string& what,
                                  const std::string& or_else = ", or raise max_axial_strain") {
  const double p0 = run.common.p0_Pa;
  std::ostringstream m;
  m << "constant_volume: q never reached csr p0 = " << csr * p0 / 1e3 << " kPa in the first loading (" << what
    << "): the packing holds q/p0 up to " << peak << " here (p0 = " << p0 / 1e3 << " kPa, p now "
    << mean_stress_p(run.sim.stress().sigma) / 1e3 << " kPa, |eps_1| allowed " << max_strain
    << "). Lower csr below " << peak << or_else;
  throw Error(m.str());
}
}  // namespace

void ConstantVolumeStage::liquefy(StageRun& run, State& s, const std::string& why) const {
  // met in the first loading: the criterion's limit is as much at fault as csr
  if (csr > 0 && run.common.cycle == 0 && run.common.phase == 0)
    beyond_strength(run, csr, s.peak_q_over_p0, max_axial_strain, why,
                    liquefaction == "Z" ? ", or lower Z_limit (the liquefaction criterion Z < Z_limit)"
                                        : liquefaction == "r_u" ? ", or raise r_u_limit (the liquefaction criterion)" : "");
  s.liquefied = 1;
  s.N_L = run.common.cycle + 0.5 * run.common.phase + 0.5;
  char buf[96];
  std::snprintf(buf, sizeof buf, "liquefaction at N_L = %g cycles (%s): ", s.N_L, why.c_str());
  run.event(ProtocolEvent::Kind::Reported, buf + run.summary());
  if (stop_at_liquefaction) run.end_stage();
}

void ConstantVolumeStage::check(StageRun& run, State& s) const {
  // only the cheap measures here: this runs every step
  const Simulation& sim = run.sim;
  const double e1 = run.eps_1(), q0 = run.q_over_p0();
  const double p0 = run.common.p0_Pa, r_u = p0 > 0 ? (p0 - mean_stress_p(sim.stress().sigma)) / p0 : 0.0;
  s.peak_q_over_p0 = std::max(s.peak_q_over_p0, std::fabs(q0));
  const bool loading = run.common.phase == 0;
  // the criteria that hold at any step
  if (!s.liquefied && liquefaction == "r_u" && r_u >= r_u_limit) {
    liquefy(run, s, "r_u = " + std::to_string(r_u));
    if (run.ended()) return;
  }
  if (!s.liquefied && liquefaction == "Z") {
    const double Z = 2.0 * static_cast<double>(sim.stress().n_contacts) / static_cast<double>(sim.particles().size());
    if (Z < Z_limit && sim.step_count() - run.common.start_step <= 1) {
      // met at the stage's first step: by the packing as prepared, not by any cycle
      std::ostringstream m;
      m << "constant_volume: the liquefaction criterion Z < Z_limit = " << Z_limit << " is met at the stage start (Z = " << Z
        << ", before any shearing): lower Z_limit below " << Z << ", or choose another criterion (liquefaction = "
        << "\"r_u\" or \"strain\")";
      throw Error(m.str());
    }
    if (Z < Z_limit) {
      liquefy(run, s, "Z = " + std::to_string(Z));
      if (run.ended()) return;
    }
  }
  bool reverse = amplitude > 0 ? (loading ? e1 >= amplitude : e1 <= -amplitude) : (loading ? q0 >= csr : q0 <= -csr);
  if (!reverse && std::fabs(e1) > max_axial_strain) {
    if (run.common.cycle == 0 && loading && !s.liquefied)
      beyond_strength(run, csr, s.peak_q_over_p0, max_axial_strain, "the axial strain ran away");
    // the packing flows: no reversal can come
    if (!s.liquefied) liquefy(run, s, "flow: |eps_1| passed max_axial_strain");
    if (!run.ended()) {
      run.event(ProtocolEvent::Kind::Reported, "no reversal within |eps_1| = " + std::to_string(max_axial_strain) +
                                                   ": the packing flows; the stage ends");
      run.end_stage();
    }
    return;
  }
  if (!reverse) return;
  // at a reversal: the double amplitude of the half cycle that ends
  if (!s.liquefied && liquefaction == "strain" && std::fabs(e1 - s.eps1_reversal) >= da_strain_limit) {
    liquefy(run, s, "double-amplitude eps_1 = " + std::to_string(std::fabs(e1 - s.eps1_reversal)));
    if (run.ended()) return;
  }
  s.eps1_reversal = e1;
  if (run.reverse(cycles)) return;
  const double d = run.common.phase == 0 ? strain_increment : -strain_increment;
  BoundaryControl bc = run.sim.control();
  bc.x = AxisControl::strain(-d);
  bc.y = AxisControl::strain(d);
  run.sim.set_control(bc);
}

}  // namespace ovallab
