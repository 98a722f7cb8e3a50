// A run's files as a researcher reads them: snapshots of one instant that a recomputation
// from their own grains and cell reproduces, every contact in the VTK, labels of the phase a
// snapshot ends, a row for every reversal and stage end, and checkpoints that are refused,
// never trusted, when damaged.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <unistd.h>

#include "ovallab/engine/contact.h"
#include "ovallab/engine/error.h"
#include "ovallab/protocol/run.h"
#include "../common/scratch.h"

namespace ovallab {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::vector<double>> csv_numbers(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) r.push_back(std::stod(c));
    rows.push_back(r);
  }
  return rows;
}

// the tiny scene run to its end in a directory, once per test process (ctest runs tests in
// parallel processes, so the directory is the process's own)
const fs::path& tiny_run() {
  static const fs::path dir = [] {
    // OVALLAB_CHECK_RUN_DIR: check the snapshots of a run made elsewhere (another build)
    if (const char* other = std::getenv("OVALLAB_CHECK_RUN_DIR")) return fs::path(other);
    const fs::path d = ovallab::test::scratch("output_tiny");
    fs::remove_all(d);
    ovallab::Run run(load_scene(OVALLAB_TESTDATA "/tiny.toml"), d.string());
    while (!run.done()) run.step();
    run.finish();
    return d;
  }();
  return dir;
}

std::vector<fs::path> snapshots() {
  std::vector<fs::path> s;
  for (const auto& e : fs::directory_iterator(tiny_run() / "snapshots")) s.push_back(e.path());
  std::sort(s.begin(), s.end(), [](const fs::path& a, const fs::path& b) {
    return std::stoll(a.filename().string()) < std::stoll(b.filename().string());
  });
  return s;
}

