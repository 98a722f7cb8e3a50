// The Python module: the same engine and protocol as the CLI (ovallab::Run), no second
// implementation. The grain state arrays are read-only numpy views of arrays the Python Run
// owns (GrainArrays below), refreshed from the engine's state (Simulation::export_state, a const
// read) by every call that changes it, so the views follow the run; other arrays (world
// positions, shapes, contacts, the series) are copies.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>
#include <variant>

#include "frame_builder.h"
#include "ovallab/engine/error.h"
#include "ovallab/files/csv.h"
#include "ovallab/protocol/estimate.h"
#include "ovallab/files/fabric_io.h"
#include "ovallab/protocol/run.h"
#include "ovallab/files/run_files.h"
#include "ovallab/protocol/schema.h"
#ifdef OVALLAB_HAVE_RENDER
#include "ovallab/render/osmesa_context.h"
#include "ovallab/render/renderer.h"
#endif

namespace py = pybind11;
using namespace ovallab;

namespace {

// a Python value (from a dict) as TOML, for the scene reader: the same keys, the same checks
using TomlValue = std::variant<bool, std::int64_t, double, std::string, toml::table, toml::array>;
TomlValue to_toml(const py::handle& v, const std::string& where);

toml::table dict_to_table(const py::dict& d, const std::string& where) {
  toml::table t;
  for (const auto& [k, v] : d) {
    const std::string key = py::str(k);
    std::visit([&](auto&& x) { t.insert(key, std::move(x)); }, to_toml(v, where + "." + key));
  }
  return t;
}

TomlValue to_toml(const py::handle& v, const std::string& where) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) {
    // a Python int has no bound: one beyond 64 bits is named, not cast into a RuntimeError
    int overflow = 0;
    const long long i = PyLong_AsLongLongAndOverflow(v.ptr(), &overflow);
    if (overflow != 0)
      throw Error(where + " = " + std::string(py::str(v)) + " is out of range: a scene integer fits in 64 bits (see ovallab.keys() for the key's range)");
    return static_cast<std::int64_t>(i);
  }
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::dict>(v)) return dict_to_table(v.cast<py::dict>(), where);
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    toml::array a;
    for (const auto& e : v.cast<py::sequence>()) std::visit([&](auto&& x) { a.push_back(std::move(x)); }, to_toml(e, where));
    return a;
  }
  throw Error(where + ": a " + std::string(py::str(v.get_type())) + " is not a scene value (numbers, strings, booleans, lists and dicts)");
}

py::object toml_to_py(const toml::node& n) {
  if (auto v = n.value_exact<bool>()) return py::bool_(*v);
  if (auto v = n.value_exact<std::int64_t>()) return py::int_(*v);
  if (auto v = n.value_exact<double>()) return py::float_(*v);
  if (auto v = n.value_exact<std::string>()) return py::str(*v);
  if (const auto* a = n.as_array()) {
    py::list l;
    for (const auto& e : *a) l.append(toml_to_py(e));
    return l;
  }
  py::dict d;
  for (const auto& [k, v] : *n.as_table()) d[py::str(std::string(k.str()))] = toml_to_py(v);
  return d;
}

Scene scene_from_dict(const py::dict& d) {
  std::ostringstream text;
  text << dict_to_table(d, "scene");
  return parse_scene(text.str(), "<dict>");
}

py::dict scene_dict(const Scene& s) { return toml_to_py(toml::parse(scene_to_toml(s))).cast<py::dict>(); }

// The grains' state as arrays, held by a Python Run (its attribute _grain_arrays, made at the
// first view) and written only by refresh_grain_arrays: after a step, an until or a set_state
struct GrainArrays {
  ParticleState state;
};
GrainArrays& grain_arrays(py::object self) {
  if (!py::hasattr(self, "_grain_arrays")) {
    auto g = std::make_shared<GrainArrays>();
    self.cast<const Run&>().sim().export_state(g->state);
    self.attr("_grain_arrays") = py::cast(g);
  }
  return *self.attr("_grain_arrays").cast<std::shared_ptr<GrainArrays>>();
}
// the arrays from the engine again, into the same buffers (the grains do not change in number),
// so that views taken before follow
void refresh_grain_arrays(py::handle self) {
  if (!py::hasattr(self, "_grain_arrays")) return;
  self.cast<const Run&>().sim().export_state(self.attr("_grain_arrays").cast<std::shared_ptr<GrainArrays>>()->state);
}

