// ovallab-gui [SCENE] [--screenshot PATH --after-steps N --quit]
//
// The window: GLFW + Dear ImGui around the renderer. The engine runs in gui::Worker's thread;
// this thread takes its latest snapshot each frame, draws it without holding a lock, and sends
// edits as commands. The window redraws when a new snapshot arrives (<= 30/s) or on input, so
// on a small machine it leaves the cores to the engine.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "ovallab/protocol/output.h"
#include "ovallab/render/glfw_hook.h"
#include "ovallab/render/renderer.h"
#include "panels.h"
#include "view.h"
#include "worker.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace ovallab;

namespace {

struct Args {
  std::string scene, screenshot, open_dir, tile;
  long long after_steps = -1;
  bool quit = false;
  int width = 1600, height = 900;
  double refresh_hz = 10;  // window redraws while the engine runs and the user is idle
  // the largest share of the wall time the idle redraws may take (software GL draws with every
  // core, so it is taken from the engine); a GPU's frames are cheap, so 1 there costs nothing
  double window_share = 0.04;
};

// a whole number or a real, all of the argument, or false ("--refresh 5x" is no 5)
bool parse_number(const char* v, double& out) {
  if (!v || !*v) return false;
  char* end = nullptr;
  out = std::strtod(v, &end);
  return end && *end == '\0' && std::isfinite(out);
}

int usage(const char* why) {
  std::fprintf(stderr, "ovallab-gui: %s\nusage: ovallab-gui [SCENE.toml] [--open RUN_DIR] [--tile K|KXxKY]"
                       " [--screenshot PATH --after-steps N --quit] [--size WxH] [--refresh HZ] [--window-share S]\n", why);
  return 2;
}

// --help for people and for help2man, which makes the man page of it at build time
int help() {
  std::printf(
      "Usage: ovallab-gui [SCENE.toml] [OPTIONS]\n"
      "The ovallab lab window: DEM of oval grains in a periodic cell, stepped in a worker thread while\n"
      "the window draws the grains coloured by force, the force chains, the live q/p loops and the\n"
      "fabric; pause, step, change colours and live keys, save a checkpoint, a screenshot or a figure.\n"
      "Without a scene, the window lists the installed scenes (PREFIX/share/ovallab/scenes).\n\n"
      "Options:\n"
      "  --open RUN_DIR        go on from a run directory's last checkpoint (ovallab run --out RUN_DIR)\n"
      "  --tile K|KXxKY        replace the state by K x K (KX x KY) copies of it in one periodic cell\n"
      "  --size WxH            the window's size in pixels (default 1600x900)\n"
      "  --refresh HZ          redraws per second while the engine runs (default 10; 0.1: one in 10 s)\n"
      "  --window-share S      the largest share of the wall time idle redraws may take, 0 < S <= 1\n"
      "                        (default 0.04: software GL draws with every core; 1 with a GPU)\n"
      "  --screenshot PATH     write the window as PNG after --after-steps N steps (with --quit: for\n"
      "                        reports and tests, e.g. under xvfb-run)\n"
      "  --after-steps N       the steps to take before the screenshot\n"
      "  --quit                close the window after the screenshot\n"
      "  -h, --help            this help\n"
      "  --version             the version and the commit it was built from\n\n"
      "See also ovallab(1), the command line: runs, resumes, frames, figures, sweeps.\n");
  return 0;
}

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

void save_screenshot(render::Renderer& r, GLFWwindow* w, const std::string& path, gui::UiState& ui) {
  int fw, fh;
  glfwGetFramebufferSize(w, &fw, &fh);
  if (fs::path(path).has_parent_path()) fs::create_directories(fs::path(path).parent_path());
  gui::write_window_png(r, fw, fh, path);
  ui.note("screenshot " + path);
}

void save_figure(render::Renderer& r, const render::Frame& f, const std::string& path, gui::UiState& ui) {
  if (fs::path(path).has_parent_path()) fs::create_directories(fs::path(path).parent_path());
  gui::Offscreen target;  // the figure at report size, independent of the window
  const int w = 1600, h = 1200;
  target.bind(w, h);
  // the stage kind's own plots, or the paper's four
  if (!f.panels.empty()) r.draw_chart(f.panels, 2, w, h);
  else r.draw_figure({render::RunSeries{f.title, f.series}}, render::FigureKind::AllFour, w, h);
  render::write_png(path, w, h, r.read_pixels(w, h));
  gui::Offscreen::bind_window();
  ui.note("figure " + path);
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int k = 1; k < argc; ++k) {
    const std::string s = argv[k];
    auto next = [&]() -> const char* { return k + 1 < argc ? argv[++k] : nullptr; };
    if (s == "--screenshot") { const char* v = next(); if (!v) return usage("--screenshot needs a path"); a.screenshot = v; }
    else if (s == "--after-steps") {
      double n = 0;
      if (!parse_number(next(), n) || n < 0 || n != std::floor(n) || n > 1e15) return usage("--after-steps needs a whole number of steps N >= 0");
      a.after_steps = static_cast<long long>(n);
    }
    else if (s == "--quit") a.quit = true;
    else if (s == "--open") { const char* v = next(); if (!v) return usage("--open needs a run directory"); a.open_dir = v; }
    else if (s == "--tile") { const char* v = next(); if (!v) return usage("--tile needs K or KXxKY"); a.tile = v; }
    else if (s == "--refresh") {
      if (!parse_number(next(), a.refresh_hz) || !(a.refresh_hz > 0) || a.refresh_hz > 1000) return usage("--refresh HZ: redraws per second, 0 < HZ <= 1000 (e.g. 0.1 for one in 10 s)");
    }
    else if (s == "--window-share") {
      if (!parse_number(next(), a.window_share) || !(a.window_share > 0) || a.window_share > 1) return usage("--window-share S: the share of the wall time idle redraws may take, 0 < S <= 1");
    }
    else if (s == "--size") { const char* v = next(); if (!v || std::sscanf(v, "%dx%d", &a.width, &a.height) != 2) return usage("--size WxH"); }
    else if (s == "-h" || s == "--help") return help();
    else if (s == "--version") {
      std::printf("ovallab-gui %s (commit %s)\n", ovallab_version(), ovallab_commit());
      return 0;
    }
    else if (!s.empty() && s[0] == '-') return usage(("unknown option " + s).c_str());
    else a.scene = s;
  }
  const bool automated = !a.screenshot.empty() || a.quit;
  if (automated && a.scene.empty()) return usage("--screenshot/--quit need a scene");

