// Errors the user can act on: each message names the cause and the fix.
#pragma once

#include <stdexcept>
#include <string>

namespace ovallab {

// A user-facing error (bad scene, unstable time step, blow-up during a run). The CLI prints
// what() and exits non-zero; nothing already written is removed.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ovallab
