"""The stress-force-fabric relation's three forms (tools/paperlib/sff.py) against contacts drawn
from the Fourier densities they assume, read by the lab's own fabric estimator, and the shipped
reversals (docs/data/*_reversals.csv) against the relation's measured accuracy."""
import glob
import os
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tools"))
from paperlib import sff  # noqa: E402

ovallab = pytest.importorskip("ovallab")


def contacts(ac, tc, an, tn, at, tt, al, tl, m=40000, f0=10.0, l0=2e-3):
    """m contacts whose normals follow E(theta) = (1 + ac cos 2(theta - tc)) / pi on [0, pi) (at its
    quantiles), with f_n, f_t and the branch length of the model"""
    q = (np.arange(m) + 0.5) / m * np.pi
    tcr = np.radians(tc)
    th = q.copy()
    for _ in range(60):  # Newton on the distribution function
        f = th + 0.5 * ac * (np.sin(2 * (th - tcr)) - np.sin(-2 * tcr)) - q
        th -= f / (1 + ac * np.cos(2 * (th - tcr)))
    nx, ny = np.cos(th), np.sin(th)
    fn = f0 * (1 + an * np.cos(2 * (th - np.radians(tn))))
    ft = -f0 * at * np.sin(2 * (th - np.radians(tt)))
    ln = l0 * (1 + al * np.cos(2 * (th - np.radians(tl))))
    return nx, ny, fn, ft, ln * nx, ln * ny


def measured_qp(nx, ny, fn, ft, lx, ly):
    """(syy - sxx) / (syy + sxx) of sigma = sum f (x) l, f = f_n n + f_t t, t = (-n_y, n_x)"""
    fx, fy = fn * nx - ft * ny, fn * ny + ft * nx
    sxx, syy = (fx * lx).sum(), (fy * ly).sum()
    return (syy - sxx) / (syy + sxx)


def estimated(c):
    a = ovallab.fabric_of(*c)["all"]
    return {"a_" + k: a[k]["a"] for k in "cntl"} | {"theta_%s_deg" % k: a[k]["theta_deg"] for k in "cntl"}, a


CASES = [(0.3, 90, 0.8, 90, 0.35, 90, 0.03, 90),     # the end of a loading: every major direction along y
         (0.5, 80, 0.7, 95, 0.3, 100, 0.05, 70),     # directions apart, as after a reversal
         (0.4, 0, 0.6, 0, 0.2, 0, 0.04, 0)]          # the end of an unloading: along x


@pytest.mark.parametrize("case", CASES)
def test_the_whole_model_is_the_stress_of_contacts_drawn_from_its_densities(case):
    c = contacts(*case)
    d, a = estimated(c)
    # the estimator reads back the densities' amplitudes and directions
    for k, (amp, th) in zip("cntl", zip(case[0::2], case[1::2])):
        assert d["a_" + k] == pytest.approx(amp, abs=1e-6)
        assert (d["theta_%s_deg" % k] - th + 90) % 180 - 90 == pytest.approx(0, abs=1e-4)
    q1, q2, q3 = sff.forms(d)
    qp = measured_qp(*c)
    assert q3 == pytest.approx(qp, abs=1e-7)
    # the first order is the fabric's qp_fabric, and it is off by the products
    assert q1 == pytest.approx(a["qp_fabric"], abs=1e-12)
    assert abs(q1 - qp) > 0.05
    assert abs(q2 - qp) < 0.01


@pytest.mark.parametrize("case", [CASES[0], CASES[2]])
def test_the_second_order_misses_exactly_the_third_order_terms_when_coaxial(case):
    ac, _, an, _, at, _, al, _ = case
    d, _ = estimated(contacts(*case))
    q1, q2, q3 = sff.forms(d)
    s = 1 if case[1] == 90 else -1  # along y, or along x
    den = 1 + 0.5 * (ac * an + ac * al + an * al)
    assert q2 == pytest.approx(s * 0.5 * (ac + an + at + al) / den, abs=1e-9)
    assert q3 == pytest.approx(s * (0.5 * (ac + an + at + al) + (3 * ac * an * al + ac * al * at) / 8) / den, abs=1e-9)


def reversals():
    files = sorted(glob.glob(os.path.join(ROOT, "docs", "data", "*_reversals.csv")))
    if not files:
        pytest.skip("no docs/data/*_reversals.csv")
    import pandas as pd
    # the cyclic-shear sweeps' tables (NAME_runs.csv beside them): the fabric with its directions and the
    # three forms; not liquefaction's, nor the small trade's (no directions)
    tables = [t for t in (pd.read_csv(f) for f in files) if "qp_sff3" in t and "theta_c_deg" in t]
    r = pd.concat(tables)
    return r[r.k > 0]


def test_the_shipped_reversals_hold_the_relation_their_columns_say():
    r = reversals()
    q1, q2, q3 = sff.forms(r)
    for got, col in ((q1, "qp_sff1"), (q2, "qp_sff2"), (q3, "qp_sff3")):
        assert np.allclose(got, r[col], rtol=0, atol=2e-6), col  # the columns are printed to 7 digits


def test_the_second_order_is_within_its_accuracy_at_every_shipped_reversal():
    # 3.5 %: the worst case of the 216 shipped reversals (the reproduction's 120, the equal-density
    # sweep's 60, balanced's 36: 3.04 %, AR 1.25 at an unloading's end) rounded up, the tolerance of
    # Fabric.StressIsTheSumOfForceTimesBranchOnAShearedPacking; the first order is off by up to 18 %
    r = reversals()
    rel2 = ((r.qp_sff2 - r.q_over_p).abs() / r.q_over_p.abs()).max()
    rel1 = ((r.qp_sff1 - r.q_over_p).abs() / r.q_over_p.abs()).max()
    assert rel2 < 0.035
    assert rel1 > 0.1
