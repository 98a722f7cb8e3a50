// ovallab render and ovallab figure: pictures from saved runs, without re-running.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "commands.h"
#include "frames.h"
#include "ovallab/engine/error.h"
#include "ovallab/protocol/scene.h"

namespace ovallab::cli {
namespace {

std::string run_name(const std::string& run_dir) {
  try {
    return load_scene(run_dir + "/scene.toml").name;
  } catch (const Error&) {
    return std::filesystem::path(run_dir).filename().string();
  }
}

// the stage kinds of a run, to keep the shear rows for the figures
std::vector<render::SeriesPoint> shear_points(const std::string& run_dir) {
  const Scene s = load_scene(run_dir + "/scene.toml");
  std::vector<render::SeriesPoint> out;
  for (const auto& p : read_series_csv(run_dir + "/series.csv"))
    if (p.stage < static_cast<int>(s.stages.size()) &&
        s.stages[static_cast<std::size_t>(p.stage)].is<CyclicShearStage>())
      out.push_back(p);
  return out;
}

}  // namespace

int render_snapshots(const std::string& run_dir, const FrameSettings& settings, bool movie) {
  namespace fs = std::filesystem;
  const fs::path snaps = fs::path(run_dir) / "snapshots";
  if (!fs::is_directory(snaps)) throw Error("'" + run_dir + "' has no snapshots/ directory: is it an ovallab run?");
  std::vector<long long> steps;
  for (const auto& d : fs::directory_iterator(snaps))
    if (d.is_directory()) steps.push_back(std::stoll(d.path().filename().string()));
  std::sort(steps.begin(), steps.end());
  FrameSettings s = settings;
  s.width += s.width % 2;  // even sizes for ffmpeg's yuv420p
  s.height += s.height % 2;
  FrameRecorder rec(s);
  const std::string out = run_dir + "/rendered";
  fs::create_directories(out);
  const std::string name = run_name(run_dir);
  int k = 0;
  for (long long step : steps) {
    const auto series = read_series_csv(run_dir + "/series.csv", step);
    char file[64];
    std::snprintf(file, sizeof file, "/frame_%05d.png", k++);
    const int stage = series.empty() ? 0 : series.back().stage;
    rec.record(frame_from_snapshot((snaps / std::to_string(step)).string(), stage_points(series, stage), name), out + file);
  }
  rec.wait();
  std::printf("%d frames (one per snapshot) in %s/frame_%%05d.png\n", k, out.c_str());
  make_movie(out, 4, movie);
  return 0;
}

int figure(const std::vector<std::string>& run_dirs, const std::vector<std::string>& labels, const std::string& out,
           const std::string& kind, int width, int height) {
  std::vector<std::string> names;
  std::vector<std::vector<render::SeriesPoint>> series;
  for (std::size_t k = 0; k < run_dirs.size(); ++k) {
    names.push_back(k < labels.size() ? labels[k] : run_name(run_dirs[k]));
    series.push_back(shear_points(run_dirs[k]));
    if (series.back().empty())
      throw Error("run '" + run_dirs[k] + "' has no cyclic-shear rows in series.csv yet: nothing to plot");
  }
  for (const auto& f : draw_figures(names, series, kind, out, width, height)) std::printf("figure: %s\n", f.c_str());
  return 0;
}

}  // namespace ovallab::cli
