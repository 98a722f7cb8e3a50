// The sweep file read as a scene is (issue 17, item 9): one schema, unknown keys, types and
// ranges refused naming the file, the line and the key; and the docs' table made from it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "../common/test_files.h"
#include "ovallab/engine/error.h"
#include "ovallab/files/sweep_file.h"

namespace ovallab {
namespace {

namespace fs = std::filesystem;
using test::slurp;

std::string error_of(const std::function<void()>& f) { return test::error_of<Error>(f); }

// the sweep file's schema refuses what issue 17 (item 9) found accepted, naming file, line and key
TEST(SweepFile, ReadLikeASceneWithOneSchema) {
  const fs::path d = test::scratch_dir("sweep_file", "reader");
  const std::string scene = std::string("scene = \"") + OVALLAB_TESTDATA + "/tiny.toml\"\n";
  const std::string head = scene + "[grid]\nseed = [1, 2]\n";
  const auto read = [&](const std::string& text) {
    std::ofstream(d / "s.toml") << text;
    return error_of([&] { read_sweep_file((d / "s.toml").string()); });
  };
  EXPECT_EQ(read(head), "");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + "[run]\njob = 2\n", "s.toml:5: [run] key 'job' is not a known key (known here: jobs, threads)"},
      {head + "[run]\nthread = 2\n", "[run] key 'thread' is not a known key"},
      {head + "[slurm]\npartiton = \"x\"\n", "[slurm] key 'partiton' is not a known key"},
      {head + "[run]\nthreads = \"4\"\n", "s.toml:5: [run] key 'threads' must be an integer"},
      {head + "[run]\nthreads = 2.5\n", "[run] key 'threads' must be an integer"},
      {head + "[run]\njobs = -1\n", "[run] key 'jobs' = -1 is out of range; allowed 0 .. 4096"},
      {scene + "run = 3\n" + head.substr(scene.size()), "s.toml:2: key 'run' must be a table [run]"},
      {head + "[slurm]\ntime_factor = -1\n", "[slurm] key 'time_factor' = -1 is out of range"},
      {head + "[slurm]\ntime_factor = nan\n", "[slurm] key 'time_factor' = nan is out of range"},
      {head + "[slurm]\npartition = \"debug; touch PWNED #\"\n", "s.toml:5: [slurm] key 'partition' = \"debug; touch PWNED #\" is not a plain name"},
      {head + "[slurm]\naccount = \"a'b\"\n", "[slurm] key 'account' = \"a'b\" is not a plain name"},
      {scene + "extra = 1\n" + head.substr(scene.size()), "s.toml:2: key 'extra' is not a known key"},
      {head + "\"material.kn_N_m\" = [1e8, -1]\n", "s.toml:4: [grid] key 'material.kn_N_m' = -1: "},
      {head + "\"material.stiffness\" = [1]\n", "not a known key of [material]"},
      {head + "threads = [1, 2]\n", "[grid] key 'threads' changes no result"},
      {head + "\"sample.rows\" = []\n", "must be a non-empty list"},
      {head + "\"sample.rows\" = [{a = 1}]\n", "each value is a number, a string"},
      {"[grid]\nseed = [1]\n", "give the base scene"},
      {std::string("scene = \"") + OVALLAB_TESTDATA + "/tiny.toml\"\n", "give the keys to vary in [grid]"},
      {"scene = \"/nonexistent.toml\"\n[grid]\nseed = [1]\n", "cannot open scene file '/nonexistent.toml'"},
      {"scene = ", "s.toml:1: malformed TOML"},
  };
  for (const auto& [text, want] : cases) {
    const std::string m = read(text);
    EXPECT_NE(m.find(want), std::string::npos) << text << "\nwant: " << want << "\ngot: " << m;
  }
  // an integer where a number goes is that number (before: time_factor = 3 was silently 2)
  std::ofstream(d / "s.toml") << head + "[slurm]\ntime_factor = 3\n[run]\nthreads = 2\njobs = 3\n";
  const SweepSpec s = read_sweep_file((d / "s.toml").string());
  EXPECT_EQ(s.time_factor, 3.0);
  EXPECT_EQ(s.threads, 2);
  EXPECT_EQ(s.jobs, 3);
  const auto points = sweep_points(s);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[1].id, "p001");
  EXPECT_TRUE(is_point_id("p001"));
  for (const char* bad : {"p000/../p001", "../x", "p", "p01a", ""}) EXPECT_FALSE(is_point_id(bad)) << bad;
}

// Issue 34, items 11 and 13: "stage.02.cycles" and "stage.2.cycles" were both taken and every
// point ran the second; an unquoted sample.rows was "key 'sample' must be a non-empty list"
TEST(SweepFile, OneSpellingPerKeyAndDottedKeysQuoted) {
  const fs::path d = test::scratch_dir("sweep_file", "spellings");
  const std::string head = std::string("scene = \"") + OVALLAB_TESTDATA + "/tiny.toml\"\n[grid]\nseed = [1, 2]\n";
  const auto read = [&](const std::string& text) {
    std::ofstream(d / "s.toml") << text;
    return error_of([&] { read_sweep_file((d / "s.toml").string()); });
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + "\"stage.02.cycles\" = [2]\n\"stage.2.cycles\" = [3]\n",
       "s.toml:5: [grid] keys 'stage.02.cycles' (line 4) and 'stage.2.cycles' are one scene key (stage.2.cycles), spelt twice"},
      {head + "\"stage.2.cycles\" = [3]\n\"stage.02.cycles\" = [2]\n",
       "[grid] keys 'stage.02.cycles' (line 5) and 'stage.2.cycles' are one scene key"},
      {head + "sample.rows = [12, 14]\n",
       "s.toml:4: [grid] key 'sample.rows' is read as a table 'sample' (TOML splits an unquoted key at its dots): quote it, "
       "\"sample.rows\" = [...]"},
      {head + "stage.2.cycles = [1]\n", "[grid] key 'stage.2.cycles' is read as a table 'stage'"},
  };
  for (const auto& [text, want] : cases) {
    const std::string m = read(text);
    EXPECT_NE(m.find(want), std::string::npos) << text << "\nwant: " << want << "\ngot: " << m;
  }
  EXPECT_EQ(read(head + "\"stage.2.cycles\" = [2, 3]\n"), "");
}

TEST(SweepFile, DocTableIsTheSchema) {
  const std::string doc = slurp(OVALLAB_SWEEP_DOC);
  const auto begin = doc.find("<!-- sweep-table:begin");
  const auto end = doc.find("<!-- sweep-table:end");
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  const auto first = doc.find('\n', begin) + 1;
  EXPECT_EQ(doc.substr(first, end - first), sweep_keys_markdown())
      << "the sweep table of docs/sweeps.md is stale: run bash tools/scene-table.sh";
}

}  // namespace
}  // namespace ovallab
