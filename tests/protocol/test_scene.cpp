// Scene files: every error path names the key, the file and the line; defaults resolve.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

#include "ovallab/engine/error.h"
#include "ovallab/protocol/scene.h"
#include "ovallab/protocol/schema.h"
#include "../common/scratch.h"

namespace ovallab {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "bad.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const char* kStages = R"(
[[stage]]
type = "compression"
[[stage]]
type = "cyclic_shear"
)";

TEST(Scene, UnknownKeyNamesKeyFileAndLine) {
  const std::string m = error_of(std::string("name = \"x\"\n[material]\nkn_N_m = 1e8\nstifness = 3\n") + kStages);
  EXPECT_NE(m.find("bad.toml:4"), std::string::npos) << m;
  EXPECT_NE(m.find("'stifness'"), std::string::npos) << m;
  EXPECT_NE(m.find("not a known key"), std::string::npos) << m;
  EXPECT_NE(m.find("kn_N_m"), std::string::npos) << m;  // lists the known keys
}

TEST(Scene, WrongTypeIsAnError) {
  const std::string m = error_of(std::string("[sample]\nrows = \"many\"\n") + kStages);
  EXPECT_NE(m.find("bad.toml:2"), std::string::npos) << m;
  EXPECT_NE(m.find("'rows' must be an integer"), std::string::npos) << m;
}

TEST(Scene, OutOfRangeIsAnError) {
  const std::string m = error_of(std::string("[material]\ndamping_coefficient = 1.5\n") + kStages);
  EXPECT_NE(m.find("bad.toml:2"), std::string::npos) << m;
  EXPECT_NE(m.find("out of range"), std::string::npos) << m;
  const std::string s = error_of("[[stage]]\ntype = \"constant_volume\"\namplitude = 0.01\ncsr = 0.2\n");
  EXPECT_NE(s.find("exactly one reversal rule"), std::string::npos) << s;
  const std::string q = error_of("[[stage]]\ntype = \"cyclic_shear\"\nq_over_p_limit = 0.5\n");
  EXPECT_NE(q.find("type = \"stress_cycles\" with csr = limit"), std::string::npos) << q;
  const std::string d = error_of(std::string("[material]\ndamping = \"viscous\"\n") + kStages);
  EXPECT_NE(d.find("not one of"), std::string::npos) << d;
}

// the rolling law's coefficient: in range, and only with the rolling law
TEST(Scene, RollingCoefficientOutOfRangeOrWithoutItsLawIsRefused) {
  const std::string r = error_of(std::string("[material]\ncontact_law = \"rolling\"\nrolling_friction = 1.5\n") + kStages);
  EXPECT_NE(r.find("bad.toml:3"), std::string::npos) << r;
  EXPECT_NE(r.find("'rolling_friction' = 1.5 is out of range; allowed 0 .. 1"), std::string::npos) << r;
  const std::string w = error_of(std::string("[material]\nrolling_friction = 0.1\n") + kStages);
  EXPECT_NE(w.find("belongs to the rolling law; add contact_law = \"rolling\""), std::string::npos) << w;
  const Scene ok = parse_scene(std::string("[material]\ncontact_law = \"rolling\"\nrolling_friction = 0.1\n") + kStages, "ok.toml");
  EXPECT_EQ(ok.material.contact_law, "rolling");
  EXPECT_EQ(ok.material.params<RollingResistance>().rolling_friction, 0.1);
  // the resolved scene names the law's keys, and reads back to the same law
  const Scene again = parse_scene(scene_to_toml(ok), "again.toml");
  EXPECT_EQ(again.material.params<RollingResistance>().rolling_friction, 0.1);
  EXPECT_EQ(scene_to_toml(parse_scene(kStages, "linear.toml")).find("rolling_friction = "), std::string::npos);
}

TEST(Scene, MalformedTomlAndMissingFile) {
  const std::string m = error_of("name = \n");
  EXPECT_NE(m.find("bad.toml:1"), std::string::npos) << m;
  EXPECT_NE(m.find("malformed TOML"), std::string::npos) << m;
  try {
    load_scene("/nonexistent/scene.toml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open scene file"), std::string::npos);
  }
  EXPECT_NE(error_of("name = \"no stages\"\n").find("no [[stage]]"), std::string::npos);
}

