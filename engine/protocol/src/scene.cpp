#include "ovallab/protocol/scene.h"
#include "ovallab/protocol/presets.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

#include "ovallab/engine/error.h"
#include "ovallab/files/import.h"
#include "ovallab/protocol/schema.h"
#include "scene_reader.h"

namespace ovallab {

const char* Stage::type() const {
  return std::visit([](const auto& k) { return std::decay_t<decltype(k)>::kType; }, params);
}

const StageTraits& Stage::traits() const {
  return std::visit([](const auto& k) -> const StageTraits& { return std::decay_t<decltype(k)>::kTraits; }, params);
}

int first_test_stage(const Scene& scene) {
  for (std::size_t k = 0; k < scene.stages.size(); ++k)
    if (!scene.stages[k].traits().preparation) return static_cast<int>(k);
  return -1;
}

namespace {

using schema::Key;
using schema::Type;

// one key of the schema read from its table; an absent key keeps its value, the default
void read_key(detail::TableReader& r, const Key& k, Scene& s, Stage* st) {
  const schema::Value now = k.get(s, st);
  switch (k.type) {
    case Type::Number: k.set(s, st, r.number(k.name, std::get<double>(now), k.lo, k.hi)); break;
    case Type::Integer: k.set(s, st, r.integer(k.name, std::get<std::int64_t>(now), k.ilo, k.ihi)); break;
    case Type::Boolean: k.set(s, st, r.boolean(k.name, std::get<bool>(now))); break;
    case Type::Text: k.set(s, st, r.text(k.name, std::get<std::string>(now), k.choices)); break;
    case Type::Numbers: k.set(s, st, r.numbers(k.name, std::get<std::vector<double>>(now), k.lo, k.hi)); break;
    case Type::Texts: k.set(s, st, r.texts(k.name, std::get<std::vector<std::string>>(now), k.choices)); break;
  }
}

void read_table(detail::TableReader& r, std::string_view table, Scene& s, Stage* st = nullptr) {
  for (const Key* k : schema::keys_of(table)) read_key(r, *k, s, st);
}

[[noreturn]] void fail_at(const std::string& path, const toml::node& n, const std::string& what) {
  throw Error(detail::where(path, n) + what);
}

Stage read_stage(const toml::table& t, Scene& scene, const std::string& path, int index) {
  detail::TableReader r(t, "stage " + std::to_string(index + 1), path);
  const std::string where = "[[stage]] " + std::to_string(index + 1);
  const std::string type = r.text("type", "", schema::stage_kinds());
  if (type.empty()) {
    std::string kinds;
    for (const auto& k : schema::stage_kinds()) kinds += (kinds.empty() ? "" : " or ") + ("\"" + k + "\"");
    fail_at(path, t, where + " needs type = " + kinds);
  }
  Stage s;
  make_stage_params(type, s.params);
  // a key the kind no longer has, with what replaces it
  for (const auto& [key, instead] : std::visit([](const auto& k) { return k.retired_keys(); }, s.params))
    if (r.has(key)) fail_at(path, t, where + " (" + type + "): " + key + " is gone: " + instead);
  read_table(r, "stage", scene, &s);
  read_table(r, type, scene, &s);
  r.finish();
  if (s.name.empty()) s.name = std::visit([](const auto& k) { return std::string(std::decay_t<decltype(k)>::kDefaultName); }, s.params);
  // the kind's checks between its keys
  const auto has = [&](const std::string& key) { return r.has(key); };
  const std::string why = std::visit([&](auto& k) { return k.validate(has, index); }, s.params);
  if (!why.empty()) fail_at(path, t, where + " (" + type + "): " + why);
  // the sample is built loose, carrying no stress: a csr of p0 = 0 or stress servos pulling a
  // gas together would fail later blaming csr
  bool prepared = !scene.import_csv.empty();
  for (const Stage& before : scene.stages) prepared = prepared || before.traits().preparation;
  if (s.traits().needs_packing && !prepared)
    fail_at(path, t, where + " (" + type + ") needs a prepared (compressed) packing before it, and the sample is built "
                     "loose (no grain touches, no stress): add a compression stage before it, or import a packing "
                     "([sample] import_csv)");
  return s;
}

// N of "stage.N.key" as an override reads it (0: none)
std::size_t stage_number(const std::string& text) {
  try {
    return std::stoul(text);
  } catch (const std::exception&) {
    return 0;
  }
}

// "table.key=value" or "stage.N.key=value" set in the parsed file, checked later as if written
void apply_override(toml::table& root, const std::string& o, const std::string& path) {
  const auto eq = o.find('=');
  const std::string fix = "; give KEY=VALUE with KEY as table.key or stage.N.key (e.g. material.kn_N_m=1e7)";
  if (eq == std::string::npos || eq == 0) throw Error("override '" + o + "' has no '='" + fix);
  const std::string key = o.substr(0, eq), value = o.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  try {
    toml::table t = toml::parse("v = " + value);
    toml::table* target = &root;
    std::string table;
    if (parts.size() == 3 && parts[0] == "stage") {
      auto* stages = root["stage"].as_array();
      const std::size_t n = stage_number(parts[1]);
      if (!stages || n < 1 || n > stages->size())
        throw Error("override '" + o + "': " + path + " has " + std::to_string(stages ? stages->size() : 0) +
                    " stages; number them from 1");
      target = (*stages)[n - 1].as_table();
      if (!target) throw Error("override '" + o + "': stage " + parts[1] + " is not a table");
      const auto* type = target->get_as<std::string>("type");
      table = type ? type->get() : "stage";
    } else if (parts.size() == 2 && parts[0] != "stage") {
      table = parts[0];
      if (!root.contains(table)) root.insert(table, toml::table{});
      target = root[table].as_table();
      if (!target) throw Error("override '" + o + "': [" + table + "] is not a table in " + path);
    } else if (parts.size() != 1) {
      throw Error("override '" + o + "': unknown key '" + key + "'" + fix);
    }
    if (!schema::find(table, parts.back())) {
      std::string known;
      for (const auto& k : schema::keys())
        if (schema::find(table, k.name) == &k) known += (known.empty() ? "" : ", ") + k.name;
      throw Error("override '" + o + "': '" + parts.back() + "' is not a known key of " +
                  (table.empty() ? std::string("the top level") : "[" + table + "]") + " (known: " + known + ")");
    }
    // a key with an alternative replaces it: dt_fraction for dt_s, and a stage kind's own
    // (a reversal at a stress for one at a strain)
    std::vector<std::pair<std::string, std::string>> alternatives = {{"dt_s", "dt_fraction"}, {"aspect_ratio", "aspect_ratios"}};
    if (StageParams kind; make_stage_params(table, kind))
      for (const auto& a : std::visit([](const auto& k) { return k.alternatives(); }, kind)) alternatives.push_back(a);
    for (const auto& [one, other] : alternatives) {
      if (parts.back() == one) target->erase(other);
      if (parts.back() == other) target->erase(one);
    }
    target->insert_or_assign(parts.back(), *t.get("v"));
  } catch (const toml::parse_error& e) {
    throw Error("override '" + o + "': the value '" + value + "' is not a TOML value (" +
                std::string(e.description()) + "); strings need quotes, e.g. material.damping=\"dashpot\"");
  }
}

// The preset named by an override (its keys over the file's values) or by the file (filling the
// keys it does not give); a stage type in a preset's setting means every stage of that type.
void apply_preset(toml::table& root, const std::vector<std::string>& overrides, const std::string& path) {
  std::string name;
  bool over = false;
  for (const auto& o : overrides)
    if (o.rfind("preset=", 0) == 0) {
      toml::table t;
      try {
        t = toml::parse("v = " + o.substr(7));
      } catch (const toml::parse_error&) {
      }
      const auto* v = t.get_as<std::string>("v");
      if (!v) throw Error("override '" + o + "': give the preset's name in quotes, e.g. preset=\"fast\"");
      name = v->get();
      over = true;
    }
  if (!over)
    if (const auto* v = root.get_as<std::string>("preset")) name = v->get();
  if (name.empty() || name == "none") return;
  const Preset* p = find_preset(name);
  if (!p) {
    std::string known;
    for (const auto& n : preset_names()) known += (known.empty() ? "" : ", ") + n;
    throw Error(path + ": unknown preset '" + name + "'; give none or one of " + known);
  }
  const auto set = [&](toml::table& t, const PresetSetting& s) {
    if (over || !t.contains(s.key)) t.insert_or_assign(s.key, *toml::parse("v = " + s.value).get("v"));
  };
  for (const auto& s : p->settings) {
    if (schema::find(s.table, s.key) && !schema::is_stage_table(s.table)) {
      if (!root.contains(s.table)) root.insert(s.table, toml::table{});
      if (auto* t = root[s.table].as_table()) set(*t, s);
      continue;
    }
    if (auto* stages = root["stage"].as_array())
      for (auto& n : *stages)
        if (auto* t = n.as_table()) {
          const auto* type = t->get_as<std::string>("type");
          if (type && type->get() == s.table) set(*t, s);
        }
  }
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& path, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << path << ":" << e.source().begin.line << ": malformed TOML: " << e.description();
    throw Error(m.str());
  }
  apply_preset(root, overrides, path);
  for (const auto& o : overrides) apply_override(root, o, path);
  Scene s;
  s.path = path;
  detail::TableReader top(root, "", path);
  read_table(top, "", s);
  for (const char* name : {"sample", "material", "time", "output"}) {
    const toml::table* t = top.table(name);
    if (!t) continue;
    detail::TableReader r(*t, name, path);
    read_table(r, name, s);
    r.finish();
    const std::string table = name;
    if (table == "sample") {
      const auto& g = s.sample;
      if (g.a_max_m < g.a_min_m) {
        std::ostringstream m;
        m << "[sample] a_max_m = " << g.a_max_m << " is smaller than a_min_m = " << g.a_min_m
          << "; give a_min_m <= a_max_m";
        fail_at(path, *t, m.str());
      }
      if (!s.import_csv.empty() && (s.import_cell_x_m <= 0 || s.import_cell_y_m <= 0))
        fail_at(path, *t, "[sample] import_csv needs the periodic cell size: cell_x_m and cell_y_m (m)");
      // a mixture: one list of shapes, one fraction per shape, the fractions a whole
      if (!g.aspect_ratios.empty() && r.has("aspect_ratio"))
        fail_at(path, *t, "[sample] gives aspect_ratio and aspect_ratios: keep one (aspect_ratios is a mixture of shapes)");
      if (g.aspect_ratios.empty() && !g.number_fractions.empty())
        fail_at(path, *t, "[sample] number_fractions without aspect_ratios: give the mixture's aspect ratios too");
      if (!g.number_fractions.empty() && g.number_fractions.size() != g.aspect_ratios.size())
        fail_at(path, *t, "[sample] gives " + std::to_string(g.aspect_ratios.size()) + " aspect_ratios and " +
                              std::to_string(g.number_fractions.size()) + " number_fractions: give one fraction per aspect ratio");
      double total = 0.0;
      for (double f : g.number_fractions) total += f;
      if (!g.number_fractions.empty() && std::fabs(total - 1.0) > 1e-9)
        fail_at(path, *t, "[sample] number_fractions add up to " + std::to_string(total) + ": make them add up to 1");
    }
    if (table == "material")  // a law's own keys with that law only
      for (const Key* k : schema::keys_of("material"))
        if (!k->law.empty() && k->law != s.material.contact_law && r.has(k->name))
          fail_at(path, *t, "[material] " + k->name + " belongs to the " + k->law + " law; add contact_law = \"" + k->law +
                                "\" (the contact law is \"" + s.material.contact_law + "\")");
    if (table == "time" && r.has("dt_s") && r.has("dt_fraction"))
      fail_at(path, *t, "[time] gives both dt_s and dt_fraction; keep one (dt_fraction is a fraction of the "
                        "critical step, dt_s an absolute step)");
  }
  if (const toml::array* a = top.array_of_tables("stage")) {
    int k = 0;
    for (const auto& n : *a) s.stages.push_back(read_stage(*n.as_table(), s, path, k++));
  }
  top.finish();
  if (s.stages.empty()) {
    std::ostringstream m;
    m << path << ":1: the scene has no [[stage]]; add a compression and a cyclic_shear stage";
    throw Error(m.str());
  }
  // what the sample builder takes from elsewhere in the scene
  s.sample.seed = s.seed;
  s.sample.density_kg_m3 = s.material.density_kg_m3;
  s.sample.thickness_m = s.material.thickness_m;
  // what the overrides changed, after what the file already records (a run's own scene.toml)
  for (const auto& o : overrides) record_override(s, o);
  // ffmpeg's yuv420p needs even sizes
  s.output.frame_width += s.output.frame_width % 2;
  s.output.frame_height += s.output.frame_height % 2;
  return s;
}

namespace {

std::vector<std::string> split_overrides(const std::string& text) {
  std::vector<std::string> out;  // "; " separates them
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find("; ", at);
    if (end == std::string::npos) end = text.size();
    if (end > at) out.push_back(text.substr(at, end - at));
    at = end + 2;
  }
  return out;
}

std::string key_of(const std::string& key_value) { return key_value.substr(0, key_value.find('=')); }

}  // namespace

