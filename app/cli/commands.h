// The ovallab subcommands; each returns the process exit code.
#pragma once

#include <string>
#include <vector>

namespace ovallab::cli {

struct RunOptions {
  std::string scene_path;  // empty with resume
  std::string out_dir;
  bool resume = false;
  int threads = 0;          // 0: the scene's
  bool frames = true;       // render frames when the scene asks for them
  bool figures = true;
  bool quiet = false;
  long long stop_after = -1;  // stop (with a checkpoint) after this many steps, for tests
  int stages = -1;            // stop (with a checkpoint) when this many stages are done
};

int run(const RunOptions& o);
int info(const std::string& scene_path);
int bench(const std::string& scene_path, int steps, int repeats);
int render_snapshots(const std::string& run_dir, const std::string& layout, const std::string& colour,
                     int width, int height, bool strong_only, bool images);
int figure(const std::vector<std::string>& run_dirs, const std::vector<std::string>& labels,
           const std::string& out, const std::string& kind, int width, int height);

}  // namespace ovallab::cli