TEST(Scene, MalformedCsvNamesTheLine) {
  const auto dir = ovallab::test::scratch("csv_test");
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "pack.csv") << "id,x,y,theta,a,b\n0,0.01,0.01,0,0.002,0.0015\n1,0.03,zero,0,0.002,0.0015\n";
    std::ofstream(dir / "short.csv") << "id,x,y,theta,a,b\n0,0.01,0.01,0\n";
  }
  for (const auto& [file, want] : {std::pair{"pack.csv", "pack.csv:3"}, std::pair{"short.csv", "short.csv:2"}}) {
    const std::string text = std::string("[sample]\nimport_csv = \"") + (dir / file).string() +
                             "\"\ncell_x_m = 0.1\ncell_y_m = 0.1\n" + kStages;
    try {
      build_sample(parse_scene(text, (dir / "scene.toml").string()));
      FAIL() << file;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    }
  }
}

TEST(Scene, ImportedPackingKeepsPositionsAndShapes) {
  const auto dir = ovallab::test::scratch("csv_ok");
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "pack.csv") << "id,x,y,theta,a,b,r_end\n0,0.01,0.02,0.5,0.002,0.0015,0.001\n1,0.05,0.06,1.0,0.002,0.002\n";
  const std::string text = "[sample]\nimport_csv = \"pack.csv\"\ncell_x_m = 0.1\ncell_y_m = 0.2\n" + std::string(kStages);
  const Sample s = build_sample(parse_scene(text, (dir / "scene.toml").string()));
  ASSERT_EQ(s.particles.size(), 2u);
  EXPECT_DOUBLE_EQ(s.state.sx[0] * 0.1, 0.01);
  EXPECT_DOUBLE_EQ(s.state.sy[1] * 0.2, 0.06);
  EXPECT_DOUBLE_EQ(s.particles.shape[0].end_radius, 0.001);
  EXPECT_TRUE(s.particles.shape[1].disk);
}

TEST(Scene, ResolvedSceneRoundTrips) {
  const Scene a = load_scene(OVALLAB_ASSETS "/scenes/quick.toml");
  const Scene b = parse_scene(scene_to_toml(a), "resolved.toml");
  EXPECT_EQ(scene_to_toml(a), scene_to_toml(b));
  EXPECT_EQ(b.sample.columns, 16);
  EXPECT_EQ(b.stages.size(), 2u);
  EXPECT_DOUBLE_EQ(std::get<CyclicShearStage>(b.stages[1].params).strain_increment, 2e-7);
}

TEST(Scene, ReferenceScenesLoad) {
  for (const auto& e : std::filesystem::directory_iterator(OVALLAB_ASSETS "/scenes")) {
    if (e.path().extension() != ".toml") continue;
    EXPECT_NO_THROW(load_scene(e.path().string())) << e.path();
  }
}

TEST(Scene, GeneratedSampleHasNoOverlaps) {
  Scene s = load_scene(OVALLAB_ASSETS "/scenes/quick.toml");
  Simulation sim = build_simulation(s);
  sim.evaluate();
  EXPECT_EQ(sim.stress().n_contacts, 0);
  EXPECT_EQ(sim.particles().size(), 512u);
}

// the scene-key table of docs/scenes.md is made from the schema, so the two cannot drift apart
TEST(Schema, SceneDocTableIsTheSchema) {
  std::ifstream in(OVALLAB_SCENE_DOC);
  ASSERT_TRUE(in) << OVALLAB_SCENE_DOC << " is missing";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string readme = ss.str();
  const auto begin = readme.find("<!-- scene-table:begin");
  const auto end = readme.find("<!-- scene-table:end");
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  const auto first = readme.find('\n', begin) + 1;
  EXPECT_EQ(readme.substr(first, end - first), schema::markdown_table())
      << "the scene table of docs/scenes.md is stale: run bash tools/scene-table.sh";
}