std::string override_key(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  if (parts.size() != 3 || parts[0] != "stage") return key;
  const std::size_t n = stage_number(parts[1]);
  return n == 0 ? key : "stage." + std::to_string(n) + "." + parts[2];
}

void record_override(Scene& scene, const std::string& key_value) {
  std::vector<std::string> all = split_overrides(scene.overridden);
  const std::string key = key_of(key_value);
  if (key == "overridden") return;
  bool replaced = false;
  for (auto& o : all)
    if (key_of(o) == key) o = key_value, replaced = true;
  if (!replaced) all.push_back(key_value);
  std::string text;
  for (const auto& o : all) text += (text.empty() ? "" : "; ") + o;
  scene.overridden = text;
}

std::vector<std::string> overridden_keys(const Scene& scene) { return split_overrides(scene.overridden); }

std::string scene_title(const Scene& scene) {
  std::string shown;
  for (const auto& o : split_overrides(scene.overridden)) {
    const std::string key = key_of(o);
    if (key == "threads" || key == "name" || key.rfind("output.", 0) == 0) continue;
    shown += (shown.empty() ? "" : "; ") + o;
  }
  return shown.empty() ? scene.name : scene.name + " [" + shown + "]";
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    throw Error("cannot open scene file '" + path +
                "': check the path (scenes live in assets/scenes/, e.g. assets/scenes/quick.toml)");
  }
  if (!S_ISREG(info.st_mode)) {
    throw Error("'" + path + "' is not a scene file but a " + (S_ISDIR(info.st_mode) ? "directory" : "special file") +
                "; give a .toml file (a run directory resumes with ovallab run --resume DIR)");
  }
  std::ifstream in(path);
  if (!in) throw Error("cannot read scene file '" + path + "': check its permissions");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scene(ss.str(), path, overrides);
}

