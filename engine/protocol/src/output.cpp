#include "ovallab/protocol/output.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <toml++/toml.h>
#include <unistd.h>

#include "ovallab/engine/error.h"

namespace ovallab {

const char* ovallab_version() { return "0.1.0"; }
const char* ovallab_build_type() {
#ifdef NDEBUG
  return "Release";
#else
  return "Debug";
#endif
}

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    if (!out) throw Error("cannot write '" + tmp + "': " + std::strerror(errno) + " (disk full or no permission?)");
  }
  std::filesystem::rename(tmp, path);
}

namespace {

// the position of grain p wrapped into the cell (m)
Eigen::Vector2d wrapped_position(const Simulation& sim, std::size_t p) {
  return sim.cell().wrapped_position(sim.state().sx[p], sim.state().sy[p]);
}

}  // namespace

void write_snapshot(const std::string& run_dir, const Simulation& sim, const Protocol& protocol, bool vtk) {
  const std::string dir = run_dir + "/snapshots/" + std::to_string(sim.step_count());
  std::filesystem::create_directories(dir);
  const auto& st = sim.state();
  const auto& pt = sim.particles();
  const std::size_t n = pt.size();
  std::ostringstream p;
  p.precision(12);
  p << "id,x,y,theta,a,b,r_end,vx,vy,omega,fx,fy,torque,n_contacts\n";
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d x = wrapped_position(sim, k);
    const auto& s = pt.shape[k];
    p << k << ',' << x.x() << ',' << x.y() << ',' << st.theta[k] << ',' << s.a << ',' << s.b << ','
      << s.end_radius << ',' << st.vx[k] << ',' << st.vy[k] << ',' << st.omega[k] << ',' << st.fx[k]
      << ',' << st.fy[k] << ',' << st.torque[k] << ',' << st.n_contacts[k] << '\n';
  }
  write_file_atomic(dir + "/particles.csv", p.str());

  // image shift of j relative to the wrapped positions written above
  const auto& pr = sim.pairs();
  std::ostringstream c;
  c.precision(12);
  c << "i,j,image_x,image_y,cx,cy,nx,ny,overlap,fn,ft,sliding\n";
  for (std::size_t e = 0; e < pr.size(); ++e) {
    if (!pr.touching[e]) continue;
    const int i = pr.i[e], j = pr.j[e];
    const long ix = pr.kx[e] + image_index(st.sx[j]) - image_index(st.sx[i]);
    const long iy = pr.ky[e] + image_index(st.sy[j]) - image_index(st.sy[i]);
    const Eigen::Vector2d xi = wrapped_position(sim, static_cast<std::size_t>(i));
    c << i << ',' << j << ',' << ix << ',' << iy << ',' << xi.x() + pr.cx[e] << ',' << xi.y() + pr.cy[e] << ','
      << pr.nx[e] << ',' << pr.ny[e] << ',' << pr.overlap[e] << ',' << pr.fn[e] << ',' << pr.ft[e] << ','
      << int(pr.sliding[e]) << '\n';
  }
  write_file_atomic(dir + "/contacts.csv", c.str());

  nlohmann::json cell;
  const auto& H = sim.cell().H;
  cell["H_m"] = {{H(0, 0), H(0, 1)}, {H(1, 0), H(1, 1)}};
  cell["thickness_m"] = sim.cell().thickness_m;
  cell["step"] = sim.step_count();
  cell["time_s"] = sim.time_s();
  cell["stage"] = protocol.stage_label();
  cell["phase"] = protocol.phase_label();
  cell["cycle"] = protocol.phase_label().empty() ? 0 : protocol.state().cycle + 1;
  const auto& m = sim.material();
  cell["material"] = {{"kn_N_m", m.kn_N_m}, {"kt_N_m", m.kt_N_m}, {"friction", m.friction},
                      {"density_kg_m3", m.density_kg_m3}, {"thickness_m", m.thickness_m},
                      {"damping_coefficient", m.damping_coefficient}};
  const auto& sg = sim.stress().sigma;
  cell["stress_Pa"] = {{sg(0, 0), sg(0, 1)}, {sg(1, 0), sg(1, 1)}};
  write_file_atomic(dir + "/cell.json", cell.dump(2) + "\n");

  if (!vtk) return;
  // legacy VTK polydata: grain centres with shape and force fields, contacts as lines
  std::ostringstream v;
  v.precision(10);
  v << "# vtk DataFile Version 3.0\novallab step " << sim.step_count() << "\nASCII\nDATASET POLYDATA\n";
  v << "POINTS " << n << " double\n";
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d x = wrapped_position(sim, k);
    v << x.x() << ' ' << x.y() << " 0\n";
  }
  std::size_t lines = 0;
  std::ostringstream l;
  for (std::size_t e = 0; e < pr.size(); ++e) {
    if (!pr.touching[e]) continue;
    const int i = pr.i[e], j = pr.j[e];
    // only chains that do not cross the boundary, so ParaView draws no cell-long lines
    const Eigen::Vector2d d = wrapped_position(sim, static_cast<std::size_t>(j)) - wrapped_position(sim, static_cast<std::size_t>(i));
    if ((d - Eigen::Vector2d(pr.lx[e], pr.ly[e])).norm() > 1e-9 * sim.cell().H.norm()) continue;
    l << "2 " << i << ' ' << j << '\n';
    ++lines;
  }
  v << "LINES " << lines << ' ' << 3 * lines << '\n' << l.str();
  v << "POINT_DATA " << n << "\n";
  const auto scalar = [&](const char* name, auto f) {
    v << "SCALARS " << name << " double 1\nLOOKUP_TABLE default\n";
    for (std::size_t k = 0; k < n; ++k) v << f(k) << '\n';
  };
  scalar("a", [&](std::size_t k) { return pt.shape[k].a; });
  scalar("b", [&](std::size_t k) { return pt.shape[k].b; });
  scalar("theta", [&](std::size_t k) { return st.theta[k]; });
  scalar("n_contacts", [&](std::size_t k) { return double(st.n_contacts[k]); });
  scalar("omega", [&](std::size_t k) { return st.omega[k]; });
  v << "VECTORS orientation double\n";
  for (std::size_t k = 0; k < n; ++k) v << std::cos(st.theta[k]) << ' ' << std::sin(st.theta[k]) << " 0\n";
  v << "VECTORS force double\n";
  for (std::size_t k = 0; k < n; ++k) v << st.fx[k] << ' ' << st.fy[k] << " 0\n";
  write_file_atomic(dir + "/grains.vtk", v.str());
}