// a read-only view of an array, kept alive by its owner: reading it changes nothing
template <class T>
py::array_t<T> view(const std::vector<T>& v, py::handle owner) {
  py::array_t<T> a({static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))}, v.data(), owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

// the grain arrays a view or an edit names, of the state's fields
template <class State> auto* state_array(State& st, const std::string& name) {
  if (name == "sx") return &st.sx;
  if (name == "sy") return &st.sy;
  if (name == "theta") return &st.theta;
  if (name == "vx") return &st.vx;
  if (name == "vy") return &st.vy;
  if (name == "omega") return &st.omega;
  return static_cast<decltype(&st.sx)>(nullptr);
}

// Run.set_state(sx=..., vx=...): the named arrays copied into the engine's state in one edit
void set_state(Run& r, const py::kwargs& arrays) {
  std::vector<std::pair<std::string, std::vector<double>>> edits;
  const std::size_t n = r.sim().particles().size();
  for (const auto& [k, v] : arrays) {
    const std::string name = py::str(k);
    ParticleState probe;
    if (!state_array(probe, name))
      throw Error("set_state: '" + name + "' is not an editable array; give sx, sy, theta, vx, vy or omega");
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(v);
    if (!a || a.ndim() != 1 || static_cast<std::size_t>(a.size()) != n)
      throw Error("set_state: '" + name + "' must be a 1-D array of " + std::to_string(n) + " numbers, one per grain");
    // the values are checked by the engine's edit (finite, in range, no two grains on one
    // point) before any is applied
    edits.emplace_back(name, std::vector<double>(a.data(), a.data() + n));
  }
  if (edits.empty()) return;
  r.sim().edit_state([&](ParticleState& st) {
    for (auto& [name, values] : edits) *state_array(st, name) = std::move(values);
  });
}

template <class T>
py::array_t<T> copy(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::dict series_dict(const std::vector<SeriesRow>& rows) {
  py::dict d;
  for (const auto& c : series_table()) {
    std::visit(
        [&](auto m) {
          using T = std::decay_t<decltype(std::declval<SeriesRow>().*m)>;
          if constexpr (std::is_same_v<T, std::string>) {
            py::list l;
            for (const auto& r : rows) l.append(r.*m);
            d[c.name] = l;
          } else {
            using A = std::conditional_t<std::is_same_v<T, double>, double, std::int64_t>;
            py::array_t<A> a(static_cast<py::ssize_t>(rows.size()));
            for (std::size_t k = 0; k < rows.size(); ++k) a.mutable_data()[k] = static_cast<A>(rows[k].*m);
            d[c.name] = a;
          }
        },
        c.member);
  }
  return d;
}

// a DataFrame when pandas is installed, else the dict of arrays
py::object series_object(const std::vector<SeriesRow>& rows) {
  py::dict d = series_dict(rows);
  try {
    return py::module_::import("pandas").attr("DataFrame")(d);
  } catch (const py::error_already_set&) {
    return d;
  }
}

py::dict contacts_dict(const Simulation& sim) {
  const PairList pr = sim.contacts();  // a copy with the evaluation
  std::vector<std::int32_t> i, j;
  std::vector<double> lx, ly, nx, ny, fn, ft, overlap, cx, cy;
  std::vector<std::uint8_t> sliding;
  for (std::size_t e = 0; e < pr.size(); ++e) {
    if (!pr.touching[e]) continue;
    i.push_back(pr.i[e]), j.push_back(pr.j[e]);
    lx.push_back(pr.lx[e]), ly.push_back(pr.ly[e]), nx.push_back(pr.nx[e]), ny.push_back(pr.ny[e]);
    fn.push_back(pr.fn[e]), ft.push_back(pr.ft[e]), overlap.push_back(pr.overlap[e]);
    cx.push_back(pr.cx[e]), cy.push_back(pr.cy[e]);
    sliding.push_back(pr.sliding[e]);
  }
  py::dict d;
  d["i"] = copy(i), d["j"] = copy(j), d["branch_x"] = copy(lx), d["branch_y"] = copy(ly);
  d["nx"] = copy(nx), d["ny"] = copy(ny), d["fn"] = copy(fn), d["ft"] = copy(ft), d["overlap"] = copy(overlap);
  d["sliding"] = copy(sliding), d["cx"] = copy(cx), d["cy"] = copy(cy);
  return d;
}

py::array_t<double> matrix(const Eigen::Matrix2d& m) {
  py::array_t<double> a({2, 2});
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) a.mutable_at(r, c) = m(r, c);
  return a;
}