namespace {

// one "key = value  # doc [unit]" line
void write_key(std::ostringstream& o, const Key& k, const Scene& s, const Stage* st) {
  o << k.name << " = " << schema::toml_literal(k.get(s, st)) << "  # " << k.doc;
  if (!k.unit.empty()) o << " [" << k.unit << "]";
  o << "\n";
}

}  // namespace

std::string scene_to_toml(const Scene& s) {
  std::ostringstream o;
  for (const Key* k : schema::keys_of("")) write_key(o, *k, s, nullptr);
  for (const char* table : {"sample", "material", "time", "output"}) {
    o << "\n[" << table << "]\n";
    for (const Key* k : schema::keys_of(table)) {
      // only the keys in use: an imported packing's, and one of the two ways to give dt
      const bool import_key = k->name == "import_csv" || k->name == "cell_x_m" || k->name == "cell_y_m";
      if (import_key && s.import_csv.empty()) continue;
      // a law's own keys with that law only
      if (!k->law.empty() && k->law != s.material.contact_law) continue;
      if (k->name == (s.dt_fraction > 0 ? "dt_s" : "dt_fraction")) continue;
      // one shape, or a mixture of them
      const bool mixture = !s.sample.aspect_ratios.empty();
      if (k->name == (mixture ? "aspect_ratio" : "aspect_ratios")) continue;
      if (k->name == "number_fractions" && !mixture) continue;
      write_key(o, *k, s, nullptr);
    }
  }
  for (const auto& st : s.stages) {
    o << "\n[[stage]]\ntype = \"" << st.type() << "\"\n";
    for (const char* table : {"stage", st.type()})
      for (const Key* k : schema::keys_of(table)) write_key(o, *k, s, &st);
  }
  return o.str();
}

