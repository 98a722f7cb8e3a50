// The snapshots' files for ParaView: VTK XML with appended binary data (grains.vtu,
// contacts.vtu, cell.vtu, and snapshots.pvd over the run), or the legacy ASCII grains.vtk.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ovallab/engine/error.h"
#include "snapshot_vtk.h"
#include "ovallab/files/vtk_xml.h"

namespace ovallab {
namespace fs = std::filesystem;

Eigen::Vector2i image_of(const PairList& pr, std::size_t e, const ParticleState& st) {
  const auto i = static_cast<std::size_t>(pr.i[e]), j = static_cast<std::size_t>(pr.j[e]);
  return {static_cast<int>(pr.kx[e] + image_index(st.sx[j]) - image_index(st.sx[i])),
          static_cast<int>(pr.ky[e] + image_index(st.sy[j]) - image_index(st.sy[i]))};
}

namespace {

// every contact as a line from the centre of i to the centre of the image of j that touches
// it. A contact across the periodic boundary ends at an image point outside the cell (a copy of
// j, image = 1) and has crosses_boundary = 1, so ParaView draws no cell-long lines.
struct ContactLines {
  std::vector<Eigen::Vector2d> points;   // the grains' centres, then the image points
  std::vector<std::size_t> owner;        // the grain each point shows
  std::vector<std::array<std::int32_t, 2>> lines;
  std::vector<std::size_t> contact;      // the pair of each line
  std::vector<Eigen::Vector2i> image;    // its image shift of j
};

ContactLines contact_lines(const Simulation& sim, const std::vector<Eigen::Vector2d>& x) {
  const ParticleState st = sim.state();  // a copy
  const PairList pr = sim.contacts();  // a copy with the evaluation
  const auto& H = sim.cell().H;
  ContactLines c;
  c.points = x;
  c.owner.resize(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) c.owner[k] = k;
  for (std::size_t e = 0; e < pr.size(); ++e) {
    if (!pr.touching[e]) continue;
    const auto i = static_cast<std::size_t>(pr.i[e]), j = static_cast<std::size_t>(pr.j[e]);
    const Eigen::Vector2i k = image_of(pr, e, st);
    auto end = static_cast<std::int32_t>(j);
    if (k != Eigen::Vector2i::Zero()) {
      end = static_cast<std::int32_t>(c.points.size());
      c.points.push_back(x[j] + H * k.cast<double>());
      c.owner.push_back(j);
    }
    c.lines.push_back({static_cast<std::int32_t>(i), end});
    c.contact.push_back(e);
    c.image.push_back(k);
  }
  return c;
}

void write_legacy(const std::string& dir, const Simulation& sim, const std::vector<Eigen::Vector2d>& x) {
  const ParticleState st = sim.state();  // a copy
  const auto& pt = sim.particles();
  const PairList pr = sim.contacts();  // a copy with the evaluation
  const std::size_t n = pt.size();
  const ContactLines cl = contact_lines(sim, x);
  const auto& points = cl.points;
  const auto& owner = cl.owner;
  std::ostringstream v;
  v.precision(17);
  v << "# vtk DataFile Version 3.0\novallab step " << sim.step_count() << "\nASCII\nDATASET POLYDATA\n";
  v << "POINTS " << points.size() << " double\n";
  for (const auto& p : points) v << p.x() << ' ' << p.y() << " 0\n";
  v << "LINES " << cl.lines.size() << ' ' << 3 * cl.lines.size() << '\n';
  for (const auto& l : cl.lines) v << "2 " << l[0] << ' ' << l[1] << '\n';
  v << "POINT_DATA " << points.size() << "\n";
  const auto point = [&](const char* name, auto f) {
    v << "SCALARS " << name << " double 1\nLOOKUP_TABLE default\n";
    for (std::size_t k = 0; k < points.size(); ++k) v << f(owner[k]) << '\n';
  };
  point("id", [&](std::size_t p) { return double(p); });
  point("a", [&](std::size_t p) { return pt.shape[p].a; });
  point("b", [&](std::size_t p) { return pt.shape[p].b; });
  point("r_end", [&](std::size_t p) { return pt.shape[p].end_radius; });
  point("theta", [&](std::size_t p) { return st.theta[p]; });
  point("n_contacts", [&](std::size_t p) { return double(st.n_contacts[p]); });
  point("omega", [&](std::size_t p) { return st.omega[p]; });
  v << "SCALARS image int 1\nLOOKUP_TABLE default\n";
  for (std::size_t k = 0; k < points.size(); ++k) v << (k >= n) << '\n';
  v << "VECTORS orientation double\n";
  for (std::size_t k = 0; k < points.size(); ++k) v << st.cos_theta[owner[k]] << ' ' << st.sin_theta[owner[k]] << " 0\n";
  v << "VECTORS force double\n";
  for (std::size_t k = 0; k < points.size(); ++k) v << st.fx[owner[k]] << ' ' << st.fy[owner[k]] << " 0\n";
  v << "CELL_DATA " << cl.lines.size() << "\n";
  const auto cell = [&](const char* name, auto f) {
    v << "SCALARS " << name << " double 1\nLOOKUP_TABLE default\n";
    for (std::size_t c = 0; c < cl.lines.size(); ++c) v << f(cl.contact[c]) << '\n';
  };
  cell("fn", [&](std::size_t e) { return pr.fn[e]; });
  cell("ft", [&](std::size_t e) { return pr.ft[e]; });
  cell("overlap", [&](std::size_t e) { return pr.overlap[e]; });
  v << "SCALARS sliding int 1\nLOOKUP_TABLE default\n";
  for (std::size_t c = 0; c < cl.lines.size(); ++c) v << int(pr.sliding[cl.contact[c]]) << '\n';
  v << "SCALARS crosses_boundary int 1\nLOOKUP_TABLE default\n";
  for (const auto& k : cl.image) v << int(k != Eigen::Vector2i::Zero()) << '\n';
  write_file_atomic(dir + "/grains.vtk", v.str());
}

// the time and step of the snapshot in every file, as ParaView's readers look for them
void add_time(VtuPiece& piece, const Simulation& sim) {
  piece.add_field_array(vtk_float64("TimeValue", {sim.time_s()}));
  piece.add_field_array(vtk_int64("step", {sim.step_count()}));
}

// grains.vtu: one vertex per grain at its centre, with glyph-ready shape attributes (ParaView:
// Glyph, sphere or 2D glyph, orientation "orientation", scale by the components of "half_axes")
void write_grains_vtu(const std::string& dir, const Simulation& sim, const std::vector<Eigen::Vector2d>& x, bool zlib) {
  const ParticleState st = sim.state();  // a copy
  const auto& pt = sim.particles();
  const PairList pr = sim.contacts();  // a copy with the evaluation
  const std::size_t n = pt.size();
  VtuPiece g;
  std::vector<double> xy(2 * n);
  for (std::size_t p = 0; p < n; ++p) {
    xy[2 * p] = x[p].x();
    xy[2 * p + 1] = x[p].y();
  }
  g.set_points(xy);
  std::vector<std::int32_t> conn(n), offsets(n);
  for (std::size_t p = 0; p < n; ++p) {
    conn[p] = static_cast<std::int32_t>(p);
    offsets[p] = static_cast<std::int32_t>(p + 1);
  }
  g.set_cells(conn, offsets, VtkCell::Vertex);
  const auto scalar = [&](const char* name, auto f) {
    std::vector<double> v(n);
    for (std::size_t p = 0; p < n; ++p) v[p] = f(p);
    g.add_point_array(vtk_float64(name, v));
  };
  const auto vector = [&](const char* name, auto f, bool single) {
    std::vector<double> v(3 * n, 0.0);
    for (std::size_t p = 0; p < n; ++p) {
      const std::array<double, 3> t = f(p);
      std::copy(t.begin(), t.end(), v.begin() + static_cast<std::ptrdiff_t>(3 * p));
    }
    g.add_point_array(single ? vtk_float32(name, v, 3) : vtk_float64(name, v, 3));
  };
  std::vector<std::int32_t> id(n);
  for (std::size_t p = 0; p < n; ++p) id[p] = static_cast<std::int32_t>(p);
  g.add_point_array(vtk_int32("id", id));
  scalar("a", [&](std::size_t p) { return pt.shape[p].a; });
  scalar("b", [&](std::size_t p) { return pt.shape[p].b; });
  scalar("r_end", [&](std::size_t p) { return pt.shape[p].end_radius; });
  scalar("theta", [&](std::size_t p) { return st.theta[p]; });
  // the glyphs' attributes: single precision is plenty to draw with
  vector("orientation", [&](std::size_t p) { return std::array<double, 3>{st.cos_theta[p], st.sin_theta[p], 0}; }, true);
  vector("half_axes", [&](std::size_t p) { return std::array<double, 3>{pt.shape[p].a, pt.shape[p].b, pt.shape[p].b}; }, true);
  vector("velocity", [&](std::size_t p) { return std::array<double, 3>{st.vx[p], st.vy[p], 0}; }, false);
  scalar("omega", [&](std::size_t p) { return st.omega[p]; });
  vector("force", [&](std::size_t p) { return std::array<double, 3>{st.fx[p], st.fy[p], 0}; }, false);
  scalar("torque", [&](std::size_t p) { return st.torque[p]; });
  g.add_point_array(vtk_int32("n_contacts", st.n_contacts));
  // the sum of the normal forces on each grain: what the lab's frames colour by
  std::vector<double> fn_sum(n, 0.0);
  for (std::size_t e = 0; e < pr.size(); ++e)
    if (pr.touching[e]) {
      fn_sum[static_cast<std::size_t>(pr.i[e])] += pr.fn[e];
      fn_sum[static_cast<std::size_t>(pr.j[e])] += pr.fn[e];
    }
  g.add_point_array(vtk_float64("fn_sum", fn_sum));
  add_time(g, sim);
  write_file_atomic(dir + "/grains.vtu", g.text(zlib));
}

// contacts.vtu: the grains' centres and the image points, and a line per contact with its forces
void write_contacts_vtu(const std::string& dir, const Simulation& sim, const std::vector<Eigen::Vector2d>& x, bool zlib) {
  const PairList pr = sim.contacts();  // a copy with the evaluation
  const ContactLines cl = contact_lines(sim, x);
  const std::size_t np = cl.points.size(), nc = cl.lines.size();
  VtuPiece c;
  std::vector<double> xy(2 * np);
  for (std::size_t k = 0; k < np; ++k) {
    xy[2 * k] = cl.points[k].x();
    xy[2 * k + 1] = cl.points[k].y();
  }
  c.set_points(xy);
  std::vector<std::int32_t> conn(2 * nc), offsets(nc);
  for (std::size_t l = 0; l < nc; ++l) {
    conn[2 * l] = cl.lines[l][0];
    conn[2 * l + 1] = cl.lines[l][1];
    offsets[l] = static_cast<std::int32_t>(2 * l + 2);
  }
  c.set_cells(conn, offsets, VtkCell::Line);
  std::vector<std::int32_t> grain(np);
  std::vector<std::uint8_t> image_point(np);
  for (std::size_t k = 0; k < np; ++k) {
    grain[k] = static_cast<std::int32_t>(cl.owner[k]);
    image_point[k] = k >= x.size();
  }
  c.add_point_array(vtk_int32("grain", grain));
  c.add_point_array(vtk_uint8("image", image_point));
  std::vector<std::int32_t> ij(2 * nc), shift(2 * nc);
  std::vector<double> fn(nc), ft(nc), overlap(nc), normal(3 * nc, 0.0), point(3 * nc, 0.0), force(3 * nc, 0.0);
  std::vector<std::uint8_t> sliding(nc), crosses(nc);
  for (std::size_t l = 0; l < nc; ++l) {
    const std::size_t e = cl.contact[l];
    const auto i = static_cast<std::size_t>(pr.i[e]);
    ij[2 * l] = pr.i[e];
    ij[2 * l + 1] = pr.j[e];
    shift[2 * l] = cl.image[l].x();
    shift[2 * l + 1] = cl.image[l].y();
    fn[l] = pr.fn[e];
    ft[l] = pr.ft[e];
    overlap[l] = pr.overlap[e];
    normal[3 * l] = pr.nx[e];
    normal[3 * l + 1] = pr.ny[e];
    point[3 * l] = x[i].x() + pr.cx[e];
    point[3 * l + 1] = x[i].y() + pr.cy[e];
    // the force on j: fn along n, ft along t = (-n_y, n_x)
    force[3 * l] = pr.fn[e] * pr.nx[e] - pr.ft[e] * pr.ny[e];
    force[3 * l + 1] = pr.fn[e] * pr.ny[e] + pr.ft[e] * pr.nx[e];
    sliding[l] = pr.sliding[e];
    crosses[l] = cl.image[l] != Eigen::Vector2i::Zero();
  }
  c.add_cell_array(vtk_int32("ij", ij, 2));
  c.add_cell_array(vtk_int32("image_shift", shift, 2));
  c.add_cell_array(vtk_float64("fn", fn));
  c.add_cell_array(vtk_float64("ft", ft));
  c.add_cell_array(vtk_float64("overlap", overlap));
  c.add_cell_array(vtk_float64("normal", normal, 3));
  c.add_cell_array(vtk_float64("contact_point", point, 3));
  c.add_cell_array(vtk_float64("force", force, 3));
  c.add_cell_array(vtk_uint8("sliding", sliding));
  c.add_cell_array(vtk_uint8("crosses_boundary", crosses));
  add_time(c, sim);
  write_file_atomic(dir + "/contacts.vtu", c.text(zlib));
}

// cell.vtu: the periodic cell as one quadrilateral, its matrix and stress as field data
void write_cell_vtu(const std::string& dir, const Simulation& sim, bool zlib) {
  const auto& H = sim.cell().H;
  VtuPiece c;
  c.set_points({0, 0, H(0, 0), H(1, 0), H(0, 0) + H(0, 1), H(1, 0) + H(1, 1), H(0, 1), H(1, 1)});
  c.set_cells({0, 1, 2, 3}, {4}, VtkCell::Polygon);
  const auto& s = sim.stress().sigma;
  c.add_field_array(vtk_float64("H_m", {H(0, 0), H(0, 1), H(1, 0), H(1, 1)}, 4));
  c.add_field_array(vtk_float64("stress_Pa", {s(0, 0), s(0, 1), s(1, 0), s(1, 1)}, 4));
  add_time(c, sim);
  write_file_atomic(dir + "/cell.vtu", c.text(zlib));
}

}  // namespace

void write_snapshot_vtk(const std::string& run_dir, const std::string& dir, const Simulation& sim,
                        const std::vector<Eigen::Vector2d>& x, VtkForm form) {
  if (form == VtkForm::None) return;
  if (form == VtkForm::Legacy) return write_legacy(dir, sim, x);
  const bool zlib = form == VtkForm::XmlZlib;
  write_grains_vtu(dir, sim, x, zlib);
  write_contacts_vtu(dir, sim, x, zlib);
  write_cell_vtu(dir, sim, zlib);
  write_pvd(run_dir);
}

// snapshots.pvd: every snapshot that has all its .vtu files, by step, at its time (cell.json's), so
// that ParaView opens the run as a time series. Rewritten whole (atomically) after each snapshot:
// a resumed run's later snapshots replace the ones the checkpoint did not keep.
void write_pvd(const std::string& run_dir) {
  std::vector<std::pair<std::int64_t, PvdEntry>> found;
  const fs::path snaps = fs::path(run_dir) / "snapshots";
  if (!fs::is_directory(snaps)) return;
  for (const auto& d : fs::directory_iterator(snaps)) {
    const std::string name = d.path().filename().string();
    if (!d.is_directory() || name.empty() || !std::all_of(name.begin(), name.end(), ::isdigit)) continue;
    // only a whole snapshot: a run killed between its files leaves grains.vtu without the rest
    const auto has = [&](const char* f) { return fs::exists(d.path() / f); };
    if (!has("grains.vtu") || !has("contacts.vtu") || !has("cell.vtu") || !has("cell.json")) continue;
    std::ifstream in(d.path() / "cell.json");
    const nlohmann::json cell = nlohmann::json::parse(in, nullptr, false);
    if (cell.is_discarded() || !cell.contains("time_s")) continue;  // not a whole snapshot yet
    PvdEntry e;
    e.time_s = cell["time_s"].get<double>();
    for (const char* f : {"grains.vtu", "contacts.vtu", "cell.vtu"}) e.files.push_back("snapshots/" + name + "/" + f);
    found.emplace_back(std::stoll(name), e);
  }
  std::sort(found.begin(), found.end(), [](const auto& u, const auto& v) { return u.first < v.first; });
  std::vector<PvdEntry> entries;
  for (auto& f : found) entries.push_back(std::move(f.second));
  write_file_atomic(run_dir + "/snapshots.pvd", pvd_text(entries));
}

VtkForm vtk_form(const OutputSpec& o) {
  if (!o.vtk) return VtkForm::None;
  if (o.vtk_format == "legacy") return VtkForm::Legacy;
  if (o.vtk_format == "xml+zlib") return VtkForm::XmlZlib;
  return VtkForm::Xml;
}

}  // namespace ovallab
