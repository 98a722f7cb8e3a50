#include "ovallab/files/series.h"

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "ovallab/engine/error.h"
#include "ovallab/engine/fabric.h"
#include "ovallab/files/csv.h"
#include "ovallab/protocol/scene.h"

namespace ovallab {

const std::vector<SeriesColumn>& series_table() {
  using R = SeriesRow;
  constexpr double kBig = std::numeric_limits<double>::max();
  static const std::vector<SeriesColumn> t = {
      {"step", "%lld", &R::step},
      {"time_s", "%.9g", &R::time_s},
      {"stage", "%d", &R::stage},
      {"cycle", "%d", &R::cycle},
      {"phase", "%s", &R::phase},
      {"eps_1", "%.10g", &R::eps_1},
      {"eps_2", "%.10g", &R::eps_2},
      {"eps_v", "%.10g", &R::eps_v},
      {"gamma", "%.10g", &R::gamma},
      {"sxx_Pa", "%.9g", &R::sxx_Pa},
      {"syy_Pa", "%.9g", &R::syy_Pa},
      {"sxy_Pa", "%.9g", &R::sxy_Pa},
      {"p_Pa", "%.9g", &R::p_Pa},
      {"q_Pa", "%.9g", &R::q_Pa},
      {"q_over_p", "%.9g", &R::q_over_p},
      {"void_ratio", "%.9g", &R::void_ratio},
      {"Z", "%.6g", &R::Z},
      {"Z_mech", "%.6g", &R::Z_mech},
      {"n_contacts", "%lld", &R::n_contacts},
      {"n_sliding", "%lld", &R::n_sliding},
      {"ke_J", "%.6g", &R::ke_J},
      {"unbalanced", "%.6g", &R::unbalanced},
      {"inertial_number", "%.6g", &R::inertial_number},
      {"dt_s", "%.6g", &R::dt_s},
      {"work_J", "%.10g", &R::work_J},
      {"elastic_J", "%.10g", &R::elastic_J},
      {"friction_J", "%.10g", &R::friction_J},
      {"local_damping_J", "%.10g", &R::local_damping_J},
      {"dashpot_J", "%.10g", &R::dashpot_J},
      {"global_damping_J", "%.10g", &R::global_damping_J},
      {"energy_residual", "%.6g", &R::energy_residual},
      // the fabric, appended: the columns before it keep their place
      {"a_c", "%.6g", &R::a_c, 0, kBig},
      {"theta_c_deg", "%.5g", &R::theta_c_deg, 0, 180},
      {"a_n", "%.6g", &R::a_n, 0, kBig},
      {"theta_n_deg", "%.5g", &R::theta_n_deg, 0, 180},
      {"a_t", "%.6g", &R::a_t, 0, kBig},
      {"theta_t_deg", "%.5g", &R::theta_t_deg, 0, 180},
      {"a_l", "%.6g", &R::a_l, 0, kBig},
      {"theta_l_deg", "%.5g", &R::theta_l_deg, 0, 180},
      {"a_p", "%.6g", &R::a_p, 0, kBig},
      {"theta_p_deg", "%.5g", &R::theta_p_deg, 0, 180},
      {"strong_fraction", "%.6g", &R::strong_fraction, 0, 1},
      {"a_c_strong", "%.6g", &R::a_c_strong, 0, kBig},
      {"theta_c_strong_deg", "%.5g", &R::theta_c_strong_deg, 0, 180},
      {"a_n_strong", "%.6g", &R::a_n_strong, 0, kBig},
      {"theta_n_strong_deg", "%.5g", &R::theta_n_strong_deg, 0, 180},
      {"a_t_strong", "%.6g", &R::a_t_strong, 0, kBig},
      {"theta_t_strong_deg", "%.5g", &R::theta_t_strong_deg, 0, 180},
      {"a_l_strong", "%.6g", &R::a_l_strong, 0, kBig},
      {"theta_l_strong_deg", "%.5g", &R::theta_l_strong_deg, 0, 180},
      {"a_c_weak", "%.6g", &R::a_c_weak, 0, kBig},
      {"theta_c_weak_deg", "%.5g", &R::theta_c_weak_deg, 0, 180},
      {"a_n_weak", "%.6g", &R::a_n_weak, 0, kBig},
      {"theta_n_weak_deg", "%.5g", &R::theta_n_weak_deg, 0, 180},
      {"a_t_weak", "%.6g", &R::a_t_weak, 0, kBig},
      {"theta_t_weak_deg", "%.5g", &R::theta_t_weak_deg, 0, 180},
      {"a_l_weak", "%.6g", &R::a_l_weak, 0, kBig},
      {"theta_l_weak_deg", "%.5g", &R::theta_l_weak_deg, 0, 180},
      {"du_Pa", "%.9g", &R::du_Pa, -kBig, kBig},
      {"r_u", "%.9g", &R::r_u, -kBig, 1},
      {"gamma_xy", "%.10g", &R::gamma_xy, -kBig, kBig},
      {"stress_axis_deg", "%.6g", &R::stress_axis_deg, -90, 90},
      {"strain_axis_deg", "%.6g", &R::strain_axis_deg, -90, 90},
      {"rolling_J", "%.10g", &R::rolling_J, 0, kBig},
      // the grains' rotations, appended (issue 32)
      {"rot_mean_deg", "%.6g", &R::rot_mean_deg, -kBig, kBig},
      {"rot_mean_abs_deg", "%.6g", &R::rot_mean_abs_deg, 0, kBig},
      {"rot_abs_sd_deg", "%.6g", &R::rot_abs_sd_deg, 0, kBig},
      {"rot_beyond_5deg", "%.6g", &R::rot_beyond_5deg, 0, 1},
  };
  return t;
}

void set_fabric_columns(SeriesRow& r, const Fabric& f) {
  const auto network = [](const NetworkFabric& n, double& ac, double& tc, double& an, double& tn, double& at, double& tt,
                          double& al, double& tl) {
    ac = n.c.a, tc = n.c.theta_deg, an = n.n.a, tn = n.n.theta_deg;
    at = n.t.a, tt = n.t.theta_deg, al = n.l.a, tl = n.l.theta_deg;
  };
  network(f.all, r.a_c, r.theta_c_deg, r.a_n, r.theta_n_deg, r.a_t, r.theta_t_deg, r.a_l, r.theta_l_deg);
  network(f.strong, r.a_c_strong, r.theta_c_strong_deg, r.a_n_strong, r.theta_n_strong_deg, r.a_t_strong,
          r.theta_t_strong_deg, r.a_l_strong, r.theta_l_strong_deg);
  network(f.weak, r.a_c_weak, r.theta_c_weak_deg, r.a_n_weak, r.theta_n_weak_deg, r.a_t_weak, r.theta_t_weak_deg,
          r.a_l_weak, r.theta_l_weak_deg);
  r.a_p = f.p.a;
  r.theta_p_deg = f.p.theta_deg;
  r.strong_fraction = f.all.contacts > 0 ? static_cast<double>(f.strong.contacts) / static_cast<double>(f.all.contacts) : 0.0;
}

void set_rotation_columns(SeriesRow& r, const std::vector<double>& theta, const std::vector<double>& theta0) {
  r.rot_mean_deg = r.rot_mean_abs_deg = r.rot_abs_sd_deg = r.rot_beyond_5deg = 0;
  const std::size_t n = theta.size();
  if (n == 0 || theta0.size() != n) return;
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  // in grain order, one pass for the sums, one for the spread about the mean (no cancellation)
  double sum = 0, sum_abs = 0;
  std::size_t beyond = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = (theta[i] - theta0[i]) * kDeg;
    sum += d;
    sum_abs += std::fabs(d);
    beyond += std::fabs(d) > 5.0 ? 1 : 0;
  }
  const double N = static_cast<double>(n);
  const double mean_abs = sum_abs / N;
  double ss = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = std::fabs((theta[i] - theta0[i]) * kDeg) - mean_abs;
    ss += e * e;
  }
  r.rot_mean_deg = sum / N;
  r.rot_mean_abs_deg = mean_abs;
  r.rot_abs_sd_deg = n > 1 ? std::sqrt(ss / (N - 1)) : 0.0;
  r.rot_beyond_5deg = static_cast<double>(beyond) / N;
}