bool event_seen(const std::vector<ProtocolEvent>& events, const std::string& what) {
  for (const auto& e : events) {
    if (what == "reversal" && e.kind == ProtocolEvent::Kind::Reversal) return true;
    if (what == "stage_end" && e.kind == ProtocolEvent::Kind::StageEnd) return true;
    if (what == "cycle_end" && e.kind == ProtocolEvent::Kind::CycleEnd) return true;
  }
  return false;
}

py::array_t<std::uint8_t> render_run(const Run& run, int width, int height, const std::string& layout) {
#ifdef OVALLAB_HAVE_RENDER
  if (width < 16 || height < 16 || width > 8192 || height > 8192) throw Error("render: width and height must be 16 .. 8192 pixels");
  if (layout != "scene+plots" && layout != "scene") throw Error("render: layout is \"scene+plots\" or \"scene\", not \"" + layout + "\"");
  static std::unique_ptr<render::OsmesaContext> context;
  static std::unique_ptr<render::Renderer> renderer;
  static int cw = 0, ch = 0;
  if (!context || cw != width || ch != height) {
    renderer.reset();
    context = std::make_unique<render::OsmesaContext>(width, height);
    context->make_current();
    renderer = std::make_unique<render::Renderer>(render::OsmesaContext::loader());
    cw = width, ch = height;
  }
  context->make_current();
  render::RenderSettings s;
  s.layout = layout == "scene" ? render::Layout::Scene : render::Layout::ScenePlots;
  renderer->draw(frame_from_run(run), s, width, height);
  const std::vector<std::uint8_t> rgba = context->read_pixels();
  py::array_t<std::uint8_t> img({height, width, 3});
  auto out = img.mutable_unchecked<3>();
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c) out(y, x, c) = rgba[(static_cast<std::size_t>(y) * width + x) * 4 + c];
  return img;
#else
  (void)run, (void)width, (void)height, (void)layout;
  throw Error("this ovallab was built without the renderer (OVALLAB_RENDER=OFF): no frames");
#endif
}

py::dict read_snapshot(const std::string& dir) {
  // the snapshot's CSV files as dicts of float arrays (the checked CSV reader: every cell a
  // finite number), and cell.json as a dict
  if (!std::filesystem::is_directory(dir)) throw Error("'" + dir + "' is not a snapshot directory (snapshots/<step>)");
  const auto csv = [](const std::string& path) {
    const CsvTable t = read_snapshot_table(path);
    py::dict d;
    for (std::size_t c = 0; c < t.header.size(); ++c) {
      std::vector<double> col(t.rows.size());
      for (std::size_t r = 0; r < t.rows.size(); ++r) col[r] = t.number(r, c);
      d[py::str(t.header[c])] = copy(col);
    }
    return d;
  };
  py::dict d;
  d["particles"] = csv(dir + "/particles.csv");
  d["contacts"] = csv(dir + "/contacts.csv");
  read_snapshot_cell(dir);  // checked as the CLI checks it, then given whole
  std::ifstream cj(dir + "/cell.json");
  std::stringstream ss;
  ss << cj.rdbuf();
  d["cell"] = py::module_::import("json").attr("loads")(ss.str());
  return d;
}

// steps with the GIL released, looking for Ctrl-C (a KeyboardInterrupt) every few steps, so a
// notebook kernel can stop a long call; the run stays at the step it reached
template <class Step>
void step_checking_signals(py::object self, Step&& one_step) {
  // the views handed out before follow the run however the loop ends
  struct Follow {
    py::object self;
    ~Follow() { refresh_grain_arrays(self); }
  } follow{self};
  using Clock = std::chrono::steady_clock;
  auto last = Clock::now();
  for (;;) {
    {
      py::gil_scoped_release release;
      for (int j = 0; j < 16; ++j)
        if (!one_step()) return;
    }
    if (Clock::now() - last > std::chrono::milliseconds(50)) {
      last = Clock::now();
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
  }
}

}  // namespace

