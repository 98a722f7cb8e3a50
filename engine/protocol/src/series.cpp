#include "ovallab/protocol/series.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>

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
  };
  return t;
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
