// A stage kind's scene keys, declared in the kind's own file: each key is a member of the
// kind's struct with its range, unit and meaning, added to the one schema (schema.h) under the
// kind's table, so that the reader, scene_to_toml, the docs table, the GUI's live edits and
// the overrides all know it.
#pragma once

#include <utility>

#include "ovallab/protocol/scene.h"
#include "ovallab/protocol/schema.h"

namespace ovallab::schema {

template <class Kind> class KindKeys {
 public:
  explicit KindKeys(std::vector<Key>& out) : out_(out) {}

  template <class T>
  void number(const char* name, T Kind::*member, double lo, double hi, const char* unit, const char* doc) {
    Key& k = add(name, member, unit, doc);
    k.lo = lo;
    k.hi = hi;
  }
  template <class T>
  void integer(const char* name, T Kind::*member, std::int64_t lo, std::int64_t hi, const char* doc) {
    Key& k = add(name, member, "", doc);
    k.ilo = lo;
    k.ihi = hi;
  }
  template <class T> void text(const char* name, T Kind::*member, std::vector<std::string> choices, const char* doc) {
    add(name, member, "", doc).choices = std::move(choices);
  }
  void flag(const char* name, bool Kind::*member, const char* doc) { add(name, member, "", doc); }

 private:
  template <class T> Key& add(const char* name, T Kind::*member, const char* unit, const char* doc) {
    Key k;
    k.table = Kind::kType;
    k.name = name;
    k.type = type_of<T>();
    k.unit = unit;
    k.doc = doc;
    k.get = [member](const Scene&, const Stage* st) { return to_value(std::get<Kind>(st->params).*member); };
    k.set = [member](Scene&, Stage* st, const Value& v) { from_value(std::get<Kind>(st->params).*member, v); };
    out_.push_back(std::move(k));
    return out_.back();
  }
  std::vector<Key>& out_;
};

}  // namespace ovallab::schema