std::int64_t estimated_steps(const Scene& scene, std::int64_t open_ended_guess) {
  std::int64_t n = 0;
  for (const auto& st : scene.stages) {
    const std::int64_t k = std::visit([](const auto& kind) { return kind.estimated_steps(); }, st.params);
    n += k >= 0 ? k : open_ended_guess;
  }
  return n;
}

Sample build_sample(const Scene& scene) {
  if (!scene.import_csv.empty()) return import_packing_csv(scene);
  return make_grid_sample(scene.sample);
}

double resolved_time_step(const Scene& scene, const ParticleTable& particles) {
  if (scene.dt_fraction > 0.0) return scene.dt_fraction * critical_time_step(particles, scene.material).dt_s;
  return scene.dt_s;
}

Simulation build_simulation(const Scene& scene) {
  Sample s = build_sample(scene);
  EngineOptions o;
  o.threads = scene.threads;
  o.energy_budget = scene.output.energy_budget;
  o.force_unstable_dt = scene.force_unstable_dt;
  o.dt_s = resolved_time_step(scene, s.particles);
  try {
    return Simulation(std::move(s.particles), std::move(s.state), s.cell, scene.material, o);
  } catch (const Error& e) {
    throw Error(scene.path + ": " + e.what());
  }
}

}  // namespace ovallab
