// The timeline strip under the plots and the keys of the window (panels.h).
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cstdio>

#include "panels.h"

namespace ovallab::gui {

namespace {
using K = Command::Kind;

// the marks a cursor jumps between: the history's exact states, or a replay's snapshots
std::vector<std::int64_t> marks(const TimelineNumbers& t) {
  if (!t.replay) return t.keyframes;
  return std::vector<std::int64_t>(t.snapshots.begin(), t.snapshots.end());
}

// live: the exact state there; replay: the snapshot (the exact state is asked for with E)
void go(Worker& w, const TimelineNumbers& t, std::int64_t step) { w.send(cmd(K::Seek, t.replay ? 0 : 1, step)); }

void step_mark(Worker& w, const TimelineNumbers& t, int direction) {
  const std::vector<std::int64_t> m = marks(t);
  const std::int64_t now = t.seeking_to >= 0 ? t.seeking_to : t.cursor;
  if (direction < 0) {
    auto it = std::lower_bound(m.begin(), m.end(), now);
    go(w, t, it == m.begin() ? t.first : *std::prev(it));
  } else {
    auto it = std::upper_bound(m.begin(), m.end(), now);
    go(w, t, it == m.end() ? t.last : *it);
  }
}

void fork(UiState& ui, Worker& w, const Snapshot& snap) {
  w.send(cmd(K::Fork, 0, 0, std::string(ui.out_dir) + "/fork_" + std::to_string(snap.timeline.cursor)));
}
}  // namespace

void note_rect(UiState& ui, const std::string& name) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  ui.rects[name] = {a.x, a.y, b.x, b.y};
}

float timeline_height() { return 3 * ImGui::GetFrameHeightWithSpacing() + ImGui::GetStyle().WindowPadding.y + 6; }

