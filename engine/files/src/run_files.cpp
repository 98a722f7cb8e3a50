#include "ovallab/files/run_files.h"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "ovallab/engine/error.h"
#include "ovallab/files/output.h"
#include "ovallab/protocol/protocol.h"

namespace ovallab {

int first_shear_stage(const Scene& scene) {
  for (std::size_t k = 0; k < scene.stages.size(); ++k)
    if (scene.stages[k].traits().paper_figures) return static_cast<int>(k);
  return -1;
}

std::vector<long long> snapshot_steps(const std::string& run_dir) {
  namespace fs = std::filesystem;
  std::vector<long long> steps;
  if (!fs::is_directory(run_dir + "/snapshots")) return steps;
  for (const auto& e : fs::directory_iterator(run_dir + "/snapshots")) {
    const std::string n = e.path().filename().string();
    if (!e.is_directory() || n.empty() || n.find_first_not_of("0123456789") != std::string::npos) continue;
    long long step = 0;
    const auto res = std::from_chars(n.data(), n.data() + n.size(), step);
    if (res.ec != std::errc() || res.ptr != n.data() + n.size())
      throw Error("'" + e.path().string() + "' is no snapshot ovallab writes: its name is no step (past 64 bits); move it away");
    steps.push_back(step);
  }
  std::sort(steps.begin(), steps.end());
  return steps;
}

RunFiles read_run_files(const std::string& dir) {
  if (!std::filesystem::is_directory(dir)) throw Error("'" + dir + "' is not a run directory (no such directory)");
  if (!std::filesystem::exists(dir + "/scene.toml"))
    throw Error("'" + dir + "' is not a run directory: scene.toml is missing (made by ovallab run)");
  RunFiles r;
  r.dir = dir;
  r.scene = load_scene(dir + "/scene.toml");
  SeriesCheck check;
  check.scene = &r.scene;
  const SeriesFile f = read_series(dir + "/series.csv", check);
  r.series = f.rows;
  std::int64_t step = -1;
  const RunRecord rec = read_run_record(dir, &step);
  const auto where = [&] {
    if (r.series.empty()) return std::string("its series holds no row yet");
    const SeriesRow& s = r.series.back();
    std::string w = "its series ends at step " + std::to_string(s.step) + ", stage " + std::to_string(s.stage + 1) + " of " +
                    std::to_string(r.scene.stages.size());
    if (!s.phase.empty()) w += ", cycle " + std::to_string(s.cycle) + " " + s.phase;
    return w;
  };
  if (f.cut)
    r.incomplete = "series.csv ends with a partial row (line " + std::to_string(f.cut_line) +
                   ": a run still writing it, or a file cut short); " + where();
  else if (!std::filesystem::exists(dir + "/manifest.json"))
    r.incomplete = "it has no manifest.json; " + where();
  else if (!rec.ended || !rec.finished)
    r.incomplete = "it has not finished (running, or stopped: ovallab run --resume " + dir + " continues it); " + where();
  else if (r.series.empty() || r.series.back().step != step)
    r.incomplete = "its manifest says it finished at step " + std::to_string(step) + ", but " + where() + " (series.csv cut short?)";
  r.complete = r.incomplete.empty();
  return r;
}

std::vector<StageResults> stage_results_of(const Scene& scene, const std::vector<SeriesRow>& series) {
  std::vector<StageResults> out;
  for (std::size_t k = 0; k < scene.stages.size(); ++k) {
    const int stage = static_cast<int>(k);
    StageResults r{stage, scene.stages[k].type(), stage_results(scene, stage, rows_of_stage(series, stage))};
    if (!r.values.empty()) out.push_back(std::move(r));
  }
  return out;
}

void write_results(const std::string& run_dir, const std::vector<StageResults>& results) {
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& r : results) {
    nlohmann::json j;
    j["stage"] = r.stage + 1;  // as stage.N in --set
    j["type"] = r.type;
    for (const auto& [name, value] : r.values) j[name] = value;
    stages.push_back(j);
  }
  nlohmann::json j;
  j["stages"] = stages;
  write_file_atomic(run_dir + "/result.json", j.dump(2) + "\n");
}

std::vector<StageResults> read_results(const std::string& run_dir) {
  const std::string path = run_dir + "/result.json";
  std::vector<StageResults> out;
  std::ifstream in(path);
  if (!in) return out;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    for (const auto& s : j.at("stages")) {
      StageResults r;
      r.stage = s.at("stage").get<int>() - 1;
      r.type = s.at("type").get<std::string>();
      for (const auto& [name, value] : s.items())
        if (name != "stage" && name != "type") r.values.emplace_back(name, value.get<double>());
      out.push_back(std::move(r));
    }
  } catch (const std::exception& e) {
    throw Error(path + " is damaged (" + e.what() + "): delete it; the results are made from series.csv, which the sweep's summary reads without it");
  }
  return out;
}

}  // namespace ovallab
