#include "ovallab/protocol/compare.h"

#include <algorithm>
#include <cmath>

#include "ovallab/engine/error.h"

namespace ovallab {
namespace {

// the rows of one half cycle, in order of the step
using HalfCycle = std::vector<const SeriesRow*>;

std::vector<HalfCycle> half_cycles(const std::vector<SeriesRow>& rows, int stage) {
  std::vector<HalfCycle> out;
  for (const auto& r : rows) {
    if (r.stage != stage || r.phase.empty()) continue;
    if (out.empty() || out.back().back()->cycle != r.cycle || out.back().back()->phase != r.phase) out.emplace_back();
    out.back().push_back(&r);
  }
  return out;
}

// the value of f at eps_1 = x along a half cycle (eps_1 is monotonic there), by linear
// interpolation; false outside the half cycle's range
template <class F>
bool at_strain(const HalfCycle& h, double x, F f, double& out) {
  for (std::size_t k = 1; k < h.size(); ++k) {
    const double x0 = h[k - 1]->eps_1, x1 = h[k]->eps_1;
    if ((x - x0) * (x - x1) > 0.0) continue;
    const double t = x1 != x0 ? (x - x0) / (x1 - x0) : 0.0;
    out = f(*h[k - 1]) + t * (f(*h[k]) - f(*h[k - 1]));
    return true;
  }
  return false;
}

// a half cycle whose end the run did not reach: the last rows of a series that is not complete
bool partial(const HalfCycle& h, const std::vector<SeriesRow>& rows, bool complete) {
  return !complete && h.back() == &rows.back();
}

}  // namespace

std::vector<SeriesRow> reversal_rows(const std::vector<SeriesRow>& rows, int stage, bool complete) {
  std::vector<SeriesRow> out;
  for (const auto& h : half_cycles(rows, stage))
    if (!partial(h, rows, complete)) out.push_back(*h.back());
  return out;
}

CurveErrors compare_shear(const std::vector<SeriesRow>& reference, const std::vector<SeriesRow>& run, int stage,
                          bool reference_complete, bool run_complete) {
  const auto ref = half_cycles(reference, stage), other = half_cycles(run, stage);
  CurveErrors e;
  e.half_cycles = static_cast<int>(std::min(ref.size(), other.size()));
  if (e.half_cycles == 0) throw Error("the runs share no half cycle of stage " + std::to_string(stage + 1) + " to compare");
  double qp2 = 0, Z2 = 0, ev2 = 0;
  for (int h = 0; h < e.half_cycles; ++h) {
    for (const SeriesRow* r : ref[static_cast<std::size_t>(h)]) {
      double qp = 0, Z = 0, ev = 0;
      const HalfCycle& o = other[static_cast<std::size_t>(h)];
      if (!at_strain(o, r->eps_1, [](const SeriesRow& s) { return s.q_over_p; }, qp)) continue;
      at_strain(o, r->eps_1, [](const SeriesRow& s) { return s.Z; }, Z);
      at_strain(o, r->eps_1, [](const SeriesRow& s) { return s.eps_v; }, ev);
      const double dq = qp - r->q_over_p, dz = Z - r->Z, dv = ev - r->eps_v;
      qp2 += dq * dq, Z2 += dz * dz, ev2 += dv * dv;
      e.qp_max = std::max(e.qp_max, std::fabs(dq));
      e.Z_max = std::max(e.Z_max, std::fabs(dz));
      e.epsv_max = std::max(e.epsv_max, std::fabs(dv));
      ++e.points;
    }
    const HalfCycle &ha = ref[static_cast<std::size_t>(h)], &hb = other[static_cast<std::size_t>(h)];
    if (partial(ha, reference, reference_complete) || partial(hb, run, run_complete)) continue;
    e.qp_reversal_max = std::max(e.qp_reversal_max, std::fabs(hb.back()->q_over_p - ha.back()->q_over_p));
    e.Z_reversal_max = std::max(e.Z_reversal_max, std::fabs(hb.back()->Z - ha.back()->Z));
    ++e.reversals;
  }
  if (e.points == 0) throw Error("the runs' half cycles share no strain range to compare");
  e.qp_rms = std::sqrt(qp2 / e.points);
  e.Z_rms = std::sqrt(Z2 / e.points);
  e.epsv_rms = std::sqrt(ev2 / e.points);
  return e;
}

}  // namespace ovallab
