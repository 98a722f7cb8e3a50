// A sweep file (docs/sweeps.md): a base scene, a grid of its keys, and how to run the points
// here and on Slurm. It is read as a scene is: one table of keys (sweep_keys(), which also
// makes the table of docs/sweeps.md) with types and ranges, read through the scene reader's
// TableReader, so an unknown key, a wrong type or an out-of-range value is refused naming the
// file, the line, the key and the fix. Every grid value is checked against the base scene as an
// override before anything is written, and the names that reach Slurm's command lines
// (partition, account) are refused unless they are plain names.
#pragma once

#include <string>
#include <vector>

#include "ovallab/protocol/schema.h"

namespace ovallab {

struct SweepAxis {
  std::string key;                  // a scene key as --set names it
  std::vector<std::string> values;  // TOML literals
};

struct SweepSpec {
  std::string path;                 // the sweep file
  std::string base;                 // the base scene (absolute)
  std::vector<SweepAxis> grid;      // in file order, the first key slowest
  int threads = 1;                  // engine threads per point
  int jobs = 0;                     // points at a time locally (0: the machine's cores)
  std::string partition = "debug";  // Slurm
  std::string account;
  double time_factor = 2.0;         // Slurm time limit over ovallab info's estimate
};

struct SweepPoint {
  std::string id;                   // p000, p001, ...
  std::vector<std::string> values;  // one per grid key
};

// one key of a sweep file, for the reader and the docs
struct SweepKey {
  std::string table, name;          // table "" is the top level
  schema::Type type;
  double lo = 0, hi = 0;            // Number, Integer
  std::string fallback;             // the default as TOML, "" for a required key
  std::string doc;
};
const std::vector<SweepKey>& sweep_keys();
std::string sweep_keys_markdown();  // the table of docs/sweeps.md

// Reads and checks a sweep file. Throws ovallab::Error with "file:line: ..." messages.
SweepSpec read_sweep_file(const std::string& path);
// the grid's points, first key slowest, with their ids
std::vector<SweepPoint> sweep_points(const SweepSpec& sweep);
// a point's scene overrides (its grid values and the thread count)
std::vector<std::string> sweep_overrides(const SweepSpec& sweep, const SweepPoint& point);
// an id sweep_points makes: p and three or more digits
bool is_point_id(const std::string& id);

}  // namespace ovallab