std::vector<std::string> series_columns() {
  std::vector<std::string> c;
  for (const auto& col : series_table()) c.push_back(col.name);
  return c;
}

std::string series_header() {
  std::string h;
  for (const auto& c : series_table()) {
    if (!h.empty()) h += ',';
    h += c.name;
  }
  return h;
}

std::string series_line(const SeriesRow& r) {
  std::string line;
  char buf[64];
  for (const auto& c : series_table()) {
    if (!line.empty()) line += ',';
    std::visit(
        [&](auto m) {
          const auto& v = r.*m;
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, std::string>) line += v;
          else if constexpr (std::is_same_v<T, std::int64_t>) std::snprintf(buf, sizeof buf, c.format, static_cast<long long>(v)), line += buf;
          else std::snprintf(buf, sizeof buf, c.format, v), line += buf;
        },
        c.member);
  }
  return line;
}

namespace {

// a row's stage, cycle and phase against the stage it names
void check_stage(const CsvTable& t, std::size_t r, const SeriesRow& row, const Scene& scene) {
  const auto n = scene.stages.size();
  if (static_cast<std::size_t>(row.stage) >= n)
    t.fail(r, 2, "= " + std::to_string(row.stage) + ", but the run's scene has " + std::to_string(n) +
                     (n == 1 ? " stage" : " stages") + " (the series numbers them 0 .. " + std::to_string(n - 1) + ")");
  const Stage& st = scene.stages[static_cast<std::size_t>(row.stage)];
  if (st.traits().cyclic) {
    const int cycles = std::visit(
        [](const auto& k) {
          if constexpr (requires { k.cycles; }) return static_cast<int>(k.cycles);
          else return 0;
        },
        st.params);
    if (row.phase.empty() || row.cycle < 1 || row.cycle > cycles)
      t.fail_row(r, "cycle " + std::to_string(row.cycle) + ", phase '" + row.phase + "' in stage " + std::to_string(row.stage) +
                        ", a " + st.type() + " stage of " + std::to_string(cycles) + (cycles == 1 ? " cycle" : " cycles") +
                        " (its rows have cycle 1 .. " + std::to_string(cycles) + ", phase loading or unloading)");
  } else if (!row.phase.empty() || row.cycle != 0) {
    t.fail_row(r, "cycle " + std::to_string(row.cycle) + ", phase '" + row.phase + "' in stage " + std::to_string(row.stage) +
                      ", a " + st.type() + " stage (its rows have cycle 0 and no phase)");
  }
}

}  // namespace

