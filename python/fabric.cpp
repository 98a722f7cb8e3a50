// The fabric from Python: the engine's one definition (fabric.h) of a run's current state, of a
// saved snapshot, or of arrays the user brings; and the per-contact data roses are drawn from.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>

#include "ovallab/engine/error.h"
#include "ovallab/files/fabric_io.h"
#include "ovallab/protocol/run.h"
#include "ovallab/files/run_files.h"
#include "ovallab/protocol/shear_measures.h"

namespace py = pybind11;
using namespace ovallab;

namespace {

py::array_t<double> matrix2(const Eigen::Matrix2d& m) {
  py::array_t<double> a({2, 2});
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) a.mutable_at(r, c) = m(r, c);
  return a;
}

py::dict anisotropy_dict(const Anisotropy& a) {
  py::dict d;
  d["a"] = a.a, d["theta_deg"] = a.theta_deg, d["along_y"] = a.along_y(), d["tensor"] = matrix2(a.tensor);
  return d;
}

py::dict network_dict(const NetworkFabric& n) {
  py::dict d;
  d["contacts"] = n.contacts, d["phi"] = matrix2(n.phi);
  d["c"] = anisotropy_dict(n.c), d["n"] = anisotropy_dict(n.n), d["t"] = anisotropy_dict(n.t), d["l"] = anisotropy_dict(n.l);
  d["a_c"] = n.c.a, d["a_n"] = n.n.a, d["a_t"] = n.t.a, d["a_l"] = n.l.a;
  d["mean_fn"] = n.mean_fn, d["f0"] = n.f0, d["l0"] = n.l0, d["qp_fabric"] = n.qp_fabric();
  return d;
}

py::dict fabric_dict(const std::vector<FabricContact>& c, const std::vector<FabricGrain>& g) {
  const Fabric f = fabric_of(c, g);
  py::dict d;
  d["all"] = network_dict(f.all), d["strong"] = network_dict(f.strong), d["weak"] = network_dict(f.weak);
  d["strong_fraction"] = f.all.contacts ? static_cast<double>(f.strong.contacts) / static_cast<double>(f.all.contacts) : 0.0;
  d["phi_p"] = matrix2(f.phi_p), d["p"] = anisotropy_dict(f.p), d["a_p"] = f.p.a, d["oriented_grains"] = f.oriented_grains;
  d["note"] = kFabricNote;
  return d;
}

// one row per contact: its normal (and its angle in [0, 180) deg), forces, branch, network
py::dict contacts_dict(const std::vector<FabricContact>& c) {
  const auto n = static_cast<py::ssize_t>(c.size());
  py::array_t<double> nx(n), ny(n), fn(n), ft(n), lx(n), ly(n), angle(n);
  py::array_t<bool> strong(n);
  double mean = 0;
  for (const auto& k : c) mean += k.fn;
  mean = c.empty() ? 0.0 : mean / static_cast<double>(c.size());
  for (py::ssize_t k = 0; k < n; ++k) {
    const auto& e = c[static_cast<std::size_t>(k)];
    nx.mutable_data()[k] = e.nx, ny.mutable_data()[k] = e.ny, fn.mutable_data()[k] = e.fn, ft.mutable_data()[k] = e.ft;
    lx.mutable_data()[k] = e.lx, ly.mutable_data()[k] = e.ly;
    double deg = std::atan2(e.ny, e.nx) * 180.0 / 3.14159265358979323846;
    deg = std::fmod(deg + 360.0, 180.0);
    angle.mutable_data()[k] = deg;
    strong.mutable_data()[k] = e.fn > mean;
  }
  py::dict d;
  d["nx"] = nx, d["ny"] = ny, d["fn"] = fn, d["ft"] = ft, d["branch_x"] = lx, d["branch_y"] = ly;
  d["angle_deg"] = angle, d["strong"] = strong;
  return d;
}

py::dict rose_dict(const std::vector<FabricContact>& c, const std::vector<FabricGrain>& g, int bins) {
  if (bins < 2 || bins > 720) throw Error("rose: bins must be 2 .. 720, not " + std::to_string(bins));
  const Rose r = rose_of(c, g, bins);
  py::dict d;
  py::array_t<double> centre(bins);
  for (int k = 0; k < bins; ++k) centre.mutable_data()[k] = (k + 0.5) * 180.0 / bins;
  d["bin_centre_deg"] = centre, d["count"] = r.count, d["mean_fn"] = r.mean_fn, d["orientation"] = r.orientation;
  d["c"] = anisotropy_dict(r.c), d["n"] = anisotropy_dict(r.n), d["p"] = anisotropy_dict(r.p);
  return d;
}

std::vector<double> as_vector(const py::array_t<double, py::array::c_style | py::array::forcecast>& a, const char* name,
                              py::ssize_t n) {
  if (a.ndim() != 1 || (n >= 0 && a.shape(0) != n))
    throw Error(std::string("fabric_of: ") + name + " must be a 1-d array as long as nx");
  return std::vector<double>(a.data(), a.data() + a.shape(0));
}