void write_manifest(const std::string& run_dir, const Scene& scene, const Simulation& sim) {
  nlohmann::json j;
  j["program"] = "ovallab";
  j["version"] = ovallab_version();
  j["build_type"] = ovallab_build_type();
  j["scene_file"] = scene.path;
  j["seed"] = scene.seed;
  j["grains"] = sim.particles().size();
  j["dt_s"] = sim.dt();
  j["critical_dt_s"] = sim.critical_step().dt_s;
  j["threads"] = sim.threads();
  // the resolved scene, every default filled in, through toml++'s JSON formatter
  std::ostringstream js;
  js << toml::json_formatter{toml::parse(scene_to_toml(scene))};
  j["scene"] = nlohmann::json::parse(js.str());
  write_file_atomic(run_dir + "/manifest.json", j.dump(2) + "\n");
}

namespace {

constexpr char kMagic[8] = {'O', 'V', 'L', 'C', 'K', 'P', 'T', '2'};

struct BinOut {
  std::string buf;
  template <class T> void pod(const T& v) { buf.append(reinterpret_cast<const char*>(&v), sizeof v); }
  template <class T> void vec(const std::vector<T>& v) {
    pod<std::uint64_t>(v.size());
    buf.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
};

struct BinIn {
  const std::string& buf;
  std::size_t at = 0;
  void need(std::size_t n) {
    if (at + n > buf.size()) throw Error("the checkpoint is truncated or damaged; start the run again");
  }
  template <class T> void pod(T& v) {
    need(sizeof v);
    std::memcpy(static_cast<void*>(&v), buf.data() + at, sizeof v);  // plain data, Eigen 2x2 included
    at += sizeof v;
  }
  template <class T> void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    pod(n);
    need(n * sizeof(T));
    v.resize(n);
    std::memcpy(v.data(), buf.data() + at, n * sizeof(T));
    at += n * sizeof(T);
  }
};

// field by field: ContactStress has tail padding (Eigen aligns its 2x2 matrix), and padding
// bytes would make two checkpoints of one state differ
template <class IO, class C>
void visit_stress(IO& io, C& c) {
  io.pod(c.sigma);
  io.pod(c.stiffness_xx);
  io.pod(c.stiffness_yy);
  io.pod(c.n_contacts);
  io.pod(c.n_sliding);
  io.pod(c.sum_fn);
}

template <class IO, class S, class P>
void visit(IO& io, S& s, P& pr) {
  for (auto* v : {&s.sx, &s.sy, &s.theta, &s.cos_theta, &s.sin_theta, &s.vx, &s.vy, &s.omega, &s.fx, &s.fy, &s.torque})
    io.vec(*v);
  io.vec(s.n_contacts);
  PairList::for_each_index_array(pr, [&](auto& v) { io.vec(v); });
  PairList::for_each_history_array(pr, [&](auto& v, auto) { io.vec(v); });
  PairList::for_each_result_array(pr, [&](auto& v) { io.vec(v); });
}

}  // namespace