// every contact of every snapshot recomputed with the narrow phase from particles.csv and
// cell.json alone: the same pairs, overlaps and normals to round-off, and the stress in
// cell.json is the Love-Weber sum of the written contacts
TEST(Snapshot, RecomputedFromItsOwnGrainsAndCell) {
  const auto snaps = snapshots();
  ASSERT_GE(snaps.size(), 3u);
  for (const auto& dir : snaps) {
    const nlohmann::json cell = nlohmann::json::parse(slurp(dir / "cell.json"));
    Eigen::Matrix2d H;
    H << cell["H_m"][0][0], cell["H_m"][0][1], cell["H_m"][1][0], cell["H_m"][1][1];
    const double t = cell["thickness_m"];
    const auto grains = csv_numbers(dir / "particles.csv");
    std::vector<GrainGeometry> g;
    std::vector<Eigen::Vector2d> x;
    std::vector<double> theta;
    double b_min = INFINITY;
    for (const auto& r : grains) {
      g.push_back(grain_geometry(OvalShape::make(r[4], r[5], r[6])));
      x.emplace_back(r[1], r[2]);
      theta.push_back(r[3]);
      b_min = std::min(b_min, r[5]);
    }
    // brute force over all pairs, minimum image
    std::map<std::pair<int, int>, ContactGeometry> found;
    for (std::size_t i = 0; i < x.size(); ++i)
      for (std::size_t j = i + 1; j < x.size(); ++j) {
        Eigen::Vector2d d = H.inverse() * (x[j] - x[i]);
        d = d - d.array().round().matrix();
        const Eigen::Vector2d l = H * d;
        if (l.norm() > g[i].bounding_radius + g[j].bounding_radius) continue;
        const ContactGeometry c = shape_contact(g[i], std::cos(theta[i]), std::sin(theta[i]), g[j], std::cos(theta[j]),
                                                std::sin(theta[j]), l.x(), l.y(), nullptr);
        if (c.overlap > 0) found[{static_cast<int>(i), static_cast<int>(j)}] = c;
      }
    const auto contacts = csv_numbers(dir / "contacts.csv");
    EXPECT_EQ(contacts.size(), found.size()) << dir;
    Eigen::Matrix2d sigma = Eigen::Matrix2d::Zero();
    for (const auto& r : contacts) {
      const int i = static_cast<int>(r[0]), j = static_cast<int>(r[1]);
      const auto it = found.find({i, j});
      ASSERT_NE(it, found.end()) << dir << ": contact " << i << "-" << j << " is not there when recomputed";
      EXPECT_NEAR(r[8], it->second.overlap, 1e-9 * b_min) << dir << " " << i << "-" << j;
      EXPECT_NEAR(r[6], it->second.nx, 1e-9);
      EXPECT_NEAR(r[7], it->second.ny, 1e-9);
      const Eigen::Vector2d l = x[static_cast<std::size_t>(j)] + H * Eigen::Vector2d(r[2], r[3]) - x[static_cast<std::size_t>(i)];
      const double fn = r[9], ft = r[10], nx = r[6], ny = r[7];
      const Eigen::Vector2d f(fn * nx - ft * ny, fn * ny + ft * nx);
      sigma += f * l.transpose();
    }
    sigma /= H.determinant() * t;
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        EXPECT_NEAR(sigma(a, b), double(cell["stress_Pa"][a][b]), 1e-9 * std::max(1.0, sigma.norm())) << dir;
    // the VTK files hold every grain as a point and every contact as a line (their values are
    // read back by meshio in tests/python/test_vtk_files.py)
    const std::string vtu = slurp(dir / "grains.vtu"), lines = slurp(dir / "contacts.vtu");
    EXPECT_NE(vtu.find("NumberOfPoints=\"" + std::to_string(x.size()) + "\" NumberOfCells=\"" +
                          std::to_string(x.size()) + "\""), std::string::npos) << dir;
    EXPECT_NE(vtu.find("Name=\"r_end\""), std::string::npos);
    EXPECT_NE(lines.find("NumberOfCells=\"" + std::to_string(contacts.size()) + "\""), std::string::npos) << dir;
    EXPECT_NE(lines.find("Name=\"crosses_boundary\""), std::string::npos);
    EXPECT_TRUE(fs::exists(dir / "cell.vtu"));
    EXPECT_FALSE(fs::exists(dir / "grains.vtk"));
  }
  // the collection names each snapshot's three files at its time
  const std::string pvd = slurp(tiny_run() / "snapshots.pvd");
  std::size_t entries = 0;
  for (std::size_t at = pvd.find("<DataSet "); at != std::string::npos; at = pvd.find("<DataSet ", at + 1)) ++entries;
  EXPECT_EQ(entries, 3 * snapshots().size());
  for (const auto& dir : snapshots())
    EXPECT_NE(pvd.find("file=\"snapshots/" + dir.filename().string() + "/contacts.vtu\""), std::string::npos);
}

// the collection names whole snapshots only: a run killed between a snapshot's grains.vtu and
// its contacts.vtu left snapshots.pvd naming files that did not exist (ParaView then fails)
TEST(Snapshot, CollectionNamesOnlyWholeSnapshots) {
  const fs::path d = ovallab::test::scratch("output_pvd_whole");
  fs::remove_all(d);
  ovallab::Run run(load_scene(OVALLAB_TESTDATA "/tiny.toml", {"output.vtk_format=\"xml\""}), d.string());
  std::vector<std::string> steps;
  for (int k = 0; k < 3; ++k) {
    run.step(), run.step();
    run.write_snapshot();
    steps.push_back(std::to_string(run.sim().step_count()));
    if (k == 1) {  // killed after grains.vtu
      fs::remove(d / "snapshots" / steps[1] / "contacts.vtu");
      fs::remove(d / "snapshots" / steps[1] / "cell.vtu");
    }
  }
  const std::string pvd = slurp(d / "snapshots.pvd");
  for (const char* f : {"grains.vtu", "contacts.vtu", "cell.vtu"}) {
    EXPECT_NE(pvd.find("snapshots/" + steps[0] + "/" + f), std::string::npos) << pvd;
    EXPECT_EQ(pvd.find("snapshots/" + steps[1] + "/" + f), std::string::npos) << pvd;
    EXPECT_NE(pvd.find("snapshots/" + steps[2] + "/" + f), std::string::npos) << pvd;
  }
  fs::remove_all(d);
}

