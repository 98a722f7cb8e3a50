#include "ovallab/files/sweep_file.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <variant>

#include "ovallab/engine/error.h"
#include "ovallab/protocol/scene.h"
#include "scene_reader.h"

namespace ovallab {
namespace {

namespace fs = std::filesystem;

// a key of the file and where it goes in the spec
struct Field {
  SweepKey key;
  std::variant<std::string SweepSpec::*, int SweepSpec::*, double SweepSpec::*> member;
  bool plain_name = false;  // reaches a command line: letters, digits and _ . , - only
};

const std::vector<Field>& fields() {
  using T = schema::Type;
  static const std::vector<Field> f = {
      {{"", "scene", T::Text, 0, 0, "", "the base scene file, relative to the sweep file"}, &SweepSpec::base},
      {{"run", "threads", T::Integer, 1, 256, "1", "engine threads per point"}, &SweepSpec::threads},
      {{"run", "jobs", T::Integer, 0, 4096, "0", "points at a time with --run local (0: the machine's cores)"}, &SweepSpec::jobs},
      {{"slurm", "partition", T::Text, 0, 0, "\"debug\"", "the Slurm partition (letters, digits, _ . , -)"},
       &SweepSpec::partition, true},
      {{"slurm", "account", T::Text, 0, 0, "\"\"", "the Slurm account, if the cluster wants one (letters, digits, _ . , -)"},
       &SweepSpec::account, true},
      {{"slurm", "time_factor", T::Number, 1, 100, "2.0",
        "the Slurm time limit: this times ovallab info's estimate (5 minutes at the least)"},
       &SweepSpec::time_factor},
  };
  return f;
}

constexpr std::size_t kMaxPoints = 10000;

void read_fields(detail::TableReader& r, const std::string& table, SweepSpec& s) {
  for (const Field& f : fields()) {
    if (f.key.table != table) continue;
    const SweepKey& k = f.key;
    std::visit(
        [&](auto m) {
          auto& v = s.*m;
          using V = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<V, int>) {
            v = static_cast<int>(r.integer(k.name, v, static_cast<std::int64_t>(k.lo), static_cast<std::int64_t>(k.hi)));
          } else if constexpr (std::is_same_v<V, double>) {
            v = r.number(k.name, v, k.lo, k.hi);
          } else {
            v = r.text(k.name, v);
            if (f.plain_name)
              for (char c : v)
                if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '.' && c != ',' && c != '-')
                  r.fail(*r.node(k.name), k.name,
                         "= \"" + v + "\" is not a plain name: it goes into Slurm's command lines, so it may hold only "
                         "letters, digits and _ . , -");
          }
        },
        f.member);
  }
}

// a grid value as the TOML literal of an override; a table or a mixed array is no scene value
std::string literal(const toml::node& n, const std::string& path, const std::string& key) {
  if (auto v = n.value_exact<std::string>()) return schema::toml_literal(*v);
  if (auto v = n.value_exact<std::int64_t>()) return std::to_string(*v);
  if (auto v = n.value_exact<double>()) return schema::toml_literal(*v);
  if (auto v = n.value_exact<bool>()) return *v ? "true" : "false";
  if (const auto* a = n.as_array()) {
    std::vector<double> xs;
    for (const auto& e : *a) {
      if (auto d = e.value_exact<double>()) xs.push_back(*d);
      else if (auto i = e.value_exact<std::int64_t>()) xs.push_back(static_cast<double>(*i));
      else throw Error(detail::where(path, e) + "[grid] key '" + key + "': a value that is a list holds numbers only");
    }
    if (!xs.empty()) return schema::toml_literal(xs);
  }
  throw Error(detail::where(path, n) + "[grid] key '" + key +
              "': each value is a number, a string, true/false or a list of numbers (as the scene key takes)");
}

}  // namespace

const std::vector<SweepKey>& sweep_keys() {
  static const std::vector<SweepKey> k = [] {
    std::vector<SweepKey> out;
    for (const auto& f : fields()) out.push_back(f.key);
    return out;
  }();
  return k;
}

std::string sweep_keys_markdown() {
  std::ostringstream o;
  o << "| table | key | default | allowed | meaning |\n|---|---|---|---|---|\n";
  const auto row = [&](const std::string& table, const SweepKey& k) {
    std::string allowed;
    if (k.type == schema::Type::Integer) allowed = std::to_string(static_cast<long long>(k.lo)) + " .. " + std::to_string(static_cast<long long>(k.hi));
    else if (k.type == schema::Type::Number) {
      std::ostringstream a;
      a << k.lo << " .. " << k.hi;
      allowed = a.str();
    } else allowed = "a string";
    o << "| " << table << " | `" << k.name << "` | " << (k.fallback.empty() ? "required" : "`" + k.fallback + "`") << " | "
      << allowed << " | " << k.doc << " |\n";
  };
  // the top level, the grid (any scene key), then [run] and [slurm]
  for (const std::string table : {"", "grid", "run", "slurm"}) {
    if (table == "grid") {
      o << "| `[grid]` | any scene key (`seed`, `\"sample.aspect_ratio\"`, `\"stage.2.cycles\"`, ...) | required | a "
           "non-empty list of the key's values (not `threads`) | the grid: one point per combination, the first key slowest |\n";
      continue;
    }
    bool first = true;
    for (const auto& k : sweep_keys())
      if (k.table == table) {
        row(first ? (table.empty() ? std::string("top") : "`[" + table + "]`") : std::string(), k);
        first = false;
      }
  }
  return o.str();
}

