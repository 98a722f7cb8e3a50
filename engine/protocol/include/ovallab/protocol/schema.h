// The scene schema: every key of a scene file once, with its table, type, range, unit, default
// and meaning. The TOML reader, scene_to_toml, `ovallab info`, the GUI's live edits, the
// overrides of `ovallab trade` and the scene table of docs/scenes.md are all made from it (as Jolt's
// settings structs feed its parser, docs and UI). Defaults are those of the structs in
// scene.h, so they live in one place too.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

namespace ovallab {
struct Scene;
struct Stage;
}  // namespace ovallab

namespace ovallab::schema {

enum class Type { Number, Integer, Boolean, Text, Numbers, Texts };

using Value = std::variant<double, std::int64_t, bool, std::string, std::vector<double>, std::vector<std::string>>;

struct Key {
  // "" (top level), "sample", "material", "time", "output"; "stage" for keys every [[stage]]
  // has, or a stage kind ("compression", "cyclic_shear") for that kind's keys
  std::string table;
  std::string name;
  Type type = Type::Number;
  double lo = 0, hi = 0;               // Number, and each entry of Numbers
  std::int64_t ilo = 0, ihi = 0;       // Integer
  std::vector<std::string> choices;    // Text, and each entry of Texts: the allowed values (empty: any)
  std::string unit;                    // SI unit, "" for pure numbers
  std::string doc;                     // one line
  std::string law;                     // a contact law's own key ([material]): read only with that law
  // the value in a scene (stage: the [[stage]] for stage keys, else ignored)
  std::function<Value(const Scene&, const Stage*)> get;
  std::function<void(Scene&, Stage*, const Value&)> set;

  bool in_stage() const;               // a key of a [[stage]] table
  Value fallback(const std::string& stage_kind = "") const;  // the default
  std::string range_text() const;      // e.g. "1e-09 .. 0.001", "local, dashpot, ..."
};

// the C++ type of a key's member, as the schema's Type and Value
template <class T> constexpr Type type_of() {
  if constexpr (std::is_same_v<T, double>) return Type::Number;
  else if constexpr (std::is_same_v<T, bool>) return Type::Boolean;
  else if constexpr (std::is_same_v<T, std::string>) return Type::Text;
  else if constexpr (std::is_same_v<T, std::vector<double>>) return Type::Numbers;
  else if constexpr (std::is_same_v<T, std::vector<std::string>>) return Type::Texts;
  else return Type::Integer;
}
template <class T> Value to_value(const T& v) {
  if constexpr (type_of<T>() == Type::Integer) return static_cast<std::int64_t>(v);
  else return v;
}
template <class T> void from_value(T& m, const Value& v) {
  if constexpr (type_of<T>() == Type::Integer) m = static_cast<T>(std::get<std::int64_t>(v));
  else m = std::get<T>(v);
}

// A stage kind's keys, declared in the kind's own file (stage_keys.h)
template <class Kind> class KindKeys;

const std::vector<Key>& keys();
// the key `name` of `table` (a stage kind finds its own keys and the common stage keys)
const Key* find(std::string_view table, std::string_view name);
std::vector<const Key*> keys_of(std::string_view table);

// stage kinds by their scene-file type name, in the order of Stage::Params
const std::vector<std::string>& stage_kinds();
// "stage" (the keys of every [[stage]]) or a stage kind's table
bool is_stage_table(std::string_view table);

// a value as a TOML literal (17 significant digits for numbers: a resolved scene reads back
// to the same bits)
std::string toml_literal(const Value& v);

// the scene table of docs/scenes.md (Markdown), one row per key
std::string markdown_table();

}  // namespace ovallab::schema
