"""The Python module against the command line: the same engine, so the same bits."""
import json
import os
import subprocess

import numpy as np
import pytest

import ovallab

BIN = os.environ["OVALLAB_BIN"]
TINY = os.path.join(os.environ["OVALLAB_TESTDATA"], "tiny.toml")


def cli(*args):
    subprocess.run([BIN, *args, "--quiet", "--no-figures", "--no-frames"], check=True)


def csv_columns(path):
    with open(path) as f:
        names = f.readline().strip().split(",")
        rows = [[float(c) for c in line.strip().split(",")] for line in f if line.strip()]
    return {n: np.array([r[k] for r in rows]) for k, n in enumerate(names)}


def test_arrays_are_the_cli_snapshot_bit_for_bit(tmp_path):
    # the CLI stops at step 3000 with a snapshot; Python steps the same scene to 3000
    cli("run", TINY, "--out", str(tmp_path / "cli"), "--set", "output.snapshot_every=3000", "--stop-after", "3000")
    run = ovallab.Run(ovallab.Scene(TINY))
    run.step(3000)
    assert run.step_count == 3000
    snap = tmp_path / "cli" / "snapshots" / "3000"
    p = csv_columns(snap / "particles.csv")
    xy = run.positions()
    # 17 digits in the files: the doubles themselves
    assert np.array_equal(xy[:, 0], p["x"]) and np.array_equal(xy[:, 1], p["y"])
    assert np.array_equal(run.theta, p["theta"])
    assert np.array_equal(run.vx, p["vx"]) and np.array_equal(run.omega, p["omega"])
    assert np.array_equal(run.fx, p["fx"])
    assert np.array_equal(run.n_contacts, p["n_contacts"].astype(np.int32))
    c = csv_columns(snap / "contacts.csv")
    contacts = run.contacts()
    assert len(contacts["fn"]) == len(c["fn"]) > 0
    assert np.array_equal(contacts["fn"], c["fn"]) and np.array_equal(contacts["i"], c["i"].astype(np.int32))
    cell = json.loads((snap / "cell.json").read_text())
    assert np.array_equal(run.stress, np.array(cell["stress_Pa"]))
    assert np.array_equal(run.cell, np.array(cell["H_m"]))


def test_views_follow_the_run_without_copying():
    run = ovallab.Run(ovallab.Scene(TINY))
    sx = run.sx
    assert not sx.flags["OWNDATA"]  # a view of the engine's array
    before = sx.copy()
    run.step(500)
    assert not np.array_equal(sx, before)  # the same view, moved on
    del run  # the view keeps the run alive
    assert np.isfinite(sx).all()


def test_series_and_until():
    run = ovallab.Run(ovallab.Scene(TINY))
    assert run.until("stage_end")
    assert run.stage == "cyclic shear"
    assert run.until("reversal")
    assert run.phase == "unloading" and run.cycle == 1
    s = run.series_dict()
    assert s["step"][-1] == run.step_count
    assert abs(s["eps_1"][-1] - 0.001) < 2e-6  # the reversal's row, at the amplitude
    frame = run.series()
    assert len(frame["q_over_p"]) == len(s["q_over_p"])


def test_scene_from_a_dict_and_back():
    scene = ovallab.Scene.from_dict({
        "name": "from python", "sample": {"columns": 6, "rows": 12, "aspect_ratio": 1.43},
        "stage": [{"type": "compression", "pressures_Pa": [5e4, 1e5], "max_strain_increment": 5e-5},
                  {"type": "cyclic_shear", "strain_increment": 1e-6, "amplitude": 0.001, "cycles": 1}]})
    d = scene.to_dict()
    assert d["name"] == "from python" and d["sample"]["columns"] == 6
    assert d["material"]["kn_N_m"] == 1e8  # a default, filled in
    # the same keys as the file: the tiny scene read from its file gives the same run
    a, b = ovallab.Run(scene), ovallab.Run(ovallab.Scene(TINY, ["name=\"from python\"", "seed=1"]))
    a.step(2000), b.step(2000)
    assert np.array_equal(a.sx, b.sx)


def test_errors_raise_with_the_cli_messages(tmp_path):
    with pytest.raises(ovallab.Error, match="cannot open scene file"):
        ovallab.Scene("/nonexistent.toml")
    with pytest.raises(ovallab.Error, match="not a known key"):
        ovallab.Scene.from_dict({"material": {"stiffness": 1}, "stage": [{"type": "compression"}]})
    with pytest.raises(ovallab.Error, match="out of range"):
        ovallab.Scene(TINY, ["material.kn_N_m=-1"])
    with pytest.raises(ovallab.Error, match="holds no run to resume"):
        ovallab.Run.resume(str(tmp_path))
    with pytest.raises(ovallab.Error, match="until"):
        ovallab.Run(ovallab.Scene(TINY)).until("lunch")


def test_checkpoint_from_python_resumes_in_the_cli(tmp_path):
    run = ovallab.Run(ovallab.Scene(TINY))
    run.step(1500)
    run.save(str(tmp_path / "py"))
    cli("run", "--resume", str(tmp_path / "py"), "--stop-after", "2500")
    cli("run", TINY, "--out", str(tmp_path / "ref"), "--stop-after", "2500")
    assert (tmp_path / "py" / "series.csv").read_bytes() == (tmp_path / "ref" / "series.csv").read_bytes()
    again = ovallab.Run.resume(str(tmp_path / "ref"))
    assert again.step_count == 2500
    d = ovallab.read_run(str(tmp_path / "ref"))
    assert d["scene"]["name"] == "tiny" and len(d["series"]["step"]) > 0


def test_a_frame_as_an_array():
    run = ovallab.Run(ovallab.Scene(TINY))
    run.step(3000)
    try:
        image = run.render(320, 240, "scene")
    except ovallab.Error as e:
        pytest.skip(str(e))
    assert image.shape == (240, 320, 3) and image.dtype == np.uint8
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 10  # grains, not one colour