bool is_point_id(const std::string& id) {
  if (id.size() < 4 || id[0] != 'p') return false;
  for (std::size_t k = 1; k < id.size(); ++k)
    if (!std::isdigit(static_cast<unsigned char>(id[k]))) return false;
  return true;
}

SweepSpec read_sweep_file(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    if (!fs::exists(path)) throw Error("cannot open the sweep file '" + path + "': check the path");
    if (!fs::is_regular_file(path)) throw Error("'" + path + "' is not a sweep file but a directory or special file");
    throw Error(path + ":" + std::to_string(e.source().begin.line) + ": malformed TOML: " + std::string(e.description()));
  }
  SweepSpec s;
  s.path = path;
  s.base.clear();
  detail::TableReader top(root, "", path);
  read_fields(top, "", s);
  if (s.base.empty())
    throw Error(path + ":1: give the base scene: scene = \"quick.toml\" (relative to the sweep file)");
  fs::path p(s.base);
  if (p.is_relative()) p = fs::path(path).parent_path() / p;
  s.base = fs::absolute(p).lexically_normal().string();
  for (const char* table : {"run", "slurm"})
    if (const toml::table* t = top.table(table)) {
      detail::TableReader r(*t, table, path);
      read_fields(r, table, s);
      r.finish();
    }
  const toml::table* grid = top.table("grid");
  top.finish();
  if (!grid || grid->empty())
    throw Error(path + ":1: give the keys to vary in [grid], e.g. \"sample.aspect_ratio\" = [1.25, 1.67] and seed = [1, 2]");
  // every value is checked as an override of the base scene before anything is written
  load_scene(s.base);
  std::size_t points = 1;
  std::map<std::string, std::pair<std::string, const toml::node*>> spelt;  // one key -> its first spelling
  for (const auto& [k, v] : *grid) {
    const std::string key(k.str());
    if (const toml::table* t = v.as_table()) {
      // sample.rows = [..] unquoted is TOML's dotted key: a table [grid.sample] holding rows
      std::string dotted = key;
      const toml::node* leaf = &v;
      for (const toml::table* at = t; at && !at->empty(); at = leaf->as_table()) {
        dotted += "." + std::string(at->begin()->first.str());
        leaf = &at->begin()->second;
      }
      throw Error(detail::where(path, *leaf) + "[grid] key '" + dotted + "' is read as a table '" + key +
                  "' (TOML splits an unquoted key at its dots): quote it, \"" + dotted + "\" = [...]");
    }
    const auto [first, fresh] = spelt.try_emplace(override_key(key), key, &v);
    if (!fresh)
      throw Error(detail::where(path, v) + "[grid] keys '" + first->second.first + "' (line " +
                  std::to_string(first->second.second->source().begin.line) + ") and '" + key +
                  "' are one scene key (" + first->first + "), spelt twice: the point would run the last one's values; "
                  "keep one of them");
    const toml::array* a = v.as_array();
    if (!a || a->empty())
      throw Error(detail::where(path, v) + "[grid] key '" + key + "' must be a non-empty list of values, e.g. [1, 2]");
    if (key == "threads")
      throw Error(detail::where(path, v) + "[grid] key 'threads' changes no result (any count gives the same bits); "
                  "set it once in [run] threads");
    SweepAxis axis;
    axis.key = key;
    for (const auto& e : *a) {
      axis.values.push_back(literal(e, path, key));
      try {
        load_scene(s.base, {key + "=" + axis.values.back()});
      } catch (const Error& err) {
        throw Error(detail::where(path, e) + "[grid] key '" + key + "' = " + axis.values.back() + ": " + err.what());
      }
    }
    points *= axis.values.size();
    if (points > kMaxPoints)
      throw Error(detail::where(path, v) + "[grid] makes more than " + std::to_string(kMaxPoints) +
                  " points; split the sweep into several");
    s.grid.push_back(std::move(axis));
  }
  return s;
}

std::vector<SweepPoint> sweep_points(const SweepSpec& s) {
  std::vector<SweepPoint> points(1);
  for (const auto& axis : s.grid) {
    std::vector<SweepPoint> next;
    for (const auto& p : points)
      for (const auto& v : axis.values) {
        SweepPoint q = p;
        q.values.push_back(v);
        next.push_back(q);
      }
    points = next;
  }
  for (std::size_t n = 0; n < points.size(); ++n) {
    char id[32];
    std::snprintf(id, sizeof id, "p%03zu", n);
    points[n].id = id;
  }
  return points;
}

std::vector<std::string> sweep_overrides(const SweepSpec& s, const SweepPoint& p) {
  std::vector<std::string> o;
  for (std::size_t k = 0; k < s.grid.size(); ++k) o.push_back(s.grid[k].key + "=" + p.values[k]);
  o.push_back("threads=" + std::to_string(s.threads));
  return o;
}

}  // namespace ovallab