  glfwSetErrorCallback([](int code, const char* what) { std::fprintf(stderr, "glfw error %d: %s\n", code, what); });
  if (!glfwInit()) { std::fprintf(stderr, "ovallab-gui: cannot initialise GLFW (no display?)\n"); return 1; }
  render::request_glfw_core_profile();
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);  // high-DPI: logical size follows the monitor
  GLFWwindow* window = glfwCreateWindow(a.width, a.height, "ovallab", nullptr, nullptr);
  if (!window) { std::fprintf(stderr, "ovallab-gui: cannot open an OpenGL 3.3 core window\n"); glfwTerminate(); return 1; }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(automated ? 0 : 1);
  // input callbacks first: ImGui's backend chains them, and they tell us when to redraw
  glfwSetCursorPosCallback(window, [](GLFWwindow*, double, double) { note_input(); });
  glfwSetMouseButtonCallback(window, [](GLFWwindow*, int, int, int) { note_input(); });
  glfwSetScrollCallback(window, [](GLFWwindow*, double, double) { note_input(); });
  glfwSetKeyCallback(window, [](GLFWwindow*, int, int, int, int) { note_input(); });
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
  {
    render::Renderer renderer(render::glfw_loader());
    gui::UiState ui;
    ui.settings.layout = render::Layout::ScenePlots;
    gui::SceneViewPanel view;
    std::unique_ptr<gui::Worker> worker;
    std::string load_error;
    auto open_scene = [&](const std::string& path) {
      try {
        worker.reset();  // joins the previous run first
        worker = std::make_unique<gui::Worker>(path, /*play=*/!automated);
        ui = gui::UiState{};
        ui.settings.layout = render::Layout::ScenePlots;
        ui.refresh_hz = float(a.refresh_hz);
        view.reset_zoom();
        // a run directory to go on from, then copies of it (a large sample from a prepared one)
        if (!a.open_dir.empty()) worker->send({gui::Command::Kind::OpenCheckpoint, 0, 0, a.open_dir});
        if (!a.tile.empty()) worker->send({gui::Command::Kind::Tile, 0, 0, a.tile});
        if (automated && a.after_steps > 0) worker->send({gui::Command::Kind::Step, 0, a.after_steps, {}});
        load_error.clear();
      } catch (const std::exception& e) {
        load_error = e.what();
        std::fprintf(stderr, "ovallab-gui: %s\n", e.what());
      }
    };
    if (!a.scene.empty()) open_scene(a.scene);
    if (automated && !worker) rc = 1;
    const std::vector<fs::path> scenes = list_scenes();

    std::uint64_t drawn_serial = 0;
    int frames_after_target = 0;   // automation: frames drawn showing the requested step
    long long frames = 0;
    const auto t_start = Clock::now();
    auto fps_t0 = t_start;
    long long fps_frames0 = 0;
    double fps = 0;
    auto last_frame = t_start;
    // OVALLAB_GUI_PROFILE=1: wait for the GL after each part, and report where the frame time goes
    const bool profile = std::getenv("OVALLAB_GUI_PROFILE") != nullptr;
    double ui_ms_total = 0, swap_ms_total = 0;
    std::string window_title;
    // the wall time of a whole redraw (scene, panels, swap), smoothed: with software GL a frame
    // of 1e5 grains takes both cores for a few hundred ms, so the idle redraw rate is also held
    // to window_share (--window-share) of the wall time, and the engine keeps the rest of the machine
    const double window_share = a.window_share;
    double frame_s = 0;
    while (rc == 0 && !glfwWindowShouldClose(window)) {
      const bool active = Clock::now() - g_last_input < std::chrono::milliseconds(400);
      // A new snapshot is drawn at most refresh_hz times a second unless the user is busy with the
      // window (then up to 60): on a software GL every frame costs the engine a share of the cores.
      const auto since = Clock::now() - last_frame;
      const bool busy = active || ui.settings_changed;
      const auto min_gap = std::chrono::duration<double>(
          busy ? 1.0 / 60 : std::max(1.0 / std::max(0.1f, ui.refresh_hz), frame_s / window_share));
      const bool settling = automated && frames_after_target > 0;  // frames around the final snapshot
      if (since < min_gap && !(settling && since >= std::chrono::milliseconds(16))) {
        glfwWaitEventsTimeout(0.01);  // wake on input, or soon for the next snapshot
        continue;
      }
      // taken only when it may be drawn: the worker builds the next snapshot after this one is taken
      std::shared_ptr<const gui::Snapshot> snap = worker ? worker->latest() : nullptr;
      const bool fresh = snap && snap->serial != drawn_serial;
      // the title says which run this is: the scene's name and what was changed from its file
      if (snap && snap->panel.scene_name != window_title) {
        window_title = snap->panel.scene_name;
        glfwSetWindowTitle(window, ("ovallab: " + window_title).c_str());
      }
      const bool due = fresh || busy || settling;
      if (!due) {
        glfwWaitEventsTimeout(0.01);
        continue;
      }
      last_frame = Clock::now();
      glfwPollEvents();

      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      const ImVec2 disp = io.DisplaySize;
      const float left_w = std::min(430.0f * ui_scale, disp.x * 0.4f);
      const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;
      if (!worker) {
        ImGui::SetNextWindowPos(ImVec2(0, 0));
        ImGui::SetNextWindowSize(disp);
        ImGui::Begin("ovallab: choose a scene", nullptr, fixed);
        ImGui::Text("scenes in %s:", (assets_dir() / "scenes").string().c_str());
        for (const auto& s : scenes)
          if (ImGui::Button(s.filename().string().c_str())) open_scene(s.string());
        if (scenes.empty()) ImGui::Text("none found; start as ovallab-gui SCENE.toml");
        if (!load_error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", load_error.c_str());
        ImGui::End();
      } else {
        gui::collect_messages(ui, *snap);
        const float numbers_h = std::min(470.0f * ui_scale, disp.y * 0.5f);
        ImGui::SetNextWindowPos(ImVec2(0, 0));
        ImGui::SetNextWindowSize(ImVec2(left_w, disp.y - numbers_h));
        ImGui::Begin("Controls", nullptr, fixed);
        gui::draw_controls(ui, *worker, *snap);
        if (const auto& g = view.picked()) {
          if (ImGui::CollapsingHeader("Picked grain", ImGuiTreeNodeFlags_DefaultOpen)) gui::draw_grain(*g);
        }
        ImGui::End();
        ImGui::SetNextWindowPos(ImVec2(0, disp.y - numbers_h));
        ImGui::SetNextWindowSize(ImVec2(left_w, numbers_h));
        ImGui::Begin("State", nullptr, fixed);
        gui::draw_numbers(*snap, fps);
        ImGui::End();
        ImGui::SetNextWindowPos(ImVec2(left_w, 0));
        ImGui::SetNextWindowSize(ImVec2(disp.x - left_w, disp.y));
        ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
        ImGui::Begin("Scene", nullptr,
                     fixed | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse | ImGuiWindowFlags_NoBackground);
        view.show(renderer, *snap->frame, snap->serial, ui.settings, ui.settings_changed, io.DisplayFramebufferScale.x);
        if (const auto& g = view.hovered()) {
          ImGui::BeginTooltip();
          gui::draw_grain(*g);
          ImGui::EndTooltip();
        }
        ImGui::End();
        ImGui::PopStyleVar();
        ui.settings_changed = false;
        drawn_serial = snap->serial;
      }
      ImGui::Render();
      int fw, fh;
      glfwGetFramebufferSize(window, &fw, &fh);
      gui::clear_window(0.1f, 0.1f, 0.1f);
      if (worker) view.blit_to_window(fh);
      const auto t_ui = Clock::now();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      if (profile) {
        renderer.finish();
        ui_ms_total += std::chrono::duration<double, std::milli>(Clock::now() - t_ui).count();
      }

      // requests that need the finished picture, before the swap
      try {
        const std::string out = ui.out_dir;
        const long long step = snap ? snap->panel.row.step : 0;
        if (ui.want_screenshot) save_screenshot(renderer, window, out + "/screenshot_" + std::to_string(step) + ".png", ui);
        if (ui.want_figure && snap) save_figure(renderer, *snap->frame, out + "/figure_" + std::to_string(step) + ".png", ui);
      } catch (const std::exception& e) {
        ui.note(std::string("failed: ") + e.what());
      }
      ui.want_screenshot = ui.want_figure = false;
      if (automated && snap) {
        const auto& p = snap->panel;
        const bool reached = (p.row.step >= a.after_steps || p.done || !p.error.empty()) && !p.running;
        frames_after_target = reached ? frames_after_target + 1 : 0;
        // a few frames, so ImGui's windows have settled around the final snapshot
        if (frames_after_target >= 3) {
          if (!a.screenshot.empty()) {
            try {
              save_screenshot(renderer, window, a.screenshot, ui);
            } catch (const std::exception& e) {
              std::fprintf(stderr, "ovallab-gui: %s\n", e.what());
              rc = 1;
            }
          }
          if (!p.error.empty()) { std::fprintf(stderr, "ovallab-gui: engine stopped: %s\n", p.error.c_str()); rc = 1; }
          if (a.quit) glfwSetWindowShouldClose(window, GLFW_TRUE);
        }
      }
      const auto t_swap = Clock::now();
      glfwSwapBuffers(window);
      const double took = std::chrono::duration<double>(Clock::now() - last_frame).count();
      frame_s = frames == 0 ? took : 0.7 * frame_s + 0.3 * took;
      if (profile) swap_ms_total += std::chrono::duration<double, std::milli>(Clock::now() - t_swap).count();
      ++frames;
      const auto now = Clock::now();
      const double dt = std::chrono::duration<double>(now - fps_t0).count();
      if (dt >= 1.0) {
        fps = double(frames - fps_frames0) / dt;
        fps_t0 = now;
        fps_frames0 = frames;
      }
    }
    // closing while running: the worker applies what is queued, stops and joins
    if (worker) {
      worker->stop();
      const auto s = worker->latest();
      const double sec = std::chrono::duration<double>(Clock::now() - t_start).count();
      std::printf("ovallab-gui: %lld steps of %lld grains, engine %.3g particle-steps/s (mean while running); "
                  "window %.1f frames/s (%lld frames in %.1f s)\n",
                  static_cast<long long>(s->panel.steps_done), static_cast<long long>(s->panel.n_particles),
                  s->panel.mean_particle_steps_per_s, frames / sec, frames, sec);
      if (profile && frames > 0)
        std::printf("ovallab-gui: scene redraws %lld, %.1f ms each; imgui %.1f ms, swap %.1f ms per frame\n",
                    view.draws(), view.mean_draw_ms(), ui_ms_total / frames, swap_ms_total / frames);
    }
    worker.reset();
  }  // renderer and framebuffers go while the context is current
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return rc;
}
