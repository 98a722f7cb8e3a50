#include "panels.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ovallab/protocol/shear_measures.h"

namespace ovallab::gui {

namespace {
using K = Command::Kind;

void row(const char* label, const char* fmt, double v) {
  ImGui::TextUnformatted(label);
  ImGui::SameLine(150);
  ImGui::Text(fmt, v);
}
}  // namespace

void UiState::note(std::string m) {
  // the terminal gets every message too: refusals and saves are read there (and by the tests)
  std::printf("ovallab-gui: %s\n", m.c_str());
  std::fflush(stdout);
  log.push_back(std::move(m));
  while (log.size() > 200) log.pop_front();
}

void collect_messages(UiState& ui, const Snapshot& snap) {
  if (snap.message_count <= ui.messages_seen) return;
  const std::uint64_t fresh = snap.message_count - ui.messages_seen;
  const std::size_t n = snap.messages.size();
  for (std::size_t k = n - std::min<std::size_t>(n, fresh); k < n; ++k) ui.note(snap.messages[k]);
  ui.messages_seen = snap.message_count;
}

void draw_controls(UiState& ui, Worker& worker, const Snapshot& snap) {
  const PanelNumbers& p = snap.panel;
  ImGui::TextWrapped("%s", p.scene_name.c_str());
  // --- run
  if (ImGui::CollapsingHeader("Run", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (p.running) {
      if (ImGui::Button("Pause")) worker.send(cmd(K::Pause));
    } else if (ImGui::Button(" Play ")) {
      worker.send(cmd(K::Play));
    }
    note_rect(ui, "play");
    ImGui::SameLine();
    if (ImGui::Button("Step")) worker.send(cmd(K::Step, 0, ui.step_n));
    ImGui::SameLine();
    ImGui::SetNextItemWidth(110);
    ImGui::InputInt("steps", &ui.step_n, 100, 1000);
    ui.step_n = std::max(1, ui.step_n);
    bool fast = ui.speed == 0;
    if (ImGui::Checkbox("as fast as possible", &fast)) {
      ui.speed = fast ? 0 : 100;
      worker.send(cmd(K::Speed, 0, ui.speed));
    }
    if (!fast) {
      ImGui::SetNextItemWidth(200);
      if (ImGui::SliderInt("steps/frame", &ui.speed, 1, 5000, "%d", ImGuiSliderFlags_Logarithmic))
        worker.send(cmd(K::Speed, 0, ui.speed));
      ImGui::SameLine();
      ImGui::TextDisabled("(%g/s)", ui.speed * Worker::publish_hz);
    }
    ImGui::SetNextItemWidth(200);
    ImGui::SliderFloat("redraws/s", &ui.refresh_hz, 1, 60, "%.0f", ImGuiSliderFlags_Logarithmic);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("while the engine runs: each redraw costs it CPU time on a software GL");
    if (ImGui::Button("Restart")) worker.send(cmd(K::Restart));
    ImGui::SameLine();
    if (ImGui::Button("Reload scene file")) worker.send(cmd(K::Reload));
    // presets: measured settings over the file's own (docs/trade.md)
    static const char* kPresets[] = {"paper", "balanced", "fast"};
    ImGui::SetNextItemWidth(120);
    if (ImGui::BeginCombo("preset", "reload with...")) {
      for (const char* name : kPresets)
        if (ImGui::Selectable(name)) {
          Command c = cmd(K::Reload);
          c.path = name;
          worker.send(c);
        }
      ImGui::EndCombo();
    }
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("paper: 2e-7 strain per step; balanced and fast: fewer shear steps, errors within the seed scatter (docs/trade.md)");
  }
  // --- display
  if (ImGui::CollapsingHeader("Display", ImGuiTreeNodeFlags_DefaultOpen)) {
    render::RenderSettings& s = ui.settings;
    bool ch = false;
    int q = static_cast<int>(s.colour_by);
    ch |= ImGui::Combo("colour by", &q, "normal force sum\0coordination\0angular velocity\0fluctuating speed\0");
    s.colour_by = static_cast<render::ColourQuantity>(q);
    int m = static_cast<int>(s.colour_map);
    ch |= ImGui::Combo("colour map", &m, "viridis\0magma\0cividis\0");
    s.colour_map = static_cast<render::ColourMap>(m);
    ch |= ImGui::Checkbox("auto range (0 .. 98th pct)", &s.auto_range);
    if (!s.auto_range) {
      float r[2] = {float(s.range_min), float(s.range_max)};
      ImGui::SetNextItemWidth(200);
      if (ImGui::InputFloat2("range", r, "%.4g")) {
        s.range_min = r[0];
        s.range_max = std::max(r[1], r[0] + 1e-12f);
        ch = true;
      }
    }
    ch |= ImGui::Checkbox("force chains", &s.draw_chains);
    ImGui::SameLine();
    ch |= ImGui::Checkbox("strong only (fn > <fn>)", &s.strong_chains_only);
    float wpx = float(s.chain_width_px);
    ImGui::SetNextItemWidth(200);
    if (ImGui::SliderFloat("chain width (px)", &wpx, 0.5f, 8.0f, "%.1f")) {
      s.chain_width_px = wpx;
      s.chain_max_width_px = std::max(7.0, 3.5 * wpx);
      ch = true;
    }
    bool by_force = s.chain_colour == render::ChainColour::ByForce;
    if (ImGui::Checkbox("chains coloured by force", &by_force)) {
      s.chain_colour = by_force ? render::ChainColour::ByForce : render::ChainColour::Dark;
      ch = true;
    }
    ch |= ImGui::Checkbox("periodic images", &s.periodic_images);
    bool plots = s.layout == render::Layout::ScenePlots;
    ImGui::SameLine();
    if (ImGui::Checkbox("plots", &plots)) {
      s.layout = plots ? render::Layout::ScenePlots : render::Layout::Scene;
      ch = true;
    }
    ImGui::SameLine();
    ch |= ImGui::Checkbox("roses", &s.roses);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("rose diagrams of the contact normals (count, mean f_n) and the long axes beside the loops");
    ui.settings_changed |= ch;
    ImGui::TextDisabled("wheel: zoom, drag: pan, double-click: reset, click: pick");
  }
  // --- live parameters
  if (ImGui::CollapsingHeader("Parameters", ImGuiTreeNodeFlags_DefaultOpen)) {
    // the live keys of the stage kind under way (or the next one that has some), from the worker
    if (!p.live.empty()) ImGui::TextDisabled("%s, applied between steps:", p.live_kind.c_str());
    for (const auto& l : p.live) {
      // stresses in kPa, the rest in the key's unit
      const bool pa = l.unit == "Pa";
      const double scale = pa ? 1e-3 : 1.0;
      float& v = ui.live[p.live_kind + "." + l.key];
      if (ui.params_from_worker) v = float(l.value * scale);
      const std::string label = l.key + (pa ? " (kPa)" : l.unit.empty() ? "" : " (" + l.unit + ")");
      ImGui::SetNextItemWidth(140);
      if (ImGui::InputFloat(label.c_str(), &v, 0, 0, "%.4g", ImGuiInputTextFlags_EnterReturnsTrue))
        worker.send(cmd(K::SetStageKey, double(v) / scale, 0, l.key));
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", l.doc.c_str());
    }
    ui.params_from_worker = !ImGui::IsAnyItemActive();
    ImGui::TextDisabled("not live (refused, or checked against the critical step):");
    ImGui::SetNextItemWidth(140);
    if (ImGui::InputInt("grain count", &ui.grain_count, 0, 0, ImGuiInputTextFlags_EnterReturnsTrue))
      worker.send(cmd(K::SetGrainCount, ui.grain_count));
    ImGui::SetNextItemWidth(140);
    if (ImGui::InputFloat("kn = kt (N/m)", &ui.kn, 0, 0, "%.3g", ImGuiInputTextFlags_EnterReturnsTrue))
      worker.send(cmd(K::SetStiffness, ui.kn));
    ImGui::SetNextItemWidth(140);
    if (ImGui::InputFloat("dt (s)", &ui.dt, 0, 0, "%.3g", ImGuiInputTextFlags_EnterReturnsTrue))
      worker.send(cmd(K::SetTimeStep, ui.dt));
  }
  // --- history
  if (ImGui::CollapsingHeader("History")) {
    const TimelineNumbers& t = snap.timeline;
    ImGui::SetNextItemWidth(140);
    bool set = ImGui::InputInt("budget (MB)", &ui.history_mb, 64, 256, ImGuiInputTextFlags_EnterReturnsTrue);
    ImGui::SetNextItemWidth(140);
    set |= ImGui::InputInt("keyframe every (steps)", &ui.history_every, 100, 1000, ImGuiInputTextFlags_EnterReturnsTrue);
    ui.history_mb = std::clamp(ui.history_mb, 0, 1 << 20);
    ui.history_every = std::max(1, ui.history_every);
    if (set) worker.send(cmd(K::SetHistory, ui.history_mb, ui.history_every));
    const double per = t.keyframes.empty() ? 0 : double(t.history_bytes) / double(t.keyframes.size());
    ImGui::TextDisabled("%zu exact states, %.1f MB (%.0f bytes a grain each)", t.keyframes.size(), t.history_bytes / 1048576.0,
                        p.n_particles > 0 ? per / double(p.n_particles) : 0.0);
    ImGui::SetNextItemWidth(140);
    ImGui::InputInt("record a frame every (steps)", &ui.record_every, 100, 1000);
    ui.record_every = std::max(1, ui.record_every);
  }
  // --- output
  if (ImGui::CollapsingHeader("Output", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::SetNextItemWidth(240);
    ImGui::InputText("folder", ui.out_dir, sizeof ui.out_dir);
    if (ImGui::Button("Save checkpoint")) worker.send(cmd(K::SaveCheckpoint, 0, 0, std::string(ui.out_dir) + "/checkpoint"));
    ImGui::SameLine();
    if (ImGui::Button("Screenshot")) ui.want_screenshot = true;
    ImGui::SameLine();
    if (ImGui::Button("Figure")) ui.want_figure = true;
    ImGui::SetNextItemWidth(240);
    ImGui::InputText("##open", ui.open_dir, sizeof ui.open_dir);
    ImGui::SameLine();
    if (ImGui::Button("Open checkpoint")) worker.send(cmd(K::OpenCheckpoint, 0, 0, ui.open_dir));
  }
  // --- messages
  if (ImGui::CollapsingHeader("Messages", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::BeginChild("log", ImVec2(0, 120), true);
    for (const auto& m : ui.log) {
      const bool refusal = m.rfind("refused", 0) == 0 || m.rfind("failed", 0) == 0 || m.rfind("engine stopped", 0) == 0;
      if (refusal) ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 110, 90, 255));
      ImGui::TextWrapped("%s", m.c_str());
      if (refusal) ImGui::PopStyleColor();
    }
    if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY() - 4) ImGui::SetScrollHereY(1.0f);
    ImGui::EndChild();
  }
}

void draw_numbers(const Snapshot& snap, double window_fps) {
  const PanelNumbers& p = snap.panel;
  const SeriesRow& r = p.row;
  if (!p.error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "engine stopped: %s", p.error.c_str());
  ImGui::Text("%s%s", p.done ? "done" : p.running ? "running" : "paused",
              p.steps_left > 0 ? "  (stepping)" : "");
  ImGui::Text("stage %d/%d  %s", p.stage_index + 1, p.n_stages, p.stage.c_str());
  if (p.cyclic) ImGui::Text("cycle %d/%d  %s", p.cycle, p.cycles, p.phase.c_str());
  row("step", "%.0f", double(r.step));
  row("time (s)", "%.5f", r.time_s);
  row("eps_1 (%)", "%+.4f", 100 * r.eps_1);
  row("eps_2 (%)", "%+.4f", 100 * r.eps_2);
  row("eps_v (%)", "%+.4f", 100 * r.eps_v);
  row("gamma (%)", "%+.4f", 100 * r.gamma);
  row("p (kPa)", "%.3f", r.p_Pa / 1e3);
  row("q/p", "%+.4f", r.q_over_p);
  row("void ratio e", "%.5f", r.void_ratio);
  row("Z", "%.3f", r.Z);
  row("Z_mech", "%.3f", r.Z_mech);
  row("contacts", "%.0f", double(r.n_contacts));
  row("sliding", "%.0f", double(r.n_sliding));
  row("inertial number", "%.2e", r.inertial_number);
  row("unbalanced", "%.2e", r.unbalanced);
  // the energy budget: the accuracy measure that needs no reference run (docs/trade.md)
  ImGui::Separator();
  ImGui::TextUnformatted("energy residual");
  ImGui::SameLine(150);
  const double res = std::fabs(r.energy_residual);
  ImGui::TextColored(res < 1e-3 ? ImVec4(0.5f, 0.9f, 0.5f, 1) : res < 1e-2 ? ImVec4(1, 0.85f, 0.3f, 1) : ImVec4(1, 0.4f, 0.3f, 1),
                     "%+.2e of the work", r.energy_residual);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("(work - stored - kinetic - dissipated) / energy put in: the accuracy measure that needs no reference run");
  row("  boundary work (J)", "%.4g", r.work_J);
  row("  elastic (J)", "%.4g", r.elastic_J);
  row("  kinetic (J)", "%.4g", r.ke_J);
  row("  friction (J)", "%.4g", r.friction_J);
  row("  damping (J)", "%.4g", r.local_damping_J + r.dashpot_J + r.global_damping_J);
  // the fabric (fabric.h): magnitude and major direction of each anisotropy, live
  ImGui::Separator();
  const auto aniso = [](const char* label, double a, double theta) {
    ImGui::TextUnformatted(label);
    ImGui::SameLine(150);
    ImGui::Text("%.3f at %5.1f deg", a, theta);
  };
  aniso("a_c normals", r.a_c, r.theta_c_deg);
  aniso("a_n normal force", r.a_n, r.theta_n_deg);
  aniso("a_t tangential", r.a_t, r.theta_t_deg);
  aniso("a_l branches", r.a_l, r.theta_l_deg);
  aniso("a_p long axes", r.a_p, r.theta_p_deg);
  aniso("a_c strong", r.a_c_strong, r.theta_c_strong_deg);
  aniso("a_c weak", r.a_c_weak, r.theta_c_weak_deg);
  row("strong contacts", "%.3f", r.strong_fraction);
  row("fabric q/p", "%+.4f", shear_measure_qp_fabric(r));
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("(a_c + a_n + a_t + a_l)_yy / 2: the stress ratio the fabric accounts for, to first order");
  ImGui::Separator();
  row("grains", "%.0f", double(p.n_particles));
  row("particle-steps/s", "%.3g", p.particle_steps_per_s);
  row("  mean", "%.3g", p.mean_particle_steps_per_s);
  ImGui::TextUnformatted("dt / critical");
  ImGui::SameLine(150);
  const double ratio = p.dt_critical_s > 0 ? p.dt_s / p.dt_critical_s : 0;
  ImGui::TextColored(ratio < 0.5 ? ImVec4(0.5f, 0.9f, 0.5f, 1) : ImVec4(1, 0.7f, 0.3f, 1), "%.3g / %.3g s (%.2f)",
                     p.dt_s, p.dt_critical_s, ratio);
  row("threads", "%.0f", double(p.threads));
  row("window fps", "%.1f", window_fps);
}

void draw_grain(const GrainInfo& g) {
  const auto& v = g.grain;
  ImGui::Text("grain %d", g.id);
  ImGui::Text("a = %.3f mm, b = %.3f mm, r_end = %.3f mm, AR = %.3f", v.a * 1e3, v.b * 1e3, v.r_end * 1e3, v.a / v.b);
  ImGui::Text("x = %.2f mm, y = %.2f mm, theta = %.1f deg", v.x * 1e3, v.y * 1e3, v.theta * 180 / M_PI);
  ImGui::Text("omega = %.3g rad/s, contacts %d, sum fn = %.4g N", v.omega_rad_s, v.n_contacts, v.fn_sum_N);
  int shown = 0;
  for (const auto& c : g.contacts) {
    if (++shown > 10) {
      ImGui::TextDisabled("...");
      break;
    }
    ImGui::Text("  with %5d: fn = %9.4g N  ft = %+9.4g N%s", c.i == g.id ? c.j : c.i, c.fn_N, c.ft_N,
                c.sliding ? "  sliding" : "");
  }
}

}  // namespace ovallab::gui
