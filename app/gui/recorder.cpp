#include "recorder.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

extern char** environ;

namespace ovallab::gui {

namespace fs = std::filesystem;

namespace {
bool exists(const std::string& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0;
}
}  // namespace

std::string free_movie_name(const std::string& dir, std::int64_t step) {
  const std::string stem = dir + "/movie_" + std::to_string(step);
  for (int k = 1;; ++k) {
    std::string p = stem;
    if (k > 1) p += '_' + std::to_string(k);
    p += ".mp4";
    if (!exists(p) && !exists(p + ".part")) return p;
  }
}

Recorder::Recorder(const std::string& path, int width, int height, int fps)
    : path_(path), part_(path + ".part"), in_width_(width), in_height_(height), width_(width & ~1), height_(height & ~1) {
  if (exists(path_)) throw std::runtime_error("'" + path_ + "' exists: a recording goes into a new file (nothing was overwritten)");
  if (exists(part_))
    throw std::runtime_error("'" + part_ + "' exists (an earlier recording cut short?): move it away or record into another file");
  if (width_ < 2 || height_ < 2) throw std::runtime_error("the window is too small to record");
  if (fs::path(path_).has_parent_path()) fs::create_directories(fs::path(path_).parent_path());
  int p[2];
  if (::pipe2(p, O_CLOEXEC) != 0) throw std::runtime_error(std::string("cannot make a pipe for ffmpeg: ") + std::strerror(errno));
  const std::string size = std::to_string(width_) + "x" + std::to_string(height_), rate = std::to_string(fps);
  // -n: never overwrite; -f mp4, since the .part name says nothing of the format
  std::vector<std::string> args = {"ffmpeg", "-hide_banner", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgba",
                                   "-s", size, "-r", rate, "-i", "pipe:0", "-an", "-c:v", "libx264", "-preset", "veryfast",
                                   "-pix_fmt", "yuv420p", "-threads", "1", "-f", "mp4", "-n", part_};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, p[0], 0);  // dup2 clears O_CLOEXEC on the copy
  const int rc = ::posix_spawnp(&pid_, "ffmpeg", &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(p[0]);
  if (rc != 0) {
    ::close(p[1]);
    pid_ = -1;
    throw std::runtime_error(rc == ENOENT ? std::string("ffmpeg is not installed (apt-get install ffmpeg): nothing recorded")
                                          : std::string("cannot start ffmpeg: ") + std::strerror(rc));
  }
  fd_ = p[1];
  writer_ = std::thread([this] { write_loop(); });
}

Recorder::~Recorder() {
  if (finished_) return;
  try {
    finish();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ovallab-gui: %s\n", e.what());
  }
}

std::string Recorder::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

bool Recorder::add(const std::vector<std::uint8_t>& rgba, int width, int height) {
  if (width != in_width_ || height != in_height_) return false;
  std::vector<std::uint8_t> frame(static_cast<std::size_t>(width_) * height_ * 4);
  for (int y = 0; y < height_; ++y)
    std::memcpy(frame.data() + static_cast<std::size_t>(y) * width_ * 4, rgba.data() + static_cast<std::size_t>(y) * width * 4,
                static_cast<std::size_t>(width_) * 4);
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [&] { return queue_.size() < 3 || !error_.empty(); });
  if (!error_.empty()) return false;
  queue_.push_back(std::move(frame));
  ++frames_;
  cv_.notify_all();
  return true;
}

void Recorder::write_loop() {
  for (;;) {
    std::vector<std::uint8_t> frame;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [&] { return !queue_.empty() || closing_; });
      if (queue_.empty()) return;
      frame = std::move(queue_.front());
      queue_.pop_front();
      cv_.notify_all();
    }
    std::size_t done = 0;
    while (done < frame.size()) {
      const ssize_t n = ::write(fd_, frame.data() + done, frame.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        std::lock_guard<std::mutex> lock(mutex_);
        error_ = std::string("ffmpeg stopped reading the frames (") + std::strerror(errno) + "); see its message above";
        queue_.clear();
        cv_.notify_all();
        return;
      }
      done += static_cast<std::size_t>(n);
    }
  }
}

std::int64_t Recorder::finish() {
  if (finished_) return frames_;
  finished_ = true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
    cv_.notify_all();
  }
  writer_.join();
  ::close(fd_);
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && error_.empty();
  if (!ok) {
    ::unlink(part_.c_str());
    throw std::runtime_error("the recording into " + path_ + " failed: " +
                             (error_.empty() ? "ffmpeg exited with status " + std::to_string(WEXITSTATUS(status)) : error_));
  }
  // named only now, and never over a file that appeared meanwhile
  if (::link(part_.c_str(), path_.c_str()) != 0)
    throw std::runtime_error("the movie is finished in " + part_ + " but cannot be named " + path_ + ": " + std::strerror(errno));
  ::unlink(part_.c_str());
  return frames_;
}

}  // namespace ovallab::gui
