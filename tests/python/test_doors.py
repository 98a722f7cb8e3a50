"""The Python module's doors as strong as the command line's (issue 17): a save never overwrites
another run, Ctrl-C stops a long step, every bad input raises ovallab.Error with a message, and
a fuzz of scene dicts: each mutation refused with ovallab.Error or accepted and run, never another
exception, never a crash."""
import math
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import time

import pytest

import ovallab

BIN = os.environ["OVALLAB_BIN"]
TINY = os.path.join(os.environ["OVALLAB_TESTDATA"], "tiny.toml")


def cli(*args):
    subprocess.run([BIN, *args, "--quiet", "--no-figures", "--no-frames"], check=True)


def tree(d):
    """every file under d with its bytes"""
    out = {}
    for root, _, files in os.walk(d):
        for f in files:
            if f != ".lock":
                p = os.path.join(root, f)
                with open(p, "rb") as h:
                    out[os.path.relpath(p, d)] = h.read()
    return out


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    d = tmp_path_factory.mktemp("finished") / "run"
    cli("run", TINY, "--out", str(d))
    return d


def test_save_refuses_another_run(tmp_path, finished):
    # issue 17, item 4: Run(scene).save(DIR) on a finished run overwrote its series (861 rows
    # to 0), checkpoint and manifest
    done = tmp_path / "done"
    shutil.copytree(finished, done)
    before = tree(done)
    run = ovallab.Run(ovallab.Scene(TINY))
    run.step(100)
    with pytest.raises(ovallab.Error, match="already holds another run"):
        run.save(str(done))
    assert tree(done) == before
    # a later state of the same run replaces its own earlier save
    run.save(str(tmp_path / "mine"))
    run.step(100)
    run.save(str(tmp_path / "mine"))
    assert ovallab.Run.resume(str(tmp_path / "mine")).step_count == 200
    # a run resumed in memory from a directory saves back into it
    again = ovallab.Run.resume(str(tmp_path / "mine"))
    again.step(50)
    again.save(str(tmp_path / "mine"))
    assert ovallab.Run.resume(str(tmp_path / "mine")).step_count == 250