// the paper's measures of a run's rows, as the sweep summary's columns (None where missing)
py::dict measures_dict(const Scene& scene, const std::vector<SeriesRow>& rows, int reversals) {
  const ShearMeasures m = shear_measures(rows, first_shear_stage(scene));
  const auto names = shear_measure_columns(reversals);
  const auto values = shear_measure_values(m, reversals);
  py::dict d;
  for (std::size_t k = 0; k < names.size(); ++k)
    d[py::str(names[k])] = values[k].empty() ? py::object(py::none()) : py::object(py::float_(std::stod(values[k])));
  return d;
}

}  // namespace

void bind_fabric(py::module_& m) {
  auto run = py::reinterpret_borrow<py::class_<Run>>(m.attr("Run"));
  const auto state = [](const Run& r) {
    return std::make_pair(fabric_contacts(r.sim().contacts()), fabric_grains(r.sim().particles(), r.sim().state()));
  };
  run.def("fabric", [state](const Run& r) {
       const auto [c, g] = state(r);
       return fabric_dict(c, g);
     }, "the fabric of the current state: all, strong and weak networks (phi, a_c, a_n, a_t, a_l with directions), "
        "the long axes (a_p), qp_fabric = (a_c + a_n + a_t + a_l)_yy / 2")
      .def("fabric_contacts", [state](const Run& r) { return contacts_dict(state(r).first); },
           "per contact: nx, ny, angle_deg (of the normal, in [0, 180)), fn, ft, branch_x, branch_y, strong")
      .def("rose", [state](const Run& r, int bins) {
         const auto [c, g] = state(r);
         return rose_dict(c, g, bins);
       }, py::arg("bins") = 36, "rose histograms over [0, 180) deg, each with a mean of 1: count, mean_fn, orientation");
  run.def("shear_measures", [](const Run& r, int reversals) { return measures_dict(r.scene(), r.series(), reversals); },
          py::arg("reversals") = 6, "the paper's measures of the series so far, as the sweep summary's columns");
  m.def("shear_measures", [](const std::string& dir, int reversals) {
    const RunFiles run = read_run_files(dir);  // the series checked against its scene, as the CLI reads it
    return measures_dict(run.scene, run.series, reversals);
  }, py::arg("dir"), py::arg("reversals") = 6,
     "the paper's measures of a run directory (the sweep summary's columns): start_* and r<k>_* states (e, Z, Z_mech, "
     "q/p, eps_v, a_c, a_n, a_t, a_l, a_p, ...), r<k>_Z_loss, r<k>_Z_mech_loss, loop_area_cycle_<k>");
  m.def("snapshot_fabric", [](const std::string& dir) {
    const SnapshotFabricInput in = read_snapshot_fabric_input(dir);
    return fabric_dict(in.contacts, in.grains);
  }, py::arg("dir"), "the fabric of a snapshot directory, recomputed from its contacts.csv, particles.csv and cell.json");
  m.def("snapshot_fabric_contacts", [](const std::string& dir) { return contacts_dict(read_snapshot_fabric_input(dir).contacts); },
        py::arg("dir"), "per contact of a snapshot: as Run.fabric_contacts()");
  m.def("snapshot_rose", [](const std::string& dir, int bins) {
    const SnapshotFabricInput in = read_snapshot_fabric_input(dir);
    return rose_dict(in.contacts, in.grains, bins);
  }, py::arg("dir"), py::arg("bins") = 36, "rose histograms of a snapshot directory, as Run.rose()");
  m.def("fabric_of", [](py::array_t<double, py::array::c_style | py::array::forcecast> nx,
                        py::array_t<double, py::array::c_style | py::array::forcecast> ny,
                        py::array_t<double, py::array::c_style | py::array::forcecast> fn,
                        py::array_t<double, py::array::c_style | py::array::forcecast> ft,
                        py::array_t<double, py::array::c_style | py::array::forcecast> lx,
                        py::array_t<double, py::array::c_style | py::array::forcecast> ly,
                        py::object theta) {
    const std::vector<double> vx = as_vector(nx, "nx", -1);
    const auto n = static_cast<py::ssize_t>(vx.size());
    const std::vector<double> vy = as_vector(ny, "ny", n), vfn = as_vector(fn, "fn", n), vft = as_vector(ft, "ft", n),
                              vlx = as_vector(lx, "lx", n), vly = as_vector(ly, "ly", n);
    std::vector<FabricContact> c;
    for (py::ssize_t k = 0; k < n; ++k) {
      const auto i = static_cast<std::size_t>(k);
      const double len = std::hypot(vx[i], vy[i]);
      if (!(std::fabs(len - 1.0) < 1e-6)) throw Error("fabric_of: normal " + std::to_string(k) + " is not a unit vector");
      c.push_back({vx[i], vy[i], vfn[i], vft[i], vlx[i], vly[i]});
    }
    std::vector<FabricGrain> g;
    if (!theta.is_none())
      for (double t : as_vector(theta.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>(), "theta", -1))
        g.push_back({t, true});
    return fabric_dict(c, g);
  }, py::arg("nx"), py::arg("ny"), py::arg("fn"), py::arg("ft"), py::arg("lx"), py::arg("ly"), py::arg("theta") = py::none(),
     "the fabric of contacts you bring (unit normals, forces on j, branch vectors) and long axes theta (rad)");
}
