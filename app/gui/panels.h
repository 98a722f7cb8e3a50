// The ImGui panels of ovallab-gui: run controls, display settings, live parameters, output,
// and the numbers of the latest snapshot. They only read snapshots and send commands.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <string>

#include "ovallab/render/renderer.h"
#include "view.h"
#include "worker.h"

namespace ovallab::gui {

struct UiState {
  render::RenderSettings settings;
  bool settings_changed = true;
  int step_n = 1000;
  int speed = 0;  // steps per publish tick, 0 = as fast as possible
  float refresh_hz = 10;  // window redraws per second while the engine runs and the user is idle
  char out_dir[512] = "ovallab-gui-out";
  char open_dir[512] = "ovallab-gui-out/checkpoint";
  // live keys being edited, by "kind.key" (taken from the worker's values until the user edits them)
  std::map<std::string, float> live;
  bool params_from_worker = true;
  int grain_count = 0;
  float kn = 1e8f, dt = 1e-6f;
  // requests the main loop carries out with the renderer after this frame
  bool want_screenshot = false, want_figure = false;
  std::deque<std::string> log;  // the worker's messages and the window's own, newest last
  std::uint64_t messages_seen = 0;
  void note(std::string m);
};

// the left column; returns false when nothing is loaded yet
void draw_controls(UiState& ui, Worker& worker, const Snapshot& snap);
// the numbers panel (stage, strains, stresses, throughput, ...)
void draw_numbers(const Snapshot& snap, double window_fps);
// a grain's id, shape, contacts and forces
void draw_grain(const GrainInfo& g);
// the worker's new messages into the log
void collect_messages(UiState& ui, const Snapshot& snap);

}  // namespace ovallab::gui