// vtk_format = "legacy": the ASCII grains.vtk instead, every contact a line, and no collection
TEST(Snapshot, LegacyVtkHoldsEveryContactAsALine) {
  const fs::path d = ovallab::test::scratch("output_legacy");
  fs::remove_all(d);
  ovallab::Run run(load_scene(OVALLAB_TESTDATA "/tiny.toml", {"output.vtk_format=\"legacy\""}), d.string());
  while (run.sim().stress().n_contacts < 20 && !run.done()) run.step();
  run.write_snapshot();
  const fs::path snap = d / "snapshots" / std::to_string(run.sim().step_count());
  const auto contacts = csv_numbers(snap / "contacts.csv");
  ASSERT_GE(contacts.size(), 20u);
  const std::string vtk = slurp(snap / "grains.vtk");
  EXPECT_NE(vtk.find("LINES " + std::to_string(contacts.size()) + " "), std::string::npos) << snap;
  EXPECT_NE(vtk.find("SCALARS crosses_boundary"), std::string::npos);
  EXPECT_NE(vtk.find("SCALARS r_end"), std::string::npos);
  EXPECT_FALSE(fs::exists(snap / "grains.vtu"));
  EXPECT_FALSE(fs::exists(d / "snapshots.pvd"));
  fs::remove_all(d);
}

// a snapshot is labelled with the phase it ends, and every snapshot has its row
TEST(Snapshot, LabelledWithThePhaseItEndsAndEveryOneHasItsRow) {
  const auto rows = read_series_file((tiny_run() / "series.csv").string());
  std::set<std::int64_t> row_steps;
  for (const auto& r : rows) row_steps.insert(r.step);
  std::vector<std::string> labels;
  for (const auto& dir : snapshots()) {
    const nlohmann::json cell = nlohmann::json::parse(slurp(dir / "cell.json"));
    labels.push_back(std::string(cell["stage"]) + "/" + std::string(cell["phase"]) + "/" +
                     std::to_string(int(cell["cycle"])));
    EXPECT_TRUE(row_steps.count(cell["step"].get<std::int64_t>())) << dir << " has no series row";
  }
  // the end of compression, the end of loading, the end of unloading (the stage's and the run's)
  ASSERT_EQ(labels.size(), 3u);
  EXPECT_EQ(labels[0], "compression 100 kPa//0");
  EXPECT_EQ(labels[1], "cyclic shear/loading/1");
  EXPECT_EQ(labels[2], "cyclic shear/unloading/1");
  // the series holds both reversals (rows at the amplitude) and the run's last step
  int reversals = 0;
  for (const auto& r : rows)
    if (r.stage == 1 && std::fabs(r.eps_1) >= 0.001 - 1e-12) ++reversals;
  EXPECT_EQ(reversals, 2);
  EXPECT_EQ(rows.back().step, std::stoll(snapshots().back().filename().string()));
}

// the energy budget of a whole packing run (compression from a sparse grid, then shear):
// nearly all the work is dissipated, and what it does not account for stays small
TEST(Energy, BudgetOfAWholeRunCloses) {
  const auto rows = read_series_file((tiny_run() / "series.csv").string());
  const SeriesRow& end = rows.back();
  // once the work is a tenth of the run's (before, a few first collisions: the ratio of small
  // numbers breathes by omega dt / 2, see Energy.UndampedCollisionConservesEnergy)
  // the residual recomputed from the budget's own columns, W - U - K - D over W (the sample
  // starts sparse and at rest: nothing stored or moving at first), not read from the engine's
  // energy_residual column, which must agree with it to the columns' printed digits
  double worst = 0;
  for (const auto& r : rows) {
    if (!(r.work_J > 0)) continue;
    const double dissipated = r.friction_J + r.local_damping_J + r.dashpot_J + r.global_damping_J;
    const double residual = (r.work_J - r.elastic_J - r.ke_J - dissipated) / r.work_J;
    // ke_J and energy_residual are printed to 6 digits (half a unit: 5e-6 of the value), the rest to 10
    EXPECT_NEAR(residual, r.energy_residual, 5e-6 * (std::fabs(r.energy_residual) + r.ke_J / r.work_J) + 1e-9)
        << "step " << r.step;
    if (r.work_J > 0.1 * end.work_J) worst = std::max(worst, std::fabs(residual));
  }
  EXPECT_GT(end.work_J, 0.0);
  EXPECT_GT(end.local_damping_J, 0.5 * end.work_J);  // the preparation's collapse is damped out
  EXPECT_GT(end.friction_J, 0.0);                    // the shear slides
  EXPECT_EQ(end.dashpot_J + end.global_damping_J, 0.0);
  EXPECT_LT(worst, 5e-3) << "the residual (W - U - K - D) / W";  // 3.0e-3 measured
  EXPECT_LT(std::fabs(end.energy_residual), 2e-3);                // 9.8e-4 measured
}