// every key reads back what scene_to_toml writes, and a wrong value is refused naming the key
TEST(Schema, EveryKeyRoundTripsAndIsRangeChecked) {
  const Scene a = load_scene(OVALLAB_ASSETS "/scenes/quick.toml");
  const Scene b = parse_scene(scene_to_toml(a), "resolved.toml");
  for (const auto& k : schema::keys()) {
    const Stage* sa = nullptr;
    const Stage* sb = nullptr;
    for (std::size_t i = 0; i < a.stages.size(); ++i)
      if (k.table == "stage" || k.table == a.stages[i].type()) {
        sa = &a.stages[i];
        sb = &b.stages[i];
        break;
      }
    if (k.in_stage() && !sa) continue;
    EXPECT_TRUE(k.get(a, sa) == k.get(b, sb)) << k.table << "." << k.name;
    if (k.type == schema::Type::Number && std::isfinite(k.hi) && !k.in_stage()) {
      const std::string table = k.table.empty() ? "" : "[" + k.table + "]\n";
      const std::string m = error_of(table + k.name + " = " + std::to_string(2 * k.hi + 1) + "\n" + kStages);
      EXPECT_NE(m.find("'" + k.name + "'"), std::string::npos) << k.name << ": " << m;
      EXPECT_NE(m.find("out of range"), std::string::npos) << k.name << ": " << m;
    }
  }
}

// [output] figure_formats: a list of the formats, each once; anything else named with the fix
TEST(Scene, FigureFormatsAreAListOfKnownFormats) {
  EXPECT_EQ(parse_scene(std::string("[output]\nfigure_formats = [\"pdf\", \"png\"]\n") + kStages, "ok.toml").output.figure_formats,
            (std::vector<std::string>{"pdf", "png"}));
  EXPECT_EQ(parse_scene(kStages, "default.toml").output.figure_formats, std::vector<std::string>{"png"});
  const struct {
    const char* value;
    const char* says;
  } bad[] = {{"[\"png\", \"eps\"]", "holds \"eps\", which is not one of \"png\", \"pdf\", \"svg\""},
             {"[\"pdf\", \"pdf\"]", "holds \"pdf\" twice"},
             {"[]", "must be a non-empty list of strings"},
             {"\"pdf\"", "must be a non-empty list of strings, e.g. [\"png\", \"pdf\", \"svg\"]"},
             {"[1]", "must hold strings only"}};
  for (const auto& b : bad) {
    const std::string m = error_of(std::string("[output]\nfigure_formats = ") + b.value + "\n" + kStages);
    EXPECT_NE(m.find("bad.toml:2: [output] key 'figure_formats' "), std::string::npos) << b.value << ": " << m;
    EXPECT_NE(m.find(b.says), std::string::npos) << b.value << ": " << m;
  }
  // the resolved scene writes it back as TOML
  Scene s = parse_scene(kStages, "default.toml");
  s.output.figure_formats = {"svg", "png"};
  EXPECT_NE(scene_to_toml(s).find("figure_formats = [\"svg\", \"png\"]"), std::string::npos);
  EXPECT_EQ(parse_scene(scene_to_toml(s), "again.toml").output.figure_formats, s.output.figure_formats);
}

