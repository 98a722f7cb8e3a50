// The ImGui panels of ovallab-gui: run controls, display settings, live parameters, output,
// and the numbers of the latest snapshot. They only read snapshots and send commands.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <utility>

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
  bool want_record = false;  // start or stop recording the window
  bool recording = false;    // set by the main loop
  std::string recording_path;
  int record_every = 500;    // steps between recorded frames
  bool want_quit = false;
  // the timeline's cursor while it is dragged (the worker shows the nearest kept state)
  bool dragging = false;
  std::int64_t drag_step = 0;
  // released at drag_step: shown there until the worker's seek has ended (no jump back)
  bool seek_pending = false;
  std::uint64_t released_serial = 0;
  int history_mb = 1024, history_every = 1000;
  // where the widgets tests drive are (OVALLAB_GUI_TEST), by name, in ImGui's coordinates
  std::map<std::string, std::array<float, 4>> rects;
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
// a command to the worker in one line
inline Command cmd(Command::Kind kind, double value = 0, std::int64_t count = 0, std::string path = {}) {
  return Command{kind, value, count, std::move(path)};
}

// the worker's new messages into the log
void collect_messages(UiState& ui, const Snapshot& snap);

// timeline_panel.cpp: the strip under the plots (the cursor over the history or a replayed
// run, its keyframes or snapshots, branch and record) and its height
void draw_timeline(UiState& ui, Worker& worker, const Snapshot& snap);
float timeline_height();
// a key pressed over the window (not while typing): Space play/pause, Left/Right the previous
// or next kept state (snapshot in a replay), Home/End the first and newest, E the exact state
// (replay), B branch here, R record, S screenshot, Ctrl+Q quit
void on_key(UiState& ui, Worker& worker, const Snapshot& snap, int glfw_key, int glfw_mods);
// the last item's rectangle under `name` in ui.rects
void note_rect(UiState& ui, const std::string& name);

}  // namespace ovallab::gui