SeriesFile parse_series(const std::string& text, const std::string& path, const SeriesCheck& check) {
  const CsvTable t = parse_csv(text, path, "a series written by ovallab run");
  const auto& table = series_table();
  if (t.header != series_columns()) {
    std::size_t k = 0;
    while (k < t.header.size() && k < table.size() && t.header[k] == table[k].name) ++k;
    throw Error(path + ":1: not the series header of this ovallab version: " +
                (k < t.header.size() ? "column " + std::to_string(k + 1) + " is '" + t.header[k] + "'"
                                     : "the header ends after " + std::to_string(k) + " columns") +
                (k < table.size() ? std::string(", where this version writes '") + table[k].name + "'" : std::string(" (one too many)")) +
                " (columns " + series_header() + ")");
  }
  constexpr std::int64_t kIntMax = 2147483647;
  SeriesFile f;
  f.cut = t.cut;
  f.cut_line = t.cut_line;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    SeriesRow row;
    for (std::size_t c = 0; c < table.size(); ++c) {
      std::visit(
          [&](auto m) {
            auto& v = row.*m;
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, std::string>) {
              v = t.text(r, c);
              if (!v.empty() && v != "loading" && v != "unloading")
                t.fail(r, c, "= '" + v.substr(0, 40) + "' is not a phase (loading, unloading, or empty outside a cyclic stage)");
            } else if constexpr (std::is_same_v<T, double>) {
              v = t.number(r, c, table[c].lo, table[c].hi);
            } else if constexpr (std::is_same_v<T, int>) {
              v = static_cast<int>(t.integer(r, c, 0, kIntMax));
            } else {
              v = t.integer(r, c, 0, std::numeric_limits<std::int64_t>::max());
            }
          },
          table[c].member);
    }
    if (row.phase.empty() != (row.cycle == 0))
      t.fail_row(r, "cycle " + std::to_string(row.cycle) + " with phase '" + row.phase + "' (a cyclic stage's rows have both, others neither)");
    if (!f.rows.empty()) {
      const SeriesRow& prev = f.rows.back();
      if (row.step <= prev.step)
        t.fail_row(r, "step " + std::to_string(row.step) + " after step " + std::to_string(prev.step) + ": the steps are out of order");
      if (row.stage < prev.stage)
        t.fail_row(r, "stage " + std::to_string(row.stage) + " after stage " + std::to_string(prev.stage) + ": the stages are out of order");
      if (row.time_s < prev.time_s) t.fail_row(r, "the time runs backwards");
    }
    if (check.scene) check_stage(t, r, row, *check.scene);
    if (check.up_to_step >= 0 && row.step > check.up_to_step) break;
    f.rows.push_back(row);
  }
  return f;
}

SeriesFile read_series(const std::string& path, const SeriesCheck& check) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw Error("cannot open the series '" + path + "': it does not exist (is it an ovallab run directory?)");
  if (!S_ISREG(st.st_mode)) throw Error("'" + path + "' is not a series file but a directory or special file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read the series '" + path + "': check its permissions");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.empty()) throw Error(path + " is empty: the run wrote no series yet");
  return parse_series(text, path, check);
}

std::vector<SeriesRow> read_series_file(const std::string& path, std::int64_t up_to_step) {
  SeriesCheck c;
  c.up_to_step = up_to_step;
  return read_series(path, c).rows;
}

}  // namespace ovallab
