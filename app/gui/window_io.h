// The window's frame loop (window_io.cpp): it takes the worker's snapshots, lays out the
// panels, the scene view and the timeline, and carries out what needs the drawn picture:
// screenshots, figures and the frames of a recording.
#pragma once

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "options.h"
#include "ovallab/render/renderer.h"
#include "panels.h"
#include "recorder.h"
#include "view.h"
#include "worker.h"

namespace ovallab::gui {

// an executable of this name in a directory of PATH
bool on_path(const std::string& name);
// "" when the window's framebuffer fits what the GL draws, else why not
std::string check_window_size(GLFWwindow* window);

class WindowLoop {
 public:
  WindowLoop(GLFWwindow* window, render::Renderer& renderer, const Options& options, float ui_scale);
  ~WindowLoop();

  void adopt(std::unique_ptr<Worker> worker);  // the run the options named
  // records the window into path from the next frame (--record); throws on a refusal
  void start_recording(const std::string& path);
  // until the window is closed (or --quit is done); the exit code
  int run(std::vector<std::pair<int, int>>& keys, const std::chrono::steady_clock::time_point& last_input,
          std::atomic<bool>& close_requested);

  std::filesystem::path assets;
  std::vector<std::filesystem::path> scenes;

 private:
  void open_scene(const std::string& path);  // from the chooser
  void draw_panels(const Snapshot& snap, double fps);
  void after_render(const Snapshot* snap, bool fresh);  // screenshots, figures, recorded frames
  void toggle_recording(const Snapshot& snap);
  void stop_recording(const std::string& why);
  void report_rects();
  bool writable(const std::string& path);  // not inside a replayed run (noted when refused)

  GLFWwindow* window_;
  render::Renderer& renderer_;
  Options options_;
  float ui_scale_;
  UiState ui_;
  SceneViewPanel view_;
  std::unique_ptr<Worker> worker_;
  std::unique_ptr<Recorder> recorder_;
  std::string load_error_;
  int picks_seen_ = 0;
  bool test_hooks_ = false;  // OVALLAB_GUI_TEST: the widgets' rectangles on stdout
  std::map<std::string, std::array<float, 4>> rects_printed_;
  int rc_ = 0;
};

}  // namespace ovallab::gui
