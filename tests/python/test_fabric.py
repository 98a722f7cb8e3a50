"""The fabric from Python: the engine's one definition, for a run, a snapshot and arrays."""
import os
import subprocess

import numpy as np

import ovallab

BIN = os.environ["OVALLAB_BIN"]
TINY = os.path.join(os.environ["OVALLAB_TESTDATA"], "tiny.toml")


def test_three_contacts_by_hand():
    s = np.sqrt(0.5)
    f = ovallab.fabric_of([1, 0, s], [0, 1, s], [2, 1, 1.5], [0.5, -0.2, 0], [2e-3, 0, 1e-3], [0.2e-3, 1.5e-3, 1e-3])
    # phi = [0.5 1/6; 1/6 0.5]: a_c = 2/3 at 45 degrees; the strong network is the contact along x
    assert abs(f["all"]["a_c"] - 2 / 3) < 1e-15
    assert abs(f["all"]["c"]["theta_deg"] - 45) < 1e-12
    assert abs(f["all"]["f0"] - 1.3) < 1e-15
    assert f["strong"]["contacts"] == 1 and abs(f["strong"]["a_c"] - 2) < 1e-15
    aligned = ovallab.fabric_of([1], [0], [1], [0], [1e-3], [0], theta=[0.3, 0.3, 0.3])
    assert abs(aligned["a_p"] - 2) < 1e-14


def test_run_fabric_is_the_snapshot_fabric_of_the_cli(tmp_path):
    subprocess.run([BIN, "run", TINY, "--out", str(tmp_path / "cli"), "--set", "output.snapshot_every=3000",
                    "--stop-after", "3000", "--quiet", "--no-figures", "--no-frames"], check=True)
    run = ovallab.Run(ovallab.Scene(TINY))
    run.step(3000)
    mine = run.fabric()
    snap = str(tmp_path / "cli" / "snapshots" / "3000")
    theirs = ovallab.snapshot_fabric(snap)
    assert mine["all"]["contacts"] == theirs["all"]["contacts"] > 0
    for k in ("a_c", "a_n", "a_t", "a_l"):
        assert abs(mine["all"][k] - theirs["all"][k]) < 1e-9, k
    # the series row of that step carries the same numbers
    assert abs(run.series().a_c.iloc[-1] - mine["all"]["a_c"]) < 1e-5
    c = run.fabric_contacts()
    assert len(c["fn"]) == mine["all"]["contacts"]
    assert np.all((c["angle_deg"] >= 0) & (c["angle_deg"] < 180))
    assert c["strong"].sum() == mine["strong"]["contacts"]
    rose = run.rose(bins=12)
    assert len(rose["count"]) == 12 and abs(np.mean(rose["count"]) - 1) < 1e-12
    assert abs(np.mean(ovallab.snapshot_rose(snap, 12)["count"]) - 1) < 1e-12


def test_shear_measures_of_a_run(tmp_path):
    run = ovallab.Run(ovallab.Scene(TINY), str(tmp_path / "r"))
    run.until("done")
    run.finish()
    m = ovallab.shear_measures(str(tmp_path / "r"))
    s = run.series()
    rev = s[(s.stage == 1)].groupby(["cycle", "phase"], sort=False).tail(1)
    # the reversals are the ends of the half cycles; the loss is counted from the start
    assert abs(m["r1_Z"] - rev.Z.iloc[0]) < 1e-5 and abs(m["r2_qp"] - rev.q_over_p.iloc[1]) < 1e-5
    assert abs(m["r1_Z_loss"] - (m["start_Z"] - m["r1_Z"])) < 1e-5
    assert abs(m["r2_Z_loss"] - (m["r1_Z"] - m["r2_Z"])) < 1e-5
    assert m["r3_Z"] is None  # one cycle: no third reversal
    # a dissipating cycle: a clockwise loop of positive area
    assert m["loop_area_cycle_1"] > 0
    assert run.shear_measures()["r1_Z"] == m["r1_Z"]
