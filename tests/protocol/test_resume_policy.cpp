// The resume policy (resume_policy.h, docs/running.md "Resuming"), key by key: every key of the
// schema edited in scene.toml is refused by name; every key given with --set on resume is
// accepted and recorded where it touches no step already taken, and refused by name where it
// does; and the checkpoint guards the rest of the run directory (its own header, the series
// rows it counts, their length).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "../common/test_files.h"
#include "ovallab/engine/error.h"
#include "ovallab/protocol/resume_policy.h"
#include "ovallab/protocol/run.h"
#include "ovallab/protocol/schema.h"

namespace ovallab {
namespace {

namespace fs = std::filesystem;
using test::slurp;

std::string error_of(const std::function<void()>& f) { return test::error_of<Error>(f); }

// an empty directory (scratch) or one not made yet (for fs::copy)
fs::path scratch(const std::string& name) {
  const fs::path d = test::scratch_dir("policy", name);
  fs::remove(d);
  return d;
}

// the tiny scene stopped with a checkpoint where `stop` first holds
template <class Stop>
fs::path stopped_run(const std::string& name, Stop stop) {
  const fs::path d = scratch(name);
  Run run(load_scene(OVALLAB_TESTDATA "/tiny.toml"), d.string());
  while (!stop(run)) run.step();
  run.write_checkpoint();
  return d;
}

// the three states a resume meets: compressing; at the first step of the shear (as --stages 1
// leaves a run); shearing
const fs::path& compressing() {
  static const fs::path d = stopped_run("compressing", [](const Run& r) { return r.sim().step_count() >= 3000; });
  return d;
}
const fs::path& shear_start() {
  static const fs::path d = stopped_run("shear_start", [](const Run& r) { return r.protocol().state().stage >= 1; });
  return d;
}
const fs::path& shearing() {
  static const fs::path d = stopped_run("shearing", [](const Run& r) {
    return r.protocol().state().stage >= 1 && r.sim().step_count() >= r.protocol().state().start_step + 500;
  });
  return d;
}

// a key as --set names it, for the stage it belongs to (1-based; 0 for keys outside stages)
std::string dotted(const schema::Key& k, std::size_t stage) {
  std::string s = k.in_stage() ? "stage." + std::to_string(stage) : k.table;
  if (!s.empty()) s += '.';
  return s + k.name;
}

// another value the key allows, as TOML
std::optional<std::string> other_value(const schema::Key& k, const schema::Value& now) {
  switch (k.type) {
    case schema::Type::Number: {
      const double v = std::get<double>(now);
      for (double c : {v * 1.5, v * 0.5, 0.5 * (k.lo + std::min(k.hi, 1e6)), k.lo})
        if (c >= k.lo && c <= k.hi && c != v && std::isfinite(c)) return schema::toml_literal(c);
      return std::nullopt;
    }
    case schema::Type::Integer: {
      const std::int64_t v = std::get<std::int64_t>(now);
      return std::to_string(v + 1 <= k.ihi ? v + 1 : v - 1);
    }
    case schema::Type::Boolean: return std::get<bool>(now) ? "false" : "true";
    case schema::Type::Text: {
      const std::string v = std::get<std::string>(now);
      for (const auto& c : k.choices)
        if (c != v) return schema::toml_literal(c);
      if (!k.choices.empty()) return std::nullopt;
      return schema::toml_literal(v + "x");
    }
    case schema::Type::Numbers: {
      std::vector<double> v = std::get<std::vector<double>>(now);
      // an empty list here is a mixture's key the tiny scene leaves out: setting it alone
      // conflicts with aspect_ratio (refused on load, tested in test_scene)
      if (v.empty()) return std::nullopt;
      v.front() = v.front() * 0.9 >= k.lo ? v.front() * 0.9 : v.front() * 1.1;
      return schema::toml_literal(v);
    }
    case schema::Type::Texts: {
      const std::vector<std::string> v = std::get<std::vector<std::string>>(now);
      for (const auto& c : k.choices)
        if (v != std::vector<std::string>{c}) return schema::toml_literal(std::vector<std::string>{c});
      return std::nullopt;
    }
  }
  return std::nullopt;
}

// every key of the tiny scene with its --set name and another value
struct Edit {
  std::string key, value;
  const schema::Key* schema_key;
  std::size_t stage;  // 1-based, 0 outside stages
};
std::vector<Edit> edits() {
  const Scene s = load_scene(OVALLAB_TESTDATA "/tiny.toml");
  std::vector<Edit> out;
  for (const auto& k : schema::keys()) {
    if (!k.in_stage()) {
      if (auto v = other_value(k, k.get(s, nullptr))) out.push_back({dotted(k, 0), *v, &k, 0});
      continue;
    }
    for (std::size_t i = 0; i < s.stages.size(); ++i)
      if (k.table == "stage" || k.table == s.stages[i].type())
        if (auto v = other_value(k, k.get(s, &s.stages[i]))) out.push_back({dotted(k, i + 1), *v, &k, i + 1});
  }
  return out;
}

// Every key edited in scene.toml after the checkpoint: refused, naming the key with both values
// (only threads is free: any count gives the same bits). Before issue 17 only the sample was
// checked (by the grains' fingerprint): kn, friction, cycles, pressures, amplitude all resumed.
TEST(ResumePolicy, EveryEditedKeyIsRefusedByName) {
  const fs::path d = scratch("edited");
  fs::copy(shearing(), d, fs::copy_options::recursive);
  const std::string original = slurp(d / "scene.toml");
  int refused = 0, by_reader = 0;
  for (const Edit& e : edits()) {
    // the edited file: the resolved scene with the key changed, as a user's editor would leave it
    std::string text;
    try {
      Scene edited = load_scene((shearing() / "scene.toml").string(), {e.key + "=" + e.value});
      if (e.key != "overridden") edited.overridden = load_scene((shearing() / "scene.toml").string()).overridden;  // not the override's record
      text = scene_to_toml(edited);
    } catch (const Error& err) {
      EXPECT_NE(std::string(err.what()).find(e.schema_key->name), std::string::npos) << e.key << ": " << err.what();
      ++by_reader;  // the scene reader refuses the value itself (e.g. import_csv without a cell)
      continue;
    }
    if (text == original) continue;  // a key the resolved scene does not write (an imported packing's cell)
    std::ofstream(d / "scene.toml") << text;
    const std::string m = error_of([&] { Run::resume(d.string(), {1, false, {}}); });
    if (e.key == "threads") {
      EXPECT_EQ(m, "") << "threads is free";
      continue;
    }
    EXPECT_NE(m.find("was edited after the run's checkpoint"), std::string::npos) << e.key << ": " << m;
    EXPECT_NE(m.find(e.key + " "), std::string::npos) << e.key << " is not named: " << m;
    ++refused;
  }
  std::ofstream(d / "scene.toml") << original;
  EXPECT_EQ(error_of([&] { Run::resume(d.string(), {1, false, {}}); }), "");
  EXPECT_GT(refused, 50);  // every key of the tiny scene's two stages but threads
  std::printf("edited keys: %d refused by name, %d refused by the scene reader\n", refused, by_reader);
}

// whether --set KEY on resume is allowed at the state: threads, the labels, [output], and the
// keys of a stage not begun (a later one, or a cyclic shear at its first step)
bool allowed(const Edit& e, int stage, bool first_step) {
  if (e.stage == 0)
    return e.key == "threads" || e.key == "name" || e.key == "preset" || e.key == "overridden" || e.key.rfind("output.", 0) == 0;
  const int index = static_cast<int>(e.stage) - 1;
  return index > stage || (index == stage && first_step && e.stage == 2);
}

// Every key with --set on resume, at three states: accepted and recorded (manifest.json and the
// top of scene.toml, which then holds the new scene) where it changes no step already taken,
// refused by name (and nothing written) where it does.
TEST(ResumePolicy, SetOnResumeIsAllowedOrRefusedKeyByKey) {
  struct State {
    const fs::path* dir;
    int stage;
    bool first_step;
  };
  const State states[] = {{&compressing(), 0, false}, {&shear_start(), 1, true}, {&shearing(), 1, false}};
  int accepted = 0, refused = 0;
  for (const State& st : states) {
    for (const Edit& e : edits()) {
      if (e.key == "preset") continue;  // a label whose settings are keys of their own: below
      const std::string o = e.key + "=" + e.value;
      try {
        load_scene((*st.dir / "scene.toml").string(), {o});
      } catch (const Error&) {
        continue;  // a value the scene reader refuses (see the test above)
      }
      const fs::path d = scratch("set");
      fs::copy(*st.dir, d, fs::copy_options::recursive);
      const std::string before = slurp(d / "scene.toml") + slurp(d / "manifest.json");
      const std::string m = error_of([&] { Run::resume(d.string(), {0, true, {o}}); });
      if (allowed(e, st.stage, st.first_step)) {
        EXPECT_EQ(m, "") << o << " at " << st.dir->filename();
        if (e.key == "threads") continue;  // free: nothing to record
        if (e.key == "overridden") {  // the label of the overrides: kept, not recorded as a change of its own
          EXPECT_EQ(error_of([&] { Run::resume(d.string(), {0, false, {}}); }), "") << "the rewritten scene resumes: " << o;
          continue;
        }
        const nlohmann::json man = nlohmann::json::parse(slurp(d / "manifest.json"));
        bool recorded = false;  // a preset may set other keys too
        for (const auto& c : man.at("changes")) recorded = recorded || c.at("key") == e.key;
        EXPECT_TRUE(recorded) << o << ": " << man.at("changes").dump();
        EXPECT_EQ(slurp(d / "scene.toml").rfind("# changed on resume at step", 0), 0u) << o;
        EXPECT_EQ(error_of([&] { Run::resume(d.string(), {0, false, {}}); }), "") << "the rewritten scene resumes: " << o;
        ++accepted;
      } else {
        EXPECT_NE(m.find(e.key + " "), std::string::npos) << o << " at " << st.dir->filename() << ": " << m;
        EXPECT_EQ(slurp(d / "scene.toml") + slurp(d / "manifest.json"), before) << "a refusal wrote: " << o;
        ++refused;
      }
    }
  }
  // a preset is judged by the keys it sets: the shear's strain increment, before the shear only
  for (const State& st : states) {
    const fs::path d = scratch("preset");
    fs::copy(*st.dir, d, fs::copy_options::recursive);
    const std::string m = error_of([&] { Run::resume(d.string(), {0, true, {"preset=\"paper\""}}); });
    if (st.dir == &shearing()) EXPECT_NE(m.find("stage.2.strain_increment 1e-06 -> 2e-07: stage 2 has begun"), std::string::npos) << m;
    else EXPECT_EQ(m, "");
  }
  EXPECT_GT(accepted, 20);
  EXPECT_GT(refused, 100);
  std::printf("--set on resume, three states: %d accepted and recorded, %d refused by name\n", accepted, refused);
}

// the shear set on resume after the preparation is the shear that runs, and it stays recorded
TEST(ResumePolicy, ShearChangedAfterThePreparationRunsAndIsRecorded) {
  const fs::path d = scratch("prepared");
  fs::copy(shear_start(), d, fs::copy_options::recursive);
  {
    auto r = Run::resume(d.string(), {0, true, {"stage.2.cycles=2"}});
    while (!r->done()) r->step();
    r->finish();
  }
  int cycle2 = 0;
  for (const auto& row : read_series_file((d / "series.csv").string())) cycle2 += row.stage == 1 && row.cycle == 2;
  EXPECT_GT(cycle2, 10);
  const nlohmann::json man = nlohmann::json::parse(slurp(d / "manifest.json"));
  ASSERT_EQ(man.at("changes").size(), 1u);
  EXPECT_EQ(man["changes"][0]["from"], "1");
  EXPECT_EQ(man["changes"][0]["to"], "2");
  EXPECT_TRUE(man.at("finished").get<bool>());
  // a finished run takes no more changes, and a resume of it writes nothing
  const std::string before = slurp(d / "manifest.json");
  EXPECT_NE(error_of([&] { Run::resume(d.string(), {0, true, {"output.series_every=7"}}); }).find("finished run"), std::string::npos);
  EXPECT_EQ(slurp(d / "manifest.json"), before);
}

// Every byte of the checkpoint's header but the magic and format is under its CRC: before format
// 6, a flipped step field (bytes 48-55) resumed.
TEST(ResumePolicy, EveryHeaderByteIsChecked) {
  const fs::path d = scratch("header");
  fs::copy(shearing(), d, fs::copy_options::recursive);
  const std::string good = slurp(d / "checkpoint.bin");
  for (std::size_t at = 0; at < 56; ++at) {
    std::string b = good;
    b[at] = static_cast<char>(b[at] ^ 0x01);
    std::ofstream(d / "checkpoint.bin", std::ios::binary) << b;
    const std::string m = error_of([&] { Run::resume(d.string(), {1, false, {}}); });
    EXPECT_NE(m.find("checkpoint.bin"), std::string::npos) << "header byte " << at << " flipped: " << m;
  }
}

// The checkpoint counts the series rows before it by length and CRC32: a row changed there is
// refused (before: read unchecked, a stage of -99999 crashed the figures), and a length beyond
// the file is refused before anything is allocated (before: std::bad_alloc for 2^40 bytes).
TEST(ResumePolicy, TheSeriesBeforeTheCheckpointIsGuarded) {
  const fs::path d = scratch("series");
  fs::copy(shearing(), d, fs::copy_options::recursive);
  const std::string series = slurp(d / "series.csv");
  std::string edited = series;
  const auto row2 = edited.find('\n') + 1;
  const auto stage = edited.find(',', edited.find(',', row2) + 1) + 1;  // the stage of row 2
  ASSERT_LT(stage, edited.size());
  edited[stage] = '7';
  std::ofstream(d / "series.csv") << edited;
  std::string m = error_of([&] { Run::resume(d.string(), {1, false, {}}); });
  EXPECT_NE(m.find("series.csv was changed before the checkpoint"), std::string::npos) << m;
  std::ofstream(d / "series.csv") << series;
  // a checkpoint that counts 2^40 bytes of series (its CRC made to match)
  Checkpoint c = read_checkpoint(d.string());
  c.series_bytes = std::int64_t{1} << 40;
  const Scene s = load_scene((d / "scene.toml").string());
  write_checkpoint(d.string(), c, build_sample(s).particles);
  m = error_of([&] { Run::resume(d.string(), {1, false, {}}); });
  EXPECT_NE(m.find("series.csv is missing or shorter than its checkpoint expects"), std::string::npos) << m;
}

// the diff names what changed in both directions, stages included
TEST(ResumePolicy, SceneChangesNameKeysAndStages) {
  const Scene a = load_scene(OVALLAB_TESTDATA "/tiny.toml");
  Scene b = load_scene(OVALLAB_TESTDATA "/tiny.toml", {"material.kn_N_m=5e7", "stage.2.cycles=3"});
  ASSERT_EQ(scene_changes(a, b).front().key, "overridden");  // the label of the overrides, then the keys
  b.overridden = a.overridden;
  const auto ch = scene_changes(a, b);
  ASSERT_EQ(ch.size(), 2u);
  EXPECT_EQ(change_text(ch[0]), "material.kn_N_m 1e+08 -> 5e+07");
  EXPECT_EQ(change_text(ch[1]), "stage.2.cycles 1 -> 3");
  Scene c = a;
  c.stages.pop_back();
  ASSERT_EQ(scene_changes(a, c).size(), 1u);
  EXPECT_EQ(change_text(scene_changes(a, c)[0]), "stage.2 [[stage]] cyclic_shear -> (none)");
  EXPECT_TRUE(scene_changes(a, a).empty());
}

}  // namespace
}  // namespace ovallab
