#include "ovallab/files/output.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <toml++/toml.h>

#include "ovallab/engine/error.h"
#include "version.h"

namespace ovallab {

const char* ovallab_version() { return "0.2.0"; }
const char* ovallab_commit() { return OVALLAB_GIT_COMMIT; }
const char* ovallab_build_type() {
#ifdef NDEBUG
  return "Release";
#else
  return "Debug";
#endif
}

namespace {

std::string cause() { return std::strerror(errno) + std::string(errno == ENOSPC ? " (the disk is full)" : ""); }

// the whole text, retrying short writes; false with errno set on a failure
bool write_fully(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      if (w == 0) errno = ENOSPC;
      return false;
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

}  // namespace

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw Error("cannot write '" + tmp + "': " + cause());
  const bool ok = write_fully(fd, text.data(), text.size()) && ::fsync(fd) == 0;
  const std::string why = ok ? "" : cause();
  if (::close(fd) != 0 && ok) {
    ::unlink(tmp.c_str());
    throw Error("cannot write '" + tmp + "': " + cause());
  }
  if (!ok) {
    ::unlink(tmp.c_str());  // the previous file, if any, stays as it was
    throw Error("cannot write '" + path + "': " + why + "; the previous version of the file is kept");
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string w = cause();
    ::unlink(tmp.c_str());
    throw Error("cannot rename '" + tmp + "' to '" + path + "': " + w);
  }
}

namespace {
std::string g_command_line;
const auto g_start = std::chrono::system_clock::now();

std::string iso_time(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}
}  // namespace

void set_invocation(int argc, char** argv) {
  g_command_line.clear();
  for (int k = 0; k < argc; ++k) {
    if (k) g_command_line += ' ';
    g_command_line += argv[k];
  }
}

void write_manifest(const std::string& run_dir, const Scene& scene, const Simulation& sim, const RunRecord& record) {
  nlohmann::json j;
  j["program"] = "ovallab";
  j["version"] = ovallab_version();
  j["commit"] = ovallab_commit();
  j["build_type"] = ovallab_build_type();
  j["compiler"] = OVALLAB_COMPILER;
  utsname u{};
  j["host"] = ::uname(&u) == 0 ? std::string(u.nodename) + " (" + u.sysname + " " + u.release + " " + u.machine + ")" : "";
  j["started"] = iso_time(g_start);
  j["command_line"] = g_command_line;
  j["scene_file"] = scene.path;
  j["seed"] = scene.seed;
  // the keys this run changed from its scene file (--set, a sweep point, a GUI edit)
  j["overridden"] = overridden_keys(scene);
  j["grains"] = sim.particles().size();
  j["dt_s"] = sim.dt();
  j["critical_dt_s"] = sim.critical_step().dt_s;
  j["threads"] = sim.threads();
  j["hardware_threads"] = ::sysconf(_SC_NPROCESSORS_ONLN);
  j["run_id"] = record.id;
  j["step"] = sim.step_count();
  nlohmann::json changes = nlohmann::json::array();
  for (const auto& c : record.changes) changes.push_back({{"step", c.step}, {"key", c.key}, {"from", c.from}, {"to", c.to}});
  j["changes"] = changes;
  if (!record.forked_from.empty()) j["forked_from"] = record.forked_from;
  if (record.ended) {
    j["finished"] = record.finished;
    j["ended"] = iso_time(std::chrono::system_clock::now());
    j["steps_this_process"] = record.steps;
    j["wall_time_s"] = record.wall_s;
  }
  // the resolved scene, every default filled in, through toml++'s JSON formatter
  std::ostringstream js;
  js << toml::json_formatter{toml::parse(scene_to_toml(scene))};
  j["scene"] = nlohmann::json::parse(js.str());
  write_file_atomic(run_dir + "/manifest.json", j.dump(2) + "\n");
}

RunRecord read_run_record(const std::string& run_dir, std::int64_t* step) {
  RunRecord r;
  const std::string path = run_dir + "/manifest.json";
  std::ifstream in(path);
  if (!in) return r;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (!j.is_object()) throw Error("not a JSON object");
    r.id = j.value("run_id", std::string());
    if (j.contains("changes"))
      for (const auto& c : j.at("changes"))
        r.changes.push_back({c.at("step").get<std::int64_t>(), c.at("key").get<std::string>(), c.at("from").get<std::string>(),
                             c.at("to").get<std::string>()});
    r.forked_from = j.value("forked_from", std::string());
    r.ended = j.contains("finished");
    r.finished = j.value("finished", false);
    r.steps = j.value("steps_this_process", std::int64_t{0});
    r.wall_s = j.value("wall_time_s", 0.0);
    if (step) *step = j.value("step", std::int64_t{-1});
  } catch (const std::exception& e) {
    throw Error(path + " is damaged (" + e.what() + "); restore it from a copy, or delete it (the run then writes a new "
                "one, without its earlier record)");
  }
  return r;
}

