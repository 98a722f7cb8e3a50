#include "ovallab/protocol/plots.h"

#include <algorithm>

namespace ovallab {

namespace {
using R = SeriesRow;
const PlotQuantity kQuantities[] = {
    {"step", "step", [](const R& r) { return static_cast<double>(r.step); }},
    {"cycles", "cycles N", nullptr},
    {"eps_1", "axial strain ε_1 (%)", [](const R& r) { return 100 * r.eps_1; }},
    {"eps_v", "volumetric strain ε_v (%)", [](const R& r) { return 100 * r.eps_v; }},
    {"gamma", "shear strain γ (%)", [](const R& r) { return 100 * r.gamma; }},
    {"gamma_xy", "simple shear γ_{xy} (%)", [](const R& r) { return 100 * r.gamma_xy; }},
    {"q_over_p", "stress ratio q/p", [](const R& r) { return r.q_over_p; }},
    {"p_kPa", "mean stress p (kPa)", [](const R& r) { return r.p_Pa / 1e3; }},
    {"q_kPa", "deviator q (kPa)", [](const R& r) { return r.q_Pa / 1e3; }},
    {"syy_kPa", "normal stress σ_{yy} (kPa)", [](const R& r) { return r.syy_Pa / 1e3; }},
    {"sxy_kPa", "shear stress σ_{xy} (kPa)", [](const R& r) { return r.sxy_Pa / 1e3; }},
    {"tau_ratio", "stress ratio σ_{xy}/σ_{yy}", [](const R& r) { return r.syy_Pa > 0 ? r.sxy_Pa / r.syy_Pa : 0.0; }},
    {"void_ratio", "void ratio e", [](const R& r) { return r.void_ratio; }},
    {"Z", "coordination number Z", [](const R& r) { return r.Z; }},
    {"r_u", "pore pressure ratio r_u", [](const R& r) { return r.r_u; }},
    {"du_kPa", "pore pressure Δu (kPa)", [](const R& r) { return r.du_Pa / 1e3; }},
    {"stress_axis_deg", "σ_1 axis from y (°)", [](const R& r) { return r.stress_axis_deg; }},
    {"strain_axis_deg", "compression axis from y (°)", [](const R& r) { return r.strain_axis_deg; }},
};
}  // namespace

const PlotQuantity* plot_quantity(const std::string& name) {
  for (const auto& q : kQuantities)
    if (name == q.name) return &q;
  return nullptr;
}

std::vector<double> plot_values(const std::string& name, const std::vector<SeriesRow>& rows) {
  std::vector<double> out;
  out.reserve(rows.size());
  const PlotQuantity* q = plot_quantity(name);
  if (!q) return std::vector<double>(rows.size(), 0.0);
  if (q->value) {
    for (const auto& r : rows) out.push_back(q->value(r));
    return out;
  }
  // cycles: the half cycles in turn, each 0.5 spread over its steps
  std::size_t k = 0;
  int half = 0;
  double start = rows.empty() ? 0.0 : static_cast<double>(rows.front().step), last_length = 0;
  while (k < rows.size()) {
    std::size_t e = k;
    while (e + 1 < rows.size() && rows[e + 1].cycle == rows[k].cycle && rows[e + 1].phase == rows[k].phase) ++e;
    const bool open = e + 1 == rows.size();  // under way: its end is not known
    const double end = static_cast<double>(rows[e].step);
    const double length = open && last_length > 0 ? std::max(last_length, end - start) : end - start;
    for (std::size_t i = k; i <= e; ++i) {
      const double f = length > 0 ? (static_cast<double>(rows[i].step) - start) / length : 0.0;
      out.push_back(0.5 * (half + std::min(f, open ? 0.999 : 1.0)));
    }
    last_length = end - start;
    start = end;
    ++half;
    k = e + 1;
  }
  return out;
}

}  // namespace ovallab
