// The ovallab binary as a user runs it, for the door and fuzz tests: its exit code and all it
// printed. OVALLAB_TEST_BIN runs the tests against another binary (e.g. the one before a fix).
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace ovallab::test {

inline std::string bin() {
  const char* other = std::getenv("OVALLAB_TEST_BIN");
  return other ? other : OVALLAB_BIN;
}
inline std::string tiny() { return std::string(OVALLAB_TESTDATA) + "/tiny.toml"; }

// exit code (-1 for a signal, a crash) and everything printed
struct Output {
  int code;
  std::string text;
};
inline Output capture(const std::string& cmd) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::string text;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) text += buf;
  const int rc = pclose(p);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, text};
}

// a word for the shell (as ovallab quotes it)
inline std::string sq(const std::string& w) {
  std::string o = "'";
  for (char c : w) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

}  // namespace ovallab::test
