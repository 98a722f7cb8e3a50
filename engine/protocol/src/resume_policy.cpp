#include "ovallab/protocol/resume_policy.h"

#include "ovallab/protocol/schema.h"

namespace ovallab {

std::vector<SceneChange> scene_changes(const Scene& from, const Scene& to) {
  std::vector<SceneChange> out;
  const auto compare = [&](const schema::Key& k, const Stage* a, const Stage* b, const std::string& name) {
    const schema::Value x = k.get(from, a), y = k.get(to, b);
    if (x != y) out.push_back({name, schema::toml_literal(x), schema::toml_literal(y)});
  };
  for (const auto& k : schema::keys())
    if (!k.in_stage()) compare(k, nullptr, nullptr, k.table.empty() ? k.name : k.table + "." + k.name);
  const std::size_t n = std::max(from.stages.size(), to.stages.size());
  for (std::size_t s = 0; s < n; ++s) {
    const std::string stage = "stage." + std::to_string(s + 1);
    const Stage* a = s < from.stages.size() ? &from.stages[s] : nullptr;
    const Stage* b = s < to.stages.size() ? &to.stages[s] : nullptr;
    if (!a || !b || std::string(a->type()) != b->type()) {
      out.push_back({stage, a ? std::string("[[stage]] ") + a->type() : "(none)", b ? std::string("[[stage]] ") + b->type() : "(none)"});
      continue;
    }
    for (const char* table : {"stage", a->type()})
      for (const schema::Key* k : schema::keys_of(table)) compare(*k, a, b, stage + "." + k->name);
  }
  return out;
}

std::string change_text(const SceneChange& c) { return c.key + " " + c.from + " -> " + c.to; }

std::string resume_refusal(const SceneChange& c, const Scene& scene, const ProtocolState& state, std::int64_t step) {
  // what changes no step: the thread count (the same bits), labels, and what is written
  if (c.key == "threads" || c.key == "name" || c.key == "preset" || c.key == "overridden" || c.key.rfind("output.", 0) == 0)
    return "";
  const std::string at = " (the run is in stage " + std::to_string(std::min<int>(state.stage + 1, static_cast<int>(scene.stages.size()))) +
                         " at step " + std::to_string(step) + ")";
  if (c.key.rfind("stage.", 0) == 0) {
    const auto dot = c.key.find('.', 6);
    if (dot == std::string::npos) return "the stages of a run cannot change" + at;
    const int index = std::stoi(c.key.substr(6, dot - 6)) - 1;
    if (index > state.stage) return "";
    // the stage not begun, or begun at this step with none of its steps taken yet
    const bool first_step = index == state.stage && (!state.started || state.start_step == step);
    if (first_step && !state.done) return "";
    return "stage " + std::to_string(index + 1) + " has begun" + at +
           ": the run would be neither the old setting nor the new one (start a new run, or resume with it from "
           "a checkpoint taken before the stage, as --stages leaves one)";
  }
  return "it changes the steps already taken" + at + " (only threads, the labels, [output] and the keys of a stage not begun "
         "yet may change on resume; for another " + c.key.substr(0, c.key.find('.')) + ", start a new run)";
}

}  // namespace ovallab
