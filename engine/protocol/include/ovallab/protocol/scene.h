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

namespace ovallab {

// The stage kinds. A new kind (constant-volume cyclic shear, stress-controlled cycles, a
// general stress path) is one struct here, its keys in schema.cpp and one handler in the
// protocol.

struct CompressionStage {
  static constexpr const char* kType = "compression";  // in scene files
  static constexpr const char* kDefaultName = "compression";
  std::vector<double> pressures_Pa{15e3, 25e3, 50e3, 100e3};  // isotropic targets, in turn
  double friction = 0.0;               // frictionless preparation, as in the paper
  double stress_tolerance = 0.01;      // relative error of sxx and syy at equilibrium
  double unbalanced_tolerance = 0.01;  // unbalanced-force ratio at equilibrium
  // "each": equilibrium (stress and unbalanced force) at every pressure; "last": the earlier
  // pressures need only their stress, equilibrium is waited for at the last one
  std::string equilibrium = "each";
  double max_strain_increment = 2e-5;  // servo cap (per step)
  // the cap in a gas of grains (fewer contacts than one per grain, or a stress below 1 % of
  // the target), far from jamming (0: the same cap)
  double gas_strain_increment = 0.0;
  double gas_damping_coefficient = -1.0;  // the damping coefficient in a gas (< 0: the stage's)
  double servo_gain = 0.2;
  std::int64_t max_steps = 2000000;    // per pressure; reaching it is an error
  // preparation to a target void ratio at the last pressure (0: off), first stage only: the
  // compression is repeated from the initial sample with a preparation friction found by
  // secant steps in [0, max_preparation_friction] (friction makes looser packings); a target
  // outside [e(0), e(max)] stops the run with the reachable range
  double target_void_ratio = 0.0;
  double void_ratio_tolerance = 5e-4;
  double max_preparation_friction = 0.5;
  int max_trials = 10;
  // where a trial restarts: "first_contact", the last state before any contact (the bits of a
  // run from the initial sample), or "network", the last gas state before the contact network
  // forms (the last gas state, saved every 500 steps; its collisions had the first trial's friction)
  std::string restart = "first_contact";
  // a target out of reach: "stop" the run with the reachable range, or take the "closest"
  // packing (the frictionless one when even it is looser: disks at the ovals' void ratio)
  std::string unreachable = "stop";
};

struct CyclicShearStage {
  static constexpr const char* kType = "cyclic_shear";
  static constexpr const char* kDefaultName = "cyclic shear";
  double friction = 0.5;
  double strain_increment = 2e-7;      // axial (y) strain per step, the paper's 0.00002 %
  double lateral_stress_Pa = 1e5;      // sxx held by the servo
  double amplitude = 0.01;             // reversal at |eps_1| = amplitude (0: use the q/p limit)
  double q_over_p_limit = 0.0;         // reversal at |q/p| = limit (0: use the amplitude)
  int cycles = 2;
  double max_strain_increment = 2e-5;  // servo cap on x
  double servo_gain = 0.2;
};

struct Stage {
  using Params = std::variant<CompressionStage, CyclicShearStage>;
  std::string name;
  // the stage's damping coefficient (same mode as [material]); < 0: the material's. A
  // preparation can settle faster with more damping than the test itself uses
  double damping_coefficient = -1.0;
  Params params;

  template <class K> bool is() const { return std::holds_alternative<K>(params); }
  template <class K> const K* as() const { return std::get_if<K>(&params); }
  template <class K> K* as() { return std::get_if<K>(&params); }
  const char* type() const;  // the kind's name in scene files
};

struct OutputSpec {
  std::int64_t series_every = 1000;      // steps between series rows
  std::int64_t snapshot_every = 0;       // steps between snapshots (0: stage and phase ends)
  std::int64_t checkpoint_every = 50000; // steps between checkpoints
  bool vtk = true;                       // VTK files with each snapshot, for ParaView
  std::string vtk_format = "xml";        // "xml" (appended binary), "xml+zlib" or "legacy" (ASCII)
  std::int64_t frame_every = 0;          // steps between PNG frames (0: no frames)
  int frame_width = 1920, frame_height = 1080;
  std::string frame_layout = "scene+plots";  // or "scene"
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

// Reads and checks a scene file. Throws ovallab::Error with "file:line: ..." messages.
// overrides: "key=value" pairs applied to the file's text before it is checked, with keys as
// `table.key` (`material.kn_N_m`, `time.dt_fraction`) or `stage.N.key` (N from 1), values
// in TOML (`1e-6`, `"dashpot"`, `[15e3, 100e3]`); a bad override is named like a bad key.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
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

// Steps of the cyclic stages with an amplitude rule: a first loading 0 -> +A, then 2A per
// half cycle, A (4 cycles - 1) / increment. Stages that end at equilibrium or at a q/p limit
// are open-ended and count `open_ended_guess` each.
std::int64_t estimated_steps(const Scene& scene, std::int64_t open_ended_guess);

// The scene's time step for these grains: dt_s, or dt_fraction of their critical step.
double resolved_time_step(const Scene& scene, const ParticleTable& particles);

// Builds the sample of a scene (grid or import) and the engine around it.
Sample build_sample(const Scene& scene);
Simulation build_simulation(const Scene& scene);

}  // namespace ovallab