// overrides (the trade command's --vary, the sweep's grid) set keys as the file would
TEST(Schema, OverridesSetKeysAndNameBadOnes) {
  const Scene s = load_scene(OVALLAB_ASSETS "/scenes/quick.toml",
                             {"material.kn_N_m=1e7", "stage.2.strain_increment=4e-7", "seed=9", "time.dt_fraction=0.1"});
  EXPECT_DOUBLE_EQ(s.material.kn_N_m, 1e7);
  EXPECT_DOUBLE_EQ(std::get<CyclicShearStage>(s.stages[1].params).strain_increment, 4e-7);
  EXPECT_EQ(s.seed, 9u);
  EXPECT_EQ(s.sample.seed, 9u);
  const auto err = [](const std::vector<std::string>& o) {
    try {
      load_scene(OVALLAB_ASSETS "/scenes/quick.toml", o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err({"material.stiffness=3"}).find("not a known key of [material]"), std::string::npos);
  EXPECT_NE(err({"stage.5.friction=0.1"}).find("has 2 stages"), std::string::npos);
  EXPECT_NE(err({"material.kn_N_m=-1"}).find("out of range"), std::string::npos);
  EXPECT_NE(err({"material.damping=dashpot"}).find("strings need quotes"), std::string::npos);
  EXPECT_NE(err({"kn_N_m"}).find("has no '='"), std::string::npos);
}

// what an override changed is recorded in the scene, survives its scene.toml, and names it
TEST(Schema, OverridesAreRecordedAndTitleTheScene) {
  const Scene s = load_scene(OVALLAB_ASSETS "/scenes/quick.toml",
                             {"sample.aspect_ratio=1.25", "threads=1", "output.series_every=50", "seed=4"});
  EXPECT_EQ(s.overridden, "sample.aspect_ratio=1.25; threads=1; output.series_every=50; seed=4");
  // the title leaves out what changes no result: threads and the output
  EXPECT_EQ(scene_title(s), "quick [sample.aspect_ratio=1.25; seed=4]");
  EXPECT_EQ(overridden_keys(s).size(), 4u);
  // its resolved scene keeps the record; another override of the same key replaces the value
  const Scene again = parse_scene(scene_to_toml(s), "run/scene.toml", {"seed=5", "material.kn_N_m=5e7"});
  EXPECT_EQ(again.overridden, "sample.aspect_ratio=1.25; threads=1; output.series_every=50; seed=5; material.kn_N_m=5e7");
  EXPECT_EQ(scene_title(again), "quick [sample.aspect_ratio=1.25; seed=5; material.kn_N_m=5e7]");
  // a scene as written is titled by its name alone
  EXPECT_EQ(scene_title(load_scene(OVALLAB_ASSETS "/scenes/quick.toml")), "quick");
  Scene live = s;
  record_override(live, "time.dt_s=2e-06");
  EXPECT_EQ(scene_title(live), "quick [sample.aspect_ratio=1.25; seed=4; time.dt_s=2e-06]");
}

// a mixture of shapes: one way to give the shape, one fraction per shape adding up to 1, and the
// resolved scene reads back to the same mixture (it wrote `aspect_ratios = []` once, which it
// then refused)
TEST(Scene, MixtureOfShapesIsCheckedAndRoundTrips) {
  const std::string both = error_of(std::string("[sample]\naspect_ratio = 1.43\naspect_ratios = [1.43, 1.0]\n") + kStages);
  EXPECT_NE(both.find("keep one"), std::string::npos) << both;
  const std::string alone = error_of(std::string("[sample]\nnumber_fractions = [0.5, 0.5]\n") + kStages);
  EXPECT_NE(alone.find("give the mixture's aspect ratios too"), std::string::npos) << alone;
  const std::string count = error_of(std::string("[sample]\naspect_ratios = [1.43, 1.0]\nnumber_fractions = [1.0]\n") + kStages);
  EXPECT_NE(count.find("one fraction per aspect ratio"), std::string::npos) << count;
  const std::string sum = error_of(std::string("[sample]\naspect_ratios = [1.43, 1.0]\nnumber_fractions = [0.5, 0.4]\n") + kStages);
  EXPECT_NE(sum.find("make them add up to 1"), std::string::npos) << sum;
  const Scene mix = parse_scene(std::string("[sample]\naspect_ratios = [1.43, 1.0]\nnumber_fractions = [0.6, 0.4]\n") + kStages, "mix.toml");
  const std::string text = scene_to_toml(mix);
  EXPECT_EQ(text.find("aspect_ratio = "), std::string::npos) << text;
  const Scene again = parse_scene(text, "again.toml");
  EXPECT_EQ(again.sample.aspect_ratios, (std::vector<double>{1.43, 1.0}));
  EXPECT_EQ(again.sample.number_fractions, (std::vector<double>{0.6, 0.4}));
  // one shape: neither mixture key in the resolved scene
  const std::string one = scene_to_toml(parse_scene(kStages, "one.toml"));
  EXPECT_EQ(one.find("aspect_ratios"), std::string::npos) << one;
  EXPECT_EQ(one.find("number_fractions"), std::string::npos) << one;
  EXPECT_NO_THROW(parse_scene(one, "one-again.toml"));
}

TEST(Scene, BothTimeStepsAreRefused) {
  const std::string m = error_of(std::string("[time]\ndt_s = 1e-6\ndt_fraction = 0.1\n") + kStages);
  EXPECT_NE(m.find("both dt_s and dt_fraction"), std::string::npos) << m;
}

TEST(Scene, NameWithQuotesAndBackslashRoundTrips) {
  const Scene a = parse_scene(std::string("name = \"a \\\"b\\\" \\\\ c\"\n") + kStages, "q.toml");
  EXPECT_EQ(a.name, "a \"b\" \\ c");
  EXPECT_EQ(parse_scene(scene_to_toml(a), "r.toml").name, a.name);
}

TEST(Scene, DirectoryOrFifoIsNotAScene) {
  try {
    load_scene(OVALLAB_ASSETS "/scenes");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is not a scene file but a directory"), std::string::npos) << e.what();
  }
  const std::string fifo = ovallab::test::scratch("fifo.toml").string();
  std::filesystem::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  try {
    load_scene(fifo);  // must not block reading it
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("special file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ovallab

namespace ovallab {
namespace {

double shear_increment(const Scene& s) { return s.stages.at(1).as<CyclicShearStage>()->strain_increment; }

TEST(Scene, PresetFillsTheKeysTheFileDoesNotGive) {
  const std::string given = "[[stage]]\ntype = \"compression\"\n[[stage]]\ntype = \"cyclic_shear\"\nstrain_increment = 3e-7\n";
  EXPECT_EQ(shear_increment(parse_scene(std::string("preset = \"fast\"\n") + kStages, "p.toml")), 1e-6);
  EXPECT_EQ(shear_increment(parse_scene(std::string("preset = \"balanced\"\n") + kStages, "p.toml")), 5e-7);
  // the file's own value stays; a preset on the command line sets it over the file
  EXPECT_EQ(shear_increment(parse_scene("preset = \"fast\"\n" + given, "p.toml")), 3e-7);
  EXPECT_EQ(shear_increment(parse_scene(given, "p.toml", {"preset=\"fast\""})), 1e-6);
  // and --set after the preset wins over both
  EXPECT_EQ(shear_increment(parse_scene(given, "p.toml", {"preset=\"fast\"", "stage.2.strain_increment=4e-7"})), 4e-7);
  // the resolved scene names the preset and reads back to the same values
  const Scene s = parse_scene(given, "p.toml", {"preset=\"balanced\""});
  const Scene again = parse_scene(scene_to_toml(s), "again.toml");
  EXPECT_EQ(again.preset, "balanced");
  EXPECT_EQ(shear_increment(again), 5e-7);
  const std::string m = error_of(std::string("preset = \"fastest\"\n") + kStages);
  EXPECT_NE(m.find("unknown preset 'fastest'"), std::string::npos) << m;
  EXPECT_NE(m.find("balanced"), std::string::npos) << m;
}

}  // namespace
}  // namespace ovallab
