// One temporary directory per test process, removed when the process ends: ctest runs test
// processes in parallel (and gui_tests beside gui_worker_tsan_test), so fixed names under /tmp
// let one test delete another's files while it still reads them.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace ovallab::test {

struct ProcessScratch {
  std::filesystem::path root = std::filesystem::temp_directory_path() / ("ovallab_test_" + std::to_string(::getpid()));
  ~ProcessScratch() {
    std::error_code ec;
    std::filesystem::remove_all(root, ec);
  }
};

// a fresh path (nothing there yet) inside this process's own directory
inline std::filesystem::path scratch(const std::string& name) {
  static const ProcessScratch dir;
  const std::filesystem::path p = dir.root / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(dir.root);
  return p;
}

}  // namespace ovallab::test
