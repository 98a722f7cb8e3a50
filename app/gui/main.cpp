// ovallab-gui [SCENE] [--open RUN | --replay RUN] [--screenshot PATH --after-steps N --quit] ...
//
// The window: GLFW + Dear ImGui around the renderer. The engine runs in gui::Worker's thread;
// this thread takes its latest snapshot each frame, draws it without holding a lock, and sends
// edits as commands. The window redraws when a new snapshot arrives (<= 30/s) or on input, so
// on a small machine it leaves the cores to the engine. Every option is checked and every run
// it names is opened before the window, so a refusal exits non-zero with the cause.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include "options.h"
#include "ovallab/files/output.h"
#include "ovallab/render/glfw_hook.h"
#include "ovallab/render/renderer.h"
#include "panels.h"
#include "recorder.h"
#include "replay.h"
#include "view.h"
#include "window_io.h"
#include "worker.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace ovallab;

namespace {

// the scenes directory: installed beside the binary (PREFIX/share/ovallab), beside the sources
// (build tree), else relative to the working directory
fs::path assets_dir() {
  std::error_code ec;
  const fs::path installed = fs::read_symlink("/proc/self/exe", ec).parent_path().parent_path() / "share/ovallab";
  for (const fs::path& p : {installed, fs::path(OVALLAB_ASSETS_DIR), fs::path("assets"), fs::path("../assets")})
    if (fs::is_directory(p / "scenes")) return p;
  return fs::path(OVALLAB_ASSETS_DIR);
}

std::vector<fs::path> list_scenes() {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(assets_dir() / "scenes", ec))
    if (e.path().extension() == ".toml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

Clock::time_point g_last_input = Clock::now();
void note_input() { g_last_input = Clock::now(); }
// keys pressed since the last frame: ImGui 1.86 drops a press and release within one frame
std::vector<std::pair<int, int>> g_keys;
// Ctrl-C or a kill in the terminal closes the window as its close button does (a movie is finished)
std::atomic<bool> g_close_requested{false};

// the worker for the options' run, made before any window: a refusal names its option
std::unique_ptr<gui::Worker> start_worker(const gui::Options& a) {
  const auto fail = [](const std::string& what, const std::string& value, const std::exception& e) {
    std::fprintf(stderr, "ovallab-gui: %s '%s': %s\n", what.c_str(), value.c_str(), e.what());
    return nullptr;
  };
  gui::Start s;
  if (!a.replay_dir.empty()) {
    try {
      s = gui::Start::replay_of(a.replay_dir);
    } catch (const std::exception& e) {
      return fail("--replay", a.replay_dir, e);
    }
  } else {
    if (!a.scene.empty()) try {
        s = gui::Start::scene(a.scene);
      } catch (const std::exception& e) {
        return fail("scene", a.scene, e);
      }
    if (!a.open_dir.empty()) try {
        s.open(a.open_dir);
      } catch (const std::exception& e) {
        return fail("--open", a.open_dir, e);
      }
    if (!a.tile.empty()) try {
        s.tile(a.tile);
      } catch (const std::exception& e) {
        return fail("--tile", a.tile, e);
      }
  }
  gui::WorkerSettings w;
  w.play = !a.automated() && !a.paused && a.after_steps < 0 && a.replay_dir.empty();
  w.history_mb = static_cast<double>(a.history_mb);
  w.history_every = a.history_every;
  try {
    return std::make_unique<gui::Worker>(std::move(s), w);
  } catch (const std::exception& e) {
    return fail(a.replay_dir.empty() ? "scene" : "--replay", a.replay_dir.empty() ? a.scene : a.replay_dir, e);
  }
}

// what a path option may not name: a file that exists (a movie), the replayed run's directory
int check_output_paths(const gui::Options& a) {
  for (const auto& [option, path] : {std::pair<const char*, std::string>{"--screenshot", a.screenshot}, {"--record", a.record}}) {
    if (path.empty()) continue;
    if (!a.replay_dir.empty()) {
      const std::string dir = fs::weakly_canonical(fs::absolute(a.replay_dir)).string();
      const std::string p = fs::weakly_canonical(fs::absolute(path)).string();
      if (p.rfind(dir + "/", 0) == 0) {
        std::fprintf(stderr, "ovallab-gui: %s '%s' lies inside the replayed run %s, which is never written: give a path elsewhere\n",
                     option, path.c_str(), a.replay_dir.c_str());
        return 2;
      }
    }
  }
  if (!a.record.empty()) {
    std::error_code ec;
    if (fs::exists(fs::symlink_status(a.record, ec)) || fs::exists(fs::symlink_status(a.record + ".part", ec))) {
      std::fprintf(stderr, "ovallab-gui: --record '%s' exists: a recording goes into a new file (nothing was overwritten)\n",
                   a.record.c_str());
      return 2;
    }
    if (!gui::on_path("ffmpeg")) {
      std::fprintf(stderr, "ovallab-gui: --record needs ffmpeg on the PATH (apt-get install ffmpeg)\n");
      return 2;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  set_invocation(argc, argv);  // a branch's manifest names the window's command line
  gui::Options a;
  if (const int rc = gui::parse_options(argc, argv, a); rc >= 0) return rc;
  if (const int rc = check_output_paths(a); rc != 0) return rc;
  const bool automated = a.automated();
  std::signal(SIGPIPE, SIG_IGN);  // a dead ffmpeg is an error of the recording, not the end of the window
  std::signal(SIGINT, [](int) { g_close_requested = true; });
  std::signal(SIGTERM, [](int) { g_close_requested = true; });

  std::unique_ptr<gui::Worker> worker;
  if (!a.scene.empty() || !a.open_dir.empty() || !a.replay_dir.empty()) {
    worker = start_worker(a);
    if (!worker) return 1;
  }

  glfwSetErrorCallback([](int code, const char* what) { std::fprintf(stderr, "glfw error %d: %s\n", code, what); });
  if (!glfwInit()) { std::fprintf(stderr, "ovallab-gui: cannot initialise GLFW (no display?)\n"); return 1; }
  render::request_glfw_core_profile();
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);  // high-DPI: logical size follows the monitor
  GLFWwindow* window = glfwCreateWindow(static_cast<int>(a.width), static_cast<int>(a.height), "ovallab", nullptr, nullptr);
  if (!window) { std::fprintf(stderr, "ovallab-gui: cannot open an OpenGL 3.3 core window\n"); glfwTerminate(); return 1; }
  glfwMakeContextCurrent(window);
  if (const std::string why = gui::check_window_size(window); !why.empty()) {
    std::fprintf(stderr, "ovallab-gui: --size %lldx%lld: %s\n", static_cast<long long>(a.width), static_cast<long long>(a.height),
                 why.c_str());
    glfwDestroyWindow(window);
    glfwTerminate();
    return 2;
  }
  glfwSwapInterval(automated ? 0 : 1);
  // input callbacks first: ImGui's backend chains them, and they tell us when to redraw
  glfwSetCursorPosCallback(window, [](GLFWwindow*, double, double) { note_input(); });
  glfwSetMouseButtonCallback(window, [](GLFWwindow*, int, int, int) { note_input(); });
  glfwSetScrollCallback(window, [](GLFWwindow*, double, double) { note_input(); });
  glfwSetKeyCallback(window, [](GLFWwindow*, int key, int, int action, int mods) {
    note_input();
    if (action == GLFW_PRESS) g_keys.emplace_back(key, mods);
  });
  glfwSetCharCallback(window, [](GLFWwindow*, unsigned) { note_input(); });
  glfwSetFramebufferSizeCallback(window, [](GLFWwindow*, int, int) { note_input(); });

  float xs = 1, ys = 1;
  glfwGetWindowContentScale(window, &xs, &ys);
  const float ui_scale = std::max(1.0f, std::max(xs, ys));
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  if (automated) io.ConfigFlags |= ImGuiConfigFlags_NoMouse;  // no tooltip where Xvfb's pointer sits
  io.IniFilename = nullptr;  // the layout follows the window; nothing to remember
  ImGui::StyleColorsDark();
  ImGui::GetStyle().ScaleAllSizes(ui_scale);
  const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  if (fs::exists(font)) io.Fonts->AddFontFromFileTTF(font, 15.0f * ui_scale);
  else io.FontGlobalScale = ui_scale;
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  int rc = 0;
  try {
    render::Renderer renderer(render::glfw_loader());
    gui::WindowLoop loop(window, renderer, a, ui_scale);
    loop.assets = assets_dir();
    loop.scenes = list_scenes();
    if (worker) loop.adopt(std::move(worker));
    if (!a.record.empty()) loop.start_recording(a.record);
    rc = loop.run(g_keys, g_last_input, g_close_requested);
  } catch (const std::exception& e) {
    // e.g. a framebuffer the GL cannot make at this size: named, never an abort
    std::fprintf(stderr, "ovallab-gui: %s\n", e.what());
    rc = 1;
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return rc;
}
