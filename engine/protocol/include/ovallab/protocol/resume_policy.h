// What a resumed run may change (docs/running.md, "Resuming"). A run is a pure function of its
// scene, so a run directory holds one scene: its checkpoint carries the resolved scene it was
// written with, and on resume
// - an edit of scene.toml is refused, naming every key that changed (only `threads` is free:
//   any thread count gives the same bits);
// - `--resume DIR --set KEY=VALUE` may change what does not touch the steps already taken:
//   `threads`, the labels `name`, `overridden` and `preset` (a preset is judged by the keys it
//   sets), every [output] key, and the keys of a stage the run has not stepped into yet (a
//   later stage, or a cyclic shear stage at its first step, as `--stages N` leaves it). Each change is recorded in manifest.json ("changes":
//   step, key, from, to) and at the top of scene.toml, which then holds the new scene;
// - everything else (the sample, material, time step, a stage under way or done, the number and
//   kinds of stages) is refused by name: the run would be neither the old scene nor the new one.
// A run resumed in memory (nothing written: the trade's variants, Python's Run.resume) may
// change any key; what it changed is recorded when it is saved.
#pragma once

#include <string>
#include <vector>

#include "ovallab/protocol/protocol.h"

namespace ovallab {

struct SceneChange {
  std::string key;       // as --set names it: "material.kn_N_m", "stage.2.cycles", "threads"; "stage.3" for a stage
  std::string from, to;  // TOML literals ("(none)" for a stage that is not there)
};

// every key whose resolved value differs between two scenes, in schema order
std::vector<SceneChange> scene_changes(const Scene& from, const Scene& to);

// why a change cannot be made on resuming a run whose protocol is at `state` at `step` (empty
// when it can)
std::string resume_refusal(const SceneChange& change, const Scene& scene, const ProtocolState& state, std::int64_t step);

// "key from -> to" for messages and records
std::string change_text(const SceneChange& c);

}  // namespace ovallab