@pytest.mark.parametrize("call", ["r.step(10**12)", "r.until('done')"])
def test_ctrl_c_stops_a_long_call(call):
    # item 6: Run.step(10**12) went on stepping 25 s after SIGINT (the loop never looked)
    code = ("import ovallab, sys\n"
            "r = ovallab.Run(ovallab.Scene(sys.argv[1], ['stage.2.cycles=100000']))\n"
            "print('stepping', flush=True)\n" + call + "\nprint('returned')\n")
    p = subprocess.Popen([sys.executable, "-c", code, TINY], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert p.stdout.readline().strip() == b"stepping"
    time.sleep(0.5)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    try:
        out, err = p.communicate(timeout=10)
    except subprocess.TimeoutExpired:
        p.kill()
        pytest.fail("still stepping 10 s after SIGINT")
    assert time.monotonic() - sent < 5
    assert b"KeyboardInterrupt" in err, err
    assert b"returned" not in out


def test_bad_input_raises_ovallab_error(tmp_path, finished):
    stages = [{"type": "compression"}]
    # item 11: columns = 2**70 raised a RuntimeError
    with pytest.raises(ovallab.Error, match=r"scene.sample.columns = 1180591620717411303424 is out of range"):
        ovallab.Scene.from_dict({"sample": {"columns": 2**70}, "stage": stages})
    with pytest.raises(ovallab.Error, match="is not a scene value"):
        ovallab.Scene.from_dict({"sample": {"columns": b"6"}, "stage": stages})
    with pytest.raises(ovallab.Error, match="holds a control character"):
        ovallab.Scene.from_dict({"name": "a\nb", "stage": stages})
    # item 11: read_snapshot of a snapshot without cell.json raised JSONDecodeError
    snaps = sorted(os.listdir(finished / "snapshots"), key=int)
    snap = tmp_path / "snap"
    shutil.copytree(finished / "snapshots" / snaps[-1], snap)
    assert len(ovallab.read_snapshot(str(snap))["particles"]["x"]) == 72
    os.remove(snap / "cell.json")
    with pytest.raises(ovallab.Error, match="cell.json is missing"):
        ovallab.read_snapshot(str(snap))
    def with_cell(text, line, column, value):
        lines = text.split("\n")
        cells = lines[line].split(",")
        cells[column] = value
        lines[line] = ",".join(cells)
        return "\n".join(lines)

    text = (finished / "snapshots" / snaps[-1] / "particles.csv").read_text()
    (snap / "particles.csv").write_text(with_cell(text, 3, 1, "nan"))
    with pytest.raises(ovallab.Error, match=r"particles.csv:4: column 'x' = 'nan' is not a finite number"):
        ovallab.read_snapshot(str(snap))
    # the series and a run directory through the checked reader of the command line
    run = tmp_path / "run"
    shutil.copytree(finished, run)
    (run / "series.csv").write_text(with_cell((finished / "series.csv").read_text(), 5, 2, "4294967297"))
    with pytest.raises(ovallab.Error, match=r"series.csv:6: column 'stage' = '4294967297' is not a whole number"):
        ovallab.read_run(str(run))
    with pytest.raises(ovallab.Error, match=r"series.csv:6: column 'stage'"):
        ovallab.read_series(str(run / "series.csv"))
    whole = (finished / "series.csv").read_text()
    (run / "series.csv").write_text(whole[: len(whole) * 99 // 100])
    d = ovallab.read_run(str(run))
    assert not d["complete"] and "partial row" in d["incomplete"]
    assert ovallab.read_run(str(finished))["complete"]


def test_fabric_readers_are_the_checked_ones(tmp_path, finished):
    # the fabric readers (a snapshot's cell.json, contacts.csv, particles.csv and the series'
    # fabric columns) refuse what the CLI refuses, naming the file and line; before, a
    # degenerate cell, a normal of length 2, an image shift of 0.5 and a_c = -1 were read
    snaps = sorted(os.listdir(finished / "snapshots"), key=int)
    good = finished / "snapshots" / snaps[-1]
    assert ovallab.snapshot_fabric(str(good))["all"]["contacts"] > 0
    cell = (good / "cell.json").read_text()
    contacts = (good / "contacts.csv").read_text().split("\n")

    def contact_cell(column, value):
        cells = contacts[1].split(",")
        cells[column] = value
        return "\n".join([contacts[0], ",".join(cells)] + contacts[2:])

    cases = [
        ("cell.json", re.sub(r'"H_m": \[[^]]*\][^]]*\][^]]*\]', '"H_m": [[1, 0], [0, 0]]', cell, flags=re.S),
         r"cell.json: key 'H_m' is a degenerate cell"),
        ("cell.json", cell.replace('"step"', '"stepp"'), r"cell.json: key 'step' is missing"),
        ("contacts.csv", contact_cell(6, "2"), r"contacts.csv:2: column 'nx' and ny are not a unit normal"),
        ("contacts.csv", contact_cell(2, "0.5"), r"contacts.csv:2: column 'image_x' = '0.5' is not a whole number"),
    ]
    for name, text, want in cases:
        snap = tmp_path / ("snap_" + str(len(os.listdir(tmp_path))))
        shutil.copytree(good, snap)
        (snap / name).write_text(text)
        for read in (ovallab.snapshot_fabric, ovallab.snapshot_rose, ovallab.read_snapshot):
            if read is ovallab.read_snapshot and name != "cell.json":
                continue  # read_snapshot gives the tables as they are: only their cells are checked
            with pytest.raises(ovallab.Error, match=want):
                read(str(snap))
    run = tmp_path / "run"
    shutil.copytree(finished, run)
    lines = (finished / "series.csv").read_text().split("\n")
    column = lines[0].split(",").index("a_c")
    cells = lines[5].split(",")
    cells[column] = "-1"
    lines[5] = ",".join(cells)
    (run / "series.csv").write_text("\n".join(lines))
    with pytest.raises(ovallab.Error, match=r"series.csv:6: column 'a_c' = -1 is out of range; allowed >= 0"):
        ovallab.shear_measures(str(run))


# --- the fuzz of scene dicts ---------------------------------------------------------------

BASE = {
    "name": "fuzz", "seed": 3, "threads": 1,
    "sample": {"columns": 6, "rows": 12, "aspect_ratio": 1.43},
    "material": {"kn_N_m": 1e8, "damping": "local"},
    "time": {"dt_s": 1e-6},
    "stage": [{"type": "compression", "pressures_Pa": [5e4, 1e5], "max_strain_increment": 5e-5},
              {"type": "cyclic_shear", "strain_increment": 1e-6, "amplitude": 0.001, "cycles": 1}],
    "output": {"series_every": 100},
}
VALUES = [None, True, False, -1, 0, 1, 2, 7, 2**70, -2**70, 1.5, 0.3, float("nan"), float("inf"), -0.0, 1e300, 1e-300,
          "", "x", "a\nb", "\0", "local", "cyclic_shear", [], [1], [1.5, "x"], [5e4], {}, {"a": 1}, (1, 2), b"bytes",
          object(), 10**6]


def leaves(d, path=()):
    """every (path, value) of a nested dict and its lists"""
    if isinstance(d, dict):
        for k, v in d.items():
            yield from leaves(v, path + (k,))
    elif isinstance(d, list) and d and isinstance(d[0], dict):
        for i, v in enumerate(d):
            yield from leaves(v, path + (i,))
    else:
        yield path, d


def at(d, path):
    for p in path[:-1]:
        d = d[p]
    return d


def mutate(rng):
    d = {k: (list(map(dict, v)) if k == "stage" else dict(v) if isinstance(v, dict) else v) for k, v in BASE.items()}
    paths = [p for p, _ in leaves(d)]
    path = rng.choice(paths)
    kind = rng.randrange(6)
    if kind <= 1:  # a value of another type or range
        v = rng.choice(VALUES)
        at(d, path)[path[-1]] = v
        return d, f"{path} = {v!r}"
    if kind == 2:  # a key deleted
        del at(d, path)[path[-1]]
        return d, f"{path} deleted"
    if kind == 3:  # a key nobody knows
        at(d, path)["unknown_" + str(rng.randrange(9))] = 1
        return d, f"an unknown key beside {path}"
    if kind == 4:  # a stage dropped, duplicated or of another kind
        s = rng.randrange(2)
        what = rng.choice(["drop", "twice", "kind"])
        if what == "drop":
            del d["stage"][s]
        elif what == "twice":
            d["stage"].append(dict(d["stage"][s]))
        else:
            d["stage"][s]["type"] = rng.choice(["cyclic_shear", "compression", "shear", 3])
        return d, f"stage {s} {what}"
    table = rng.choice(["sample", "material", "time", "output", "stage"])  # a table as something else
    d[table] = rng.choice(VALUES)
    return d, f"{table} = {d[table]!r}"


def test_scene_dict_fuzz():
    rng = random.Random(17)
    mutations = refused = accepted = 0
    for trial in range(400):
        d, what = mutate(rng)
        mutations += 1
        try:
            scene = ovallab.Scene.from_dict(d)
            if scene.to_dict()["sample"]["columns"] * scene.to_dict()["sample"]["rows"] > 5000:
                accepted += 1  # a large sample is read, not stepped, here
                continue
            run = ovallab.Run(scene)
            run.step(50)
            assert math.isfinite(run.measure()["p_Pa"][0]), what
            accepted += 1
        except ovallab.Error as e:
            assert str(e), what
            refused += 1
        except Exception as e:  # noqa: BLE001 - every other exception is the failure looked for
            pytest.fail(f"{what}: {type(e).__name__}: {e}")
    print(f"scene dicts: {mutations} mutations, {refused} refused, {accepted} accepted")
    assert refused > 150 and accepted > 50