SeriesWriter::SeriesWriter(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | O_TRUNC, 0644);
  if (fd_ < 0) throw Error("cannot open " + path + " for writing: " + cause());
  write_all(series_header() + "\n");
}

SeriesWriter::SeriesWriter(const std::string& path, bool resume, std::int64_t keep_bytes, std::uint32_t keep_crc32)
    : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (resume ? 0 : O_TRUNC), 0644);
  if (fd_ < 0) throw Error("cannot open " + path + " for writing: " + cause());
  if (resume) {
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || st.st_size < keep_bytes) {
      ::close(fd_);
      fd_ = -1;
      throw Error(path + " is shorter than its checkpoint expects (" + std::to_string(keep_bytes) +
                  " bytes): the series before the checkpoint is lost; start the run again");
    }
    truncate(keep_bytes, keep_crc32);  // rows after the checkpoint are taken again
  } else {
    write_all(series_header() + "\n");
  }
}

SeriesWriter::~SeriesWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void SeriesWriter::write_all(const std::string& text) {
  // one write for the whole row: a kill leaves whole rows; a failed or short write is cut back
  if (::lseek(fd_, bytes_, SEEK_SET) < 0 || !write_fully(fd_, text.data(), text.size())) {
    const std::string why = cause();
    if (::ftruncate(fd_, bytes_) != 0) {
      // nothing more to do: the checkpoint names the length that resume cuts back to
    }
    throw Error("cannot write a row to " + path_ + ": " + why +
                ". The series holds every row up to the failed one; free space, then continue with "
                "ovallab run --resume on the run directory (it repairs the series from the last checkpoint)");
  }
  bytes_ += static_cast<std::int64_t>(text.size());
  crc_ = crc32_update(crc_, text);
}

void SeriesWriter::append(const SeriesRow& row) { write_all(series_line(row) + "\n"); }

void SeriesWriter::truncate(std::int64_t bytes, std::uint32_t crc32) {
  if (::ftruncate(fd_, bytes) != 0) throw Error("cannot cut " + path_ + ": " + cause());
  bytes_ = bytes;
  crc_ = crc32;
}

void SeriesWriter::sync() {
  if (::fdatasync(fd_) != 0) throw Error("cannot write " + path_ + " to disk: " + cause());
}

std::string shell_quote(const std::string& word) {
  std::string o = "'";
  for (char c : word) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

RunLock::RunLock(const std::string& dir) {
  const std::string path = dir + "/.lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error("cannot lock the run directory '" + dir + "' (" + path + "): " + cause());
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {};
    const ssize_t r = ::pread(fd_, pid, sizeof pid - 1, 0);
    ::close(fd_);
    fd_ = -1;
    const std::string holder(pid, r > 0 ? static_cast<std::size_t>(r) : 0);
    // this process's own pid: another Run object of this program holds the directory
    if (holder == std::to_string(::getpid()))
      throw Error("another run of this process (pid " + holder + ") is writing to '" + dir +
                  "'; save or write into another directory, or end that run first (nothing was written)");
    throw Error("another ovallab run" + (r > 0 ? " (pid " + holder + ")" : std::string()) + " is writing to '" + dir +
                "'; wait for it to end, or choose another --out (nothing was written)");
  }
  const std::string me = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) == 0 && ::pwrite(fd_, me.data(), me.size(), 0) < 0) {
    // the pid is only for the message above
  }
}

RunLock::~RunLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

}  // namespace ovallab
