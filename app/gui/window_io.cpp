#include "window_io.h"

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "replay.h"

namespace ovallab::gui {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

bool on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string d;
  while (std::getline(dirs, d, ':'))
    if (!d.empty() && ::access((d + "/" + name).c_str(), X_OK) == 0) return true;
  return false;
}

std::string check_window_size(GLFWwindow* window) {
  using GetInt = void (*)(unsigned, int*);
  const auto get = reinterpret_cast<GetInt>(glfwGetProcAddress("glGetIntegerv"));
  if (!get) return "";
  int tex = 0, vp[2] = {0, 0};
  get(0x0D33, &tex);  // GL_MAX_TEXTURE_SIZE: the scene view draws into a texture of the window's size
  get(0x0D3A, vp);    // GL_MAX_VIEWPORT_DIMS
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window, &fw, &fh);
  const int w_max = std::min(tex, vp[0]), h_max = std::min(tex, vp[1]);
  if (fw <= 0 || fh <= 0) return "the window has no framebuffer (the display refused its size)";
  if (fw > w_max || fh > h_max)
    return "its framebuffer (" + std::to_string(fw) + " x " + std::to_string(fh) + " pixels) is larger than this OpenGL draws (" +
           std::to_string(w_max) + " x " + std::to_string(h_max) + "); give a smaller --size";
  return "";
}

namespace {

void save_screenshot(render::Renderer& r, GLFWwindow* w, const std::string& path, UiState& ui) {
  int fw, fh;
  glfwGetFramebufferSize(w, &fw, &fh);
  if (fs::path(path).has_parent_path()) fs::create_directories(fs::path(path).parent_path());
  write_window_png(r, fw, fh, path);
  ui.note("screenshot " + path);
}

void save_figure(render::Renderer& r, const render::Frame& f, const std::string& path, UiState& ui) {
  if (fs::path(path).has_parent_path()) fs::create_directories(fs::path(path).parent_path());
  Offscreen target;  // the figure at report size, independent of the window
  const int w = 1600, h = 1200;
  target.bind(w, h);
  // the stage kind's own plots, or the paper's four. PNG through the GL renderer; the vector
  // formats (PDF, SVG) are to come from ovallab figure's cairo drawing: a figure_formats
  // choice here would hand f.series / f.panels to that writer instead of render::write_png
  if (!f.panels.empty()) r.draw_chart(f.panels, 2, w, h);
  else r.draw_figure({render::RunSeries{f.title, f.series}}, render::FigureKind::AllFour, w, h);
  render::write_png(path, w, h, r.read_pixels(w, h));
  Offscreen::bind_window();
  ui.note("figure " + path);
}

}  // namespace

WindowLoop::WindowLoop(GLFWwindow* window, render::Renderer& renderer, const Options& options, float ui_scale)
    : window_(window), renderer_(renderer), options_(options), ui_scale_(ui_scale) {
  ui_.settings.layout = render::Layout::ScenePlots;
  ui_.refresh_hz = float(options.refresh_hz);
  ui_.history_mb = static_cast<int>(options.history_mb);
  ui_.history_every = static_cast<int>(std::min<std::int64_t>(options.history_every, 1 << 30));
  ui_.record_every = static_cast<int>(std::min<std::int64_t>(options.record_every, 1 << 30));
  test_hooks_ = std::getenv("OVALLAB_GUI_TEST") != nullptr;
}

WindowLoop::~WindowLoop() {
  if (recorder_) stop_recording("the window closed");
  if (worker_) worker_->stop();
}

void WindowLoop::adopt(std::unique_ptr<Worker> worker) { worker_ = std::move(worker); }

void WindowLoop::open_scene(const std::string& path) {
  try {
    worker_.reset();  // joins the previous run first
    Options o = options_;
    WorkerSettings w;
    w.play = !options_.paused;
    w.history_mb = static_cast<double>(options_.history_mb);
    w.history_every = options_.history_every;
    worker_ = std::make_unique<Worker>(Start::scene(path), w);
    ui_ = UiState{};
    ui_.settings.layout = render::Layout::ScenePlots;
    ui_.refresh_hz = float(options_.refresh_hz);
    view_.reset_zoom();
    load_error_.clear();
  } catch (const std::exception& e) {
    load_error_ = e.what();
    std::fprintf(stderr, "ovallab-gui: %s\n", e.what());
  }
}