// Damaged checkpoints: every single-byte flip (the 120 header and first payload bytes, then
// anywhere) and every truncation is refused with a message naming checkpoint.bin; none
// crashes, none resumes (issue 21, item 5: all of them, not "more than 390": the CRC covers
// the whole header and payload, so a damaged file that resumes is a reader's bug).
TEST(Checkpoint, DamagedOnesAreRefusedNeverRun) {
  const fs::path good = ovallab::test::scratch("fuzz_good");
  fs::remove_all(good);
  Scene scene = load_scene(OVALLAB_TESTDATA "/tiny.toml");
  {
    ovallab::Run run(scene, good.string());
    for (int k = 0; k < 3000; ++k) run.step();
    run.write_checkpoint();
  }
  const std::string bytes = slurp(good / "checkpoint.bin");
  const auto reference = [&] {
    auto r = ovallab::Run::resume(good.string(), {1, false, {}});
    for (int k = 0; k < 50; ++k) r->step();
    return r->protocol().measure();
  }();
  const fs::path bad = ovallab::test::scratch("fuzz_bad");
  fs::remove_all(bad);
  fs::create_directories(bad);
  fs::copy_file(good / "scene.toml", bad / "scene.toml");
  fs::copy_file(good / "series.csv", bad / "series.csv");
  std::mt19937_64 rng(11);
  int refused = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::string b = bytes;
    if (trial % 4 == 3) {
      b.resize(rng() % b.size());  // cut short
    } else {
      const std::size_t at = trial < 120 ? static_cast<std::size_t>(trial) : rng() % b.size();  // the header, then anywhere
      b[at] = static_cast<char>(b[at] ^ static_cast<char>(1 + rng() % 255));
    }
    std::ofstream(bad / "checkpoint.bin", std::ios::binary) << b;
    try {
      auto r = ovallab::Run::resume(bad.string(), {1, false, {}});
      for (int k = 0; k < 50; ++k) r->step();
      ADD_FAILURE() << "trial " << trial << " (" << (trial % 4 == 3 ? "cut to " + std::to_string(b.size()) + " bytes" : "a byte flipped")
                    << ") resumed" << (series_line(r->protocol().measure()) == series_line(reference) ? " to the same bits" : " to other bits");
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("checkpoint.bin"), std::string::npos) << e.what();
      ++refused;
    }
  }
  std::printf("damaged checkpoints: %d of 400 refused\n", refused);
  EXPECT_EQ(refused, 400);
}

