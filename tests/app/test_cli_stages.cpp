// The stage kinds beyond the paper's from the command line: an undrained run writes its pore
// pressure columns and each stage's own figure, `figure --kind stage` draws a saved run's stage,
// and a scene's bad key in a new kind stops the run naming the file and the line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "run_binary.h"

namespace {

namespace fs = std::filesystem;

using namespace ovallab::test;

const fs::path& scratch() {
  static const fs::path d = [] {
    const fs::path r = fs::temp_directory_path() / ("ovallab_cli_stages_" + std::to_string(::getpid()));
    fs::remove_all(r);
    fs::create_directories(r);
    return r;
  }();
  return d;
}

// the undrained scene cut to 128 grains and 3 cycles
const fs::path& undrained_run() {
  static const fs::path d = [] {
    const fs::path r = scratch() / "undrained";
    const Output o = capture(bin() + " run " + std::string(OVALLAB_ASSETS) + "/scenes/undrained.toml --out " + r.string() +
                             " --no-frames --quiet --set sample.columns=8 --set sample.rows=16 --set stage.2.cycles=3"
                             " --set output.frame_every=0 --set threads=1");
    EXPECT_EQ(o.code, 0) << o.text;
    return r;
  }();
  return d;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) out.push_back(c);
  return out;
}

TEST(CliStages, UndrainedRunWritesPorePressureAndEachStagesFigure) {
  std::ifstream in(undrained_run() / "series.csv");
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const auto head = split(line);
  const auto col = [&](const std::string& name) {
    for (std::size_t k = 0; k < head.size(); ++k)
      if (head[k] == name) return static_cast<int>(k);
    return -1;
  };
  const int stage = col("stage"), p = col("p_Pa"), du = col("du_Pa"), ru = col("r_u");
  ASSERT_GE(du, 0) << line;
  ASSERT_GE(ru, 0) << line;
  // du = p0 - p and r_u = du / p0 in every undrained row, p0 the same throughout; 0 when drained
  double p0 = -1;
  int undrained = 0;
  while (std::getline(in, line)) {
    const auto v = split(line);
    const double pv = std::stod(v[p]), dv = std::stod(v[du]), rv = std::stod(v[ru]);
    if (v[stage] == "0") {
      ASSERT_EQ(dv, 0.0) << line;
      continue;
    }
    if (p0 < 0) p0 = pv + dv;
    EXPECT_NEAR(pv + dv, p0, 1e-6 * p0) << line;
    EXPECT_NEAR(rv, dv / p0, 1e-8) << line;
    ++undrained;
  }
  EXPECT_GT(undrained, 10);
  EXPECT_GT(p0, 0.9e5);
  if (capture(bin() + " --version").text.find("renderer OSMesa") == std::string::npos) GTEST_SKIP() << "no renderer";
  EXPECT_GT(fs::file_size(undrained_run() / "figures" / "stage1_compression.png"), 1000u);
  EXPECT_GT(fs::file_size(undrained_run() / "figures" / "stage2_constant_volume.png"), 1000u);
}

// info counts a shear that reverses at a strain amplitude and says it cannot count one that
// reverses at a stress (it printed "shear 0 steps" for the undrained scene's csr)
TEST(CliStages, InfoSaysWhenTheShearStepsAreNotKnownInAdvance) {
  const std::string scenes = std::string(OVALLAB_ASSETS) + "/scenes/";
  const Output csr = capture(bin() + " info " + scenes + "undrained.toml");
  ASSERT_EQ(csr.code, 0) << csr.text;
  EXPECT_NE(csr.text.find("shear           not known in advance"), std::string::npos) << csr.text;
  EXPECT_EQ(csr.text.find("shear           0 steps"), std::string::npos) << csr.text;
  // the same scene reversing at an axial strain amplitude
  std::ifstream in(scenes + "undrained.toml");
  std::stringstream text;
  for (std::string line; std::getline(in, line);) text << (line.rfind("csr = ", 0) == 0 ? "amplitude = 0.002" : line) << "\n";
  const fs::path scene = scratch() / "undrained_amplitude.toml";
  std::ofstream(scene) << text.str();
  const Output amp = capture(bin() + " info " + scene.string());
  ASSERT_EQ(amp.code, 0) << amp.text;
  EXPECT_NE(amp.text.find("steps (counted from the amplitude and cycles)"), std::string::npos) << amp.text;
  EXPECT_EQ(amp.text.find("not known in advance"), std::string::npos) << amp.text;
}

