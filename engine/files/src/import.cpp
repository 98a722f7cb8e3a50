#include "ovallab/files/import.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "ovallab/engine/error.h"
#include "ovallab/protocol/scene.h"

namespace ovallab {
namespace {

const char* kColumns[] = {"id", "x", "y", "theta", "a", "b", "r_end"};
const char* kRows = "rows are id, x, y, theta, a, b[, r_end] in SI units";

// the cells of a line as numbers; false at the first cell that is not a finite number
bool numbers(const std::string& line, std::vector<double>& v, std::string& bad, std::size_t& bad_column) {
  v.clear();
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    const std::size_t first = cell.find_first_not_of(" \t\r");
    const std::size_t last = cell.find_last_not_of(" \t\r");
    const std::string c = first == std::string::npos ? "" : cell.substr(first, last - first + 1);
    char* end = nullptr;
    const double x = std::strtod(c.c_str(), &end);
    if (c.empty() || *end != '\0' || !std::isfinite(x)) {
      bad = c;
      bad_column = v.size();
      return false;
    }
    v.push_back(x);
  }
  if (!line.empty() && line.back() == ',') {  // a trailing empty cell
    bad.clear();
    bad_column = v.size();
    return false;
  }
  return true;
}

// Two grains whose centres are closer than half the sum of their half-heights overlap by more
// than half their size: no contact law holds there (two grains at one point find no contact
// at all). Another code's packing overlaps by a fraction of a percent, so this is a duplicated
// row or a unit mistake, refused naming both lines. Grid bins one largest grain wide, periodic.
void check_no_deep_overlap(const Sample& s, const std::vector<int>& rows, const std::string& file) {
  const std::size_t n = s.particles.size();
  const double Lx = s.cell.H(0, 0), Ly = s.cell.H(1, 1);
  double reach = 0;
  for (const auto& sh : s.particles.shape) reach = std::max(reach, sh.b);
  const int nx = std::max(1, static_cast<int>(Lx / reach)), ny = std::max(1, static_cast<int>(Ly / reach));
  std::vector<std::vector<std::size_t>> bins(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  const auto bin_x = [&](std::size_t k) { return std::min(nx - 1, static_cast<int>(s.state.sx[k] * nx)); };
  const auto bin_y = [&](std::size_t k) { return std::min(ny - 1, static_cast<int>(s.state.sy[k] * ny)); };
  for (std::size_t k = 0; k < n; ++k) bins[static_cast<std::size_t>(bin_y(k) * nx + bin_x(k))].push_back(k);
  for (std::size_t i = 0; i < n; ++i) {
    // the distinct bins around i's (a cell one or two bins wide has fewer than three a side)
    std::vector<int> xs, ys;
    for (int d = -1; d <= 1; ++d) {
      const int cx = ((bin_x(i) + d) % nx + nx) % nx, cy = ((bin_y(i) + d) % ny + ny) % ny;
      if (std::find(xs.begin(), xs.end(), cx) == xs.end()) xs.push_back(cx);
      if (std::find(ys.begin(), ys.end(), cy) == ys.end()) ys.push_back(cy);
    }
    for (int cy : ys)
      for (int cx : xs) {
        for (std::size_t j : bins[static_cast<std::size_t>(cy * nx + cx)]) {
          if (j <= i) continue;
          double ddx = (s.state.sx[j] - s.state.sx[i]) * Lx, ddy = (s.state.sy[j] - s.state.sy[i]) * Ly;
          ddx -= Lx * std::round(ddx / Lx);
          ddy -= Ly * std::round(ddy / Ly);
          const double limit = 0.5 * (s.particles.shape[i].b + s.particles.shape[j].b);
          if (ddx * ddx + ddy * ddy < limit * limit) {
            std::ostringstream m;
            m << file << ":" << rows[j] << ": this grain's centre is " << std::hypot(ddx, ddy) << " m from that of the grain of line "
              << rows[i] << ", closer than the mean of their half-heights b (" << limit
              << " m): they would overlap by more than half their size (a duplicated row, or positions in other units?)";
            throw Error(m.str());
          }
        }
      }
  }
}

}  // namespace

Sample import_packing_csv(const Scene& scene) {
  // a relative path is relative to the scene file
  std::filesystem::path p(scene.import_csv);
  if (p.is_relative()) p = std::filesystem::path(scene.path).parent_path() / p;
  std::error_code ec;
  if (std::filesystem::exists(p, ec) && !std::filesystem::is_regular_file(p, ec))
    throw Error("the packing '" + p.string() + "' named by import_csv in " + scene.path + " is not a file but a " +
                (std::filesystem::is_directory(p, ec) ? "directory" : "special file") + "; give the CSV file (" + kRows + ")");
  std::ifstream in(p);
  if (!in) throw Error("cannot open the packing '" + p.string() + "' named by import_csv in " + scene.path);
  const std::string file = p.string();
  const double Lx = scene.import_cell_x_m, Ly = scene.import_cell_y_m;
  Sample s;
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  H(0, 0) = Lx;
  H(1, 1) = Ly;
  s.cell.set(H);
  s.cell.thickness_m = scene.material.thickness_m;
  std::string line;
  int line_no = 0;
  bool first = true;
  std::vector<double> x, y, th, v;
  std::vector<int> rows;  // the file line of each grain
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    const auto where = [&] { return file + ":" + std::to_string(line_no) + ": "; };
    std::string bad;
    std::size_t col = 0;
    const bool ok = numbers(line, v, bad, col);
    if (first) {
      first = false;
      // the first line is the header if it is not a row of numbers; a file without one keeps
      // its first grain
      if (!ok) {
        if (line.rfind("id,x,y,theta,a,b", 0) != 0)
          throw Error(where() + "the header must be id,x,y,theta,a,b or id,x,y,theta,a,b,r_end; " + kRows);
        continue;
      }
    }
    if (!ok) {
      std::ostringstream m;
      m << where() << "column '" << (col < 7 ? kColumns[col] : "?") << "' = '" << bad << "' is not a finite number; " << kRows;
      throw Error(m.str());
    }
    if (v.size() != 6 && v.size() != 7) {
      std::ostringstream m;
      m << where() << v.size() << " columns; " << kRows << " (6 or 7 columns)";
      throw Error(m.str());
    }
    // positions within a cell's length of the cell (another code's origin may differ), wrapped in
    if (v[1] < -Lx || v[1] > 2 * Lx || v[2] < -Ly || v[2] > 2 * Ly) {
      std::ostringstream m;
      m << where() << "the grain at (" << v[1] << ", " << v[2] << ") m lies far outside the cell 0 .. " << Lx << " x 0 .. "
        << Ly << " m; check the units (metres) and cell_x_m, cell_y_m";
      throw Error(m.str());
    }
    if (v.size() == 7 && v[6] < 0)
      throw Error(where() + "r_end must be >= 0 (0: the default b^2/a); got " + std::to_string(v[6]));
    try {
      s.particles.add(OvalShape::make(v[4], v[5], v.size() == 7 ? v[6] : 0.0), scene.material.density_kg_m3,
                      scene.material.thickness_m);
    } catch (const Error& e) {
      throw Error(where() + e.what());
    }
    x.push_back(v[1]);
    y.push_back(v[2]);
    th.push_back(v[3]);
    rows.push_back(line_no);
  }
  if (x.empty()) throw Error(file + ": no grains in the packing (" + kRows + ")");
  s.state.resize(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    s.state.sx[k] = wrap_unit(x[k] / Lx);
    s.state.sy[k] = wrap_unit(y[k] / Ly);
    s.state.theta[k] = th[k];
  }
  check_no_deep_overlap(s, rows, file);
  return s;
}

}  // namespace ovallab