void bind_fabric(py::module_& m);  // fabric.cpp

PYBIND11_MODULE(_ovallab, m) {
  m.doc() = "ovallab: DEM of oval grains in a periodic cell (the engine and protocol of the ovallab CLI)";
  static py::exception<Error> error(m, "Error");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      error(e.what());
    } catch (const std::filesystem::filesystem_error& e) {
      error(e.what());  // a path that cannot be made or read is the user's to fix, as on the command line
    }
  });
  m.attr("__version__") = ovallab_version();
  m.attr("commit") = ovallab_commit();
#ifdef OVALLAB_HAVE_RENDER
  m.attr("has_renderer") = true;
#else
  m.attr("has_renderer") = false;
#endif

  py::class_<Scene>(m, "Scene", "A scene: the sample, material, time step, stages and output")
      .def(py::init([](const std::string& path, const std::vector<std::string>& overrides) {
             return load_scene(path, overrides);
           }),
           py::arg("path"), py::arg("overrides") = std::vector<std::string>{},
           "Reads a scene file; overrides are 'table.key=value' strings, as ovallab run --set")
      .def_static("from_dict", &scene_from_dict, py::arg("scene"),
                  "A scene from a dict with the scene file's keys: {'sample': {'columns': 8}, 'stage': [{...}]}")
      .def("to_dict", &scene_dict, "The resolved scene, every default filled in (as ovallab info prints it)")
      .def("to_toml", &scene_to_toml)
      .def_readonly("name", &Scene::name)
      .def_readonly("overridden", &Scene::overridden, "the keys changed from the scene file, 'key=value; ...'")
      .def_property_readonly("title", &scene_title, "the name and the overridden keys, as frames and figures show it")
      .def_readonly("path", &Scene::path)
      .def("estimate", [](const Scene& s) {
        const Sample sample = build_sample(s);
        const RunEstimate e = estimate_run(s, sample.particles, s.threads);
        py::dict d;
        d["shear_steps"] = e.shear_steps, d["preparation_steps"] = e.preparation_steps, d["seconds"] = e.seconds();
        return d;
      }, "The cost estimate of ovallab info (steps and seconds)");
  m.def("keys", [] {
    py::list l;
    for (const auto& k : schema::keys()) {
      py::dict d;
      d["table"] = k.table, d["name"] = k.name, d["unit"] = k.unit, d["doc"] = k.doc, d["allowed"] = k.range_text();
      l.append(d);
    }
    return l;
  }, "Every scene key: table, name, unit, allowed range and meaning");

  py::class_<GrainArrays, std::shared_ptr<GrainArrays>>(m, "_GrainArrays");
  py::class_<Run>(m, "Run", py::dynamic_attr(), "A run of a scene: its engine, protocol and series (the CLI's run driver)")
      .def(py::init([](const Scene& s, const std::string& out) { return std::make_unique<Run>(s, out); }),
           py::arg("scene"), py::arg("out") = std::string(),
           "A new run; with out, it writes a run directory as ovallab run does")
      .def_static("resume", [](const std::string& dir, bool write, int threads) {
        Run::ResumeOptions o;
        o.write = write;
        o.threads = threads;
        return Run::resume(dir, o);
      }, py::arg("dir"), py::arg("write") = false, py::arg("threads") = 0,
         "Continues the run in dir from its checkpoint (in memory unless write=True)")
      .def("step", [](py::object self, std::int64_t n) {
        Run& r = self.cast<Run&>();
        std::int64_t k = 0;
        step_checking_signals(self, [&] {
          if (k >= n || r.done()) return false;
          r.step();
          ++k;
          return true;
        });
      }, py::arg("n") = 1, "n protocol steps (fewer if the protocol ends); Ctrl-C stops it where it is")
      .def("until", [](py::object self, const std::string& what, std::int64_t max_steps) {
        Run& r = self.cast<Run&>();
        if (what != "reversal" && what != "stage_end" && what != "cycle_end" && what != "done")
          throw Error("until(\"" + what + "\"): give \"reversal\", \"cycle_end\", \"stage_end\" or \"done\"");
        std::int64_t k = 0;
        bool seen = false;
        step_checking_signals(self, [&] {
          if (k >= max_steps || r.done()) return false;
          r.step();
          ++k;
          seen = event_seen(r.events(), what);
          return !seen;
        });
        return seen || r.done();
      }, py::arg("event"), py::arg("max_steps") = std::int64_t{1} << 40,
         "Steps until the event (reversal, cycle_end, stage_end, done); True when it came. Ctrl-C stops it where it is")
      .def("save", &Run::save, py::arg("dir"),
           "A run directory of the current state, that ovallab run --resume continues; a directory holding another run "
           "is refused (an earlier save of this run is replaced)")
      .def("finish", &Run::finish, "The end of a run with a directory: last checkpoint, snapshot and manifest")
      .def_property_readonly("done", &Run::done)
      .def_property_readonly("step_count", [](const Run& r) { return r.sim().step_count(); })
      .def_property_readonly("time", [](const Run& r) { return r.sim().time_s(); })
      .def_property_readonly("scene", [](const Run& r) { return r.scene(); })
      .def_property_readonly("stage", [](const Run& r) { return r.protocol().stage_label(); })
      .def_property_readonly("phase", [](const Run& r) { return r.protocol().phase_label(); })
      .def_property_readonly("cycle", [](const Run& r) { return r.protocol().cycle_number(); })
      .def_property_readonly("events", [](const Run& r) {
        py::list l;
        for (const auto& e : r.events()) l.append(e.text);
        return l;
      }, "The protocol's messages of the last step")
      // read-only views of the engine's arrays: no copy, they follow the run as it steps, and
      // reading them leaves the run as it is (the CLI's bits)
      .def_property_readonly("sx", [](py::object self) { const auto& a = grain_arrays(self).state.sx; return view(a, self.attr("_grain_arrays")); },
                             "fractional x positions (a read-only view; edit with set_state)")
      .def_property_readonly("sy", [](py::object self) { const auto& a = grain_arrays(self).state.sy; return view(a, self.attr("_grain_arrays")); })
      .def_property_readonly("theta", [](py::object self) { const auto& a = grain_arrays(self).state.theta; return view(a, self.attr("_grain_arrays")); },
                             "orientations of the long axis (rad, view)")
      .def_property_readonly("vx", [](py::object self) { const auto& a = grain_arrays(self).state.vx; return view(a, self.attr("_grain_arrays")); },
                             "fluctuating velocities at the half step (m/s, view)")
      .def_property_readonly("vy", [](py::object self) { const auto& a = grain_arrays(self).state.vy; return view(a, self.attr("_grain_arrays")); })
      .def_property_readonly("omega", [](py::object self) { const auto& a = grain_arrays(self).state.omega; return view(a, self.attr("_grain_arrays")); })
      .def_property_readonly("fx", [](py::object self) { const auto& a = grain_arrays(self).state.fx; return view(a, self.attr("_grain_arrays")); },
                             "net contact forces at the end of the last step (N, view)")
      .def_property_readonly("fy", [](py::object self) { const auto& a = grain_arrays(self).state.fy; return view(a, self.attr("_grain_arrays")); })
      .def_property_readonly("torque", [](py::object self) { const auto& a = grain_arrays(self).state.torque; return view(a, self.attr("_grain_arrays")); })
      .def_property_readonly("n_contacts", [](py::object self) { const auto& a = grain_arrays(self).state.n_contacts; return view(a, self.attr("_grain_arrays")); })
      .def("set_state", [](py::object self, const py::kwargs& arrays) {
        set_state(self.cast<Run&>(), arrays);
        refresh_grain_arrays(self);
      },
           "Edits the grains' state between steps: set_state(sx=..., sy=..., theta=..., vx=..., vy=..., omega=...),\n"
           "each a 1-D array with one value per grain (sx, sy: fractional cell coordinates; vx, vy: the\n"
           "fluctuating velocity about the cell's affine field, m/s; theta in rad, omega in rad/s). All the\n"
           "arrays given are one edit: the neighbour list is rebuilt and contacts, forces and stress are\n"
           "evaluated at once at the edited state, which advances the tangential springs by the current\n"
           "velocities as a step would; the energy budget does not count what the edit adds. A run with an\n"
           "edit is another run than the CLI's (its checkpoint resumes it bit-exactly all the same).")
      .def("positions", [](const Run& r) {
        const auto& st = r.sim().state();
        py::array_t<double> a({static_cast<py::ssize_t>(st.size()), py::ssize_t{2}});
        for (std::size_t p = 0; p < st.size(); ++p) {
          const Eigen::Vector2d x = r.sim().cell().wrapped_position(st.sx[p], st.sy[p]);
          a.mutable_at(p, 0) = x.x(), a.mutable_at(p, 1) = x.y();
        }
        return a;
      }, "world positions wrapped into the cell (m, a copy: (N, 2))")
      .def("shapes", [](const Run& r) {
        const auto& sh = r.sim().particles().shape;
        std::vector<double> a, b, re, rs;
        for (const auto& s : sh) a.push_back(s.a), b.push_back(s.b), re.push_back(s.end_radius), rs.push_back(s.disk ? 0.0 : s.side_radius);
        py::dict d;
        d["a"] = copy(a), d["b"] = copy(b), d["r_end"] = copy(re), d["r_side"] = copy(rs);
        d["mass"] = copy(r.sim().particles().mass_kg), d["inertia"] = copy(r.sim().particles().inertia_kg_m2);
        return d;
      }, "half-widths a, half-heights b, end and side arc radii, masses and inertias (copies)")
      .def("contacts", [](const Run& r) { return contacts_dict(r.sim()); },
           "the contacts: i, j, branch_x, branch_y (i to the image of j), nx, ny, fn, ft, overlap, sliding, "
           "cx, cy (the contact point from the centre of i)")
      .def("series", [](const Run& r) { return series_object(r.series()); },
           "the series so far: a pandas DataFrame when pandas is installed, else a dict of arrays")
      .def("series_dict", [](const Run& r) { return series_dict(r.series()); })
      .def_property_readonly("cell", [](const Run& r) { return matrix(r.sim().cell().H); }, "the cell matrix H (m)")
      .def_property_readonly("stress", [](const Run& r) { return matrix(r.sim().stress().sigma); },
                             "the Love-Weber stress (Pa, compression positive)")
      .def("measure", [](const Run& r) { return series_dict({r.protocol().measure()}); }, "this instant as a series row")
      .def("render", &render_run, py::arg("width") = 960, py::arg("height") = 540, py::arg("layout") = "scene+plots",
           "a frame as an RGB numpy array (height, width, 3), drawn through OSMesa as the CLI's frames");

  m.def("read_series", [](const std::string& path) { return series_object(read_series_file(path)); }, py::arg("path"),
        "a series.csv written by ovallab run, checked as the CLI checks it (a DataFrame with pandas, else a dict of arrays)");
  m.def("read_run", [](const std::string& dir) {
    const RunFiles run = read_run_files(dir);
    py::dict d;
    d["scene"] = scene_dict(run.scene);
    d["series"] = series_object(run.series);
    d["complete"] = run.complete;
    d["incomplete"] = run.incomplete;
    py::list snaps;
    for (long long s : snapshot_steps(dir)) snaps.append(dir + "/snapshots/" + std::to_string(s));
    d["snapshots"] = snaps;
    py::list results;  // result.json: what the test stages found (N_L, ...)
    for (const StageResults& r : read_results(dir)) {
      py::dict one;
      one["stage"] = r.stage + 1;
      one["type"] = r.type;
      for (const auto& [name, value] : r.values) one[py::str(name)] = value;
      results.append(one);
    }
    d["results"] = results;
    return d;
  }, py::arg("dir"), "a run directory: its resolved scene, its series (checked against the scene), whether it is complete "
                     "(and if not, why), its snapshot directories and its results (result.json: each test stage's, "
                     "e.g. N_L, with the stage numbered as in --set stage.N)");
  m.def("read_snapshot", &read_snapshot, py::arg("dir"),
        "a snapshot directory: particles and contacts as dicts of arrays, and cell.json");
  bind_fabric(m);  // after Run: it adds Run.fabric(), .fabric_contacts() and .rose()
}
