#include "ovallab/protocol/schema.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <limits>
#include <sstream>

#include "ovallab/protocol/scene.h"
#include "ovallab/protocol/stage_keys.h"
#include "ovallab/engine/laws.h"

namespace ovallab::schema {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::int64_t kMaxSteps = std::int64_t{1} << 40;

// the struct a key's member lives in, found from the scene and the stage being read
template <class Owner> Owner& owner(Scene& s, Stage* st);
template <> Scene& owner<Scene>(Scene& s, Stage*) { return s; }
template <> GridSampleSpec& owner<GridSampleSpec>(Scene& s, Stage*) { return s.sample; }
template <> MaterialBase& owner<MaterialBase>(Scene& s, Stage*) { return s.material; }
template <> OutputSpec& owner<OutputSpec>(Scene& s, Stage*) { return s.output; }
template <> Stage& owner<Stage>(Scene&, Stage* st) { return *st; }
template <class Owner> const Owner& owner(const Scene& s, const Stage* st) {
  return owner<Owner>(const_cast<Scene&>(s), const_cast<Stage*>(st));
}

template <class Owner, class T>
Key field(const char* table, const char* name, T Owner::*member, const char* unit, const char* doc) {
  Key k;
  k.table = table;
  k.name = name;
  k.type = type_of<T>();
  k.unit = unit;
  k.doc = doc;
  k.get = [member](const Scene& s, const Stage* st) { return to_value(owner<Owner>(s, st).*member); };
  k.set = [member](Scene& s, Stage* st, const Value& v) { from_value(owner<Owner>(s, st).*member, v); };
  return k;
}

template <class Owner, class T>
Key number(const char* table, const char* name, T Owner::*member, double lo, double hi, const char* unit,
           const char* doc) {
  Key k = field(table, name, member, unit, doc);
  k.lo = lo;
  k.hi = hi;
  return k;
}

template <class Owner, class T>
Key integer(const char* table, const char* name, T Owner::*member, std::int64_t lo, std::int64_t hi,
            const char* doc) {
  Key k = field(table, name, member, "", doc);
  k.ilo = lo;
  k.ihi = hi;
  return k;
}

template <class Owner, class T>
Key text(const char* table, const char* name, T Owner::*member, std::vector<std::string> choices, const char* doc) {
  Key k = field(table, name, member, "", doc);
  k.choices = std::move(choices);
  return k;
}

// a [material] key whose value is one of a table's names (kDampingModes), held
// as the enum the table maps it to
template <class Enum, class Info, std::size_t N, class Of>
Key named_key(const char* name, Enum MaterialBase::*member, const Info (&table)[N], Of enum_of, const char* doc) {
  Key k;
  k.table = "material";
  k.name = name;
  k.type = Type::Text;
  for (const auto& i : table) k.choices.push_back(i.name);
  k.doc = doc;
  k.get = [member, &table, enum_of](const Scene& s, const Stage*) {
    for (const auto& i : table)
      if (enum_of(i) == s.material.*member) return Value(std::string(i.name));
    return Value(std::string(table[0].name));
  };
  k.set = [member, &table, enum_of](Scene& s, Stage*, const Value& v) {
    for (const auto& i : table)
      if (std::get<std::string>(v) == i.name) s.material.*member = enum_of(i);
  };
  return k;
}

// the contact laws' names (laws.h), and a line on each
std::vector<std::string> law_choices() {
  std::vector<std::string> c;
  for_each_law([&](auto law) { c.push_back(decltype(law)::kName); });
  return c;
}
const std::string& law_doc() {
  static const std::string doc = [] {
    std::string d;
    for_each_law([&](auto law) {
      using Law = decltype(law);
      d += (d.empty() ? "" : "; ") + std::string(Law::kName) + ": " + Law::kDescription;
    });
    return d;
  }();
  return doc;
}

// each law's own keys, in [material], declared in its file (law_api.h: LawKey)
void add_law_keys(std::vector<Key>& keys) {
  for_each_law([&](auto law) {
    using Law = decltype(law);
    for (const auto& lk : Law::kKeys) {
      Key k;
      k.table = "material";
      k.name = lk.name;
      k.type = Type::Number;
      k.lo = lk.lo;
      k.hi = lk.hi;
      k.unit = lk.unit;
      k.doc = lk.doc;
      k.law = Law::kName;
      const auto member = lk.member;
      k.get = [member](const Scene& s, const Stage*) { return Value(s.material.params<Law>().*member); };
      k.set = [member](Scene& s, Stage*, const Value& v) { s.material.params<Law>().*member = std::get<double>(v); };
      keys.push_back(std::move(k));
    }
  });
}

std::vector<Key> make_keys() {
  using S = Scene;
  using G = GridSampleSpec;
  using M = Material;
  return {
      text("", "name", &S::name, {}, "shown in frames, figures and the manifest"),
      integer("", "seed", &S::seed, 0, std::int64_t{1} << 62, "the sample's sizes and orientations"),
      integer("", "threads", &S::threads, 1, 256, "engine threads (the same bits for any count)"),
      text("", "preset", &S::preset, {"none", "paper", "balanced", "fast"},
           "settings measured against the paper's (docs/trade.md): fill the keys the file does not give"),
      text("", "overridden", &S::overridden, {},
           "keys this run changed from its scene file (--set, a sweep point, the GUI), shown in frames and figures"),

      integer("sample", "columns", &G::columns, 1, 4096, "grains along x on the sparse grid"),
      integer("sample", "rows", &G::rows, 1, 4096, "grains along y"),
      number("sample", "aspect_ratio", &G::aspect_ratio, 1.0, 10.0, "", "a/b; 1 = disks"),
      number("sample", "aspect_ratios", &G::aspect_ratios, 1.0, 10.0, "",
             "a mixture instead of aspect_ratio: its aspect ratios (1 = disks), e.g. [1.43, 1.0]"),
      number("sample", "number_fractions", &G::number_fractions, 0.0, 1.0, "",
             "the mixture's number fractions, one per aspect ratio, adding up to 1 (empty: equal)"),
      number("sample", "end_radius_ratio", &G::end_radius_ratio, 0.0, 0.999, "", "r/b; 0: r = b^2/a"),
      number("sample", "a_min_m", &G::a_min_m, 1e-9, 1e3, "m", "half-width uniform in [a_min, a_max]"),
      number("sample", "a_max_m", &G::a_max_m, 1e-9, 1e3, "m", "largest half-width"),
      number("sample", "gap", &G::gap, 0.0, 10.0, "", "grid spacing = 2 a_max (1 + gap)"),
      text("sample", "import_csv", &S::import_csv, {},
           "a packing from another code instead: id, x, y, theta, a, b[, r_end]"),
      number("sample", "cell_x_m", &S::import_cell_x_m, 0.0, kInf, "m", "the imported packing's cell width"),
      number("sample", "cell_y_m", &S::import_cell_y_m, 0.0, kInf, "m", "and height"),

      number("material", "kn_N_m", &M::kn_N_m, 1e-3, 1e15, "N/m", "normal contact stiffness"),
      number("material", "kt_N_m", &M::kt_N_m, 0.0, 1e15, "N/m", "tangential contact stiffness"),
      number("material", "density_kg_m3", &M::density_kg_m3, 1e-6, 1e6, "kg/m^3", "grain density"),
      number("material", "thickness_m", &M::thickness_m, 1e-9, 1e6, "m", "out-of-plane thickness"),
      named_key("damping", &M::damping, kDampingModes, [](const DampingModeInfo& d) { return d.mode; },
                "local (Cundall), dashpot (contact), global (mass-proportional) or none"),
      number("material", "damping_coefficient", &M::damping_coefficient, 0.0, 0.99, "",
             "alpha (local) or damping ratio zeta (dashpot, global)"),
      text("material", "contact_law", &M::contact_law, law_choices(), law_doc().c_str()),

      number("time", "dt_s", &S::dt_s, 1e-15, 1.0, "s", "time step"),
      number("time", "dt_fraction", &S::dt_fraction, 0.0, 10.0, "", "or dt as a fraction of the critical step"),
      field("time", "force_unstable", &S::force_unstable_dt, "", "run a dt above the critical step anyway"),

      text("stage", "name", &Stage::name, {}, "shown in the progress, frames and series"),
      number("stage", "damping_coefficient", &Stage::damping_coefficient, -1.0, 0.99, "",
             "this stage's damping coefficient; < 0: the material's"),
  };
}

std::vector<Key> output_keys() {
  using O = OutputSpec;
  return {
      integer("output", "series_every", &O::series_every, 1, kMaxSteps, "steps between series rows"),
      integer("output", "snapshot_every", &O::snapshot_every, 0, kMaxSteps,
              "steps between snapshots; 0: at reversals and stage ends"),
      integer("output", "checkpoint_every", &O::checkpoint_every, 1, kMaxSteps, "steps between checkpoints"),
      field("output", "vtk", &O::vtk, "", "VTK files with each snapshot, for ParaView"),
      text("output", "vtk_format", &O::vtk_format, {"xml", "xml+zlib", "legacy"},
           "binary .vtu files and snapshots.pvd (zlib: compressed), or the ASCII grains.vtk"),
      field("output", "energy_budget", &O::energy_budget, "",
            "the energy budget (work_J .. energy_residual) and its watch; false: ~8 % faster, those columns hold 0"),
      integer("output", "frame_every", &O::frame_every, 0, kMaxSteps, "steps between PNG frames; 0: none"),
      integer("output", "frame_width", &O::frame_width, 16, 8192, "pixels (made even for ffmpeg)"),
      integer("output", "frame_height", &O::frame_height, 16, 8192, "pixels"),
      text("output", "frame_layout", &O::frame_layout, {"scene+plots", "scene"}, "the grains alone, or with the plots"),
      text("output", "figure_formats", &O::figure_formats, {"png", "pdf", "svg"},
           "the formats of the run's figures (figures/): png as the frames are drawn, pdf and svg as vectors with their text kept as text"),
      number("output", "frame_force_max_N", &O::frame_force_max_N, 0.0, 1e15, "N",
             "top of the frames' force colour range, one for the whole movie; 0: 1.5 x the mean at the largest mean stress"),
  };
}

// every key: the scene's, each stage kind's (declared in its own file), then the output's
std::vector<Key> make_all_keys() {
  std::vector<Key> k = make_keys();
  // each law's keys right after the key that names the law
  std::vector<Key> laws;
  add_law_keys(laws);
  const auto after = std::find_if(k.begin(), k.end(), [](const Key& key) { return key.name == "contact_law"; });
  k.insert(after + 1, laws.begin(), laws.end());
  StageKinds::for_each([&](auto kind) {
    KindKeys<decltype(kind)> keys(k);
    decltype(kind)::keys(keys);
  });
  for (auto& o : output_keys()) k.push_back(std::move(o));
  return k;
}

bool is_stage_kind(std::string_view table) {
  for (const auto& k : stage_kinds())
    if (k == table) return true;
  return false;
}

// the shortest text that reads back to the same bits
std::string number_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string string_literal(const std::string& x) {
  std::string o = "\"";
  for (char c : x) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 32 || c == 127) {  // TOML's escape: the text reads back
      char u[8];
      std::snprintf(u, sizeof u, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      o += u;
      continue;
    }
    o += c;
  }
  return o + "\"";
}

}  // namespace