bool WindowLoop::writable(const std::string& path) {
  if (options_.replay_dir.empty()) return true;
  const std::string dir = fs::weakly_canonical(fs::absolute(options_.replay_dir)).string();
  const std::string p = fs::weakly_canonical(fs::absolute(path)).string();
  if (p.rfind(dir + "/", 0) != 0 && p != dir) return true;
  ui_.note("refused: " + path + " lies inside the replayed run " + options_.replay_dir + ", which is never written");
  return false;
}

void WindowLoop::start_recording(const std::string& path) {
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  recorder_ = std::make_unique<Recorder>(path, fw, fh, static_cast<int>(options_.record_fps));
  ui_.recording = true;
  ui_.recording_path = path;
  ui_.note("recording " + path + " (" + std::to_string(recorder_->width()) + " x " + std::to_string(recorder_->height()) +
           ", a frame every " + std::to_string(ui_.record_every) + " steps, " + std::to_string(options_.record_fps) + " frames/s)");
  if (worker_) worker_->send({Command::Kind::RecordEvery, 0, ui_.record_every, {}});
}

void WindowLoop::stop_recording(const std::string& why) {
  if (!recorder_) return;
  if (worker_) worker_->send({Command::Kind::RecordEvery, 0, 0, {}});
  try {
    const std::int64_t n = recorder_->finish();
    ui_.note("recorded " + std::to_string(n) + " frames (" + std::to_string(recorder_->width()) + " x " +
             std::to_string(recorder_->height()) + ") to " + recorder_->path() + (why.empty() ? "" : " (" + why + ")"));
  } catch (const std::exception& e) {
    ui_.note(std::string("failed: ") + e.what());
    rc_ = rc_ ? rc_ : 1;
  }
  recorder_.reset();
  ui_.recording = false;
}

void WindowLoop::toggle_recording(const Snapshot& snap) {
  if (recorder_) {
    stop_recording("");
    return;
  }
  const std::string path = free_movie_name(ui_.out_dir, snap.timeline.cursor);
  if (!writable(path)) return;
  try {
    start_recording(path);
  } catch (const std::exception& e) {
    ui_.note(std::string("failed: ") + e.what());
  }
}

void WindowLoop::report_rects() {
  int wx = 0, wy = 0;
  glfwGetWindowPos(window_, &wx, &wy);
  ui_.rects["cell"] = view_.cell_on_screen();
  for (const auto& [name, r] : ui_.rects) {
    const std::array<float, 4> s{r[0] + wx, r[1] + wy, r[2] + wx, r[3] + wy};
    auto& last = rects_printed_[name];
    if (last == s) continue;
    last = s;
    std::printf("ovallab-gui: rect %s %.0f %.0f %.0f %.0f\n", name.c_str(), s[0], s[1], s[2], s[3]);
  }
  std::fflush(stdout);
}

void WindowLoop::draw_panels(const Snapshot& snap, double fps) {
  ImGuiIO& io = ImGui::GetIO();
  const ImVec2 disp = io.DisplaySize;
  const float left_w = std::min(430.0f * ui_scale_, disp.x * 0.4f);
  const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;
  collect_messages(ui_, snap);
  const float numbers_h = std::min(470.0f * ui_scale_, disp.y * 0.5f);
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(left_w, disp.y - numbers_h));
  ImGui::Begin("Controls", nullptr, fixed);
  draw_controls(ui_, *worker_, snap);
  if (const auto& g = view_.picked()) {
    if (ImGui::CollapsingHeader("Picked grain", ImGuiTreeNodeFlags_DefaultOpen)) draw_grain(*g);
  }
  ImGui::End();
  ImGui::SetNextWindowPos(ImVec2(0, disp.y - numbers_h));
  ImGui::SetNextWindowSize(ImVec2(left_w, numbers_h));
  ImGui::Begin("State", nullptr, fixed);
  draw_numbers(snap, fps);
  ImGui::End();
  ImGui::SetNextWindowPos(ImVec2(left_w, 0));
  ImGui::SetNextWindowSize(ImVec2(disp.x - left_w, disp.y));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::Begin("Scene", nullptr,
               fixed | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse | ImGuiWindowFlags_NoBackground);
  view_.show(renderer_, *snap.frame, snap.serial, ui_.settings, ui_.settings_changed, io.DisplayFramebufferScale.x,
             timeline_height());
  if (const auto& g = view_.hovered()) {
    ImGui::BeginTooltip();
    draw_grain(*g);
    ImGui::EndTooltip();
  }
  draw_timeline(ui_, *worker_, snap);
  ImGui::End();
  ImGui::PopStyleVar();
  ui_.settings_changed = false;
  // a click that picked a grain, in the log (and on stdout)
  if (view_.picks() != picks_seen_) {
    picks_seen_ = view_.picks();
    const auto at = view_.picked_at();
    char m[200];
    if (const auto& g = view_.picked())
      std::snprintf(m, sizeof m, "picked grain %d at (%.3f, %.3f) mm, a = %.3f mm (clicked at (%.3f, %.3f) mm)", g->id,
                    g->grain.x * 1e3, g->grain.y * 1e3, g->grain.a * 1e3, at[0] * 1e3, at[1] * 1e3);
    else
      std::snprintf(m, sizeof m, "picked no grain (clicked at (%.3f, %.3f) mm)", at[0] * 1e3, at[1] * 1e3);
    ui_.note(m);
  }
}

