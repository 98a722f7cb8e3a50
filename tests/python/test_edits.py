"""Edits and errors of a Python Run (issue 34, item 10): a refused set_state leaves the run, its
views and its later steps exactly as they were; grains stacked on one point, non-finite and absurd
values are refused before anything is applied, naming the array and the grain; a Run that raised
steps no further; an edit's energy is not read as an unstable leapfrog; and Run.save into the
run's own directory or an empty name says what it does."""
import os

import numpy as np
import pytest

import ovallab

TINY = os.path.join(os.environ["OVALLAB_TESTDATA"], "tiny.toml")
ARRAYS = ["sx", "sy", "theta", "vx", "vy", "omega", "fx", "fy", "torque", "n_contacts"]


def everything(run):
    """what a reader sees of a run: the views, the stress, the contacts and the series"""
    out = {name: getattr(run, name).copy() for name in ARRAYS}
    out["stress"] = run.stress.copy()
    out.update({"contacts." + k: v.copy() for k, v in run.contacts().items()})
    out.update({"series." + k: np.array(v) for k, v in run.series_dict().items()})
    out["step"] = run.step_count
    return out


def assert_same(a, b):
    assert a.keys() == b.keys()
    for k in a:
        assert np.array_equal(a[k], b[k]), k


def saved(run, d):
    """the bytes a save of the run writes that resume reads"""
    run.save(str(d))
    return {f: (d / f).read_bytes() for f in ("series.csv", "checkpoint.bin")}


@pytest.fixture(scope="module")
def base():
    run = ovallab.Run(ovallab.Scene(TINY))
    run.step(3000)
    return run


def twin():
    run = ovallab.Run(ovallab.Scene(TINY))
    run.step(3000)
    return run


def refused_cases(run):
    """edits that must be refused: (arrays, what the message names)"""
    n = len(run.sx)
    c = run.contacts()
    i, j = int(c["i"][0]), int(c["j"][0])
    deep = {"sx": run.sx.copy(), "sy": run.sy.copy()}  # j pushed into i: a contact past its meaning
    H = run.cell
    d = np.linalg.solve(H, [c["branch_x"][0], c["branch_y"][0]])
    deep["sx"][j] -= 0.9 * d[0]
    deep["sy"][j] -= 0.9 * d[1]
    stacked = {"sx": run.sx.copy(), "sy": run.sy.copy()}  # two grains on one point
    stacked["sx"][j], stacked["sy"][j] = stacked["sx"][i], stacked["sy"][i]
    cases = [(deep, "overlap by"),
             (stacked, f"grains {min(i, j)} and {max(i, j)} would be at the same point")]
    k = n // 2
    for name, value, want in [("omega", 1e308, "the blow-up watch"), ("vx", 1e200, "the blow-up watch"),
                              ("vy", -np.inf, "not a finite number"), ("theta", np.nan, "not a finite number"),
                              ("sx", 1e300, "out of range"), ("theta", 1e300, "out of range")]:
        a = getattr(run, name).copy()
        a[k] = value
        cases.append(({name: a}, rf"{name}\[{k}\].*grain {k}.*{want}"))
    return cases


def test_a_refused_edit_leaves_the_run_and_its_views_as_they_were(base, tmp_path):
    # item 10: a refused set_state ("grains 32 and 33 overlap") left its edit applied, so every
    # later step raised; stacked grains were read as touching nothing; omega = 1e308 stepped on
    # into ke_J = inf
    views = {name: getattr(base, name) for name in ARRAYS}  # taken before: they must not move
    kept = everything(base)
    for arrays, want in refused_cases(base):
        with pytest.raises(ovallab.Error, match=want):
            base.set_state(**arrays)
        assert_same(everything(base), kept)
        for name, v in views.items():
            assert np.array_equal(v, kept[name]), name
    # and it steps on as a run never edited
    other = twin()
    base.step(200)
    other.step(200)
    assert saved(base, tmp_path / "a") == saved(other, tmp_path / "b")


def test_a_run_that_raised_steps_no_further():
    # item 10: after "target void ratio out of reach" the Run kept stepping
    scene = ovallab.Scene(TINY, ["stage.1.target_void_ratio=0.01"])
    run = ovallab.Run(scene)
    with pytest.raises(ovallab.Error, match="out of reach"):
        run.until("done")
    at = run.step_count
    for again in (lambda: run.step(10), lambda: run.until("done")):
        with pytest.raises(ovallab.Error, match=r"(?s)stopped at step \d+ with an error.*out of reach.*resume.*new Run"):
            again()
        assert run.step_count == at


def test_zeroed_velocities_are_not_an_unstable_leapfrog():
    # item 10: zeroing every velocity at step 3000 made the next step fail as "the leapfrog is
    # unstable" (the edit, not dt)
    run = twin()
    zero = np.zeros(len(run.sx))
    run.set_state(vx=zero, vy=zero, omega=zero)
    run.step(2000)
    assert abs(run.measure()["energy_residual"][0]) < 0.05


def test_save_into_its_own_directory_and_an_empty_name(tmp_path):
    # item 10: Run.save into its own directory said another run (its own pid) was writing;
    # item 13: r.save('') said "cannot create directories: Invalid argument []"
    d = tmp_path / "own"
    run = ovallab.Run(ovallab.Scene(TINY), str(d))
    run.step(300)
    run.save(str(d))
    assert ovallab.Run.resume(str(d)).step_count == 300
    with pytest.raises(ovallab.Error, match="the directory name is empty"):
        run.save("")
    assert sorted(os.listdir(tmp_path)) == ["own"]


def test_an_edit_that_changes_nothing_leaves_every_bit(tmp_path):
    """issue 34, 1: set_state of every array to its own value once moved the stress by 4.6e-5
    after a step (the forces evaluated twice, the springs advanced twice): now the run goes on
    as the run without it, to the bit"""
    edited, plain = twin(), twin()
    edited.set_state(**{name: getattr(edited, name).copy() for name in ("sx", "sy", "theta", "vx", "vy", "omega")})
    assert_same(everything(edited), everything(plain))
    edited.step(500)
    plain.step(500)
    assert saved(edited, tmp_path / "edited") == saved(plain, tmp_path / "plain")
