// snapshots/<step>/: the grains, contacts, cell and stress of one instant (the end of a step:
// positions, contacts, forces and stress are all evaluated there), to 17 digits so that a
// recomputation from the files agrees to round-off; the files for ParaView in snapshot_vtk.cpp.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ovallab/files/fabric_io.h"
#include "ovallab/files/output.h"
#include "snapshot_vtk.h"

namespace ovallab {

namespace {

std::string snapshot_dir(const std::string& run_dir, const Simulation& sim) {
  const std::string dir = run_dir + "/snapshots/" + std::to_string(sim.step_count());
  std::filesystem::create_directories(dir);
  return dir;
}

std::vector<Eigen::Vector2d> wrapped_centres(const Simulation& sim) {
  std::vector<Eigen::Vector2d> x(sim.particles().size());
  const auto& rows = sim.data().grains;
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = sim.cell().wrapped_position(rows[k].sx, rows[k].sy);
  return x;
}

void write_csv(const std::string& dir, const Simulation& sim, const std::vector<Eigen::Vector2d>& x) {
  const ParticleState st = sim.state();  // a copy
  const auto& pt = sim.particles();
  const std::size_t n = pt.size();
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
  const PairList pr = sim.contacts();  // a copy with the evaluation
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
}

}  // namespace

void write_snapshot_csv(const std::string& run_dir, const Simulation& sim) {
  write_csv(snapshot_dir(run_dir, sim), sim, wrapped_centres(sim));
}

void write_snapshot_vtk(const std::string& run_dir, const Simulation& sim, VtkForm form) {
  write_snapshot_vtk(run_dir, snapshot_dir(run_dir, sim), sim, wrapped_centres(sim), form);
}

void write_snapshot(const std::string& run_dir, const Simulation& sim, const Protocol& protocol, VtkForm vtk) {
  const std::string dir = snapshot_dir(run_dir, sim);
  const std::vector<Eigen::Vector2d> x = wrapped_centres(sim);
  write_csv(dir, sim, x);
  const ParticleState st = sim.state();  // a copy
  const auto& pt = sim.particles();
  const auto& cellm = sim.cell();
  const PairList pr = sim.contacts();  // a copy with the evaluation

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

  write_snapshot_vtk(run_dir, dir, sim, x, vtk);
}

}  // namespace ovallab
