// snapshots/<step>/: the grains, contacts, cell and stress of one instant (the end of a step:
// positions, contacts, forces and stress are all evaluated there), to 17 digits so that a
// recomputation from the files agrees to round-off.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ovallab/protocol/fabric_io.h"
#include "ovallab/protocol/output.h"

namespace ovallab {
namespace {

// the image shift of j as seen from i, for grains wrapped into the cell
Eigen::Vector2i image_of(const PairList& pr, std::size_t e, const ParticleState& st) {
  const auto i = static_cast<std::size_t>(pr.i[e]), j = static_cast<std::size_t>(pr.j[e]);
  return {static_cast<int>(pr.kx[e] + image_index(st.sx[j]) - image_index(st.sx[i])),
          static_cast<int>(pr.ky[e] + image_index(st.sy[j]) - image_index(st.sy[i]))};
}

void write_vtk(const std::string& dir, const Simulation& sim, const std::vector<Eigen::Vector2d>& x) {
  // legacy VTK polydata: grain centres with shape and force fields, and every contact as a line
  // from the centre of i to the centre of the image of j that touches it. A contact across the
  // periodic boundary ends at an image point outside the cell (point data image = 1, a copy of
  // j's fields) and has crosses_boundary = 1, so ParaView draws no cell-long lines.
  const auto& st = sim.state();
  const auto& pt = sim.particles();
  const auto& pr = sim.pairs();
  const auto& H = sim.cell().H;
  const std::size_t n = pt.size();
  std::vector<std::size_t> owner(n);  // the grain each point shows
  for (std::size_t k = 0; k < n; ++k) owner[k] = k;
  std::vector<Eigen::Vector2d> points = x;
  std::vector<std::array<std::size_t, 2>> lines;
  std::vector<std::size_t> contact;  // the pair of each line
  std::vector<int> crosses;
  for (std::size_t e = 0; e < pr.size(); ++e) {
    if (!pr.touching[e]) continue;
    const auto i = static_cast<std::size_t>(pr.i[e]), j = static_cast<std::size_t>(pr.j[e]);
    const Eigen::Vector2i k = image_of(pr, e, st);
    std::size_t end = j;
    if (k != Eigen::Vector2i::Zero()) {
      end = points.size();
      points.push_back(x[j] + H * k.cast<double>());
      owner.push_back(j);
    }
    lines.push_back({i, end});
    contact.push_back(e);
    crosses.push_back(k != Eigen::Vector2i::Zero());
  }
  std::ostringstream v;
  v.precision(17);
  v << "# vtk DataFile Version 3.0\novallab step " << sim.step_count() << "\nASCII\nDATASET POLYDATA\n";
  v << "POINTS " << points.size() << " double\n";
  for (const auto& p : points) v << p.x() << ' ' << p.y() << " 0\n";
  v << "LINES " << lines.size() << ' ' << 3 * lines.size() << '\n';
  for (const auto& l : lines) v << "2 " << l[0] << ' ' << l[1] << '\n';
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
  v << "CELL_DATA " << lines.size() << "\n";
  const auto cell = [&](const char* name, auto f) {
    v << "SCALARS " << name << " double 1\nLOOKUP_TABLE default\n";
    for (std::size_t c = 0; c < lines.size(); ++c) v << f(contact[c]) << '\n';
  };
  cell("fn", [&](std::size_t e) { return pr.fn[e]; });
  cell("ft", [&](std::size_t e) { return pr.ft[e]; });
  cell("overlap", [&](std::size_t e) { return pr.overlap[e]; });
  v << "SCALARS sliding int 1\nLOOKUP_TABLE default\n";
  for (std::size_t c = 0; c < lines.size(); ++c) v << int(pr.sliding[contact[c]]) << '\n';
  v << "SCALARS crosses_boundary int 1\nLOOKUP_TABLE default\n";
  for (int c : crosses) v << c << '\n';
  write_file_atomic(dir + "/grains.vtk", v.str());
}

}  // namespace

void write_snapshot(const std::string& run_dir, const Simulation& sim, const Protocol& protocol, bool vtk) {
  const std::string dir = run_dir + "/snapshots/" + std::to_string(sim.step_count());
  std::filesystem::create_directories(dir);
  const auto& st = sim.state();
  const auto& pt = sim.particles();
  const auto& cellm = sim.cell();
  const std::size_t n = pt.size();
  std::vector<Eigen::Vector2d> x(n);
  for (std::size_t k = 0; k < n; ++k) x[k] = cellm.wrapped_position(st.sx[k], st.sy[k]);

  std::ostringstream p;
  p.precision(17);
  p << "id,x,y,theta,a,b,r_end,vx,vy,omega,fx,fy,torque,n_contacts\n";
  for (std::size_t k = 0; k < n; ++k) {
    const auto& s = pt.shape[k];
    p << k << ',' << x[k].x() << ',' << x[k].y() << ',' << st.theta[k] << ',' << s.a << ',' << s.b << ','
      << s.end_radius << ',' << st.vx[k] << ',' << st.vy[k] << ',' << st.omega[k] << ',' << st.fx[k]
      << ',' << st.fy[k] << ',' << st.torque[k] << ',' << st.n_contacts[k] << '\n';
  }
  write_file_atomic(dir + "/particles.csv", p.str());

  // image shift of j relative to the wrapped positions written above
  const auto& pr = sim.pairs();
  std::ostringstream c;
  c.precision(17);
  c << "i,j,image_x,image_y,cx,cy,nx,ny,overlap,fn,ft,sliding\n";
  for (std::size_t e = 0; e < pr.size(); ++e) {
    if (!pr.touching[e]) continue;
    const auto i = static_cast<std::size_t>(pr.i[e]);
    const Eigen::Vector2i k = image_of(pr, e, st);
    c << pr.i[e] << ',' << pr.j[e] << ',' << k.x() << ',' << k.y() << ',' << x[i].x() + pr.cx[e] << ','
      << x[i].y() + pr.cy[e] << ',' << pr.nx[e] << ',' << pr.ny[e] << ',' << pr.overlap[e] << ',' << pr.fn[e]
      << ',' << pr.ft[e] << ',' << int(pr.sliding[e]) << '\n';
  }
  write_file_atomic(dir + "/contacts.csv", c.str());

  // what the step belonged to: a reversal's snapshot is the end of the phase it ends
  const StepLabels& labels = protocol.step_labels();
  nlohmann::json cell;
  const auto& H = cellm.H;
  cell["H_m"] = {{H(0, 0), H(0, 1)}, {H(1, 0), H(1, 1)}};
  cell["thickness_m"] = cellm.thickness_m;
  cell["step"] = sim.step_count();
  cell["time_s"] = sim.time_s();
  cell["stage_index"] = labels.stage;
  cell["stage"] = labels.stage_label;
  cell["phase"] = labels.phase;
  cell["cycle"] = labels.cycle;
  const auto& m = sim.material();
  cell["material"] = {{"kn_N_m", m.kn_N_m}, {"kt_N_m", m.kt_N_m}, {"friction", m.friction},
                      {"density_kg_m3", m.density_kg_m3}, {"thickness_m", m.thickness_m},
                      {"damping", damping_name(m.damping)}, {"damping_coefficient", m.damping_coefficient}};
  const auto& sg = sim.stress().sigma;
  cell["stress_Pa"] = {{sg(0, 0), sg(0, 1)}, {sg(1, 0), sg(1, 1)}};
  cell["stress_note"] = "Love-Weber: (1/(A t)) sum_c f_c (x) l_c over contacts.csv, f the force on j, l from i to j";
  std::ostringstream js;
  js.precision(17);
  js << cell.dump(2) << "\n";
  write_file_atomic(dir + "/cell.json", js.str());

  // the fabric of the same contacts and grains, with its roses
  const std::vector<FabricContact> fc = fabric_contacts(pr);
  const std::vector<FabricGrain> fg = fabric_grains(pt, st);
  write_file_atomic(dir + "/fabric.json", fabric_json(fabric_of(fc, fg), rose_of(fc, fg), sim.step_count()));

  if (vtk) write_vtk(dir, sim, x);
}

}  // namespace ovallab
