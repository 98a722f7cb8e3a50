// The fabric in a run's files: every snapshot's fabric.json is the fabric recomputed from the
// snapshot's own contacts, grains and cell, and the series row of that step carries the same
// numbers; the fabric columns come after every earlier column, which keep their place.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "ovallab/files/fabric_io.h"
#include "ovallab/protocol/run.h"

namespace ovallab {
namespace {

namespace fs = std::filesystem;

TEST(FabricOutput, SnapshotFabricIsTheFabricOfItsOwnFiles) {
  const fs::path d = fs::temp_directory_path() / ("ovallab_fabric_tiny_" + std::to_string(::getpid()));
  fs::remove_all(d);
  {
    ovallab::Run run(load_scene(OVALLAB_TESTDATA "/tiny.toml"), d.string());
    while (!run.done()) run.step();
    run.finish();
  }
  const auto rows = read_series_file((d / "series.csv").string());
  int checked = 0;
  for (const auto& e : fs::directory_iterator(d / "snapshots")) {
    std::ifstream in(e.path() / "fabric.json");
    ASSERT_TRUE(in) << e.path();
    const nlohmann::json j = nlohmann::json::parse(in);
    const SnapshotFabricInput input = read_snapshot_fabric_input(e.path().string());
    const Fabric f = fabric_of(input.contacts, input.grains);
    ASSERT_EQ(j["all"]["contacts"].get<std::int64_t>(), f.all.contacts);
    // the branches come back from the wrapped positions: equal to round-off
    EXPECT_NEAR(j["all"]["c"]["a"].get<double>(), f.all.c.a, 1e-12);
    EXPECT_NEAR(j["all"]["n"]["a"].get<double>(), f.all.n.a, 1e-12);
    EXPECT_NEAR(j["all"]["t"]["a"].get<double>(), f.all.t.a, 1e-12);
    EXPECT_NEAR(j["all"]["l"]["a"].get<double>(), f.all.l.a, 1e-9);
    EXPECT_NEAR(j["particles"]["p"]["a"].get<double>(), f.p.a, 1e-12);
    EXPECT_EQ(j["strong"]["contacts"].get<std::int64_t>(), f.strong.contacts);
    double mean = 0;
    for (double v : j["rose"]["count"]) mean += v;
    EXPECT_NEAR(mean / j["rose"]["bins"].get<double>(), f.all.contacts ? 1.0 : 0.0, 1e-12);
    // the row of the snapshot's step, printed to 6 digits
    const long long step = std::stoll(e.path().filename().string());
    for (const auto& r : rows)
      if (r.step == step) {
        EXPECT_NEAR(r.a_c, f.all.c.a, 1e-5 * std::max(1.0, f.all.c.a));
        EXPECT_NEAR(r.a_n_strong, f.strong.n.a, 1e-5 * std::max(1.0, f.strong.n.a));
        EXPECT_NEAR(r.a_p, f.p.a, 1e-5);
        ++checked;
      }
  }
  EXPECT_GE(checked, 3);  // the end of the compression and the two reversals at least
  fs::remove_all(d);
}

TEST(FabricOutput, FabricColumnsComeAfterEveryEarlierColumn) {
  // the columns before the fabric, in their order: a reader of older series finds them in place
  const std::vector<std::string> before = {
      "step", "time_s", "stage", "cycle", "phase", "eps_1", "eps_2", "eps_v", "gamma", "sxx_Pa", "syy_Pa",
      "sxy_Pa", "p_Pa", "q_Pa", "q_over_p", "void_ratio", "Z", "Z_mech", "n_contacts", "n_sliding", "ke_J",
      "unbalanced", "inertial_number", "dt_s", "work_J", "elastic_J", "friction_J", "local_damping_J",
      "dashpot_J", "global_damping_J", "energy_residual"};
  const auto cols = series_columns();
  ASSERT_GT(cols.size(), before.size());
  for (std::size_t k = 0; k < before.size(); ++k) EXPECT_EQ(cols[k], before[k]) << k;
  EXPECT_EQ(cols[before.size()], "a_c");
}

}  // namespace
}  // namespace ovallab
