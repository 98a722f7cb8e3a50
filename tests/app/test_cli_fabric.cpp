// The fabric from the command line: ovallab info of a run directory, the rose and fabric
// figures of its snapshots, and their mistakes named.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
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

}  // namespace
