// What the worker tests share: a command in one line, and polling the published snapshots.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "worker.h"

namespace ovallab::gui::test {

inline Command cmd(Command::Kind k, double value = 0, std::int64_t count = 0, std::string path = {}) {
  return Command{k, value, count, std::move(path)};
}

// polls the published snapshots until pred holds; the latest snapshot either way
inline std::shared_ptr<const Snapshot> wait_for(const Worker& w, const std::function<bool(const Snapshot&)>& pred,
                                                std::chrono::milliseconds timeout = std::chrono::seconds(60)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  auto s = w.latest();
  while (!pred(*s) && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    s = w.latest();
  }
  return s;
}

}  // namespace ovallab::gui::test