void draw_timeline(UiState& ui, Worker& worker, const Snapshot& snap) {
  const TimelineNumbers& t = snap.timeline;
  const float pad = 8;
  ImGui::SetCursorPosX(ImGui::GetCursorPosX() + pad);
  ImGui::SetCursorPosY(ImGui::GetCursorPosY() + 4);
  // the slider over the steps the window can show
  std::int64_t lo = t.first, hi = std::max(t.last, t.first);
  if (ui.seek_pending && snap.serial > ui.released_serial && t.seeking_to < 0) ui.seek_pending = false;
  std::int64_t v = ui.dragging || ui.seek_pending ? ui.drag_step : t.seeking_to >= 0 ? t.seeking_to : t.cursor;
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - pad);
  const bool changed = ImGui::SliderScalar("##timeline", ImGuiDataType_S64, &v, &lo, &hi, "step %lld");
  note_rect(ui, "timeline");
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  if (ImGui::IsItemActive()) {
    if (!ui.dragging) worker.send(cmd(K::Pause));
    ui.dragging = true;
    if (changed) {
      ui.drag_step = v;
      worker.send(cmd(K::Seek, 0, v));  // the nearest kept state at once, while dragging
    }
  }
  if (ImGui::IsItemDeactivated() && ui.dragging) {
    ui.dragging = false;
    ui.seek_pending = true;
    ui.released_serial = snap.serial;
    go(worker, t, ui.drag_step);  // on release: the exact step (live)
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(t.replay ? "drag: the nearest snapshot from the run's files; E: the exact state re-stepped to the cursor"
                               : "drag back through the history: on release, the exact state there (re-stepped from the "
                                 "keyframe before it); Play goes on from it");
  // the marks: keyframes (live) or snapshots (replay), and the checkpoint
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float grab = ImGui::GetStyle().GrabMinSize;
  const auto x_of = [&](std::int64_t s) {
    const double f = hi > lo ? double(s - lo) / double(hi - lo) : 0.0;
    return a.x + grab / 2 + float(f) * (b.x - a.x - grab);
  };
  const ImU32 mark = t.replay ? IM_COL32(120, 200, 255, 200) : IM_COL32(255, 210, 90, 160);
  for (std::int64_t s : marks(t)) dl->AddLine(ImVec2(x_of(s), b.y - 5), ImVec2(x_of(s), b.y), mark);
  if (t.checkpoint_step >= 0)
    dl->AddTriangleFilled(ImVec2(x_of(t.checkpoint_step) - 4, b.y), ImVec2(x_of(t.checkpoint_step) + 4, b.y),
                          ImVec2(x_of(t.checkpoint_step), b.y - 7), IM_COL32(120, 255, 140, 230));

  // the buttons
  ImGui::SetCursorPosX(ImGui::GetCursorPosX() + pad);
  if (ImGui::Button("|<")) go(worker, t, t.first);
  ImGui::SameLine();
  if (ImGui::Button(" < ")) step_mark(worker, t, -1);
  ImGui::SameLine();
  if (ImGui::Button(" > ")) step_mark(worker, t, +1);
  ImGui::SameLine();
  if (ImGui::Button(">|")) go(worker, t, t.last);
  if (t.replay) {
    ImGui::SameLine();
    const bool can = !t.exact && t.exact_note.empty() && t.seeking_to < 0;
    if (!can) ImGui::BeginDisabled();
    if (ImGui::Button("Exact state (E)")) worker.send(cmd(K::Seek, 1, t.cursor));
    if (!can) ImGui::EndDisabled();
    note_rect(ui, "exact");
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip("%s", !t.exact_note.empty() ? t.exact_note.c_str()
                                                    : "re-step the run to the cursor from the nearest exact state (a kept "
                                                      "state, the checkpoint, or the scene at step 0)");
  }
  ImGui::SameLine();
  if (ImGui::Button("Branch here (B)")) fork(ui, worker, snap);
  note_rect(ui, "fork");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("a new run directory (in the Output folder) from the state under the cursor, which ovallab run --resume continues");
  ImGui::SameLine();
  if (ImGui::Button(ui.recording ? "Stop recording (R)" : "Record (R)")) ui.want_record = true;
  note_rect(ui, "record");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("the window as it is laid out, a frame every %d steps, into a new movie_<step>.mp4 (ffmpeg)", ui.record_every);
  ImGui::SameLine();
  if (snap.panel.running && t.seeking_to < 0) {
    if (ImGui::Button("Pause")) worker.send(cmd(K::Pause));
  } else if (ImGui::Button(" Play ")) {
    worker.send(cmd(K::Play));
  }
  note_rect(ui, "play2");

  // what the cursor shows
  ImGui::SetCursorPosX(ImGui::GetCursorPosX() + pad);
  char what[160];
  if (t.seeking_to >= 0) std::snprintf(what, sizeof what, "re-stepping to step %lld ...", static_cast<long long>(t.seeking_to));
  else if (t.replay && !t.exact && t.snapshot >= 0) std::snprintf(what, sizeof what, "snapshot at step %lld (its files)", t.snapshot);
  else if (t.replay && !t.exact) std::snprintf(what, sizeof what, "no snapshot: the series only");
  else if (t.replay) std::snprintf(what, sizeof what, "the exact state, re-stepped");
  else std::snprintf(what, sizeof what, t.at_head ? "newest state" : "exact state, %lld steps back",
                     static_cast<long long>(t.last - t.cursor));
  char kept[200];
  std::snprintf(kept, sizeof kept, "  |  kept: %zu states, %.1f of %.0f MB, every %lld steps  |  last seek %lld steps, %.0f ms",
                t.keyframes.size(), double(t.history_bytes) / 1048576.0, t.history_budget_mb,
                static_cast<long long>(t.history_every), static_cast<long long>(t.last_seek_steps), t.last_seek_ms);
  ImGui::TextDisabled("step %lld: %s%s%s", static_cast<long long>(t.cursor), what, kept,
                      t.record_every > 0 ? "  |  recording" : "");
}

void on_key(UiState& ui, Worker& worker, const Snapshot& snap, int key, int mods) {
  const TimelineNumbers& t = snap.timeline;
  const bool ctrl = (mods & GLFW_MOD_CONTROL) != 0;
  switch (key) {
    case GLFW_KEY_SPACE:
      worker.send(cmd(snap.panel.running ? K::Pause : K::Play));
      break;
    case GLFW_KEY_LEFT: step_mark(worker, t, -1); break;
    case GLFW_KEY_RIGHT: step_mark(worker, t, +1); break;
    case GLFW_KEY_HOME: go(worker, t, t.first); break;
    case GLFW_KEY_END: go(worker, t, t.last); break;
    case GLFW_KEY_E:
      if (t.replay) worker.send(cmd(K::Seek, 1, t.cursor));
      break;
    case GLFW_KEY_B: fork(ui, worker, snap); break;
    case GLFW_KEY_R: ui.want_record = true; break;
    case GLFW_KEY_S: ui.want_screenshot = true; break;
    case GLFW_KEY_Q:
      if (ctrl) ui.want_quit = true;
      break;
    default: break;
  }
}

}  // namespace ovallab::gui
