#include "frame_builder.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "ovallab/engine/error.h"
#include "ovallab/files/csv.h"
#include "ovallab/files/fabric_io.h"
#include "ovallab/protocol/plots.h"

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

std::vector<render::RoseView> rose_views(const Rose& r) {
  char note[128];
  render::RoseView normals;
  normals.title = "contact normals";
  normals.filled = r.count;
  normals.outline = r.mean_fn;
  normals.filled_label = "count";
  normals.outline_label = "mean f_n";
  normals.fit_a = r.c.a;
  normals.fit_theta_deg = r.c.theta_deg;
  std::snprintf(note, sizeof note, "a_c = %.3f at %.0f deg, a_n = %.3f at %.0f deg", r.c.a, r.c.theta_deg, r.n.a,
                r.n.theta_deg);
  normals.note = note;
  render::RoseView axes;
  axes.title = "long axes";
  axes.filled = r.orientation;
  axes.filled_label = "grains";
  axes.fit_a = r.p.a;
  axes.fit_theta_deg = r.p.theta_deg;
  bool any = false;
  for (double v : r.orientation) any = any || v > 0;
  if (any) {
    std::snprintf(note, sizeof note, "a_p = %.3f at %.0f deg", r.p.a, r.p.theta_deg);
    axes.note = note;
  } else {
    axes.filled.clear();
    axes.note = "disks: no long axis";
  }
  return {normals, axes};
}

std::vector<render::ChartPanel> stage_panels(const std::vector<StagePlot>& plots, const std::vector<SeriesRow>& all,
                                             bool cyclic, bool now) {
  // a cyclic stage's rows of a grain gas are noise, as in stage_points
  std::vector<SeriesRow> rows;
  double p_max = 0.0;
  for (const auto& r : all) p_max = std::max(p_max, r.p_Pa);
  for (const auto& r : all)
    if (!cyclic || r.p_Pa >= 0.01 * p_max) rows.push_back(r);
  std::vector<render::ChartPanel> out;
  for (const StagePlot& sp : plots) {
    render::ChartPanel panel;
    const PlotQuantity* qx = plot_quantity(sp.x);
    const PlotQuantity* qy = plot_quantity(sp.y);
    panel.x_label = qx ? qx->label : sp.x;
    panel.y_label = qy ? qy->label : sp.y;
    panel.title = sp.title.empty() ? panel.y_label + " against " + panel.x_label : sp.title;
    panel.log_x = sp.log_x;
    const std::vector<double> x = plot_values(sp.x, rows), y = plot_values(sp.y, rows);
    const int last_cycle = rows.empty() ? 0 : rows.back().cycle, first_coloured = std::max(0, last_cycle - 4);
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (std::size_t i = 0; i < rows.size();) {
      // one line a cycle, with the next cycle's first point so that the curve has no gap
      const int cycle = cyclic ? rows[i].cycle : 0;
      render::ChartLine line;
      std::size_t j = i;
      while (j < rows.size() && (!cyclic || rows[j].cycle == cycle)) {
        line.x.push_back(x[j]), line.y.push_back(y[j]);
        // the data's range for the levels: on a log axis, of the values it can show
        if (!sp.log_x || x[j] > 0) x0 = std::min(x0, x[j]), x1 = std::max(x1, x[j]);
        y0 = std::min(y0, y[j]), y1 = std::max(y1, y[j]);
        ++j;
      }
      if (j < rows.size()) line.x.push_back(x[j]), line.y.push_back(y[j]);
      line.muted = cyclic && cycle < first_coloured;
      line.colour = cyclic ? cycle - first_coloured : 0;
      if (cyclic && !line.muted) line.label = "cycle " + std::to_string(cycle);
      panel.lines.push_back(std::move(line));
      i = j;
    }
    // the levels across the data (or across the level itself when there is no data yet)
    for (const PlotLevel& l : sp.levels) {
      render::ChartLine line;
      line.dashed = true;
      line.colour = 5;
      if (l.vertical) {
        line.x = {l.value, l.value};
        line.y = {y0 <= y1 ? y0 : l.value, y0 <= y1 ? y1 : l.value};
      } else {
        line.x = {x0 <= x1 ? x0 : 0.0, x0 <= x1 ? x1 : 1.0};
        line.y = {l.value, l.value};
      }
      panel.lines.push_back(std::move(line));
    }
    for (const PlotMarkAt& m : sp.marks) panel.points.push_back({m.x, m.y, m.label, 6});
    if (now && !rows.empty()) {
      panel.has_now = true;
      panel.now_x = x.back();
      panel.now_y = y.back();
    }
    panel.legend = out.empty();  // one legend: the cycles have the same colours in every panel
    out.push_back(std::move(panel));
  }
  return out;
}