// a checkpoint does not resume a scene whose sample or stages were edited
TEST(Checkpoint, RefusedForAnEditedScene) {
  const fs::path d = ovallab::test::scratch("edited");
  fs::remove_all(d);
  fs::copy(tiny_run(), d, fs::copy_options::recursive);  // a finished run: at the end of stage 2
  const std::string scene = slurp(d / "scene.toml");
  const std::string shear = scene.substr(scene.find("[[stage]]\ntype = \"cyclic_shear\""));
  for (const auto& [from, to, why] : {std::tuple{std::string("columns = 6"), std::string("columns = 64"), "sample.columns 6 -> 64"},
                                      std::tuple{std::string("aspect_ratio = 1.43"), std::string("aspect_ratio = 1.5"), "sample.aspect_ratio 1.43 -> 1.5"},
                                      std::tuple{shear, std::string(), "stage.2 [[stage]] cyclic_shear -> (none)"}}) {
    std::string edited = scene;
    ASSERT_NE(edited.find(from), std::string::npos) << from;
    edited.replace(edited.find(from), from.size(), to);
    std::ofstream(d / "scene.toml") << edited;
    try {
      ovallab::Run::resume(d.string(), {1, false, {}});
      ADD_FAILURE() << to << " was resumed";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  }
}

// a few thousand mutations of a scene file: each parses or is refused with ovallab::Error
TEST(Fuzz, SceneParserRefusesOrAccepts) {
  const std::string base = slurp(OVALLAB_ASSETS "/scenes/quick.toml");
  std::mt19937_64 rng(5);
  const std::string alphabet = " =[]{}\"'#.,\n-+e0123456789abcdefghijklmnopqrstuvwxyz_\\";
  int refused = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string s = base;
    for (int m = 0, n = 1 + static_cast<int>(rng() % 4); m < n && !s.empty(); ++m) {
      const std::size_t at = rng() % s.size();
      switch (rng() % 4) {
        case 0: s[at] = alphabet[rng() % alphabet.size()]; break;
        case 1: s.insert(at, 1, alphabet[rng() % alphabet.size()]); break;
        case 2: s.erase(at, 1 + rng() % 8); break;
        default: s.resize(at); break;
      }
    }
    try {
      parse_scene(s, "fuzz.toml");
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("fuzz.toml"), std::string::npos) << e.what();
      ++refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an ovallab::Error: " << e.what() << "\n" << s;
    }
  }
  EXPECT_GT(refused, 1000);
}

// and of an imported packing: each imports or is refused naming the file and line
TEST(Fuzz, ImportedPackingRefusesOrAccepts) {
  const fs::path dir = ovallab::test::scratch("fuzz_csv");
  fs::create_directories(dir);
  std::string base = "id,x,y,theta,a,b,r_end\n";
  for (int k = 0; k < 8; ++k)
    base += std::to_string(k) + "," + std::to_string(0.01 + 0.02 * k) + ",0.05," + std::to_string(0.3 * k) + ",0.004,0.003,0.002\n";
  const std::string scene = "[sample]\nimport_csv = \"pack.csv\"\ncell_x_m = 0.2\ncell_y_m = 0.1\n"
                            "[[stage]]\ntype = \"compression\"\n";
  const Scene s = parse_scene(scene, (dir / "scene.toml").string());
  std::mt19937_64 rng(9);
  const std::string alphabet = ",.-e0123456789\nnaif x#";
  for (int trial = 0; trial < 2000; ++trial) {
    std::string c = base;
    for (int m = 0, n = 1 + static_cast<int>(rng() % 3); m < n && !c.empty(); ++m) {
      const std::size_t at = rng() % c.size();
      if (rng() % 2) c[at] = alphabet[rng() % alphabet.size()];
      else c.erase(at, 1 + rng() % 4);
    }
    std::ofstream(dir / "pack.csv") << c;
    try {
      const Sample p = build_sample(s);
      for (std::size_t k = 0; k < p.particles.size(); ++k) {
        EXPECT_TRUE(p.state.sx[k] >= 0 && p.state.sx[k] < 1 && std::isfinite(p.state.theta[k])) << c;
        EXPECT_GT(p.particles.shape[k].end_radius, 0.0);
      }
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("pack.csv"), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an ovallab::Error: " << e.what() << "\n" << c;
    }
  }
}

// the packing p.csv holding csv (or a directory p.csv)
Sample import_text(const std::string& csv, std::string* error, bool directory = false) {
  const fs::path dir = ovallab::test::scratch("import_rows");
  fs::create_directories(dir);
  if (directory) fs::create_directories(dir / "p.csv");
  else std::ofstream(dir / "p.csv") << csv;
  const Scene s = parse_scene("[sample]\nimport_csv = \"p.csv\"\ncell_x_m = 0.2\ncell_y_m = 0.1\n[[stage]]\ntype = \"compression\"\n",
                              (dir / "scene.toml").string());
  try {
    return build_sample(s);
  } catch (const Error& e) {
    *error = e.what();
    return {};
  }
}

