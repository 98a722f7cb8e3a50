#include "frame_builder.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ovallab/engine/error.h"

namespace ovallab {

render::SeriesPoint series_point(const SeriesRow& r) {
  render::SeriesPoint p;
  p.eps_1 = r.eps_1;
  p.eps_2 = r.eps_2;
  p.eps_v = r.eps_v;
  p.gamma = r.gamma;
  p.q_over_p = r.q_over_p;
  p.p_Pa = r.p_Pa;
  p.Z = r.Z;
  p.void_ratio = r.void_ratio;
  p.cycle = r.cycle;
  p.stage = r.stage;
  return p;
}

std::vector<render::SeriesPoint> stage_points(const std::vector<render::SeriesPoint>& all, int stage) {
  // q/p of a gas of grains (p below 1 % of the stage's largest p, a few contacts) is noise
  // between -1 and 1, not a stress ratio: those rows are not plotted
  double p_max = 0.0;
  for (const auto& p : all)
    if (p.stage == stage) p_max = std::max(p_max, p.p_Pa);
  std::vector<render::SeriesPoint> out;
  for (const auto& p : all)
    if (p.stage == stage && p.p_Pa >= 0.01 * p_max) out.push_back(p);
  return out;
}

std::vector<render::SeriesPoint> series_points(const std::vector<SeriesRow>& rows) {
  std::vector<render::SeriesPoint> out;
  out.reserve(rows.size());
  for (const auto& r : rows) out.push_back(series_point(r));
  return out;
}

render::Frame frame_from_run(const Run& run) {
  return frame_from_simulation(run.sim(), run.protocol(),
                               stage_points(series_points(run.series()), run.protocol().state().stage),
                               run.scene().name);
}

render::Frame frame_from_simulation(const Simulation& sim, const Protocol& protocol,
                                    const std::vector<render::SeriesPoint>& series,
                                    const std::string& title) {
  render::Frame f;
  const auto& H = sim.cell().H;
  f.cell[0] = H(0, 0);
  f.cell[1] = H(1, 0);
  f.cell[2] = H(0, 1);
  f.cell[3] = H(1, 1);
  const auto& st = sim.state();
  const auto& pt = sim.particles();
  const auto& pr = sim.pairs();
  f.particles.resize(pt.size());
  std::vector<double> wx(pt.size()), wy(pt.size());
  for (std::size_t p = 0; p < pt.size(); ++p) {
    const Eigen::Vector2d x = sim.cell().wrapped_position(st.sx[p], st.sy[p]);
    wx[p] = x.x();
    wy[p] = x.y();
    auto& v = f.particles[p];
    v.x = wx[p];
    v.y = wy[p];
    v.theta = st.theta[p];
    v.a = pt.shape[p].a;
    v.b = pt.shape[p].b;
    v.r_end = pt.shape[p].end_radius;
    v.r_side = pt.shape[p].disk ? 0.0 : pt.shape[p].side_radius;
    v.n_contacts = st.n_contacts[p];
    v.omega_rad_s = st.omega[p];
    v.vx_fluct = st.vx[p];
    v.vy_fluct = st.vy[p];
  }
  for (std::size_t e = 0; e < pr.size(); ++e) {
    if (!pr.touching[e]) continue;
    const int i = pr.i[e], j = pr.j[e];
    f.particles[static_cast<std::size_t>(i)].fn_sum_N += pr.fn[e];
    f.particles[static_cast<std::size_t>(j)].fn_sum_N += pr.fn[e];
    render::ContactView c;
    c.i = i;
    c.j = j;
    c.xi = wx[static_cast<std::size_t>(i)];
    c.yi = wy[static_cast<std::size_t>(i)];
    c.lx = pr.lx[e];
    c.ly = pr.ly[e];
    c.fn_N = pr.fn[e];
    c.ft_N = pr.ft[e];
    c.sliding = pr.sliding[e] != 0;
    f.contacts.push_back(c);
  }
  f.series = series;
  f.step = sim.step_count();
  f.time_s = sim.time_s();
  f.stage_name = protocol.stage_label();
  f.cycle = protocol.cycle_number();
  f.phase = protocol.phase_label();
  f.title = title;
  return f;
}

namespace {

// rows of a CSV with a header, as column name -> values
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& name, const std::string& path) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return static_cast<int>(k);
    throw Error(path + ": no column '" + name + "'");
  }
};

Csv read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot open '" + path + "'");
  Csv c;
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (first) c.header = cells;
    else if (cells.size() == c.header.size()) c.rows.push_back(cells);  // a cut last line is skipped
    first = false;
  }
  return c;
}

}  // namespace