std::vector<render::ChartPanel> run_panels(const Run& run) {
  const Protocol& p = run.protocol();
  if (p.traits().paper_figures) return {};
  const int last = static_cast<int>(run.scene().stages.size()) - 1;
  return stage_panels(p.plots(), rows_of_stage(run.series(), std::min(p.state().stage, last)), p.traits().cyclic, true);
}

render::Frame frame_from_run(const Run& run) {
  render::Frame f = frame_from_simulation(run.sim(), run.protocol(),
                                          stage_points(series_points(run.series()), run.protocol().state().stage),
                                          scene_title(run.scene()));
  f.panels = run_panels(run);
  return f;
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
  const ParticleState st = sim.state();  // copies: the engine keeps its own
  const auto& pt = sim.particles();
  const PairList pr = sim.contacts();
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
  f.roses = rose_views(rose_of(fabric_contacts(pr), fabric_grains(pt, st)));
  f.step = sim.step_count();
  f.time_s = sim.time_s();
  // labelled as its snapshot and series row are: with the phase the last step belonged to
  const StepLabels& labels = protocol.step_labels();
  f.stage_name = labels.stage_label;
  f.cycle = labels.cycle;
  f.phase = labels.phase;
  f.title = title;
  return f;
}

render::Frame frame_from_snapshot(const std::string& dir, const std::vector<render::SeriesPoint>& series,
                                  const std::string& title) {
  render::Frame f;
  const SnapshotCell cell = read_snapshot_cell(dir);
  f.cell[0] = cell.H(0, 0);
  f.cell[1] = cell.H(1, 0);
  f.cell[2] = cell.H(0, 1);
  f.cell[3] = cell.H(1, 1);
  f.step = cell.step;
  f.time_s = cell.time_s;
  f.stage_name = cell.stage;
  f.phase = cell.phase;
  f.cycle = cell.cycle;
  f.title = title;
  const CsvTable p = read_snapshot_table(dir + "/particles.csv");
  const std::size_t x = p.col("x"), y = p.col("y"), th = p.col("theta"), a = p.col("a"), b = p.col("b"), r = p.col("r_end"),
            nc = p.col("n_contacts"), w = p.col("omega"), vx = p.col("vx"), vy = p.col("vy");
  for (std::size_t k = 0; k < p.rows.size(); ++k) {
    render::ParticleView v;
    v.x = p.number(k, x);
    v.y = p.number(k, y);
    v.theta = p.number(k, th);
    try {
      // the shape as the engine builds it from a, b and r
      const OvalShape shape = OvalShape::make(p.number(k, a), p.number(k, b), p.number(k, r));
      v.a = shape.a;
      v.b = shape.b;
      v.r_end = shape.end_radius;
      v.r_side = shape.disk ? 0.0 : shape.side_radius;
    } catch (const Error& e) {
      throw Error(p.path + ":" + std::to_string(p.lines[k]) + ": " + e.what());
    }
    v.n_contacts = static_cast<int>(p.integer(k, nc, 0, 1000));
    v.omega_rad_s = p.number(k, w);
    v.vx_fluct = p.number(k, vx);
    v.vy_fluct = p.number(k, vy);
    f.particles.push_back(v);
  }
  const CsvTable c = read_snapshot_table(dir + "/contacts.csv");
  const std::size_t ci = c.col("i"), cjj = c.col("j"), ix = c.col("image_x"), iy = c.col("image_y"), fn = c.col("fn"),
            ft = c.col("ft"), sl = c.col("sliding");
  for (std::size_t k = 0; k < c.rows.size(); ++k) {
    render::ContactView v;
    v.i = static_cast<int>(snapshot_grain(c, k, ci, p));
    v.j = static_cast<int>(snapshot_grain(c, k, cjj, p));
    const auto& pi = f.particles[static_cast<std::size_t>(v.i)];
    const auto& pj = f.particles[static_cast<std::size_t>(v.j)];
    const double kx = static_cast<double>(c.integer(k, ix, -kSnapshotMaxImage, kSnapshotMaxImage)),
                 ky = static_cast<double>(c.integer(k, iy, -kSnapshotMaxImage, kSnapshotMaxImage));
    v.xi = pi.x;
    v.yi = pi.y;
    v.lx = pj.x + f.cell[0] * kx + f.cell[2] * ky - pi.x;
    v.ly = pj.y + f.cell[1] * kx + f.cell[3] * ky - pi.y;
    v.fn_N = c.number(k, fn);
    v.ft_N = c.number(k, ft);
    v.sliding = c.integer(k, sl, 0, 1) == 1;
    f.particles[static_cast<std::size_t>(v.i)].fn_sum_N += v.fn_N;
    f.particles[static_cast<std::size_t>(v.j)].fn_sum_N += v.fn_N;
    f.contacts.push_back(v);
  }
  f.series = series;
  const SnapshotFabricInput fabric = read_snapshot_fabric_input(dir);
  f.roses = rose_views(rose_of(fabric.contacts, fabric.grains));
  return f;
}

}  // namespace ovallab
