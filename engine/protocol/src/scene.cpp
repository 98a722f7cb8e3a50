#include "ovallab/protocol/scene.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "ovallab/engine/error.h"
#include "ovallab/protocol/import.h"
#include "scene_reader.h"

namespace ovallab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::int64_t kMaxSteps = std::int64_t{1} << 40;

DampingMode damping_mode(const std::string& s) {
  if (s == "none") return DampingMode::None;
  if (s == "dashpot") return DampingMode::Dashpot;
  if (s == "global") return DampingMode::Global;
  return DampingMode::Local;
}

const char* damping_name(DampingMode m) {
  switch (m) {
    case DampingMode::None: return "none";
    case DampingMode::Dashpot: return "dashpot";
    case DampingMode::Global: return "global";
    default: return "local";
  }
}

Stage read_stage(const toml::table& t, const std::string& path, int index) {
  detail::TableReader r(t, "stage " + std::to_string(index + 1), path);
  Stage s;
  const std::string type = r.text("type", "", {"compression", "cyclic_shear"});
  s.damping_coefficient = r.number("damping_coefficient", -1.0, -1.0, 0.99);
  if (type.empty()) {
    std::ostringstream m;
    m << path << ":" << t.source().begin.line << ": [[stage]] " << index + 1
      << " needs type = \"compression\" or \"cyclic_shear\"";
    throw Error(m.str());
  }
  if (type == "compression") {
    s.kind = Stage::Kind::Compression;
    auto& c = s.compression;
    c.pressures_Pa = r.numbers("pressures_Pa", c.pressures_Pa, 1.0, 1e9);
    c.friction = r.number("friction", c.friction, 0.0, 10.0);
    c.stress_tolerance = r.number("stress_tolerance", c.stress_tolerance, 1e-6, 0.5);
    c.unbalanced_tolerance = r.number("unbalanced_tolerance", c.unbalanced_tolerance, 1e-6, 1.0);
    c.max_strain_increment = r.number("max_strain_increment", c.max_strain_increment, 1e-9, 1e-3);
    c.servo_gain = r.number("servo_gain", c.servo_gain, 1e-3, 1.0);
    c.max_steps = r.integer("max_steps", c.max_steps, 1, kMaxSteps);
    c.target_void_ratio = r.number("target_void_ratio", c.target_void_ratio, 0.0, 10.0);
    c.void_ratio_tolerance = r.number("void_ratio_tolerance", c.void_ratio_tolerance, 1e-6, 1.0);
    c.max_preparation_friction = r.number("max_preparation_friction", c.max_preparation_friction, 1e-3, 10.0);
    c.max_trials = static_cast<int>(r.integer("max_trials", c.max_trials, 2, 100));
    s.name = r.text("name", "compression");
    if (c.target_void_ratio > 0 && index != 0) {
      std::ostringstream m;
      m << path << ":" << t.source().begin.line << ": [[stage]] " << index + 1
        << ": target_void_ratio is only possible in the first stage (it restarts from the initial sample)";
      throw Error(m.str());
    }
  } else {
    s.kind = Stage::Kind::CyclicShear;
    auto& c = s.shear;
    c.friction = r.number("friction", c.friction, 0.0, 10.0);
    c.strain_increment = r.number("strain_increment", c.strain_increment, 1e-10, 1e-3);
    c.lateral_stress_Pa = r.number("lateral_stress_Pa", c.lateral_stress_Pa, 1.0, 1e9);
    c.amplitude = r.number("amplitude", r.has("q_over_p_limit") ? 0.0 : c.amplitude, 0.0, 0.5);
    c.q_over_p_limit = r.number("q_over_p_limit", c.q_over_p_limit, 0.0, 0.99);
    c.cycles = static_cast<int>(r.integer("cycles", c.cycles, 1, 100000));
    c.max_strain_increment = r.number("max_strain_increment", c.max_strain_increment, 1e-9, 1e-3);
    c.servo_gain = r.number("servo_gain", c.servo_gain, 1e-3, 1.0);
    s.name = r.text("name", "cyclic shear");
    if ((c.amplitude > 0) == (c.q_over_p_limit > 0)) {
      std::ostringstream m;
      m << path << ":" << t.source().begin.line << ": [[stage]] " << index + 1
        << " (cyclic_shear) needs exactly one reversal rule: amplitude (axial strain) or "
        << "q_over_p_limit (stress ratio)";
      throw Error(m.str());
    }
  }
  r.finish();
  return s;
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& path) {
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << path << ":" << e.source().begin.line << ": malformed TOML: " << e.description();
    throw Error(m.str());
  }
  Scene s;
  s.path = path;
  detail::TableReader top(root, "", path);
  s.name = top.text("name", s.name);
  s.seed = static_cast<std::uint64_t>(top.integer("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  s.threads = static_cast<int>(top.integer("threads", s.threads, 1, 256));

  if (const toml::table* t = top.table("sample")) {
    detail::TableReader r(*t, "sample", path);
    auto& g = s.sample;
    g.columns = static_cast<int>(r.integer("columns", g.columns, 1, 4096));
    g.rows = static_cast<int>(r.integer("rows", g.rows, 1, 4096));
    g.aspect_ratio = r.number("aspect_ratio", g.aspect_ratio, 1.0, 10.0);
    g.end_radius_ratio = r.number("end_radius_ratio", g.end_radius_ratio, 0.0, 0.999);
    g.a_min_m = r.number("a_min_m", g.a_min_m, 1e-9, 1e3);
    g.a_max_m = r.number("a_max_m", g.a_max_m, 1e-9, 1e3);
    g.gap = r.number("gap", g.gap, 0.0, 10.0);
    s.import_csv = r.text("import_csv", "");
    s.import_cell_x_m = r.number("cell_x_m", 0.0, 0.0, kInf);
    s.import_cell_y_m = r.number("cell_y_m", 0.0, 0.0, kInf);
    r.finish();
    if (g.a_max_m < g.a_min_m) {
      std::ostringstream m;
      m << path << ":" << t->source().begin.line << ": [sample] a_max_m = " << g.a_max_m
        << " is smaller than a_min_m = " << g.a_min_m << "; give a_min_m <= a_max_m";
      throw Error(m.str());
    }
    if (!s.import_csv.empty() && (s.import_cell_x_m <= 0 || s.import_cell_y_m <= 0)) {
      std::ostringstream m;
      m << path << ":" << t->source().begin.line
        << ": [sample] import_csv needs the periodic cell size: cell_x_m and cell_y_m (m)";
      throw Error(m.str());
    }
  }
  s.sample.seed = s.seed;

  if (const toml::table* t = top.table("material")) {
    detail::TableReader r(*t, "material", path);
    auto& m = s.material;
    m.kn_N_m = r.number("kn_N_m", m.kn_N_m, 1e-3, 1e15);
    m.kt_N_m = r.number("kt_N_m", m.kt_N_m, 0.0, 1e15);
    m.density_kg_m3 = r.number("density_kg_m3", m.density_kg_m3, 1e-6, 1e6);
    m.thickness_m = r.number("thickness_m", m.thickness_m, 1e-9, 1e6);
    m.damping = damping_mode(r.text("damping", "local", {"local", "dashpot", "global", "none"}));
    m.damping_coefficient = r.number("damping_coefficient", m.damping_coefficient, 0.0, 0.99);
    r.finish();
  }
  s.sample.density_kg_m3 = s.material.density_kg_m3;
  s.sample.thickness_m = s.material.thickness_m;

  if (const toml::table* t = top.table("time")) {
    detail::TableReader r(*t, "time", path);
    s.dt_s = r.number("dt_s", s.dt_s, 1e-15, 1.0);
    s.dt_fraction = r.number("dt_fraction", 0.0, 0.0, 10.0);
    s.force_unstable_dt = r.boolean("force_unstable", false);
    r.finish();
  }

  if (const toml::array* a = top.array_of_tables("stage")) {
    int k = 0;
    for (const auto& n : *a) s.stages.push_back(read_stage(*n.as_table(), path, k++));
  }
  if (s.stages.empty()) {
    std::ostringstream m;
    m << path << ":1: the scene has no [[stage]]; add a compression and a cyclic_shear stage";
    throw Error(m.str());
  }

  if (const toml::table* t = top.table("output")) {
    detail::TableReader r(*t, "output", path);
    auto& o = s.output;
    o.series_every = r.integer("series_every", o.series_every, 1, kMaxSteps);
    o.snapshot_every = r.integer("snapshot_every", o.snapshot_every, 0, kMaxSteps);
    o.checkpoint_every = r.integer("checkpoint_every", o.checkpoint_every, 1, kMaxSteps);
    o.vtk = r.boolean("vtk", o.vtk);
    o.frame_every = r.integer("frame_every", o.frame_every, 0, kMaxSteps);
    o.frame_width = static_cast<int>(r.integer("frame_width", o.frame_width, 16, 8192));
    o.frame_height = static_cast<int>(r.integer("frame_height", o.frame_height, 16, 8192));
    o.frame_layout = r.text("frame_layout", o.frame_layout, {"scene+plots", "scene"});
    r.finish();
    // ffmpeg's yuv420p needs even sizes
    o.frame_width += o.frame_width % 2;
    o.frame_height += o.frame_height % 2;
  }
  top.finish();
  return s;
}

Scene load_scene(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw Error("cannot open scene file '" + path +
                "': check the path (scenes live in assets/scenes/, e.g. assets/scenes/quick.toml)");
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scene(ss.str(), path);
}

std::string scene_to_toml(const Scene& s) {
  std::ostringstream o;
  o.precision(17);
  o << "name = \"" << s.name << "\"\nseed = " << s.seed << "\nthreads = " << s.threads << "\n\n";
  o << "[sample]\n";
  if (!s.import_csv.empty()) {
    o << "import_csv = \"" << s.import_csv << "\"\ncell_x_m = " << s.import_cell_x_m
      << "\ncell_y_m = " << s.import_cell_y_m << "\n";
  } else {
    const auto& g = s.sample;
    o << "columns = " << g.columns << "\nrows = " << g.rows << "\naspect_ratio = " << g.aspect_ratio
      << "\nend_radius_ratio = " << g.end_radius_ratio << "  # r/b; 0 = b/a (r = b^2/a)\n"
      << "a_min_m = " << g.a_min_m << "\na_max_m = " << g.a_max_m << "\ngap = " << g.gap << "\n";
  }
  const auto& m = s.material;
  o << "\n[material]\nkn_N_m = " << m.kn_N_m << "\nkt_N_m = " << m.kt_N_m
    << "\ndensity_kg_m3 = " << m.density_kg_m3 << "\nthickness_m = " << m.thickness_m
    << "\ndamping = \"" << damping_name(m.damping) << "\"\ndamping_coefficient = "
    << m.damping_coefficient << "\n";
  o << "\n[time]\ndt_s = " << s.dt_s << "\ndt_fraction = " << s.dt_fraction
    << "\nforce_unstable = " << (s.force_unstable_dt ? "true" : "false") << "\n";
  for (const auto& st : s.stages) {
    o << "\n[[stage]]\nname = \"" << st.name << "\"\ndamping_coefficient = " << st.damping_coefficient
      << "  # < 0: the material's\n";
    if (st.kind == Stage::Kind::Compression) {
      const auto& c = st.compression;
      o << "type = \"compression\"\npressures_Pa = [";
      for (std::size_t k = 0; k < c.pressures_Pa.size(); ++k) o << (k ? ", " : "") << c.pressures_Pa[k];
      o << "]\nfriction = " << c.friction << "\nstress_tolerance = " << c.stress_tolerance
        << "\nunbalanced_tolerance = " << c.unbalanced_tolerance
        << "\nmax_strain_increment = " << c.max_strain_increment << "\nservo_gain = " << c.servo_gain
        << "\nmax_steps = " << c.max_steps << "\ntarget_void_ratio = " << c.target_void_ratio
        << "  # 0: off\nvoid_ratio_tolerance = " << c.void_ratio_tolerance
        << "\nmax_preparation_friction = " << c.max_preparation_friction << "\nmax_trials = " << c.max_trials << "\n";
    } else {
      const auto& c = st.shear;
      o << "type = \"cyclic_shear\"\nfriction = " << c.friction << "\nstrain_increment = "
        << c.strain_increment << "\nlateral_stress_Pa = " << c.lateral_stress_Pa
        << "\namplitude = " << c.amplitude << "\nq_over_p_limit = " << c.q_over_p_limit
        << "\ncycles = " << c.cycles << "\nmax_strain_increment = " << c.max_strain_increment
        << "\nservo_gain = " << c.servo_gain << "\n";
    }
  }
  const auto& out = s.output;
  o << "\n[output]\nseries_every = " << out.series_every << "\nsnapshot_every = " << out.snapshot_every
    << "\ncheckpoint_every = " << out.checkpoint_every << "\nvtk = " << (out.vtk ? "true" : "false")
    << "\nframe_every = " << out.frame_every << "\nframe_width = " << out.frame_width
    << "\nframe_height = " << out.frame_height << "\nframe_layout = \"" << out.frame_layout << "\"\n";
  return o.str();
}

std::int64_t estimated_steps(const Scene& scene, std::int64_t open_ended_guess) {
  std::int64_t n = 0;
  for (const auto& st : scene.stages) {
    const auto& c = st.shear;
    if (st.kind == Stage::Kind::CyclicShear && c.amplitude > 0)
      n += static_cast<std::int64_t>(std::llround(c.amplitude * (4.0 * c.cycles - 1.0) / c.strain_increment));
    else
      n += open_ended_guess;
  }
  return n;
}

Sample build_sample(const Scene& scene) {
  if (!scene.import_csv.empty()) return import_packing_csv(scene);
  return make_grid_sample(scene.sample);
}

Simulation build_simulation(const Scene& scene) {
  Sample s = build_sample(scene);
  EngineOptions o;
  o.threads = scene.threads;
  o.force_unstable_dt = scene.force_unstable_dt;
  o.dt_s = scene.dt_s;
  if (scene.dt_fraction > 0.0) o.dt_s = scene.dt_fraction * critical_time_step(s.particles, scene.material).dt_s;
  try {
    return Simulation(std::move(s.particles), std::move(s.state), s.cell, scene.material, o);
  } catch (const Error& e) {
    throw Error(scene.path + ": " + e.what() + " (set [time] dt_s or dt_fraction)");
  }
}

}  // namespace ovallab