bool is_stage_table(std::string_view table) { return table == "stage" || is_stage_kind(table); }

bool Key::in_stage() const { return is_stage_table(table); }

Value Key::fallback(const std::string& stage_kind) const {
  const Scene scene;
  Stage stage;
  make_stage_params(stage_kind.empty() ? table : stage_kind, stage.params);
  return get(scene, &stage);
}

std::string Key::range_text() const {
  switch (type) {
    case Type::Number:
    case Type::Numbers: {
      std::ostringstream o;
      o << lo << " .. " << hi;
      return o.str();
    }
    case Type::Integer: return std::to_string(ilo) + " .. " + std::to_string(ihi);
    case Type::Boolean: return "true, false";
    case Type::Text:
    case Type::Texts: {
      std::string s;
      for (const auto& c : choices) s += (s.empty() ? "" : ", ") + ("\"" + c + "\"");
      return type == Type::Texts ? "a list of " + s + ", each once" : s;
    }
  }
  return "";
}

const std::vector<Key>& keys() {
  static const std::vector<Key> k = make_all_keys();
  return k;
}

const std::vector<std::string>& stage_kinds() {
  static const std::vector<std::string> k = [] {
    std::vector<std::string> names;
    StageKinds::for_each([&](auto kind) { names.push_back(decltype(kind)::kType); });
    return names;
  }();
  return k;
}

