#include "ovallab/files/fabric_io.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ovallab/engine/error.h"
#include "ovallab/files/csv.h"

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

CsvTable read_snapshot_table(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error("cannot open '" + path + "': is it a snapshot directory (snapshots/<step>/)?");
  const CsvTable t = read_csv(path, "a snapshot's table written by ovallab run");
  if (t.cut) throw Error(path + ":" + std::to_string(t.cut_line) + ": a partial row (a snapshot is written whole: damaged)");
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    for (std::size_t c = 0; c < t.header.size(); ++c) t.number(r, c);
  return t;
}

std::size_t snapshot_grain(const CsvTable& contacts, std::size_t row, std::size_t column, const CsvTable& particles) {
  const std::int64_t g = contacts.integer(row, column, 0, std::numeric_limits<std::int64_t>::max());
  if (static_cast<std::uint64_t>(g) >= particles.rows.size())
    contacts.fail(row, column, "= " + std::to_string(g) + " names no grain: " + particles.path + " holds " +
                                   std::to_string(particles.rows.size()) + " grains, numbered from 0");
  return static_cast<std::size_t>(g);
}

SnapshotCell read_snapshot_cell(const std::string& dir) {
  const std::string cpath = dir + "/cell.json";
  std::ifstream cj(cpath);
  if (!cj) throw Error("'" + dir + "' is not a snapshot: cell.json is missing");
  SnapshotCell s;
  nlohmann::json cell;
  try {
    cell = nlohmann::json::parse(cj);
  } catch (const nlohmann::json::exception& e) {
    throw Error(cpath + ": not JSON, a damaged snapshot (" + e.what() + ")");
  }
  const auto bad = [&](const std::string& key, const std::string& why) {
    return Error(cpath + ": key '" + key + "' " + why + " (a damaged snapshot, or not one of this ovallab version)");
  };
  const auto number = [&](const nlohmann::json& v, const std::string& key) {
    if (!v.is_number()) throw bad(key, "is not a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) throw bad(key, "is not finite");
    return x;
  };
  const auto whole = [&](const char* key, std::int64_t hi) {
    if (!cell.is_object() || !cell.contains(key)) throw bad(key, "is missing");
    const auto& v = cell[key];
    const bool ok = v.is_number_unsigned() ? v.get<std::uint64_t>() <= static_cast<std::uint64_t>(hi)
                                           : v.is_number_integer() && v.get<std::int64_t>() >= 0 && v.get<std::int64_t>() <= hi;
    if (!ok) throw bad(key, "is not a whole number in 0 .. " + std::to_string(hi));
    return v.get<std::int64_t>();
  };
  const auto text = [&](const char* key) {
    if (!cell.is_object() || !cell.contains(key) || !cell[key].is_string()) throw bad(key, "is not a string");
    return cell[key].get<std::string>();
  };
  if (!cell.is_object() || !cell.contains("H_m") || !cell["H_m"].is_array() || cell["H_m"].size() != 2)
    throw bad("H_m", "is not the 2 x 2 cell matrix");
  for (int r = 0; r < 2; ++r) {
    const auto& row = cell["H_m"][r];
    if (!row.is_array() || row.size() != 2) throw bad("H_m", "is not the 2 x 2 cell matrix");
    for (int c = 0; c < 2; ++c) s.H(r, c) = number(row[c], "H_m");
  }
  if (!(s.H.determinant() > 0)) throw bad("H_m", "is a degenerate cell (its determinant is not positive)");
  s.step = whole("step", std::numeric_limits<std::int64_t>::max());
  if (!cell.contains("time_s")) throw bad("time_s", "is missing");
  s.time_s = number(cell["time_s"], "time_s");
  if (s.time_s < 0) throw bad("time_s", "is negative");
  s.stage = text("stage");
  s.phase = text("phase");
  if (!s.phase.empty() && s.phase != "loading" && s.phase != "unloading") throw bad("phase", "is not loading, unloading or empty");
  s.cycle = static_cast<int>(whole("cycle", std::numeric_limits<int>::max()));
  return s;
}

SnapshotFabricInput read_snapshot_fabric_input(const std::string& dir) {
  const Eigen::Matrix2d H = read_snapshot_cell(dir).H;
  const CsvTable p = read_snapshot_table(dir + "/particles.csv");
  const std::size_t x = p.col("x"), y = p.col("y"), th = p.col("theta"), a = p.col("a"), b = p.col("b");
  constexpr double kTiny = std::numeric_limits<double>::min(), kHuge = std::numeric_limits<double>::max();
  SnapshotFabricInput in;
  for (std::size_t k = 0; k < p.rows.size(); ++k)
    in.grains.push_back({p.number(k, th), p.number(k, a, kTiny, kHuge) > p.number(k, b, kTiny, kHuge)});
  const CsvTable c = read_snapshot_table(dir + "/contacts.csv");
  const std::size_t ci = c.col("i"), cj = c.col("j"), ix = c.col("image_x"), iy = c.col("image_y"), nx = c.col("nx"),
                    ny = c.col("ny"), fn = c.col("fn"), ft = c.col("ft");
  for (std::size_t k = 0; k < c.rows.size(); ++k) {
    const std::size_t i = snapshot_grain(c, k, ci, p), j = snapshot_grain(c, k, cj, p);
    const Eigen::Vector2d image(static_cast<double>(c.integer(k, ix, -kSnapshotMaxImage, kSnapshotMaxImage)),
                                static_cast<double>(c.integer(k, iy, -kSnapshotMaxImage, kSnapshotMaxImage)));
    const Eigen::Vector2d l = Eigen::Vector2d(p.number(j, x), p.number(j, y)) + H * image - Eigen::Vector2d(p.number(i, x), p.number(i, y));
    const Eigen::Vector2d n(c.number(k, nx), c.number(k, ny));
    // written with 17 digits: a unit normal reads back as one to rounding
    if (std::fabs(n.norm() - 1) > 1e-9) c.fail(k, nx, "and ny are not a unit normal (|n| = " + std::to_string(n.norm()) + ")");
    in.contacts.push_back({n.x(), n.y(), c.number(k, fn), c.number(k, ft), l.x(), l.y()});
  }
  return in;
}

}  // namespace ovallab