std::vector<render::SeriesPoint> read_series_csv(const std::string& path, long long up_to_step) {
  const Csv c = read_csv(path);
  const int step = c.col("step", path), e1 = c.col("eps_1", path), e2 = c.col("eps_2", path),
            ev = c.col("eps_v", path), g = c.col("gamma", path), qp = c.col("q_over_p", path),
            p = c.col("p_Pa", path), z = c.col("Z", path), e = c.col("void_ratio", path),
            cy = c.col("cycle", path), stg = c.col("stage", path);
  std::vector<render::SeriesPoint> out;
  for (const auto& r : c.rows) {
    if (up_to_step >= 0 && std::stoll(r[step]) > up_to_step) break;
    render::SeriesPoint s;
    s.eps_1 = std::stod(r[e1]);
    s.eps_2 = std::stod(r[e2]);
    s.eps_v = std::stod(r[ev]);
    s.gamma = std::stod(r[g]);
    s.q_over_p = std::stod(r[qp]);
    s.p_Pa = std::stod(r[p]);
    s.Z = std::stod(r[z]);
    s.void_ratio = std::stod(r[e]);
    s.cycle = std::stoi(r[cy]);
    s.stage = std::stoi(r[stg]);
    out.push_back(s);
  }
  return out;
}

render::Frame frame_from_snapshot(const std::string& dir, const std::vector<render::SeriesPoint>& series,
                                  const std::string& title) {
  render::Frame f;
  std::ifstream cj(dir + "/cell.json");
  if (!cj) throw Error("'" + dir + "' is not a snapshot: cell.json is missing");
  const nlohmann::json cell = nlohmann::json::parse(cj);
  f.cell[0] = cell["H_m"][0][0];
  f.cell[1] = cell["H_m"][1][0];
  f.cell[2] = cell["H_m"][0][1];
  f.cell[3] = cell["H_m"][1][1];
  f.step = cell["step"];
  f.time_s = cell["time_s"];
  f.stage_name = cell["stage"];
  f.phase = cell["phase"];
  f.cycle = cell["cycle"];
  f.title = title;
  const std::string pp = dir + "/particles.csv";
  const Csv p = read_csv(pp);
  const int x = p.col("x", pp), y = p.col("y", pp), th = p.col("theta", pp), a = p.col("a", pp),
            b = p.col("b", pp), r = p.col("r_end", pp), nc = p.col("n_contacts", pp), w = p.col("omega", pp),
            vx = p.col("vx", pp), vy = p.col("vy", pp);
  for (const auto& row : p.rows) {
    render::ParticleView v;
    v.x = std::stod(row[x]);
    v.y = std::stod(row[y]);
    v.theta = std::stod(row[th]);
    // the shape as the engine builds it from a, b and r
    const OvalShape shape = OvalShape::make(std::stod(row[a]), std::stod(row[b]), std::stod(row[r]));
    v.a = shape.a;
    v.b = shape.b;
    v.r_end = shape.end_radius;
    v.r_side = shape.disk ? 0.0 : shape.side_radius;
    v.n_contacts = std::stoi(row[nc]);
    v.omega_rad_s = std::stod(row[w]);
    v.vx_fluct = std::stod(row[vx]);
    v.vy_fluct = std::stod(row[vy]);
    f.particles.push_back(v);
  }
  const std::string cp = dir + "/contacts.csv";
  const Csv c = read_csv(cp);
  const int ci = c.col("i", cp), cjj = c.col("j", cp), ix = c.col("image_x", cp), iy = c.col("image_y", cp),
            fn = c.col("fn", cp), ft = c.col("ft", cp), sl = c.col("sliding", cp);
  for (const auto& row : c.rows) {
    render::ContactView v;
    v.i = std::stoi(row[ci]);
    v.j = std::stoi(row[cjj]);
    const auto& pi = f.particles.at(static_cast<std::size_t>(v.i));
    const auto& pj = f.particles.at(static_cast<std::size_t>(v.j));
    const double kx = std::stod(row[ix]), ky = std::stod(row[iy]);
    v.xi = pi.x;
    v.yi = pi.y;
    v.lx = pj.x + f.cell[0] * kx + f.cell[2] * ky - pi.x;
    v.ly = pj.y + f.cell[1] * kx + f.cell[3] * ky - pi.y;
    v.fn_N = std::stod(row[fn]);
    v.ft_N = std::stod(row[ft]);
    v.sliding = row[sl] == "1";
    f.particles[static_cast<std::size_t>(v.i)].fn_sum_N += v.fn_N;
    f.particles[static_cast<std::size_t>(v.j)].fn_sum_N += v.fn_N;
    f.contacts.push_back(v);
  }
  f.series = series;
  return f;
}

}  // namespace ovallab
