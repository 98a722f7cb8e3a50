// ovallab-gui's options probed as a careless user would: every bad value is refused before a
// window opens, with a non-zero exit and a message that names the option, with and without
// --screenshot --quit. (Before, --size -5x-5 aborted in GLFW, 99999999999x2 on an incomplete
// framebuffer, and a bad --tile or a failed --open was dropped with exit 0.)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../common/scratch.h"
#include "process.h"

namespace fs = std::filesystem;
using ovallab::test::run_program;
using ovallab::test::slurp_file;

namespace {

struct Case {
  std::vector<std::string> args;
  std::string names;  // what the message must name
};

std::string scratch(const std::string& name) { return ovallab::test::scratch("opt_" + name).string(); }

void write(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

// run directories that --open and --replay must refuse, each named by what is wrong with it
struct BadRuns {
  std::string empty, junk, damaged, no_scene, file, missing, good;
  BadRuns() {
    good = scratch("good");
    const auto r = run_program({OVALLAB_BIN, "run", OVALLAB_QUICK_SCENE, "--out", good, "--stop-after", "300", "--no-figures",
                                "--no-frames", "--quiet"},
                               scratch("good.log"));
    if (r.code != 0) throw std::runtime_error("cannot make a run: " + r.text);
    empty = scratch("empty");
    fs::create_directories(empty);
    junk = scratch("junk");
    write(junk + "/notes.txt", "not a run\n");
    write(junk + "/series.csv", "a,b\n1,2\n");
    damaged = scratch("damaged");
    fs::copy(good, damaged, fs::copy_options::recursive);
    std::string cp = slurp_file(damaged + "/checkpoint.bin");
    for (std::size_t k = cp.size() / 2; k < cp.size() / 2 + 16; ++k) cp[k] = static_cast<char>(~cp[k]);
    write(damaged + "/checkpoint.bin", cp);
    no_scene = scratch("no_scene");
    fs::copy(good, no_scene, fs::copy_options::recursive);
    fs::remove(no_scene + "/scene.toml");
    file = scratch("a_file.toml");
    write(file, "[[[ not a scene\n");
    missing = scratch("missing");
  }
};

}  // namespace

TEST(GuiOptions, EveryBadValueIsRefusedNamingTheOption) {
  const BadRuns runs;
  const std::string scene = OVALLAB_QUICK_SCENE, exists = scratch("exists.mp4");
  write(exists, "x");
  std::vector<Case> cases;
  for (const char* v : {"-5x-5", "99999999999x2", "0x0", "100x100", "8000x900", "1600x5000", "1600", "1600x", "x900",
                        "1600x900x2", "abc", "1.5x2", "", "0x10x0x10", " 1600x900", "4294968896x900"})
    cases.push_back({{scene, "--size", v}, "--size"});
  for (const char* v : {"0", "-1", "abc", "3x", "1025", "2x3x4", "4294967297", "4294967298x2", "", "x2", "1e2", "0x2"})
    cases.push_back({{scene, "--tile", v}, "--tile"});
  cases.push_back({{scene, "--tile", "1000"}, "--tile"});  // 5.1e8 grains: the engine says the memory it needs
  for (const char* v : {"abc", "1.5", "-1", "1e3", "0x10", "99999999999999999999", ""})
    cases.push_back({{scene, "--after-steps", v}, "--after-steps"});
  for (const char* v : {"5x", "0", "-1", "nan", "inf", "1001", ""}) cases.push_back({{scene, "--refresh", v}, "--refresh"});
  for (const char* v : {"0", "2", "nan", "-0.5"}) cases.push_back({{scene, "--window-share", v}, "--window-share"});
  for (const char* v : {"-1", "abc", "2097152", "1.5"}) cases.push_back({{scene, "--history-mb", v}, "--history-mb"});
  for (const char* v : {"0", "-5", "1.5", "4294967297000"}) cases.push_back({{scene, "--history-every", v}, "--history-every"});
  for (const char* v : {"movie.avi", "mp4", ""}) cases.push_back({{scene, "--record", v}, "--record"});
  cases.push_back({{scene, "--record", exists}, "--record"});
  for (const char* v : {"0", "x", "-3"}) cases.push_back({{scene, "--record-every", v}, "--record-every"});
  for (const char* v : {"0", "1000", "29.97"}) cases.push_back({{scene, "--record-fps", v}, "--record-fps"});
  for (const std::string& d : {runs.empty, runs.junk, runs.damaged, runs.no_scene, runs.file, runs.missing}) {
    cases.push_back({{scene, "--open", d}, "--open"});
    cases.push_back({{"--open", d}, "--open"});
    // a damaged checkpoint does not stop a replay of the series and snapshots (it says so)
    if (d != runs.damaged) cases.push_back({{"--replay", d}, "--replay"});
  }
  cases.push_back({{"--replay", runs.good, "--open", runs.good}, "--replay"});
  cases.push_back({{"--replay", runs.good, "--tile", "2"}, "--replay"});
  cases.push_back({{"--replay", runs.good, scene}, "--replay"});
  cases.push_back({{"--replay", runs.good, "--screenshot", runs.good + "/shot.png"}, "--screenshot"});
  cases.push_back({{"--tile", "2"}, "--tile"});
  cases.push_back({{runs.missing + ".toml"}, "scene"});
  cases.push_back({{runs.file}, "scene"});
  cases.push_back({{"--no-such-option"}, "--no-such-option"});
  cases.push_back({{scene, "--open"}, "--open"});
  int refused = 0, total = 0;
  for (const Case& c : cases)
    for (const bool automated : {false, true}) {
      std::vector<std::string> argv{OVALLAB_GUI_EXE};
      argv.insert(argv.end(), c.args.begin(), c.args.end());
      if (automated) argv.insert(argv.begin() + 1, {"--screenshot", scratch("never.png"), "--quit"});
      if (automated && c.names == "--screenshot") continue;  // the case is its own --screenshot
      std::string line;
      for (const auto& a : argv) line += " '" + a + "'";
      // no display: a refusal comes before any window, so none is needed
      const auto r = run_program(argv, scratch("opt.log"), 120, {"DISPLAY=", "WAYLAND_DISPLAY="});
      ++total;
      const bool ok = r.code > 0 && r.code < 128 && r.text.find(c.names) != std::string::npos &&
                      r.text.find("GLFW") == std::string::npos && r.text.find("glfw") == std::string::npos;
      refused += ok;
      EXPECT_TRUE(ok) << line << "\n  exit " << r.code << ": " << r.text;
      EXPECT_FALSE(fs::exists(scratch("never.png"))) << line;
    }
  std::printf("%d of %d bad command lines refused, each naming its option, before any window\n", refused, total);
  // what the refusals say, for one of each kind
  const auto say = [&](std::vector<std::string> args) {
    args.insert(args.begin(), OVALLAB_GUI_EXE);
    return run_program(args, scratch("say.log"), 120, {"DISPLAY="}).text;
  };
  EXPECT_NE(say({scene, "--tile", "1000"}).find("GB"), std::string::npos) << say({scene, "--tile", "1000"});
  EXPECT_NE(say({"--open", runs.damaged}).find("damaged"), std::string::npos) << say({"--open", runs.damaged});
  EXPECT_NE(say({scene, "--size", "-5x-5"}).find("e.g. --size 1600x900"), std::string::npos);
}

// good values pass the parser: the refusal that follows is the missing display's, not an option's
TEST(GuiOptions, GoodValuesReachTheWindow) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{OVALLAB_QUICK_SCENE, "--size", "1280x720", "--tile", "2x3", "--after-steps", "0"},
        std::vector<std::string>{OVALLAB_QUICK_SCENE, "--history-mb", "0", "--history-every", "1", "--refresh", "0.1"},
        std::vector<std::string>{OVALLAB_QUICK_SCENE, "--window-share", "1", "--record-every", "1", "--record-fps", "60"}}) {
    std::vector<std::string> argv{OVALLAB_GUI_EXE};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto r = run_program(argv, scratch("good_opts.log"), 120, {"DISPLAY=", "WAYLAND_DISPLAY="});
    EXPECT_EQ(r.code, 1) << r.text;
    EXPECT_NE(r.text.find("cannot initialise GLFW"), std::string::npos) << r.text;
  }
  const auto help = run_program({OVALLAB_GUI_EXE, "--help"}, scratch("help.log"));
  EXPECT_EQ(help.code, 0);
  for (const char* o : {"--replay", "--history-mb", "--record", "--tile", "--size"})
    EXPECT_NE(help.text.find(o), std::string::npos) << o;
  const auto version = run_program({OVALLAB_GUI_EXE, "--version"}, scratch("version.log"));
  EXPECT_EQ(version.code, 0);
  EXPECT_EQ(version.text.rfind("ovallab-gui ", 0), 0u) << version.text;
}
