#include "ovallab/protocol/import.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "ovallab/engine/error.h"
#include "ovallab/protocol/scene.h"

namespace ovallab {

Sample import_packing_csv(const Scene& scene) {
  // a relative path is relative to the scene file
  std::filesystem::path p(scene.import_csv);
  if (p.is_relative()) p = std::filesystem::path(scene.path).parent_path() / p;
  std::ifstream in(p);
  if (!in) throw Error("cannot open the packing '" + p.string() + "' named by import_csv in " + scene.path);
  Sample s;
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  H(0, 0) = scene.import_cell_x_m;
  H(1, 1) = scene.import_cell_y_m;
  s.cell.set(H);
  s.cell.thickness_m = scene.material.thickness_m;
  std::string line;
  int line_no = 0;
  std::vector<double> x, y, th;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    if (line_no == 1 || (x.empty() && line.find_first_of("abcdefghijklmnopqrstuvwxyz") == 0)) continue;  // header
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      try {
        std::size_t used = 0;
        v.push_back(std::stod(cell, &used));
        if (cell.find_first_not_of(" \t\r", used) != std::string::npos) throw std::invalid_argument(cell);
      } catch (const std::exception&) {
        std::ostringstream m;
        m << p.string() << ":" << line_no << ": '" << cell << "' is not a number; rows are id, x, y, theta, a, b[, r_end]";
        throw Error(m.str());
      }
    }
    if (v.size() != 6 && v.size() != 7) {
      std::ostringstream m;
      m << p.string() << ":" << line_no << ": " << v.size()
        << " columns; rows are id, x, y, theta, a, b[, r_end] (6 or 7 columns)";
      throw Error(m.str());
    }
    try {
      s.particles.add(OvalShape::make(v[4], v[5], v.size() == 7 ? v[6] : 0.0), scene.material.density_kg_m3,
                      scene.material.thickness_m);
    } catch (const Error& e) {
      std::ostringstream m;
      m << p.string() << ":" << line_no << ": " << e.what();
      throw Error(m.str());
    }
    x.push_back(v[1]);
    y.push_back(v[2]);
    th.push_back(v[3]);
  }
  if (x.empty()) throw Error(p.string() + ": no grains in the packing (expected rows id, x, y, theta, a, b[, r_end])");
  s.state.resize(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    s.state.sx[k] = x[k] / H(0, 0);
    s.state.sy[k] = y[k] / H(1, 1);
    s.state.theta[k] = th[k];
  }
  return s;
}

}  // namespace ovallab