TEST(CliStages, FigureOfAStageAndItsMistakesNamed) {
  if (capture(bin() + " --version").text.find("renderer OSMesa") == std::string::npos) GTEST_SKIP() << "no renderer";
  const fs::path png = scratch() / "stage.png";
  const Output o = capture(bin() + " figure " + undrained_run().string() + " --kind stage --out " + png.string());
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_GT(fs::file_size(png), 1000u);
  const Output past = capture(bin() + " figure " + undrained_run().string() + " --kind stage --stage 3 --out " + png.string());
  EXPECT_NE(past.code, 0);
  EXPECT_NE(past.text.find("has stages 1 .. 2"), std::string::npos) << past.text;
  const Output two = capture(bin() + " figure " + undrained_run().string() + " " + undrained_run().string() +
                             " --kind stage --out " + png.string());
  EXPECT_NE(two.code, 0);
  EXPECT_NE(two.text.find("give one run directory"), std::string::npos) << two.text;
}

// N_L in the run's directory (it was on the progress line only, which --quiet hides): result.json
// gives the test stage's results, the same as the series says, and info shows them
TEST(CliStages, TheCyclesToLiquefactionAreInTheRunsResult) {
  std::ifstream in(undrained_run() / "result.json");
  ASSERT_TRUE(in) << "no result.json";
  std::stringstream text;
  text << in.rdbuf();
  const std::string j = text.str();
  EXPECT_NE(j.find("\"type\": \"constant_volume\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"stage\": 2"), std::string::npos) << j;
  // r_u_max against the series' own largest r_u
  std::ifstream series(undrained_run() / "series.csv");
  std::string line;
  std::getline(series, line);
  const auto head = split(line);
  const int ru = static_cast<int>(std::find(head.begin(), head.end(), "r_u") - head.begin());
  double largest = 0, first_fired = -1;
  long long fired_step = -1;
  const int step = static_cast<int>(std::find(head.begin(), head.end(), "step") - head.begin());
  while (std::getline(series, line)) {
    const auto v = split(line);
    largest = std::max(largest, std::stod(v[ru]));
    if (first_fired < 0 && std::stod(v[ru]) >= 0.95) first_fired = std::stod(v[ru]), fired_step = std::stoll(v[step]);
  }
  const auto value = [&](const std::string& key) {
    const std::size_t at = j.find("\"" + key + "\": ");
    return at == std::string::npos ? std::nan("") : std::stod(j.substr(at + key.size() + 4));
  };
  EXPECT_NEAR(value("r_u_max"), largest, 1e-8) << j;  // series.csv keeps 9 digits
  if (fired_step >= 0) {  // liquefied (r_u >= 0.95): where it fired
    EXPECT_EQ(static_cast<long long>(value("N_L_step")), fired_step) << j;
    EXPECT_NEAR(value("N_L_r_u"), first_fired, 1e-8) << j;
    EXPECT_GT(value("N_L"), 0) << j;
  } else {
    EXPECT_EQ(j.find("\"N_L\""), std::string::npos) << j;
  }
  const Output info = capture(bin() + " info " + undrained_run().string());
  ASSERT_EQ(info.code, 0) << info.text;
  EXPECT_NE(info.text.find("results         stage 2 (constant_volume):"), std::string::npos) << info.text;
  EXPECT_NE(info.text.find("r_u_max = "), std::string::npos) << info.text;
  // a damaged result.json is named
  const fs::path copy = scratch() / "undrained_damaged";
  fs::remove_all(copy);
  fs::copy(undrained_run(), copy, fs::copy_options::recursive);
  std::ofstream(copy / "result.json") << "{\"stages\": [ {\"stage\": ";
  const Output bad = capture(bin() + " info " + copy.string());
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.text.find("result.json is damaged"), std::string::npos) << bad.text;
}

TEST(CliStages, BadKeyOfANewKindStopsTheRunNamingFileAndLine) {
  const fs::path scene = scratch() / "bad_undrained.toml";
  std::ofstream(scene) << "[[stage]]\ntype = \"compression\"\n[[stage]]\ntype = \"constant_volume\"\ncsr = 1.2\n";
  const fs::path out = scratch() / "bad_run";
  const Output o = capture(bin() + " run " + scene.string() + " --out " + out.string() + " --quiet");
  EXPECT_NE(o.code, 0);
  EXPECT_NE(o.text.find("bad_undrained.toml:5"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("'csr' = 1.2 is out of range; allowed 0 .. 0.99"), std::string::npos) << o.text;
  EXPECT_FALSE(fs::exists(out / "series.csv")) << "a refused scene started a run";
}

}  // namespace
