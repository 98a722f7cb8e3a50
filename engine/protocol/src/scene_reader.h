// Checked reading of one TOML table: each key read once with its type and range; whatever is
// left unread at the end is an unknown key. Messages are "file:line: [table] key ...".
#pragma once

#include <algorithm>
#include <set>
#include <sstream>
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "ovallab/engine/error.h"

namespace ovallab::detail {

// "file:line: " of a node; a node set by an override (`--set`, `--vary`) has no line
inline std::string where(const std::string& path, const toml::node& n) {
  const auto line = n.source().begin.line;
  return line == 0 ? path + " (override): " : path + ":" + std::to_string(line) + ": ";
}

class TableReader {
 public:
  TableReader(const toml::table& table, std::string section, std::string path)
      : table_(table), section_(std::move(section)), path_(std::move(path)) {}

  double number(const std::string& key, double fallback, double lo, double hi) {
    const toml::node* n = take(key);
    if (!n) return fallback;
    double v;
    if (auto f = n->value_exact<double>()) v = *f;
    else if (auto i = n->value_exact<std::int64_t>()) v = static_cast<double>(*i);
    else fail(*n, key, "must be a number");
    if (!(v >= lo && v <= hi)) {
      std::ostringstream m;
      m << "= " << v << " is out of range; allowed " << lo << " .. " << hi;
      fail(*n, key, m.str());
    }
    return v;
  }

  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) {
    const toml::node* n = take(key);
    if (!n) return fallback;
    auto i = n->value_exact<std::int64_t>();
    if (!i) fail(*n, key, "must be an integer");
    if (*i < lo || *i > hi) {
      std::ostringstream m;
      m << "= " << *i << " is out of range; allowed " << lo << " .. " << hi;
      fail(*n, key, m.str());
    }
    return *i;
  }

  bool boolean(const std::string& key, bool fallback) {
    const toml::node* n = take(key);
    if (!n) return fallback;
    auto b = n->value_exact<bool>();
    if (!b) fail(*n, key, "must be true or false");
    return *b;
  }

  std::string text(const std::string& key, const std::string& fallback,
                   const std::vector<std::string>& allowed = {}) {
    const toml::node* n = take(key);
    if (!n) return fallback;
    auto s = n->value_exact<std::string>();
    if (!s) fail(*n, key, "must be a string");
    // one line of text: it goes into file names' neighbours, TOML, CSV and messages
    for (char c : *s)
      if (static_cast<unsigned char>(c) < 32 || c == 127)
        fail(*n, key, "holds a control character (a NUL, newline or tab); give one line of printable text");
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), *s) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
      fail(*n, key, "= \"" + *s + "\" is not one of " + list);
    }
    return *s;
  }

  std::vector<double> numbers(const std::string& key, const std::vector<double>& fallback,
                              double lo, double hi) {
    const toml::node* n = take(key);
    if (!n) return fallback;
    const toml::array* a = n->as_array();
    if (!a || a->empty()) fail(*n, key, "must be a non-empty array of numbers");
    std::vector<double> out;
    for (const auto& e : *a) {
      double v;
      if (auto f = e.value_exact<double>()) v = *f;
      else if (auto i = e.value_exact<std::int64_t>()) v = static_cast<double>(*i);
      else fail(e, key, "must hold numbers only");
      if (!(v >= lo && v <= hi)) {
        std::ostringstream m;
        m << "holds " << v << ", out of range; allowed " << lo << " .. " << hi;
        fail(e, key, m.str());
      }
      out.push_back(v);
    }
    return out;
  }

  // a non-empty list of strings, each one of `allowed` (when given) and each once
  std::vector<std::string> texts(const std::string& key, const std::vector<std::string>& fallback,
                                 const std::vector<std::string>& allowed) {
    const toml::node* n = take(key);
    if (!n) return fallback;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
    const toml::array* a = n->as_array();
    if (!a || a->empty()) fail(*n, key, "must be a non-empty list of strings" + (list.empty() ? "" : ", e.g. [" + list + "]"));
    std::vector<std::string> out;
    for (const auto& e : *a) {
      auto s = e.value_exact<std::string>();
      if (!s) fail(e, key, "must hold strings only" + (list.empty() ? "" : " (of " + list + ")"));
      if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), *s) == allowed.end())
        fail(e, key, "holds \"" + *s + "\", which is not one of " + list);
      if (std::find(out.begin(), out.end(), *s) != out.end()) fail(e, key, "holds \"" + *s + "\" twice; give each once");
      out.push_back(*s);
    }
    return out;
  }

  const toml::table* table(const std::string& key) {
    const toml::node* n = take(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(*n, key, "must be a table [" + key + "]");
    return n->as_table();
  }

  const toml::array* array_of_tables(const std::string& key) {
    const toml::node* n = take(key);
    if (!n) return nullptr;
    if (!n->is_array_of_tables()) fail(*n, key, "must be an array of tables [[" + key + "]]");
    return n->as_array();
  }

  bool has(const std::string& key) const { return table_.contains(key); }
  const toml::node* node(const std::string& key) const { return table_.get(key); }

  // every key not read is unknown
  void finish() const {
    for (const auto& [k, v] : table_) {
      const std::string key(k.str());
      if (used_.count(key)) continue;
      std::string known;
      for (const auto& u : asked_) known += (known.empty() ? "" : ", ") + u;
      fail(v, key, "is not a known key (known here: " + known + ")");
    }
  }

  [[noreturn]] void fail(const toml::node& n, const std::string& key, const std::string& why) const {
    throw Error(where(path_, n) + (section_.empty() ? "" : "[" + section_ + "] ") + "key '" + key + "' " + why);
  }

 private:
  const toml::node* take(const std::string& key) {
    asked_.insert(key);
    const toml::node* n = table_.get(key);
    if (n) used_.insert(key);
    return n;
  }

  const toml::table& table_;
  std::string section_, path_;
  std::set<std::string> used_, asked_;
};

}  // namespace ovallab::detail