const Key* find(std::string_view table, std::string_view name) {
  for (const auto& k : keys())
    if (k.name == name && (k.table == table || (k.table == "stage" && is_stage_kind(table)))) return &k;
  return nullptr;
}

std::vector<const Key*> keys_of(std::string_view table) {
  std::vector<const Key*> out;
  for (const auto& k : keys())
    if (k.table == table) out.push_back(&k);
  return out;
}

std::string toml_literal(const Value& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, double>) return number_text(x);
        else if constexpr (std::is_same_v<T, std::int64_t>) return std::to_string(x);
        else if constexpr (std::is_same_v<T, bool>) return x ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>) return string_literal(x);
        else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
          std::string o = "[";
          for (std::size_t i = 0; i < x.size(); ++i) o += (i ? ", " : "") + string_literal(x[i]);
          return o + "]";
        } else {
          std::string o = "[";
          for (std::size_t i = 0; i < x.size(); ++i) o += (i ? ", " : "") + number_text(x[i]);
          return o + "]";
        }
      },
      v);
}

std::string markdown_table() {
  std::ostringstream o;
  o << "| table | key | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n";
  std::string last;
  for (const auto& k : keys()) {
    std::string table = k.table.empty() ? "top" : k.table;
    if (k.table == "stage") table = "`[[stage]]` any";
    else if (k.in_stage()) table = "`[[stage]]` " + k.table;
    else if (!k.table.empty()) table = "`[" + k.table + "]`";
    const bool first = table != last;
    last = table;
    std::string def = toml_literal(k.fallback());
    if (def == "\"\"") def = "";
    o << "| " << (first ? table : "") << " | `" << k.name << "` | " << k.unit << " | " << (def.empty() ? "" : "`" + def + "`")
      << " | " << k.range_text() << " | " << k.doc << " |\n";
  }
  return o.str();
}

}  // namespace ovallab::schema
