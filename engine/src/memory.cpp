#include "ovallab/engine/memory.h"

#include <unistd.h>

#include <fstream>
#include <sstream>

#include "ovallab/engine/error.h"

namespace ovallab {

double available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0;
  while (in >> key >> kb) {
    if (key == "MemAvailable:") return kb * 1024.0;
    in.ignore(256, '\n');
  }
  const long pages = sysconf(_SC_AVPHYS_PAGES), size = sysconf(_SC_PAGESIZE);
  return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size) : 0.0;
}

std::string gigabytes(double bytes) {
  std::ostringstream s;
  s.precision(3);
  s << bytes / 1e9 << " GB";
  return s.str();
}

void check_memory(double need_bytes, const std::string& what, const std::string& fix) {
  const double have = available_memory_bytes();
  if (have > 0 && need_bytes > have)
    throw Error(what + ": about " + gigabytes(need_bytes) + " needed; this machine has " + gigabytes(have) + " available: " + fix);
}

}  // namespace ovallab
