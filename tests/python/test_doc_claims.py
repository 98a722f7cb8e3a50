"""What the docs say a scene shows, against the scene's own run (issue 34, 4): the numbers a page
quotes are read from the page and compared with a fresh run, so a page that says "contracts" of a
packing that dilates, or a fabric accuracy the run does not have, fails here."""
import csv
import math
import os
import re
import subprocess

import pytest

BIN = os.environ["OVALLAB_BIN"]
ROOT = os.path.normpath(os.path.join(os.environ["OVALLAB_TESTDATA"], "..", "..", ".."))


def run_scene(name, out):
    subprocess.run([BIN, "run", os.path.join(ROOT, "assets", "scenes", name), "--out", str(out), "--quiet",
                    "--no-figures", "--no-frames"], check=True)
    with open(out / "series.csv") as f:
        return list(csv.DictReader(f))


def page(path):
    with open(os.path.join(ROOT, path)) as f:
        return " ".join(f.read().split())  # sentences wrapped over lines read as one


def reversals(rows, stage):
    """the last row of each half cycle of the stage"""
    shear = [r for r in rows if r["stage"] == str(stage)]
    return [r for k, r in enumerate(shear) if k + 1 == len(shear) or
            (shear[k + 1]["cycle"], shear[k + 1]["phase"]) != (r["cycle"], r["phase"])]


def along_y(a, theta_deg):
    return -a * math.cos(2.0 * math.radians(theta_deg))


def qp_fabric(r):
    return 0.5 * sum(along_y(float(r["a_" + k]), float(r["theta_" + k + "_deg"])) for k in "cntl")


def test_simple_shear_dilates_as_the_pages_say(tmp_path):
    rows = run_scene("simple_shear.toml", tmp_path / "s")
    start = [r for r in rows if r["stage"] == "0"][-1]
    rev = reversals(rows, 1)
    e = [float(start["void_ratio"])] + [float(r["void_ratio"]) for r in rev]
    text = page("docs/protocols.md")
    m = re.search(r"the packing dilates: e ([0-9.]+) before the shear, ([0-9.]+) at the last reversal", text)
    assert m, "docs/protocols.md no longer says what simple_shear.toml's packing does"
    assert float(m.group(1)) == pytest.approx(e[0], abs=5e-5)
    assert float(m.group(2)) == pytest.approx(e[-1], abs=5e-5)
    assert e[-1] > e[0]  # dilates
    assert "dilation" in page("README.md").split("simple_shear.toml")[1].split("|")[2]


def test_the_fabric_relation_is_as_accurate_as_docs_fabric_says(tmp_path):
    rows = run_scene("quick.toml", tmp_path / "q")
    shear = [r for r in rows if r["stage"] == "1"]
    below = max(abs(float(r["q_over_p"]) - qp_fabric(r)) for r in shear if abs(float(r["q_over_p"])) < 0.5)
    at = max(abs(float(r["q_over_p"]) - qp_fabric(r)) for r in reversals(rows, 1))
    m = re.search(r"within ([0-9.]+) below \|q/p\| = 0.5 .*? and up to ([0-9.]+) at the reversals", page("docs/fabric.md"))
    assert m, "docs/fabric.md no longer states the relation's accuracy"
    assert float(m.group(1)) == pytest.approx(below, abs=5e-4)
    assert float(m.group(2)) == pytest.approx(at, abs=5e-4)


def test_the_undrained_pages_data_is_what_the_scene_gives(tmp_path):
    """docs/protocols.md's undrained paragraph is generated from docs/data/undrained.csv: the scene,
    run today, gives those rows (the same bits: the run is deterministic)"""
    rows = run_scene("undrained.toml", tmp_path / "u")
    with open(os.path.join(ROOT, "docs", "data", "undrained.csv")) as f:
        shipped = list(csv.DictReader(f))
    by_step = {r["step"]: r for r in rows}
    assert len(shipped) > 5
    for s in shipped:
        r = by_step[s["step"]]
        for key in ("eps_1", "p_Pa", "q_Pa", "r_u", "Z", "void_ratio"):
            assert float(r[key]) == pytest.approx(float(s[key]), rel=1e-6, abs=1e-9), (s["step"], key)