void WindowLoop::after_render(const Snapshot* snap, bool fresh) {
  // requests that need the finished picture, before the swap
  try {
    const std::string out = ui_.out_dir;
    const long long step = snap ? snap->timeline.cursor : 0;
    const std::string shot = out + "/screenshot_" + std::to_string(step) + ".png";
    const std::string fig = out + "/figure_" + std::to_string(step) + ".png";
    if (ui_.want_screenshot && writable(shot)) save_screenshot(renderer_, window_, shot, ui_);
    if (ui_.want_figure && snap && writable(fig)) save_figure(renderer_, *snap->frame, fig, ui_);
  } catch (const std::exception& e) {
    ui_.note(std::string("failed: ") + e.what());
  }
  ui_.want_screenshot = ui_.want_figure = false;
  // a frame of the fixed step, the whole window as it is laid out
  if (recorder_ && snap && fresh && snap->record_frame) {
    int fw, fh;
    glfwGetFramebufferSize(window_, &fw, &fh);
    Offscreen::bind_window();
    if (!recorder_->add(renderer_.read_pixels(fw, fh), fw, fh))
      stop_recording(recorder_->error().empty() ? "the window was resized: a movie keeps one size" : recorder_->error());
  }
}

int WindowLoop::run(std::vector<std::pair<int, int>>& keys, const Clock::time_point& last_input,
                    std::atomic<bool>& close_requested) {
  ImGuiIO& io = ImGui::GetIO();
  const bool automated = options_.automated();
  std::uint64_t drawn_serial = 0;
  int frames_after_target = 0;  // automation: frames drawn showing the requested step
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
  // to window_share (--window-share) of the wall time, and the engine keeps the rest
  const double window_share = options_.window_share;
  double frame_s = 0;
  if (automated && !worker_) rc_ = 1;
  // automation and --after-steps: that many steps, then paused (after a --record began, so
  // that its first frame is the first state)
  if (worker_ && options_.after_steps > 0) worker_->send({Command::Kind::Step, 0, options_.after_steps, {}});
  while (rc_ == 0 && !glfwWindowShouldClose(window_)) {
    if (close_requested) glfwSetWindowShouldClose(window_, GLFW_TRUE);
    const bool active = Clock::now() - last_input < std::chrono::milliseconds(400);
    // A new snapshot is drawn at most refresh_hz times a second unless the user is busy with the
    // window (then up to 60), or a frame of a recording waits: on a software GL every frame
    // costs the engine a share of the cores.
    const auto since = Clock::now() - last_frame;
    const bool busy = active || ui_.settings_changed || !keys.empty();
    const bool record_due = recorder_ && worker_ && worker_->record_frame_waiting();
    const auto min_gap = std::chrono::duration<double>(
        busy ? 1.0 / 60 : std::max(1.0 / std::max(0.1f, ui_.refresh_hz), frame_s / window_share));
    const bool settling = automated && frames_after_target > 0;  // frames around the final snapshot
    if (!record_due && since < min_gap && !(settling && since >= std::chrono::milliseconds(16))) {
      glfwWaitEventsTimeout(recorder_ ? 0.002 : 0.01);  // wake on input, or soon for the next snapshot
      continue;
    }
    // taken only when it may be drawn: the worker builds the next snapshot after this one is taken
    std::shared_ptr<const Snapshot> snap = worker_ ? worker_->latest() : nullptr;
    const bool fresh = snap && snap->serial != drawn_serial;
    // the title says which run this is: the scene's name and what was changed from its file
    if (snap && snap->panel.scene_name != window_title) {
      window_title = snap->panel.scene_name;
      glfwSetWindowTitle(window_, ("ovallab: " + window_title).c_str());
    }
    if (!(fresh || busy || settling)) {
      glfwWaitEventsTimeout(0.01);
      continue;
    }
    last_frame = Clock::now();
    glfwPollEvents();
    // the keys of the window, unless ImGui is taking text
    if (snap && !io.WantTextInput)
      for (const auto& [key, mods] : keys) on_key(ui_, *worker_, *snap, key, mods);
    keys.clear();
    if (ui_.want_quit) glfwSetWindowShouldClose(window_, GLFW_TRUE);
    if (ui_.want_record && snap) toggle_recording(*snap);
    ui_.want_record = false;

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    if (!worker_) {
      const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;
      ImGui::SetNextWindowPos(ImVec2(0, 0));
      ImGui::SetNextWindowSize(io.DisplaySize);
      ImGui::Begin("ovallab: choose a scene", nullptr, fixed);
      ImGui::Text("scenes in %s:", (assets / "scenes").string().c_str());
      for (const auto& s : scenes)
        if (ImGui::Button(s.filename().string().c_str())) open_scene(s.string());
      if (scenes.empty()) ImGui::Text("none found; start as ovallab-gui SCENE.toml");
      if (!load_error_.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", load_error_.c_str());
      ImGui::End();
    } else {
      draw_panels(*snap, fps);
      drawn_serial = snap->serial;
    }
    ImGui::Render();
    int fw, fh;
    glfwGetFramebufferSize(window_, &fw, &fh);
    clear_window(0.1f, 0.1f, 0.1f);
    if (worker_) view_.blit_to_window(fh);
    const auto t_ui = Clock::now();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (profile) {
      renderer_.finish();
      ui_ms_total += std::chrono::duration<double, std::milli>(Clock::now() - t_ui).count();
    }
    after_render(snap.get(), fresh);
    if (test_hooks_) report_rects();
    if (automated && snap) {
      const auto& p = snap->panel;
      const bool reached = (p.row.step >= options_.after_steps || p.done || !p.error.empty() || snap->timeline.replay) &&
                           !p.running && !worker_->record_frame_waiting();
      frames_after_target = reached ? frames_after_target + 1 : 0;
      // a few frames, so ImGui's windows have settled around the final snapshot
      if (frames_after_target >= 3) {
        if (!options_.screenshot.empty()) {
          try {
            save_screenshot(renderer_, window_, options_.screenshot, ui_);
          } catch (const std::exception& e) {
            std::fprintf(stderr, "ovallab-gui: %s\n", e.what());
            rc_ = 1;
          }
        }
        if (!p.error.empty()) {
          std::fprintf(stderr, "ovallab-gui: engine stopped: %s\n", p.error.c_str());
          rc_ = 1;
        }
        if (options_.quit) glfwSetWindowShouldClose(window_, GLFW_TRUE);
      }
    }
    const auto t_swap = Clock::now();
    glfwSwapBuffers(window_);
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
  // closing while running: the movie is finished, the worker applies what is queued and joins
  if (recorder_) stop_recording("the window closed");
  if (worker_) {
    worker_->stop();
    const auto s = worker_->latest();
    const double sec = std::chrono::duration<double>(Clock::now() - t_start).count();
    std::printf("ovallab-gui: %lld steps of %lld grains, engine %.3g particle-steps/s (mean while running); "
                "window %.1f frames/s (%lld frames in %.1f s)\n",
                static_cast<long long>(s->panel.steps_done), static_cast<long long>(s->panel.n_particles),
                s->panel.mean_particle_steps_per_s, frames / sec, frames, sec);
    if (profile && frames > 0)
      std::printf("ovallab-gui: scene redraws %lld, %.1f ms each; imgui %.1f ms, swap %.1f ms per frame\n", view_.draws(),
                  view_.mean_draw_ms(), ui_ms_total / frames, swap_ms_total / frames);
  }
  worker_.reset();
  return rc_;
}

}  // namespace ovallab::gui
