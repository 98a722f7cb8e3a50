// A scene: the sample, the material, the time step, the protocol stages and the output,
// read from a TOML file. Every key has a default and a unit; unknown keys, wrong types and
// out-of-range values are errors that name the key, the file and the line.
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "ovallab/engine/sample.h"
#include "ovallab/engine/simulation.h"
#include "ovallab/protocol/stages.h"

namespace ovallab {

struct Stage {
  using Params = StageParams;  // the kind and its parameters (stages.h)
  std::string name;
  // the stage's damping coefficient (same mode as [material]); < 0: the material's. A
  // preparation can settle faster with more damping than the test itself uses
  double damping_coefficient = -1.0;
  Params params;

  template <class K> bool is() const { return std::holds_alternative<K>(params); }
  template <class K> const K* as() const { return std::get_if<K>(&params); }
  template <class K> K* as() { return std::get_if<K>(&params); }
  const char* type() const;  // the kind's name in scene files
  const StageTraits& traits() const;
};

struct OutputSpec {
  std::int64_t series_every = 1000;      // steps between series rows
  std::int64_t snapshot_every = 0;       // steps between snapshots (0: stage and phase ends)
  std::int64_t checkpoint_every = 50000; // steps between checkpoints
  bool vtk = true;                       // VTK files with each snapshot, for ParaView
  std::string vtk_format = "xml";        // "xml" (appended binary), "xml+zlib" or "legacy" (ASCII)
  // the energy budget in the series and the energy watch that stops an unstable run; off, the
  // step is about 8 % cheaper (the trajectory is the same) and the budget's columns hold 0
  bool energy_budget = true;
  std::int64_t frame_every = 0;          // steps between PNG frames (0: no frames)
  int frame_width = 1920, frame_height = 1080;
  std::string frame_layout = "scene+plots";  // or "scene"
  // the formats the run's figures are written in: "png" (OpenGL, as the frames), "pdf", "svg"
  // (cairo: vectors, their text kept as text); each once, at least one
  std::vector<std::string> figure_formats = {"png"};
  // the top of the frames' colour range of the grains' normal-force sums (N), the same in every
  // frame so that a movie's colours compare; 0: 1.5 x the mean sum at the largest mean stress
  double frame_force_max_N = 0;
};

struct Scene {
  std::string path;           // the file it came from
  std::string name = "scene";
  std::uint64_t seed = 1;
  int threads = 2;
  std::string preset = "none";  // presets.h: named settings that fill the keys not given
  // the keys this run changed from its scene file ("sample.aspect_ratio=1.25; seed=2"): by
  // --set, a sweep point, a trade variant or a live edit in the GUI. Kept in the run's
  // scene.toml, so a resumed run or a sweep point's scene still says what it is
  std::string overridden;
  GridSampleSpec sample;      // the paper's sparse grid
  std::string import_csv;     // or a packing from another code: id, x, y, theta, a, b[, r_end]
  double import_cell_x_m = 0, import_cell_y_m = 0;
  Material material;
  double dt_s = 1e-6;         // absolute time step, or
  double dt_fraction = 0.0;   // a fraction of the critical step (used when > 0)
  bool force_unstable_dt = false;
  std::vector<Stage> stages;
  OutputSpec output;
};

// The first stage that is not a preparation (the test: what trade, compare, sweep and the
// figures read), or -1.
int first_test_stage(const Scene& scene);

// Reads and checks a scene file. Throws ovallab::Error with "file:line: ..." messages.
// overrides: "key=value" pairs applied to the file's text before it is checked, with keys as
// `table.key` (`material.kn_N_m`, `time.dt_fraction`) or `stage.N.key` (N from 1), values
// in TOML (`1e-6`, `"dashpot"`, `[15e3, 100e3]`); a bad override is named like a bad key.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
// The key of an override in one spelling: "stage.02.cycles" and "stage.2.cycles" set one key,
// both "stage.2.cycles"; a key that is no stage key is itself.
std::string override_key(const std::string& key);
// Parses scene text (the path is used in messages only).
Scene parse_scene(const std::string& text, const std::string& path,
                  const std::vector<std::string>& overrides = {});
// The resolved scene with every default filled in, as TOML.
std::string scene_to_toml(const Scene& scene);

// Adds "key=value" to scene.overridden, replacing an earlier value of the same key.
void record_override(Scene& scene, const std::string& key_value);
// scene.overridden as its "key=value" entries
std::vector<std::string> overridden_keys(const Scene& scene);
// The scene as frames, figures, the GUI's title and the progress name it: its name, then the
// overridden keys that change the physics (not threads, the output or the name), e.g.
// "quick [sample.aspect_ratio=1.25; seed=2]"
std::string scene_title(const Scene& scene);

// Steps of the stages that know them in advance (each kind's estimated_steps: a cyclic stage
// with an amplitude rule); the others (ending at equilibrium or at a stress) are open-ended and
// count `open_ended_guess` each.
std::int64_t estimated_steps(const Scene& scene, std::int64_t open_ended_guess);

// The scene's time step for these grains: dt_s, or dt_fraction of their critical step.
double resolved_time_step(const Scene& scene, const ParticleTable& particles);

// Builds the sample of a scene (grid or import) and the engine around it.
Sample build_sample(const Scene& scene);
Simulation build_simulation(const Scene& scene);

}  // namespace ovallab
