// The fabric from the command line: ovallab info of a run directory, the rose and fabric
// figures of its snapshots, and their mistakes named.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "run_binary.h"

namespace {

namespace fs = std::filesystem;
using namespace ovallab::test;

const fs::path& tiny_run() {
  static const fs::path d = [] {
    const fs::path r = fs::temp_directory_path() / ("ovallab_cli_fabric_" + std::to_string(::getpid()));
    fs::remove_all(r);
    const Output o = capture(bin() + " run " + std::string(OVALLAB_TESTDATA) + "/tiny.toml --out " + r.string() +
                             " --no-frames --quiet");
    EXPECT_EQ(o.code, 0) << o.text;
    return r;
  }();
  return d;
}

TEST(CliFabric, InfoOfARunDirectoryGivesItsLastStateAndFabric) {
  const Output o = capture(bin() + " info " + tiny_run().string());
  ASSERT_EQ(o.code, 0) << o.text;
  for (const char* s : {"last row", "q/p =", "a_c ", "a_n ", "a_t ", "a_l ", "a_p ", "strong (f_n > mean)", "weak:"})
    EXPECT_NE(o.text.find(s), std::string::npos) << s << "\n" << o.text;
  const fs::path empty = tiny_run().string() + "_not_a_run";
  fs::create_directories(empty);
  const Output bad = capture(bin() + " info " + empty.string());
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.text.find("not a run directory"), std::string::npos) << bad.text;
  fs::remove_all(empty);
  // a snapshot cut short (a run killed while writing it): the last whole one is read, and named
  const fs::path cut = tiny_run().string() + "_cut_snapshot";
  fs::remove_all(cut);
  fs::copy(tiny_run(), cut, fs::copy_options::recursive);
  fs::create_directories(cut / "snapshots" / "999999999");
  fs::copy_file(tiny_run() / "series.csv", cut / "snapshots" / "999999999" / "particles.csv");
  const Output partial = capture(bin() + " info " + cut.string());
  EXPECT_EQ(partial.code, 0) << partial.text;
  EXPECT_NE(partial.text.find("snapshot 999999999 is not whole"), std::string::npos) << partial.text;
  EXPECT_NE(partial.text.find("a_c "), std::string::npos) << partial.text;
  fs::remove_all(cut);
}

TEST(CliFabric, RoseAndFabricFiguresOfASavedRun) {
  if (capture(bin() + " --version").text.find("renderer OSMesa") == std::string::npos) GTEST_SKIP() << "no renderer";
  // the run's own figures
  EXPECT_TRUE(fs::file_size(tiny_run() / "figures" / "roses.png") > 1000);
  EXPECT_TRUE(fs::file_size(tiny_run() / "figures" / "fabric.png") > 1000);
  const fs::path png = tiny_run() / "roses_start_1.png";
  const Output o = capture(bin() + " figure " + tiny_run().string() + " --kind rose --at start,1 --out " + png.string());
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_TRUE(fs::file_size(png) > 1000);
  // a reversal the run does not have, and a moment that is none, are named
  const Output past = capture(bin() + " figure " + tiny_run().string() + " --kind rose --at 9 --out " + png.string());
  EXPECT_NE(past.code, 0);
  EXPECT_NE(past.text.find("reversals"), std::string::npos) << past.text;
  const Output word = capture(bin() + " figure " + tiny_run().string() + " --kind rose --at middle --out " + png.string());
  EXPECT_NE(word.code, 0);
  EXPECT_NE(word.text.find("give start or a reversal number"), std::string::npos) << word.text;
}

std::string slurp_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A packing from another code sheared at once (import_csv and one cyclic_shear stage, the way a
// LAMMPS packing is tested): the run exits 0 with every figure it can draw. It exited 1 after
// its series, asking the roses for a state before the shear that such a run never has.
TEST(CliFabric, AnImportedPackingShearedAtOnceExitsZeroWithItsFigures) {
  if (capture(bin() + " --version").text.find("renderer OSMesa") == std::string::npos) GTEST_SKIP() << "no renderer";
  const fs::path d = tiny_run().string() + "_imported";
  fs::remove_all(d);
  fs::create_directories(d);
  // the tiny run's prepared state: its first snapshot (the end of the compression)
  std::vector<long long> steps;
  for (const auto& e : fs::directory_iterator(tiny_run() / "snapshots")) steps.push_back(std::stoll(e.path().filename()));
  std::sort(steps.begin(), steps.end());
  const fs::path snap = tiny_run() / "snapshots" / std::to_string(steps.front());
  {
    std::ifstream in(snap / "particles.csv");
    std::ofstream out(d / "pack.csv");
    for (std::string line; std::getline(in, line);) {
      std::size_t cut = 0;
      for (int k = 0; k < 7 && cut != std::string::npos; ++k) cut = line.find(',', cut + (k ? 1 : 0));
      out << line.substr(0, cut) << "\n";  // id, x, y, theta, a, b, r_end
    }
  }
  std::smatch m;
  const std::string cell = slurp_text(snap / "cell.json");
  ASSERT_TRUE(std::regex_search(cell, m, std::regex(R"(\[\s*\[\s*([0-9.e+-]+),\s*[0-9.e+-]+\s*\],\s*\[\s*[0-9.e+-]+,\s*([0-9.e+-]+))"))) << cell;
  std::string scene = slurp_text(std::string(OVALLAB_TESTDATA) + "/tiny.toml");
  scene.replace(scene.find("[sample]\n"), 9, "[sample]\nimport_csv = \"pack.csv\"\ncell_x_m = " + m[1].str() + "\ncell_y_m = " + m[2].str() + "\n");
  const std::size_t c = scene.find("[[stage]]\ntype = \"compression\"");
  scene.erase(c, scene.find("[[stage]]", c + 9) - c);
  std::ofstream(d / "s.toml") << scene;
  const Output o = capture(bin() + " run " + (d / "s.toml").string() + " --out " + (d / "run").string() + " --no-frames");
  ASSERT_EQ(o.code, 0) << o.text;
  for (const char* f : {"figs2-5.png", "fabric.png", "roses.png"}) EXPECT_TRUE(fs::exists(d / "run" / "figures" / f)) << f << "\n" << o.text;
  EXPECT_NE(o.text.find("no state before the shear"), std::string::npos) << o.text;
  // and the rose figure of such a run, asked for afterwards, draws its reversals too
  const Output rose = capture(bin() + " figure " + (d / "run").string() + " --kind rose --out " + (d / "r.png").string());
  EXPECT_EQ(rose.code, 0) << rose.text;
  EXPECT_TRUE(fs::exists(d / "r.png"));
  fs::remove_all(d);
}

}  // namespace
