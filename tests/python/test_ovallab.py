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


PARTICLE_VIEWS = ["theta", "vx", "vy", "omega", "fx", "fy", "torque"]
CONTACT_COLUMNS = ["nx", "ny", "overlap", "fn", "ft"]


def assert_is_the_cli_snapshot(run, snap):
    """Every array of the run equals the CLI's snapshot of the same step, to the bit."""
    p = csv_columns(snap / "particles.csv")
    xy = run.positions()
    # 17 digits in the files: the doubles themselves
    assert np.array_equal(xy[:, 0], p["x"]) and np.array_equal(xy[:, 1], p["y"])
    for name in PARTICLE_VIEWS:
        assert np.array_equal(getattr(run, name), p[name]), name
    assert np.array_equal(run.n_contacts, p["n_contacts"].astype(np.int32))
    shapes = run.shapes()
    for name in ["a", "b", "r_end"]:
        assert np.array_equal(shapes[name], p[name]), name
    c = csv_columns(snap / "contacts.csv")
    contacts = run.contacts()
    assert len(contacts["fn"]) == len(c["fn"]) > 0
    for name in ["i", "j"]:
        assert np.array_equal(contacts[name], c[name].astype(np.int32)), name
    for name in CONTACT_COLUMNS:
        assert np.array_equal(contacts[name], c[name]), name
    assert np.array_equal(contacts["sliding"], c["sliding"].astype(np.uint8))
    # the contact point: the file holds the centre of i plus the point, in the same arithmetic
    i = contacts["i"]
    assert np.array_equal(xy[i, 0] + contacts["cx"], c["cx"]) and np.array_equal(xy[i, 1] + contacts["cy"], c["cy"])
    cell = json.loads((snap / "cell.json").read_text())
    assert np.array_equal(run.stress, np.array(cell["stress_Pa"]))
    assert np.array_equal(run.cell, np.array(cell["H_m"]))


def test_arrays_are_the_cli_snapshot_bit_for_bit(tmp_path):
    # the CLI stops at step 3000 with a snapshot; Python steps the same scene to 3000
    cli("run", TINY, "--out", str(tmp_path / "cli"), "--set", "output.snapshot_every=3000", "--stop-after", "3000")
    run = ovallab.Run(ovallab.Scene(TINY))
    run.step(3000)
    assert run.step_count == 3000
    assert_is_the_cli_snapshot(run, tmp_path / "cli" / "snapshots" / "3000")


def read_everything(run):
    """What a user reads while stepping: every view, copy and measure the module offers."""
    total = 0.0
    for name in ["sx", "sy"] + PARTICLE_VIEWS:
        total += float(np.sum(getattr(run, name)))
    total += float(np.sum(run.n_contacts)) + float(np.sum(run.positions()))
    total += float(np.sum(run.contacts()["fn"])) + float(np.sum(run.stress)) + float(np.sum(run.cell))
    run.measure(), run.series_dict(), run.shapes(), run.stage, run.phase, run.cycle, run.events
    return total


def test_reading_every_view_between_steps_leaves_the_cli_run(tmp_path):
    # the shear of the tiny scene in batches of 37 steps, everything read between batches: the
    # same bits as the CLI's run (reading a view once marked the state edited, so the next step
    # advanced the tangential springs twice: a different trajectory)
    # (the shear starts near step 34 100: friction, so tangential springs, from there on)
    stop = 36000
    cli("run", TINY, "--out", str(tmp_path / "cli"), "--set", f"output.snapshot_every={stop}", "--stop-after", str(stop))
    # the same scene (a checkpoint holds the scene it was written with, format 6)
    run = ovallab.Run(ovallab.Scene(TINY, [f"output.snapshot_every={stop}"]))
    while run.step_count < stop and not run.done:
        run.step(min(500 if run.step_count < 34000 else 37, stop - run.step_count))
        assert np.isfinite(read_everything(run))
    assert run.step_count == stop
    assert_is_the_cli_snapshot(run, tmp_path / "cli" / "snapshots" / str(stop))
    run.save(str(tmp_path / "py"))
    assert (tmp_path / "py" / "series.csv").read_bytes() == (tmp_path / "cli" / "series.csv").read_bytes()
    assert (tmp_path / "py" / "checkpoint.bin").read_bytes() == (tmp_path / "cli" / "checkpoint.bin").read_bytes()


def test_views_are_read_only_and_edits_are_explicit():
    run = ovallab.Run(ovallab.Scene(TINY))
    run.step(3000)
    for name in ["sx", "sy", "n_contacts"] + PARTICLE_VIEWS:
        a = getattr(run, name)
        assert not a.flags["WRITEABLE"], name
        with pytest.raises(ValueError):
            a[0] = 0
    # an edit: one grain pushed into its first neighbour; the contacts are evaluated at once
    c = run.contacts()
    e = int(np.argmax(c["fn"]))
    i, j = int(c["i"][e]), int(c["j"][e])
    fn_before = float(c["fn"][e])
    sx, sy = run.sx.copy(), run.sy.copy()
    l = np.array([c["branch_x"][e], c["branch_y"][e]])
    push = 0.2 * c["overlap"][e] * l / np.linalg.norm(l)  # j moved towards i by a fifth of the overlap
    H = run.cell
    ds = np.linalg.solve(H, -push)
    sx[j] += ds[0]
    sy[j] += ds[1]
    run.set_state(sx=sx, sy=sy)
    assert np.array_equal(run.sx, sx) and np.array_equal(run.sy, sy)
    after = run.contacts()
    k = np.flatnonzero((after["i"] == i) & (after["j"] == j))
    assert len(k) == 1 and after["fn"][k[0]] > fn_before  # deeper, so a larger normal force now
    run.step(10)
    assert np.isfinite(run.vx).all()
    with pytest.raises(ovallab.Error, match="one per grain"):
        run.set_state(vx=np.zeros(3))
    with pytest.raises(ovallab.Error, match="not an editable array"):
        run.set_state(fx=np.zeros(len(sx)))
    with pytest.raises(ovallab.Error, match=r"omega\[0\] = nan \(grain 0\) is not a finite number"):
        run.set_state(omega=np.full(len(sx), np.nan))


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
    if not ovallab.has_renderer:
        pytest.skip("built without the renderer (-DOVALLAB_RENDER=OFF)")
    run = ovallab.Run(ovallab.Scene(TINY))
    run.step(3000)
    image = run.render(320, 240, "scene")  # a failure to draw fails the test
    assert image.shape == (240, 320, 3) and image.dtype == np.uint8
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 10  # grains, not one colour


def test_read_run_gives_the_cycles_to_liquefaction(tmp_path):
    """result.json (what the test stage found: N_L, where it fired, r_u_max) through read_run"""
    undrained = os.path.join(os.environ["OVALLAB_TESTDATA"], "..", "..", "..", "assets", "scenes", "undrained.toml")
    cli("run", undrained, "--out", str(tmp_path / "u"), "--set", "sample.columns=8", "--set", "sample.rows=16",
        "--set", "stage.2.cycles=3", "--set", "output.frame_every=0", "--set", "threads=1")
    d = ovallab.read_run(str(tmp_path / "u"))
    with open(tmp_path / "u" / "result.json") as f:
        stages = json.load(f)["stages"]
    assert [(r["stage"], r["type"]) for r in d["results"]] == [(2, "constant_volume")]  # numbered as --set stage.N
    assert d["results"][0] == stages[0]
    assert d["results"][0]["r_u_max"] == pytest.approx(float(np.max(d["series"]["r_u"])), abs=1e-8)  # series.csv: 9 digits