// one field list for writing and reading, so the two cannot drift apart
template <class IO, class C>
void visit_checkpoint(IO& io, C& c) {
  auto& e = c.engine;
  visit(io, e.state, e.pairs);
  io.pod(e.cell.H);
  io.pod(e.cell.L);
  io.pod(e.cell.thickness_m);
  io.pod(e.strains);
  visit_stress(io, e.stress);
  io.vec(e.disp_x);
  io.vec(e.disp_y);
  io.pod(e.H_build);
  io.pod(e.step);
  io.pod(e.builds);
  io.pod(e.time);
  io.pod(e.need_build);
  io.pod(c.protocol);
  io.pod(c.series_bytes);
  io.pod(c.frames_written);
}

void write_checkpoint(const std::string& run_dir, const Checkpoint& c) {
  BinOut o;
  o.buf.append(kMagic, 8);
  visit_checkpoint(o, c);
  write_file_atomic(run_dir + "/checkpoint.bin", o.buf);
}

Checkpoint read_checkpoint(const std::string& run_dir) {
  const std::string path = run_dir + "/checkpoint.bin";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("no checkpoint in '" + run_dir + "' (" + path + " is missing): nothing to resume; start with ovallab run SCENE --out DIR");
  const std::string buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (buf.size() < 8 || std::memcmp(buf.data(), kMagic, 8) != 0)
    throw Error(path + " is not an ovallab checkpoint of this version");
  BinIn r{buf, 8};
  Checkpoint c;
  visit_checkpoint(r, c);
  c.engine.cell.set(c.engine.cell.H);  // the inverse is derived, not stored
  return c;
}

SeriesWriter::SeriesWriter(const std::string& path, bool resume, std::int64_t keep_bytes) : path_(path) {
  if (resume) {
    if (::truncate(path.c_str(), keep_bytes) != 0)
      throw Error("cannot cut " + path + " back to the checkpoint: " + std::strerror(errno));
    file_ = std::fopen(path.c_str(), "ab");
  } else {
    file_ = std::fopen(path.c_str(), "wb");
    if (file_) std::fprintf(file_, "%s\n", series_header().c_str());
  }
  if (!file_) throw Error("cannot open " + path + " for writing: " + std::strerror(errno));
}

SeriesWriter::~SeriesWriter() {
  if (file_) std::fclose(file_);
}

void SeriesWriter::append(const SeriesRow& row) { std::fprintf(file_, "%s\n", series_line(row).c_str()); }

void SeriesWriter::truncate(std::int64_t bytes) {
  std::fflush(file_);
  if (ftruncate(fileno(file_), bytes) != 0) throw Error("cannot cut " + path_ + ": " + std::strerror(errno));
  std::fseek(file_, 0, SEEK_END);
}

std::int64_t SeriesWriter::bytes() {
  std::fflush(file_);
  return static_cast<std::int64_t>(std::ftell(file_));
}

}  // namespace ovallab
