// The window's movie: each recorded frame (the whole window, its current layout) is piped as
// raw RGBA to Debian's ffmpeg, spawned with an argv (never a shell string), which encodes
// H.264 into FILE.mp4. The movie is written as FILE.mp4.part and named FILE.mp4 only when
// ffmpeg has finished it, so neither an existing file nor a half-written movie is ever
// mistaken for the result. A writer thread feeds the pipe, so the window does not wait on the
// encoder unless three frames are already queued.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <sys/types.h>
#include <thread>
#include <vector>

namespace ovallab::gui {

class Recorder {
 public:
  // Starts ffmpeg for frames of width x height (cropped to even sides, as yuv420p needs) at
  // fps. Throws std::runtime_error naming the cause and the fix: a path that exists (or its
  // .part), no ffmpeg on the PATH, a pipe that cannot be made.
  Recorder(const std::string& path, int width, int height, int fps);
  ~Recorder();  // finishes the movie if finish() was not called (errors are printed)
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // a frame of the window, top row first, 4 bytes a pixel; false when its size is not the
  // movie's (the window was resized) or the encoder has failed (error() says why)
  bool add(const std::vector<std::uint8_t>& rgba, int width, int height);
  // closes the pipe, waits for ffmpeg and names the movie; the frames written. Throws
  // std::runtime_error when ffmpeg failed (the .part file is then removed)
  std::int64_t finish();

  const std::string& path() const { return path_; }
  int width() const { return width_; }
  int height() const { return height_; }
  std::int64_t frames() const { return frames_; }
  std::string error() const;

 private:
  void write_loop();
  std::string path_, part_;
  int in_width_ = 0, in_height_ = 0, width_ = 0, height_ = 0;
  int fd_ = -1;  // the pipe's write end
  pid_t pid_ = -1;
  bool finished_ = false;
  std::int64_t frames_ = 0;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::vector<std::uint8_t>> queue_;  // cropped frames waiting for the pipe
  bool closing_ = false;
  std::string error_;
  std::thread writer_;
};

// the first free name dir/movie_<step>.mp4, dir/movie_<step>_2.mp4, ... (the Record button)
std::string free_movie_name(const std::string& dir, std::int64_t step);

}  // namespace ovallab::gui
