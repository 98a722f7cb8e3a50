// Files for the tests: read and written whole, scratch directories made (on scratch.h's
// directory of this process's own), and the message of an error.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "scratch.h"

namespace ovallab::test {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void spit(const std::filesystem::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// an empty directory of this process's own (scratch() gives the path only)
inline std::filesystem::path scratch_dir(const std::string& prefix, const std::string& name) {
  const auto d = scratch(prefix + "_" + name);
  std::filesystem::create_directories(d);
  return d;
}

// the message of the error f throws ("" when it throws none); E is the error type looked for
template <class E = std::runtime_error>
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

}  // namespace ovallab::test
