// A private X server (Xvfb, a free display picked by -displayfd) and the window driven in it
// with synthetic input from xdotool (XTEST: real pointer and key events, as a user's).
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <regex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "process.h"

namespace ovallab::test {

// the first directory of PATH that holds an executable of this name, or ""
inline std::string which(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin", d;
  for (std::size_t k = 0; k <= dirs.size(); ++k) {
    if (k == dirs.size() || dirs[k] == ':') {
      if (!d.empty() && ::access((d + "/" + name).c_str(), X_OK) == 0) return d + "/" + name;
      d.clear();
    } else {
      d += dirs[k];
    }
  }
  return "";
}

class XServer {
 public:
  XServer() {
    int p[2];
    if (::pipe(p) != 0) throw std::runtime_error("pipe");
    std::vector<std::string> args{"Xvfb", "-displayfd", std::to_string(p[1]), "-screen", "0", "1600x900x24", "-nolisten", "tcp"};
    std::vector<char*> a;
    for (auto& s : args) a.push_back(s.data());
    a.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addclose(&fa, p[0]);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    const int rc = posix_spawnp(&pid_, "Xvfb", &fa, nullptr, a.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    ::close(p[1]);
    if (rc != 0) {
      ::close(p[0]);
      throw std::runtime_error("cannot start Xvfb");
    }
    // the display number, written once the server listens
    pollfd pf{p[0], POLLIN, 0};
    std::string number;
    while (::poll(&pf, 1, 10000) > 0) {
      char c;
      if (::read(p[0], &c, 1) != 1 || c == '\n') break;
      number += c;
    }
    ::close(p[0]);
    if (number.empty()) throw std::runtime_error("Xvfb gave no display");
    display_ = ":" + number;
  }
  ~XServer() {
    ::kill(pid_, SIGTERM);
    ::waitpid(pid_, nullptr, 0);
  }
  const std::string& display() const { return display_; }
  std::vector<std::string> env() const { return {"DISPLAY=" + display_}; }

  // xdotool with these arguments in this display; false when it failed
  bool xdotool(const std::vector<std::string>& args, const std::string& log) const {
    std::vector<std::string> argv{"xdotool"};
    argv.insert(argv.end(), args.begin(), args.end());
    return run_program(argv, log, 30, env()).code == 0;
  }

 private:
  pid_t pid_ = -1;
  std::string display_;
};

// the last "rect NAME x0 y0 x1 y1" the window printed (OVALLAB_GUI_TEST), in screen pixels
inline std::array<int, 4> window_rect(const std::string& output, const std::string& name) {
  const std::regex re("ovallab-gui: rect " + name + " (-?[0-9]+) (-?[0-9]+) (-?[0-9]+) (-?[0-9]+)");
  std::array<int, 4> r{-1, -1, -1, -1};
  for (auto it = std::sregex_iterator(output.begin(), output.end(), re); it != std::sregex_iterator(); ++it)
    for (int k = 0; k < 4; ++k) r[static_cast<std::size_t>(k)] = std::stoi((*it)[k + 1].str());
  return r;
}

// the first number after the last occurrence of `prefix` (-1 when none)
inline long long number_after(const std::string& output, const std::string& prefix) {
  const auto at = output.rfind(prefix);
  if (at == std::string::npos) return -1;
  return std::atoll(output.c_str() + at + prefix.size());
}

}  // namespace ovallab::test
