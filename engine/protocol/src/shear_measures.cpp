#include "ovallab/protocol/shear_measures.h"

#include <cmath>
#include <cstdio>

#include "ovallab/protocol/compare.h"

namespace ovallab {
namespace {

// (a^k)_yy of an anisotropy written as magnitude and direction: -a cos 2 theta
double along_y(double a, double theta_deg) { return -a * std::cos(2.0 * theta_deg * 3.14159265358979323846 / 180.0); }


}  // namespace

double shear_measure_qp_fabric(const SeriesRow& r) {
  return 0.5 * (along_y(r.a_c, r.theta_c_deg) + along_y(r.a_n, r.theta_n_deg) + along_y(r.a_t, r.theta_t_deg) +
                along_y(r.a_l, r.theta_l_deg));
}

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// the values of one state: the fabric signed along the loading axis, so that unloading reads
// as negative
const char* const kState[] = {"e", "Z", "Z_mech", "qp", "eps_v", "a_c", "a_n", "a_t", "a_l", "a_p", "a_c_yy", "qp_fabric",
                              "a_c_strong", "a_c_weak"};
std::vector<double> state_values(const SeriesRow& r) {
  return {r.void_ratio, r.Z, r.Z_mech, r.q_over_p, r.eps_v, r.a_c, r.a_n, r.a_t, r.a_l, r.a_p,
          along_y(r.a_c, r.theta_c_deg), shear_measure_qp_fabric(r), r.a_c_strong, r.a_c_weak};
}
constexpr std::size_t kStateCount = sizeof(kState) / sizeof(kState[0]);

}  // namespace

ShearMeasures shear_measures(const std::vector<SeriesRow>& rows, int shear_stage) {
  ShearMeasures m;
  m.stage = shear_stage;
  if (shear_stage < 0) return m;
  for (const auto& r : rows)
    if (r.stage < shear_stage) {
      m.start = r;
      m.has_start = true;
    }
  m.reversals = reversal_rows(rows, shear_stage);
  const SeriesRow* before = m.has_start ? &m.start : nullptr;
  for (const auto& r : m.reversals) {
    if (before) {
      m.Z_loss.push_back(before->Z - r.Z);
      m.Z_mech_loss.push_back(before->Z_mech - r.Z_mech);
    }
    before = &r;
  }
  // each complete cycle's loop: from the state before its loading to the end of its unloading
  // (the first from the prepared state at eps_1 = 0, a new stage's strain), closed by the
  // straight line back to where it began (nothing for later cycles, which end at -amplitude)
  for (std::size_t c = 0; c + 1 < m.reversals.size(); c += 2) {
    std::vector<std::pair<double, double>> path;  // (eps_1, q/p)
    std::int64_t from = -1;
    if (c > 0) {
      from = m.reversals[c - 1].step;
      path.emplace_back(m.reversals[c - 1].eps_1, m.reversals[c - 1].q_over_p);
    } else if (m.has_start) {
      from = m.start.step;
      path.emplace_back(0.0, m.start.q_over_p);
    }
    for (const auto& r : rows)
      if (r.stage == shear_stage && r.step > from && r.step <= m.reversals[c + 1].step) path.emplace_back(r.eps_1, r.q_over_p);
    double area = 0;
    for (std::size_t k = 0; k < path.size(); ++k) {
      const auto& a = path[k];
      const auto& b = path[(k + 1) % path.size()];
      area += 0.5 * (a.second + b.second) * (b.first - a.first);
    }
    m.loop_area.push_back(area);
  }
  return m;
}

std::vector<std::string> shear_measure_columns(int reversals) {
  std::vector<std::string> c;
  for (const char* s : kState) c.push_back(std::string("start_") + s);
  for (int k = 1; k <= reversals; ++k) {
    std::string p = "r";  // built by appends: GCC 12 warns (-Wrestrict) on "r" + to_string
    p += std::to_string(k);
    p += '_';
    for (const char* s : kState) c.push_back(p + s);
    c.push_back(p + "Z_loss");
    c.push_back(p + "Z_mech_loss");
  }
  for (int k = 1; k <= reversals / 2; ++k) c.push_back("loop_area_cycle_" + std::to_string(k));
  return c;
}

std::vector<std::string> shear_measure_values(const ShearMeasures& m, int reversals) {
  std::vector<std::string> v;
  const auto state = [&](const SeriesRow* r) {
    if (!r) {
      v.insert(v.end(), kStateCount, "");
      return;
    }
    for (double x : state_values(*r)) v.push_back(num(x));
  };
  state(m.has_start ? &m.start : nullptr);
  for (int k = 0; k < reversals; ++k) {
    const auto i = static_cast<std::size_t>(k);
    state(i < m.reversals.size() ? &m.reversals[i] : nullptr);
    // the losses are counted from the start: without it, none
    const bool loss = i < m.Z_loss.size();
    v.push_back(loss ? num(m.Z_loss[i]) : "");
    v.push_back(loss ? num(m.Z_mech_loss[i]) : "");
  }
  for (int k = 0; k < reversals / 2; ++k)
    v.push_back(static_cast<std::size_t>(k) < m.loop_area.size() ? num(m.loop_area[static_cast<std::size_t>(k)]) : "");
  return v;
}

}  // namespace ovallab
