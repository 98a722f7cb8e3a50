// checkpoint.bin: a header (magic, format, sizes, the grains' fingerprint, the step, a CRC32 of
// the header's fields and the payload), then the payload: the engine's and the protocol's
// state field by field, the scene it was written with and the length and CRC32 of the series
// rows it counts. Nothing in a checkpoint is trusted before the checksum and every count and
// index are checked.
// Format 6 (issue 17): the CRC covers the header's sizes, fingerprint and step too (format 5
// left the step outside it); the payload holds the resolved scene and the series' CRC32.
// Format 8 (issue 31): the engine's state as the engine holds it (data.h: the grains' rows,
// the pairs' history and forces), the contact law's name and history count before its history.
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <type_traits>

#include "ovallab/engine/error.h"
#include "ovallab/engine/laws.h"
#include "ovallab/files/output.h"

namespace ovallab {
namespace {

// format 7 (issue 20): the protocol's state field by field, the stage kind's own state after
// it; format 8 (issue 31): the engine's Data, the law named
// format 9 (issue 32): the rotation columns' reference angles after the stage kind's state
constexpr char kMagic[8] = {'O', 'V', 'L', 'C', 'K', 'P', 'T', '9'};
constexpr std::uint32_t kFormat = 9;

struct Header {
  char magic[8];
  std::uint32_t format;
  std::uint32_t crc32;  // of the fields below and the payload
  std::uint64_t payload_bytes;
  std::uint64_t grains;
  std::uint64_t pairs;
  std::uint64_t fingerprint;  // particle_fingerprint of the grains
  std::int64_t step;
};
static_assert(sizeof(Header) == 56, "written as raw bytes: no padding");
constexpr std::size_t kCheckedFrom = 16;  // the header's bytes after the CRC, which it covers

struct BinOut {
  std::string buf;
  std::string path;  // for messages, as BinIn's
  std::string law;   // the contact law of the state written
  template <class T> void pod(const T& v) { buf.append(reinterpret_cast<const char*>(&v), sizeof v); }
  template <class T> void vec(const std::vector<T>& v) {
    pod<std::uint64_t>(v.size());
    buf.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void text(const std::string& s) {
    pod<std::uint64_t>(s.size());
    buf += s;
  }
};

struct BinIn {
  const char* data;
  std::size_t size, at = 0;
  std::string path;
  std::string law;  // the contact law of the last state read
  void need(std::size_t n) {
    if (n > size - at) throw Error(path + " is damaged: its payload ends early (a truncated or corrupt checkpoint)");
  }
  template <class T> void pod(T& v) {
    need(sizeof v);
    std::memcpy(static_cast<void*>(&v), data + at, sizeof v);  // plain data, Eigen 2x2 included
    at += sizeof v;
  }
  template <class T> void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    pod(n);
    if (n > (size - at) / sizeof(T)) throw Error(path + " is damaged: an array is longer than the file");
    v.resize(n);
    std::memcpy(v.data(), data + at, n * sizeof(T));
    at += n * sizeof(T);
  }
  void text(std::string& s) {
    std::uint64_t n = 0;
    pod(n);
    if (n > size - at) throw Error(path + " is damaged: a text is longer than the file");
    s.assign(data + at, n);
    at += n;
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

// field by field too: AxisControl's mode is followed by padding
template <class IO, class C>
void visit_control(IO& io, C& c) {
  for (auto* a : {&c.x, &c.y}) {
    auto mode = static_cast<std::uint32_t>(a->mode);
    io.pod(mode);
    if constexpr (!std::is_const_v<C>) {
      if (mode > 1) throw Error(io.path + " is damaged: an axis control of no known mode");
      a->mode = static_cast<AxisControl::Mode>(mode);
    }
    io.pod(a->strain_increment);
    io.pod(a->target_stress_Pa);
    io.pod(a->max_strain_increment);
    io.pod(a->servo_gain);
  }
  io.pod(c.shear_increment);
}

// one field list for writing and reading, so the two cannot drift apart
template <class IO, class E>
void visit_snapshot(IO& io, E& e) {
  io.vec(e.grains);
  io.vec(e.theta);
  io.vec(e.disp_x);
  io.vec(e.disp_y);
  PairList::for_each_index_array(e.pairs, [&](auto& v) { io.vec(v); });
  // the history: the contact law that keeps it, by name, and its doubles per pair (laws.h),
  // so that a checkpoint of one law is never read as another's
  std::string law;
  if constexpr (std::is_const_v<E>) law = io.law;
  io.text(law);
  auto slots = static_cast<std::uint32_t>(e.pairs.slots);
  io.pod(slots);
  if constexpr (!std::is_const_v<E>) {
    if (slots < 1 || slots > static_cast<std::uint32_t>(kMaxHistory))
      throw Error(io.path + " is damaged: its contact history has " + std::to_string(slots) + " doubles per pair");
    e.pairs.slots = static_cast<int>(slots);
    io.law = law;
  }
  io.vec(e.pairs.history);
  io.vec(e.pairs.touching);
  io.vec(e.pairs.sliding);
  io.vec(e.pairs.arcs);
  io.vec(e.pair_force);
  io.pod(e.cell.H);
  io.pod(e.cell.L);
  io.pod(e.cell.thickness_m);
  io.pod(e.strains);
  visit_stress(io, e.stress);
  visit_control(io, e.control);
  EnergyBudget::fields(e.energy, [&](auto& v) { io.pod(v); });
  io.pod(e.energy.rolling_J);
  io.pod(e.energy_started);
  io.pod(e.H_build);
  io.pod(e.skin);
  io.pod(e.neighbours.builds);
  io.pod(e.step);
  io.pod(e.time);
  io.pod(e.need_build);
  io.pod(e.evaluated);
}

// a snapshot that may be absent: a flag byte, then the snapshot
template <class IO, class O>
void visit_optional(IO& io, O& o) {
  std::uint8_t present = o.has_value() ? 1 : 0;
  io.pod(present);
  if (present > 1) throw Error("a checkpoint's restart flag is neither 0 nor 1 (a damaged checkpoint)");
  if constexpr (!std::is_const_v<O>) {
    if (present && !o.has_value()) o.emplace();
  }
  if (present) visit_snapshot(io, *o);
}

// the protocol's fields, then the index of the stage kind whose state follows, then its fields
template <class IO, class P>
void visit_protocol(IO& io, P& p) {
  ProtocolCommon::fields(p, [&](auto& v) { io.pod(v); });
  auto kind = static_cast<std::uint32_t>(p.kind.index());
  io.pod(kind);
  if constexpr (!std::is_const_v<P>) {
    if (!stage_state_at(kind, p.kind))
      throw Error(io.path + " is damaged: it names stage kind " + std::to_string(kind) + ", which this version has not");
  }
  std::visit([&](auto& s) { std::decay_t<decltype(s)>::fields(s, [&](auto& v) { io.pod(v); }); }, p.kind);
  // format 9 (issue 32): the rotation columns' reference angles
  RotationReference::fields(p.rotation, [&](auto& v) {
    if constexpr (requires { v.data(); }) io.vec(v);
    else io.pod(v);
  });
}

template <class IO, class C>
void visit_checkpoint(IO& io, C& c) {
  visit_snapshot(io, c.engine);
  // a preparation trial restarts from these: without them a resumed run would restart elsewhere
  visit_optional(io, c.restart.before_contact);
  visit_optional(io, c.restart.before_network);
  visit_protocol(io, c.protocol);
  io.pod(c.series_bytes);
  io.pod(c.series_crc32);
  io.pod(c.frames_written);
  io.text(c.scene_toml);
}

// of the header's fields after the CRC, then the payload
std::uint32_t crc_of(const char* header, const char* payload, std::size_t n) {
  const uLong crc = crc32_z(crc32_z(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(header) + kCheckedFrom,
                            sizeof(Header) - kCheckedFrom);
  return static_cast<std::uint32_t>(crc32_z(crc, reinterpret_cast<const Bytef*>(payload), n));
}

// every count and index of the state, so that a damaged checkpoint is refused, never run
void check_structure(const Data& c, std::size_t n, const std::string& path) {
  const std::size_t m = c.pairs.size();
  const auto bad = [&](const std::string& what) {
    throw Error(path + " is damaged: " + what + "; start the run again, or resume an earlier copy");
  };
  if (c.grains.size() != n || c.theta.size() != n || c.disp_x.size() != n || c.disp_y.size() != n)
    bad("a grain array does not have one entry per grain");
  for (std::size_t p = 0; p < n; ++p) {
    const GrainRow& g = c.grains[p];
    if (!std::isfinite(g.sx + g.sy + g.cos_t + g.sin_t + g.vx + g.vy + g.omega + g.mass + c.theta[p]))
      bad("grain " + std::to_string(p) + " has a non-finite state");
  }
  const PairList& pr = c.pairs;
  bool sizes = pr.history.size() == static_cast<std::size_t>(pr.slots) * m && pr.touching.size() == m &&
               pr.sliding.size() == m && pr.arcs.size() == m && (c.pair_force.size() == m || c.pair_force.empty());
  for (const auto* v : {&pr.j, &pr.kx, &pr.ky}) sizes = sizes && v->size() == m;
  if (!sizes) bad("a pair array does not have one entry per pair");
  const bool built = !pr.i_start.empty();
  if (!built && m > 0) bad("pairs without their gather lists");
  if (built && (pr.i_start.size() != n + 1 || pr.j_start.size() != n + 1 || pr.j_pairs.size() != m))
    bad("the gather lists do not match the grains and pairs");
  for (std::size_t e = 0; e < m; ++e) {
    if (pr.i[e] < 0 || pr.i[e] >= pr.j[e] || static_cast<std::size_t>(pr.j[e]) >= n || (e > 0 && pr.i[e] < pr.i[e - 1]))
      bad("pair " + std::to_string(e) + " names grains out of order or out of range");
    if (std::abs(pr.kx[e]) > 4 || std::abs(pr.ky[e]) > 4) bad("pair " + std::to_string(e) + " has an impossible image");
    if (pr.touching[e] > 1 || pr.sliding[e] > 1 || (pr.arcs[e] > 15 && pr.arcs[e] != kNoArcs))
      bad("pair " + std::to_string(e) + " has an impossible contact flag");
  }
  if (built) {
    for (std::size_t p = 0; p < n; ++p)
      if (pr.i_start[p] > pr.i_start[p + 1] || pr.j_start[p] > pr.j_start[p + 1]) bad("the gather lists are not ordered");
    if (pr.i_start[0] != 0 || pr.j_start[0] != 0 || static_cast<std::size_t>(pr.i_start[n]) != m ||
        static_cast<std::size_t>(pr.j_start[n]) != m)
      bad("the gather lists do not cover the pairs");
    for (std::size_t p = 0; p < n; ++p) {
      for (std::int32_t e = pr.i_start[p]; e < pr.i_start[p + 1]; ++e)
        if (static_cast<std::size_t>(pr.i[static_cast<std::size_t>(e)]) != p) bad("the gather lists do not match the pairs");
      for (std::int32_t k = pr.j_start[p]; k < pr.j_start[p + 1]; ++k) {
        const std::int32_t e = pr.j_pairs[static_cast<std::size_t>(k)];
        if (e < 0 || static_cast<std::size_t>(e) >= m || static_cast<std::size_t>(pr.j[static_cast<std::size_t>(e)]) != p)
          bad("the gather lists do not match the pairs");
      }
    }
  }
  const auto& H = c.cell.H;
  if (!H.allFinite() || !(H.determinant() > 0) || !c.H_build.allFinite()) bad("the cell is degenerate");
  if (c.step < 0 || !(c.time >= 0)) bad("a negative count");
}

// the protocol's indices against the scene the checkpoint is resumed with
void check_protocol(const ProtocolState& p, const Scene& scene, const std::string& path) {
  const auto bad = [&](const std::string& what) {
    throw Error(path + " does not belong to this scene: " + what +
                " (was scene.toml edited? resume with the scene the run was written with)");
  };
  const auto stages = static_cast<std::int32_t>(scene.stages.size());
  if (p.stage < 0 || p.stage > stages || (p.stage == stages && !p.done) || (p.done && p.stage != stages))
    bad("it is at stage " + std::to_string(p.stage + 1) + " of " + std::to_string(stages) + (p.done ? ", finished" : ""));
  if (p.phase < 0 || p.phase > 1 || p.cycle < 0 || p.started < 0 || p.started > 1 || p.done < 0 || p.done > 1)
    bad("a negative or impossible index");
  if (p.stage == stages) return;
  const Stage& s = scene.stages[static_cast<std::size_t>(p.stage)];
  if (p.kind.index() != s.params.index()) bad(std::string("its stage state is not of a ") + s.type() + " stage");
  const std::string why = std::visit(
      [&](const auto& k) { return k.check_state(p, state_of<std::decay_t<decltype(k)>>(p.kind)); }, s.params);
  if (!why.empty()) bad(why);
}

}  // namespace

std::uint32_t crc32_update(std::uint32_t crc, const std::string& bytes) {
  return static_cast<std::uint32_t>(crc32_z(crc, reinterpret_cast<const Bytef*>(bytes.data()), bytes.size()));
}

std::uint64_t particle_fingerprint(const ParticleTable& particles) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  const auto mix = [&](double v) {
    unsigned char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    for (unsigned char c : b) h = (h ^ c) * 1099511628211ull;
  };
  for (std::size_t p = 0; p < particles.size(); ++p) {
    mix(particles.shape[p].a);
    mix(particles.shape[p].b);
    mix(particles.shape[p].end_radius);
    mix(particles.mass_kg[p]);
  }
  return h;
}

void write_checkpoint(const std::string& run_dir, const Checkpoint& c, const ParticleTable& particles) {
  if (!law_index(c.law)) throw Error("internal: a checkpoint of no contact law (\"" + c.law + "\")");
  BinOut o;
  o.law = c.law;
  visit_checkpoint(o, c);
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.format = kFormat;
  h.payload_bytes = o.buf.size();
  h.grains = c.engine.grains.size();
  h.pairs = c.engine.pairs.size();
  h.fingerprint = particle_fingerprint(particles);
  h.step = c.engine.step;
  h.crc32 = crc_of(reinterpret_cast<const char*>(&h), o.buf.data(), o.buf.size());
  std::string file(reinterpret_cast<const char*>(&h), sizeof h);
  file += o.buf;
  write_file_atomic(run_dir + "/checkpoint.bin", file);
}

Checkpoint read_checkpoint(const std::string& run_dir) {
  const std::string path = run_dir + "/checkpoint.bin";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("no checkpoint in '" + run_dir + "' (" + path + " is missing): nothing to resume; start with ovallab run SCENE --out DIR");
  const std::string buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Header h{};
  if (buf.size() < sizeof h || std::memcmp(buf.data(), kMagic, 7) != 0)
    throw Error(path + " is not an ovallab checkpoint (or it is cut short); start the run again");
  std::memcpy(&h, buf.data(), sizeof h);
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0 || h.format != kFormat)
    throw Error(path + " was written by another version of ovallab (format " + std::string(h.magic + 7, 1) +
                ", this one reads format " + std::to_string(kFormat) + "); resume it with that version, or start the run again");
  if (h.payload_bytes != buf.size() - sizeof h)
    throw Error(path + " is damaged: " + std::to_string(buf.size() - sizeof h) + " bytes of payload where the header says " +
                std::to_string(h.payload_bytes) + " (cut short, or written by a process that was killed)");
  if (crc_of(buf.data(), buf.data() + sizeof h, h.payload_bytes) != h.crc32)
    throw Error(path + " is damaged: its checksum does not match; start the run again, or resume an earlier copy");
  BinIn r{buf.data() + sizeof h, static_cast<std::size_t>(h.payload_bytes), 0, path, {}};
  Checkpoint c;
  visit_checkpoint(r, c);
  if (r.at != r.size) throw Error(path + " is damaged: bytes after the last field");
  c.law = r.law;
  const auto law = law_index(c.law);
  if (!law) throw Error(path + " keeps the history of a contact law this version has not (\"" + c.law + "\"; it has " + law_names() + ")");
  // the law's history, and the dashpot's force when the run damps by it (history_layout)
  if (c.engine.pairs.slots != law_info(*law).history && c.engine.pairs.slots != law_info(*law).history + 1)
    throw Error(path + " is damaged: its \"" + c.law + "\" history has " + std::to_string(c.engine.pairs.slots) +
                " doubles per pair, the law keeps " + std::to_string(law_info(*law).history));
  if (c.engine.pairs.size() != h.pairs) throw Error(path + " is damaged: the header and the payload count other pairs");
  if (c.engine.step != h.step) throw Error(path + " is damaged: the header and the payload are at other steps");
  if (c.series_bytes < 0 || c.frames_written < 0) throw Error(path + " is damaged: a negative count");
  for (Data* s : {&c.engine, c.restart.before_contact ? &*c.restart.before_contact : nullptr,
                                  c.restart.before_network ? &*c.restart.before_network : nullptr}) {
    if (!s) continue;
    check_structure(*s, h.grains, path);
    s->cell.set(s->cell.H);  // the inverse is derived, not stored
  }
  if (!c.protocol.rotation.theta0.empty() && c.protocol.rotation.theta0.size() != h.grains)
    throw Error(path + " is damaged: its rotation reference holds " + std::to_string(c.protocol.rotation.theta0.size()) +
                " angles for " + std::to_string(h.grains) + " grains");
  c.grains = h.grains;
  c.fingerprint = h.fingerprint;
  return c;
}

void check_checkpoint_fits(const Checkpoint& c, const std::string& run_dir, const ParticleTable& particles,
                           const Scene* scene) {
  const std::string path = run_dir + "/checkpoint.bin";
  if (c.grains != particles.size() || c.fingerprint != particle_fingerprint(particles)) {
    std::ostringstream m;
    m << path << " belongs to another sample: it holds " << c.grains << " grains, the scene builds "
      << particles.size() << (c.grains == particles.size() ? " of other shapes or masses" : "")
      << " (was scene.toml edited? resume with the scene the run was written with)";
    throw Error(m.str());
  }
  if (scene) {
    if (c.law != scene->material.contact_law)
      throw Error(path + " keeps the contact history of the \"" + c.law + "\" law, the scene names \"" +
                  scene->material.contact_law + "\" (material.contact_law): resume with the scene the run was written with");
    if (c.engine.pairs.slots != history_layout(scene->material).slots)
      throw Error(path + " keeps " + std::to_string(c.engine.pairs.slots) + " doubles of history per contact, the scene's law and "
                  "damping keep " + std::to_string(history_layout(scene->material).slots) +
                  " (material.damping): resume with the scene the run was written with");
    check_protocol(c.protocol, *scene, path);
  }
}

Checkpoint read_checkpoint(const std::string& run_dir, const ParticleTable& particles, const Scene* scene) {
  Checkpoint c = read_checkpoint(run_dir);
  check_checkpoint_fits(c, run_dir, particles, scene);
  return c;
}

}  // namespace ovallab
