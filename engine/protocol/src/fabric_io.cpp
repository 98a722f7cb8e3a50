#include "ovallab/protocol/fabric_io.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ovallab/engine/error.h"

namespace ovallab {

const char* const kFabricNote =
    "2D fabric (Satake; Rothenburg & Bathurst 1989), one normalisation: phi = (1/Nc) sum n n (trace 1), "
    "a_c = 2 (phi_1 - phi_2) = |4 dev phi| (a single chain: phi = diag(1, 0), a_c = 2; a square lattice: a_c = 0); "
    "a_n, a_t, a_l: 4 dev of (1/Nc) sum w f_n n n, w f_t sym(t n), w sym(l n), with w = 1/(1 + a^c:nn), over their "
    "trace f0 (forces) or l0 (branches); a_p = |4 dev (1/Np) sum m m| of the long axes (all aligned: 2); theta: the "
    "major direction, degrees counter-clockwise from x in [0, 180); strong: f_n above the mean f_n; "
    "q/p ~ (a^c + a^n + a^t + a^l)_yy / 2 to first order (qp_fabric)";

namespace {

nlohmann::json matrix(const Eigen::Matrix2d& m) { return {{m(0, 0), m(0, 1)}, {m(1, 0), m(1, 1)}}; }

nlohmann::json anisotropy(const Anisotropy& a) {
  return {{"a", a.a}, {"theta_deg", a.theta_deg}, {"along_y", a.along_y()}, {"tensor", matrix(a.tensor)}};
}

nlohmann::json network(const NetworkFabric& n) {
  return {{"contacts", n.contacts}, {"phi", matrix(n.phi)}, {"c", anisotropy(n.c)}, {"n", anisotropy(n.n)},
          {"t", anisotropy(n.t)}, {"l", anisotropy(n.l)}, {"mean_fn_N", n.mean_fn}, {"f0_N", n.f0},
          {"l0_m", n.l0}, {"qp_fabric", n.qp_fabric()}};
}

// a checked CSV with a header: the named columns of every row as numbers
struct Table {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::size_t col(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return k;
    throw Error(path + ": no column '" + name + "' in its header: not a snapshot file of this ovallab version");
  }
};

Table read_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot open '" + path + "': is it a snapshot directory (snapshots/<step>/)?");
  Table t;
  t.path = path;
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (no == 1) {
      t.header = cells;
      continue;
    }
    if (cells.size() != t.header.size())
      throw Error(path + ":" + std::to_string(no) + ": " + std::to_string(cells.size()) + " values where the header has " +
                  std::to_string(t.header.size()) + " (a damaged or cut file)");
    std::vector<double> row;
    for (const auto& c : cells) {
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      if (c.empty() || *end != '\0' || !std::isfinite(v))
        throw Error(path + ":" + std::to_string(no) + ": '" + c + "' is not a finite number");
      row.push_back(v);
    }
    t.rows.push_back(std::move(row));
  }
  if (t.header.empty()) throw Error(path + " is empty");
  return t;
}

}  // namespace

std::string fabric_json(const Fabric& f, const Rose& rose, long long step) {
  nlohmann::json j;
  j["note"] = kFabricNote;
  j["step"] = step;
  j["all"] = network(f.all);
  j["strong"] = network(f.strong);
  j["weak"] = network(f.weak);
  j["strong_fraction"] = f.all.contacts ? static_cast<double>(f.strong.contacts) / static_cast<double>(f.all.contacts) : 0.0;
  j["particles"] = {{"oriented_grains", f.oriented_grains}, {"phi_p", matrix(f.phi_p)}, {"p", anisotropy(f.p)}};
  j["rose"] = {{"bins", rose.bins},
               {"bin_deg", 180.0 / rose.bins},
               {"note", "bins over [0, 180) deg from x (n and -n in one bin), each normalised to a mean of 1: "
                        "count = 2 pi E(theta), mean_fn = the bin's mean f_n over the mean f_n"},
               {"count", rose.count},
               {"mean_fn", rose.mean_fn},
               {"orientation", rose.orientation}};
  std::ostringstream o;
  o.precision(17);
  o << j.dump(2) << "\n";
  return o.str();
}

SnapshotFabricInput read_snapshot_fabric_input(const std::string& dir) {
  const std::string cpath = dir + "/cell.json";
  std::ifstream cj(cpath);
  if (!cj) throw Error("'" + dir + "' is not a snapshot: cell.json is missing");
  Eigen::Matrix2d H;
  try {
    const nlohmann::json cell = nlohmann::json::parse(cj);
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) H(r, c) = cell.at("H_m").at(r).at(c).get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(cpath + ": not a snapshot's cell.json (" + e.what() + ")");
  }
  const Table p = read_table(dir + "/particles.csv");
  const std::size_t x = p.col("x"), y = p.col("y"), th = p.col("theta"), a = p.col("a"), b = p.col("b");
  SnapshotFabricInput in;
  for (const auto& r : p.rows) in.grains.push_back({r[th], r[a] > r[b]});
  const Table c = read_table(dir + "/contacts.csv");
  const std::size_t ci = c.col("i"), cj2 = c.col("j"), ix = c.col("image_x"), iy = c.col("image_y"), nx = c.col("nx"),
                    ny = c.col("ny"), fn = c.col("fn"), ft = c.col("ft");
  const double n = static_cast<double>(p.rows.size());
  for (std::size_t k = 0; k < c.rows.size(); ++k) {
    const auto& r = c.rows[k];
    if (!(r[ci] >= 0 && r[ci] < n && r[cj2] >= 0 && r[cj2] < n))
      throw Error(c.path + ":" + std::to_string(k + 2) + ": grain index out of range (" + std::to_string(p.rows.size()) +
                  " grains in particles.csv)");
    const auto& pi = p.rows[static_cast<std::size_t>(r[ci])];
    const auto& pj = p.rows[static_cast<std::size_t>(r[cj2])];
    const Eigen::Vector2d l = Eigen::Vector2d(pj[x], pj[y]) + H * Eigen::Vector2d(r[ix], r[iy]) - Eigen::Vector2d(pi[x], pi[y]);
    in.contacts.push_back({r[nx], r[ny], r[fn], r[ft], l.x(), l.y()});
  }
  return in;
}

}  // namespace ovallab