TEST(Import, EveryRowIsCheckedAndNamed) {
  std::string e;
  // no header: the first row is a grain, not lost
  EXPECT_EQ(import_text("0,0.01,0.02,0,0.004,0.003\n1,0.05,0.02,0,0.004,0.003\n", &e).particles.size(), 2u) << e;
  for (const auto& [row, want] : {std::pair{"1,0.05,0.02,nan,0.004,0.003", "'theta' = 'nan' is not a finite number"},
                                  std::pair{"1,nan,0.02,0,0.004,0.003", "'x' = 'nan' is not a finite number"},
                                  std::pair{"1,1e300,0.02,0,0.004,0.003", "far outside the cell"},
                                  std::pair{"1,0.05,0.02,0,0.004,0.003,-0.001", "r_end must be >= 0"}}) {
    e.clear();
    import_text(std::string("id,x,y,theta,a,b,r_end\n0,0.01,0.02,0,0.004,0.003\n") + row + "\n", &e);
    EXPECT_NE(e.find("p.csv:3"), std::string::npos) << row << ": " << e;
    EXPECT_NE(e.find(want), std::string::npos) << row << ": " << e;
  }
}

// 20 grains at one position ran with no contacts; a directory was "no grains in the packing"
TEST(Import, CoincidentGrainsAndDirectoriesAreRefused) {
  std::string rows = "id,x,y,theta,a,b\n", e;
  for (int k = 0; k < 20; ++k) rows += std::to_string(k) + ",0.05,0.05,0,0.004,0.003\n";
  import_text(rows, &e);
  EXPECT_NE(e.find("p.csv:3: this grain's centre is 0 m from that of the grain of line 2"), std::string::npos) << e;
  // across the periodic boundary too
  e.clear();
  import_text("id,x,y,theta,a,b\n0,0.0001,0.05,0,0.004,0.003\n1,0.1999,0.05,0,0.004,0.003\n", &e);
  EXPECT_NE(e.find("p.csv:3:"), std::string::npos) << e;
  // neighbours that touch, as another code's packing does, are kept
  e.clear();
  EXPECT_EQ(import_text("id,x,y,theta,a,b\n0,0.05,0.05,0,0.004,0.003\n1,0.0559,0.05,1.5708,0.004,0.003\n", &e).particles.size(), 2u) << e;
  e.clear();
  import_text("", &e, true);
  EXPECT_NE(e.find("is not a file but a directory"), std::string::npos) << e;
}

}  // namespace
}  // namespace ovallab

namespace ovallab {
namespace {

// a scene without the energy budget: the same rows but for the budget's columns, which hold 0
TEST(Energy, SceneWithoutTheBudgetHasTheSameRows) {
  const auto rows = [](const std::vector<std::string>& set) {
    ovallab::Run run(load_scene(OVALLAB_TESTDATA "/tiny.toml", set));
    while (!run.done()) run.step();
    return run.series();
  };
  const auto on = rows({}), off = rows({"output.energy_budget=false"});
  ASSERT_EQ(on.size(), off.size());
  ASSERT_GT(on.back().friction_J, 0.0);
  for (std::size_t k = 0; k < on.size(); ++k) {
    SeriesRow a = on[k], b = off[k];
    EXPECT_EQ(b.work_J + b.elastic_J + b.friction_J + b.local_damping_J + b.energy_residual + b.rolling_J, 0.0);
    a.work_J = a.elastic_J = a.friction_J = a.local_damping_J = a.dashpot_J = a.global_damping_J = a.energy_residual = 0;
    a.rolling_J = 0;
    EXPECT_EQ(series_line(a), series_line(b)) << "row " << k;
  }
}

}  // namespace
}  // namespace ovallab
