#include "ovallab/protocol/series.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "ovallab/engine/error.h"
#include "ovallab/engine/fabric.h"

namespace ovallab {

const std::vector<SeriesColumn>& series_table() {
  using R = SeriesRow;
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
      {"a_c", "%.6g", &R::a_c},
      {"theta_c_deg", "%.5g", &R::theta_c_deg},
      {"a_n", "%.6g", &R::a_n},
      {"theta_n_deg", "%.5g", &R::theta_n_deg},
      {"a_t", "%.6g", &R::a_t},
      {"theta_t_deg", "%.5g", &R::theta_t_deg},
      {"a_l", "%.6g", &R::a_l},
      {"theta_l_deg", "%.5g", &R::theta_l_deg},
      {"a_p", "%.6g", &R::a_p},
      {"theta_p_deg", "%.5g", &R::theta_p_deg},
      {"strong_fraction", "%.6g", &R::strong_fraction},
      {"a_c_strong", "%.6g", &R::a_c_strong},
      {"theta_c_strong_deg", "%.5g", &R::theta_c_strong_deg},
      {"a_n_strong", "%.6g", &R::a_n_strong},
      {"theta_n_strong_deg", "%.5g", &R::theta_n_strong_deg},
      {"a_t_strong", "%.6g", &R::a_t_strong},
      {"theta_t_strong_deg", "%.5g", &R::theta_t_strong_deg},
      {"a_l_strong", "%.6g", &R::a_l_strong},
      {"theta_l_strong_deg", "%.5g", &R::theta_l_strong_deg},
      {"a_c_weak", "%.6g", &R::a_c_weak},
      {"theta_c_weak_deg", "%.5g", &R::theta_c_weak_deg},
      {"a_n_weak", "%.6g", &R::a_n_weak},
      {"theta_n_weak_deg", "%.5g", &R::theta_n_weak_deg},
      {"a_t_weak", "%.6g", &R::a_t_weak},
      {"theta_t_weak_deg", "%.5g", &R::theta_t_weak_deg},
      {"a_l_weak", "%.6g", &R::a_l_weak},
      {"theta_l_weak_deg", "%.5g", &R::theta_l_weak_deg},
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

std::vector<SeriesRow> read_series_file(const std::string& path, std::int64_t up_to_step) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open the series '" + path + "': is it an ovallab run directory?");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<SeriesRow> rows;
  std::size_t at = 0;
  int line_no = 0;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos) break;  // a row still being written
    const std::string line = text.substr(at, end - at);
    at = end + 1;
    if (++line_no == 1) {
      if (line != series_header())
        throw Error(path + ":1: not the series header of this ovallab version (columns " + series_header() + ")");
      continue;
    }
    SeriesRow r;
    if (!parse_series_line(line, r))
      throw Error(path + ":" + std::to_string(line_no) + ": a damaged row (want " + std::to_string(series_table().size()) +
                  " values: " + series_header() + ")");
    if (r.stage < 0 || r.cycle < 0 || r.step < 0)
      throw Error(path + ":" + std::to_string(line_no) + ": a negative stage, cycle or step");
    if (up_to_step >= 0 && r.step > up_to_step) break;
    rows.push_back(r);
  }
  if (line_no == 0) throw Error(path + " is empty: the run wrote no series yet");
  return rows;
}

bool parse_series_line(const std::string& line, SeriesRow& row) {
  const auto& table = series_table();
  std::stringstream ss(line);
  std::string cell;
  std::size_t k = 0;
  for (; std::getline(ss, cell, ','); ++k) {
    if (k >= table.size()) return false;
    char* end = nullptr;
    bool ok = true;
    std::visit(
        [&](auto m) {
          auto& v = row.*m;
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, std::string>) v = cell;
          else if constexpr (std::is_same_v<T, double>) v = std::strtod(cell.c_str(), &end);
          else v = static_cast<T>(std::strtoll(cell.c_str(), &end, 10));
          if constexpr (!std::is_same_v<T, std::string>) ok = !cell.empty() && end && *end == '\0';
        },
        table[k].member);
    if (!ok) return false;
  }
  // a phase may be empty, so a row can end in an empty last cell only if it is the phase
  return k == table.size();
}

}  // namespace ovallab
