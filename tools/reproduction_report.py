#!/usr/bin/python3
"""docs/reproduction.md from the reproduction sweep's output: the paper's Figs. 2-5 with the
seed spread as bands, the roses per aspect ratio, a table of every measure (mean +- sd over the
seeds), a verdict per claim of the paper, what `balanced` changes, the frictionless void ratio
and the LAMMPS check.

    build/app/ovallab sweep assets/sweeps/paper_reproduction.toml --out out/reproduction
    /usr/bin/python3 tools/reproduction_report.py out/reproduction \
        [--balanced out/balanced] [--void out/void_ratio/void_ratio.csv] [--lammps out/lammps]

Debian's numpy, pandas and matplotlib; the roses and the fabric figure are the lab's own
(`ovallab figure --kind rose|fabric`). Writes docs/reproduction.md and docs/reproduction/*.png.
"""
import argparse
import math
import os
import subprocess
import sys
import warnings

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

# one run of a kind has no standard deviation: its sd is nan, and says so in the table
warnings.filterwarnings("ignore", category=RuntimeWarning)
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
AR_KEY = "sample.aspect_ratio"
COLOURS = {1.0: "#555555", 1.25: "#0072B2", 1.43: "#E69F00", 1.67: "#009E73"}


def label(ar):
    return "disks (AR 1)" if ar == 1.0 else "AR %.2f" % ar


def run(cmd):
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


# ---------------------------------------------------------------------------------------------
# the sweep


def load_sweep(sweep, binary):
    # the summary again with this build's measures (shear_measures.h)
    run([binary, "summarize", sweep])
    s = pd.read_csv(os.path.join(sweep, "summary.csv"))
    s = s[s.ok == 1].copy()
    s["ar"] = s[AR_KEY].astype(float)
    series = {}
    for _, r in s.iterrows():
        d = pd.read_csv(os.path.join(sweep, "runs", r.id, "series.csv"))
        series[r.id] = d[d.stage == 1].reset_index(drop=True)
    return s, series


def half_cycles(d):
    """the rows of each half cycle, in order: [(cycle, phase, frame), ...]"""
    out = []
    for (c, ph), g in d.groupby(["cycle", "phase"], sort=False):
        out.append((c, ph, g))
    return out


def banded(series, ids, x, y, grid=120):
    """mean and sd of y over the runs, per half cycle, on a common grid of eps_1"""
    out = []
    hc = [half_cycles(series[i]) for i in ids]
    for k in range(min(len(h) for h in hc)):
        lo = max(min(h[k][2].eps_1.min() for h in hc), -1)
        hi = min(max(h[k][2].eps_1.max() for h in hc), 1)
        e = np.linspace(lo, hi, grid)
        xs, ys = [], []
        for h in hc:
            g = h[k][2].sort_values("eps_1")
            xs.append(np.interp(e, g.eps_1, g[x]))
            ys.append(np.interp(e, g.eps_1, g[y]))
        xs, ys = np.array(xs), np.array(ys)
        if hc[0][k][1] == "unloading":
            e, xs, ys = e[::-1], xs[:, ::-1], ys[:, ::-1]
        out.append((xs.mean(0), xs.std(0, ddof=1), ys.mean(0), ys.std(0, ddof=1)))
    return out


def figures_2_to_5(s, series, out):
    kinds = [("eps_1", "q_over_p", "axial strain ε₁ (%)", "stress ratio q/p", "Fig. 2"),
             ("gamma", "q_over_p", "shear strain γ (%)", "stress ratio q/p", "Fig. 3"),
             ("eps_v", "q_over_p", "volumetric strain εv (%)", "stress ratio q/p", "Fig. 4"),
             ("eps_1", "Z", "axial strain ε₁ (%)", "coordination number Z", "Fig. 5")]
    fig, axes = plt.subplots(2, 2, figsize=(13, 10))
    for ax, (x, y, xl, yl, tag) in zip(axes.flat, kinds):
        for ar, g in s.groupby("ar"):
            ids = list(g.id)
            for k, (xm, xsd, ym, ysd) in enumerate(banded(series, ids, x, y)):
                c = COLOURS.get(ar, "k")
                ax.plot(100 * xm, ym, color=c, lw=1.6, label="%s (%d seeds)" % (label(ar), len(ids)) if k == 0 else None)
                if x == "eps_1":
                    ax.fill_between(100 * xm, ym - ysd, ym + ysd, color=c, alpha=0.25, lw=0)
                else:  # the spread of both, at a few points
                    sel = slice(0, None, 12)
                    ax.errorbar(100 * xm[sel], ym[sel], xerr=100 * xsd[sel], yerr=ysd[sel], fmt="none", ecolor=c,
                                alpha=0.6, lw=1)
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.set_title("%s: %s against %s (mean ± sd over the seeds)" % (tag, yl.split(" ")[-1], xl.split(" (")[0]),
                     fontsize=10)
        ax.grid(alpha=0.3)
        if y == "q_over_p":
            ax.axhline(0, color="0.6", lw=0.8)
    axes[0, 0].legend(fontsize=9)
    fig.tight_layout()
    path = os.path.join(out, "figs2-5_bands.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def fabric_figure(s, series, out):
    """the anisotropies along y against eps_1, mean +- sd, per aspect ratio"""
    def along_y(d, a, t):
        return -d[a] * np.cos(np.radians(2 * d[t]))
    for i in series:
        d = series[i]
        for k in "cntl":
            d["y_" + k] = along_y(d, "a_" + k, "theta_%s_deg" % k)
        d["qp_fabric"] = 0.5 * (d.y_c + d.y_n + d.y_t + d.y_l)
    panels = [("y_c", "(a_c)_yy: contact normals"), ("y_n", "(a_n)_yy: normal forces"),
              ("y_t", "(a_t)_yy: tangential forces"), ("y_l", "(a_l)_yy: branches"),
              ("a_p", "a_p: long axes"), ("qp_fabric", "(a_c+a_n+a_t+a_l)_yy/2 and q/p (dotted)")]
    fig, axes = plt.subplots(2, 3, figsize=(15, 8.5))
    for ax, (col, title) in zip(axes.flat, panels):
        for ar, g in s.groupby("ar"):
            c = COLOURS.get(ar, "k")
            for k, (xm, _, ym, ysd) in enumerate(banded(series, list(g.id), "eps_1", col)):
                ax.plot(100 * xm, ym, color=c, lw=1.5, label=label(ar) if k == 0 else None)
                ax.fill_between(100 * xm, ym - ysd, ym + ysd, color=c, alpha=0.25, lw=0)
            if col == "qp_fabric":
                for xm, _, ym, _ in banded(series, list(g.id), "eps_1", "q_over_p"):
                    ax.plot(100 * xm, ym, color=c, lw=1, ls=":")
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("axial strain ε₁ (%)")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=9)
    fig.tight_layout()
    path = os.path.join(out, "fabric_bands.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


# ---------------------------------------------------------------------------------------------
# statistics and verdicts


def stats(s, col):
    """{ar: (mean, sd, n)} of a summary column"""
    out = {}
    for ar, g in s.groupby("ar"):
        v = g[col].dropna().astype(float)
        out[ar] = (v.mean(), v.std(ddof=1) if len(v) > 1 else float("nan"), len(v))
    return out


def fmt(m, sd, digits=3):
    if math.isnan(m):
        return "–"
    return ("%.*f ± %.*f" % (digits, m, digits, sd)) if not math.isnan(sd) else "%.*f" % (digits, m)


def separable(a, b):
    """two means apart by more than twice the standard error of their difference"""
    (ma, sa, na), (mb, sb, nb) = a, b
    se = math.sqrt(sa * sa / na + sb * sb / nb)
    return abs(ma - mb) > 2 * se, se


def ordering_verdict(st, ars, decreasing, what, scale=1.0):
    """the paper's ordering over the aspect ratios `ars`: reproduced when it holds and each
    step is beyond the seed scatter; not separable when it holds (or fails) within it; not
    reproduced when a step goes the other way beyond the scatter"""
    steps, against, within = [], False, False
    for a, b in zip(ars, ars[1:]):
        d = st[b][0] - st[a][0]
        sep, se = separable(st[a], st[b])
        right = d < 0 if decreasing else d > 0
        steps.append("%s → %s: %+.4f (2 SE %.4f)" % (label(a), label(b), scale * d, scale * 2 * se))
        if sep and not right:
            against = True
        if not sep:
            within = True
    if against:
        v = "**not reproduced**"
    elif within:
        v = "**not separable from the seed scatter**"
    else:
        v = "**reproduced**"
    return v, "; ".join(steps)


# ---------------------------------------------------------------------------------------------


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sweep")
    ap.add_argument("--balanced")
    ap.add_argument("--void")
    ap.add_argument("--lammps")
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "app", "ovallab"))
    ap.add_argument("--out", default=os.path.join(ROOT, "docs"))
    a = ap.parse_args()
    figdir = os.path.join(a.out, "reproduction")
    os.makedirs(figdir, exist_ok=True)
    s, series = load_sweep(a.sweep, a.bin)
    ovals = sorted(x for x in s.ar.unique() if x > 1)
    ars = sorted(s.ar.unique())
    md = []
    w = md.append
    seeds = s.groupby("ar").size()
    w("# The paper with error bars, and the fabric that explains it\n")
    w("Generated by `tools/reproduction_report.py` from the sweep in `%s` (do not edit by hand):\n" % os.path.relpath(a.sweep, ROOT))
    w("```sh\nbuild/app/ovallab sweep assets/sweeps/paper_reproduction.toml --out out/reproduction      # the 20 runs\n"
      "build/app/ovallab sweep assets/sweeps/paper_balanced_subset.toml --out out/balanced      # balanced, 6 runs\n"
      "bash bench/frictionless_void_ratio.sh out/void_ratio                                     # 26 preparations\n"
      "bash bench/lammps/first_loading.sh out/lammps                                            # Debian's lammps\n"
      "/usr/bin/python3 tools/reproduction_report.py out/reproduction --balanced out/balanced \\\n"
      "    --void out/void_ratio/void_ratio.csv --lammps out/lammps                             # this page\n```\n")
    w("Measured here (each through `olong`, at low priority on the shared 2-core machine, so upper bounds): the "
      "reproduction sweep 53 min, the balanced subset 15 min, the void-ratio runs 13 min, the LAMMPS check 1 min, "
      "this page 13 s.\n")
    w("Samples: %s; seeds per shape: %s. 8192 grains each (a in 0.75..3 mm), the paper's settings "
      "(`preset = \"paper\"`: 2e-7 axial strain per step, μ = 0.5, σxx = 100 kPa, Cundall damping 0.05), "
      "prepared to e = 0.1214 by a preparation friction; the disks cannot reach it (their frictionless packing is "
      "looser) and take the frictionless packing (`unreachable = \"closest\"`): e = %s. One cycle of ±0.5 %% "
      "(two reversals): the paper's conclusions are about the first loading and unloading, and three cycles "
      "take three times the shear on this machine (the sweep file says how to run them).\n" % (
          ", ".join(label(x) for x in ars), ", ".join("%s: %d" % (label(k), v) for k, v in seeds.items()),
          fmt(*stats(s, "start_e")[1.0][:2], digits=4) if 1.0 in ars else "–"))
    wall = s.wall_s.astype(float)
    # the sweep's own wall clock: from the first point's start to the last one's end (each
    # status.json is written at the end of its point, which ran wall_s seconds)
    ends = [os.path.getmtime(os.path.join(a.sweep, "runs", i, "status.json")) for i in s.id]
    span = max(ends) - min(e - t for e, t in zip(ends, wall))
    w("Wall time (each point on 1 thread, two at a time, from the points' `status.json`): a point took %.0f .. %.0f s, "
      "%.1f min of point time in all; the sweep ran %.1f min from its first point's start to its last one's end, "
      "at low priority (`olong`) on a 2-core machine shared with other work: an upper bound.\n" % (
          wall.min(), wall.max(), wall.sum() / 60, span / 60))

    # figures
    f25 = figures_2_to_5(s, series, figdir)
    ffab = fabric_figure(s, series, figdir)
    w("## Figs. 2-5 with the seed spread\n")
    w("![Figs. 2-5, mean ± sd over the seeds](%s)\n" % os.path.relpath(f25, a.out))
    w("Bands and bars: one standard deviation over the seeds, on a common ε₁ grid per half cycle.\n")
    w("## The fabric along the loading axis\n")
    w("![anisotropies against eps_1](%s)\n" % os.path.relpath(ffab, a.out))
    w("Each anisotropy's component along y (`−a cos 2θ`, docs/fabric.md): positive when its major direction is "
      "the loading axis. The last panel is the stress-force-fabric relation: the fabric's first-order q/p (solid) "
      "against the measured q/p (dotted).\n")
    # roses: seed 1 of each shape, before shear and at the first reversal (the lab's renderer)
    version = subprocess.run([a.bin, "--version"], capture_output=True, text=True).stdout
    w("## Rose diagrams: before shear and at the first reversal (seed 1)\n")
    for ar in (ars if "renderer OSMesa" in version else []):
        rid = s[(s.ar == ar)].sort_values("seed").id.iloc[0]
        path = os.path.join(figdir, "roses_ar%s.png" % str(ar).replace(".", ""))
        run([a.bin, "figure", os.path.join(a.sweep, "runs", rid), "--kind", "rose", "--at", "start,1", "--label",
             label(ar), "--out", path, "--width", "1300", "--height", "1150"])
        w("![roses %s](%s)\n" % (label(ar), os.path.relpath(path, a.out)))
    first = [s[s.ar == ar].sort_values("seed").id.iloc[0] for ar in ars]
    frel = os.path.join(figdir, "fabric_relation_seed1.png")
    if "renderer OSMesa" in version:
        run([a.bin, "figure"] + [os.path.join(a.sweep, "runs", i) for i in first] + ["--kind", "fabric", "--out", frel] +
            sum([["--label", label(ar)] for ar in ars], []))
        w("![q/p against the fabric, seed 1](%s)\n" % os.path.relpath(frel, a.out))

    # the table
    rows = [("e before shear", "start_e", 4), ("Z before shear", "start_Z", 3), ("Z_mech before shear", "start_Z_mech", 3),
            ("a_c before shear", "start_a_c", 3), ("a_n before shear", "start_a_n", 3), ("a_t before shear", "start_a_t", 3),
            ("a_l before shear", "start_a_l", 3), ("a_p before shear", "start_a_p", 3),
            ("q/p, end of loading (r1)", "r1_qp", 3), ("q/p, end of unloading (r2)", "r2_qp", 3),
            ("Z at r1", "r1_Z", 3), ("Z at r2", "r2_Z", 3), ("Z_mech at r1", "r1_Z_mech", 3), ("Z_mech at r2", "r2_Z_mech", 3),
            ("Z loss in loading", "r1_Z_loss", 3), ("Z loss in unloading", "r2_Z_loss", 3),
            ("Z_mech loss in loading", "r1_Z_mech_loss", 3), ("Z_mech loss in unloading", "r2_Z_mech_loss", 3),
            ("ε_v at r1 (%)", "r1_eps_v", 3), ("ε_v at r2 (%)", "r2_eps_v", 3),
            ("a_c at r1", "r1_a_c", 3), ("a_n at r1", "r1_a_n", 3), ("a_t at r1", "r1_a_t", 3), ("a_l at r1", "r1_a_l", 3),
            ("a_p at r1", "r1_a_p", 3), ("a_c strong at r1", "r1_a_c_strong", 3), ("a_c weak at r1", "r1_a_c_weak", 3),
            ("fabric q/p at r1", "r1_qp_fabric", 3),
            ("a_c at r2", "r2_a_c", 3), ("a_n at r2", "r2_a_n", 3), ("a_t at r2", "r2_a_t", 3), ("a_l at r2", "r2_a_l", 3),
            ("a_p at r2", "r2_a_p", 3), ("fabric q/p at r2", "r2_qp_fabric", 3),
            ("loop area, cycle 1 (∮ q/p dε₁, %)", "loop_area_cycle_1", 4)]
    w("## Every measure, mean ± sd over the seeds\n")
    w("| measure | " + " | ".join(label(x) for x in ars) + " |")
    w("|---|" + "---|" * len(ars))
    for name, col, dg in rows:
        if col not in s:
            continue
        st = stats(s, col)
        scale = 100.0 if ("eps_v" in col or "loop_area" in col) else 1.0
        w("| %s | %s |" % (name, " | ".join(fmt(st[x][0] * scale, st[x][1] * scale, dg) for x in ars)))
    w("")
    w("r1, r2: the first and second reversals (the ends of the first loading and unloading). Losses are "
      "the value at the start of the half cycle minus at its end. a's are magnitudes (their directions "
      "turn with the loading; the figure above gives them signed along y). The loop of cycle 1 runs from ε₁ = 0 "
      "to +0.5 %, to −0.5 %, closed by the line back to its start.\n")

    # verdicts
    S = lambda col: stats(s, col)  # noqa: E731
    w("## The paper's claims, one by one\n")
    w("A claim about an ordering over the aspect ratios is **reproduced** when it holds and each step between "
      "neighbouring aspect ratios is beyond twice the standard error of the difference of the means (5 seeds "
      "each), **not separable from the seed scatter** when a step is within it, and **not reproduced** when a "
      "step goes the other way beyond it.\n")
    claims = []

    def claim(where, text, verdict, numbers, fabric=""):
        claims.append((where, text, verdict, numbers, fabric))

    fab = {c: S(c) for c in ("r1_a_c", "r1_a_n", "r1_a_t", "r1_a_l", "r1_a_p", "r1_qp_fabric", "start_a_c", "start_a_p",
                             "r2_a_c", "r2_a_n")}

    def fab_line(cols):
        return "; ".join("%s %s" % (c, ", ".join("%s %s" % (label(x), fmt(fab[c][x][0], fab[c][x][1])) for x in ovals))
                         for c in cols)

    v, n = ordering_verdict(S("loop_area_cycle_1"), ovals, False, "loop area", 100.0)
    claim("§5", "The higher the aspect ratio, the higher the area covered by the stress-strain cyclic loop.", v,
          "loop area of cycle 1 (%%): %s; %s" % (", ".join("%s %s" % (label(x), fmt(100 * S("loop_area_cycle_1")[x][0], 100 * S("loop_area_cycle_1")[x][1], 4)) for x in ovals), n))
    v1, n1 = ordering_verdict(S("r1_qp"), ovals, True, "q/p")
    neg = s.copy()
    neg["abs_r2_qp"] = -neg.r2_qp
    v2, n2 = ordering_verdict(stats(neg, "abs_r2_qp"), ovals, True, "|q/p|")
    claim("§5", "Particles with lower aspect ratio yield the higher stress ratio both at the end of loading and unloading.",
          "loading: %s; unloading: %s" % (v1, v2),
          "q/p at r1: %s (%s); −q/p at r2: %s (%s)" % (
              ", ".join("%s %s" % (label(x), fmt(*S("r1_qp")[x][:2])) for x in ovals), n1,
              ", ".join("%s %s" % (label(x), fmt(*stats(neg, "abs_r2_qp")[x][:2])) for x in ovals), n2),
          "at r1: " + fab_line(["r1_a_c", "r1_a_n", "r1_a_t", "r1_a_l", "r1_qp_fabric"]))
    dil = {x: S("r2_eps_v")[x] for x in ars}
    dil_ok = all(dil[x][0] < 0 and dil[x][0] + 2 * dil[x][1] < 0 for x in ovals)
    claim("§5 (Fig. 4)", "Dilation is dominant over compression during unloading.",
          "**reproduced**" if dil_ok else "**not separable from the seed scatter**",
          "ε_v at r1 (%%): %s; at r2: %s (negative: dilated past the start)" % (
              ", ".join("%s %s" % (label(x), fmt(100 * S("r1_eps_v")[x][0], 100 * S("r1_eps_v")[x][1])) for x in ars),
              ", ".join("%s %s" % (label(x), fmt(100 * dil[x][0], 100 * dil[x][1])) for x in ars)))
    vz0, nz0 = ordering_verdict(S("start_Z"), ovals, False, "Z")
    vz1, nz1 = ordering_verdict(S("r1_Z"), ovals, False, "Z")
    vz2, nz2 = ordering_verdict(S("r2_Z"), ovals, False, "Z")
    claim("§6", "The highest coordination numbers are for AR 1.67, above AR 1.25 (flatter grains touch more neighbours).",
          "before shear %s; at r1 %s; at r2 %s" % (vz0, vz1, vz2),
          "Z before shear: %s (%s); at r1: %s (%s); at r2: %s (%s)" % (
              ", ".join("%s %s" % (label(x), fmt(*S("start_Z")[x][:2])) for x in ovals), nz0,
              ", ".join("%s %s" % (label(x), fmt(*S("r1_Z")[x][:2])) for x in ovals), nz1,
              ", ".join("%s %s" % (label(x), fmt(*S("r2_Z")[x][:2])) for x in ovals), nz2),
          fab_line(["start_a_c", "start_a_p"]))
    loss1 = S("r1_Z_loss")
    big = all(loss1[x][0] > 0.1 * S("start_Z")[x][0] for x in ovals)
    claim("§6", "Huge reduction of Z in the first loading, whatever the aspect ratio.",
          "**reproduced**" if big else "**not reproduced**",
          "Z loss in loading: %s (%s of Z before shear)" % (
              ", ".join("%s %s" % (label(x), fmt(*loss1[x][:2])) for x in ovals),
              ", ".join("%s %.0f %%" % (label(x), 100 * loss1[x][0] / S("start_Z")[x][0]) for x in ovals)))
    loss2 = S("r2_Z_loss")
    claim("§6", "During the first unloading, the reduction of Z continues.",
          "**reproduced**" if all(loss2[x][0] - 2 * loss2[x][1] > 0 for x in ovals) else "**not separable from the seed scatter**",
          "Z loss in unloading: %s" % ", ".join("%s %s" % (label(x), fmt(*loss2[x][:2])) for x in ovals))
    for key, name in (("Z", "Z"), ("Z_mech", "Z_mech")):
        s["tot_%s" % key] = s["r1_%s_loss" % key] + s["r2_%s_loss" % key]
    vl1, nl1 = ordering_verdict(S("r1_Z_loss"), ovals, True, "")
    vl2, nl2 = ordering_verdict(S("r2_Z_loss"), ovals, True, "")
    vlm1, nlm1 = ordering_verdict(S("r1_Z_mech_loss"), ovals, True, "")
    vlm2, nlm2 = ordering_verdict(S("r2_Z_mech_loss"), ovals, True, "")
    claim("§6, conclusion (iii)", "The lower the aspect ratio, the higher the loss of coordination number in loading and "
          "unloading (at the same initial void ratio).",
          "Z: loading %s, unloading %s; Z_mech: loading %s, unloading %s" % (vl1, vl2, vlm1, vlm2),
          "Z loss in loading: %s (%s); in unloading: %s (%s); Z_mech loss in loading: %s; in unloading: %s" % (
              ", ".join("%s %s" % (label(x), fmt(*loss1[x][:2])) for x in ovals), nl1,
              ", ".join("%s %s" % (label(x), fmt(*loss2[x][:2])) for x in ovals), nl2,
              ", ".join("%s %s" % (label(x), fmt(*S("r1_Z_mech_loss")[x][:2])) for x in ovals),
              ", ".join("%s %s" % (label(x), fmt(*S("r2_Z_mech_loss")[x][:2])) for x in ovals)),
          fab_line(["r1_a_c", "r2_a_c"]))
    per, verdicts = [], {}
    for x in ars:
        d = s[s.ar == x]
        diff = (d.r2_Z_loss - d.r1_Z_loss).astype(float)
        m, sd = diff.mean(), diff.std(ddof=1)
        se2 = 2 * sd / math.sqrt(len(diff))
        verdicts[x] = "reproduced" if m - se2 > 0 else "not reproduced" if m + se2 < 0 else "not separable from the seed scatter"
        per.append("%s %s (higher in unloading in %d of %d seeds)%s" % (
            label(x), fmt(m, sd), int((diff > 0).sum()), len(diff), " (not in the paper)" if x == 1.0 else ""))
    ov = [verdicts[x] for x in ovals]
    v4 = ("**reproduced**" if all(v == "reproduced" for v in ov) else
          "; ".join("%s **%s**" % (label(x), verdicts[x]) for x in ars))
    claim("§6, conclusion (iv)", "The reduction of Z is higher during unloading than during loading, whatever the aspect ratio.",
          v4, "loss in unloading minus loss in loading (per seed, then mean ± sd): " + "; ".join(per))
    any_sep = []
    for col in ("r1_qp", "r2_qp", "loop_area_cycle_1", "r2_eps_v"):
        st = S(col)
        sep = separable(st[ovals[0]], st[ovals[-1]])[0]
        any_sep.append("%s: AR 1.25 against 1.67 %s" % (col, "apart" if sep else "within the scatter"))
    claim("conclusion (i)", "Aspect ratio has significant influence on the stress-strain-dilative responses in cycles.",
          "**reproduced**" if any("apart" in t for t in any_sep) else "**not separable from the seed scatter**",
          "; ".join(any_sep))
    zsep = [separable(S(c)[ovals[0]], S(c)[ovals[-1]])[0] for c in ("start_Z", "r1_Z", "r2_Z")]
    claim("conclusion (ii)", "The evolution of the coordination number is affected by the aspect ratio in loading and unloading.",
          "**reproduced**" if all(zsep) else "**not separable from the seed scatter**",
          "AR 1.25 against 1.67 beyond the scatter before shear, at r1, at r2: %s" % ", ".join("yes" if z else "no" for z in zsep))
    for where, text, verdict, numbers, fabric in claims:
        w("**%s.** *%s*  \nVerdict: %s.  \nNumbers: %s." % (where, text, verdict, numbers))
        if fabric:
            w("  \nFabric: %s." % fabric)
        w("")
    w(open(os.path.join(ROOT, "tools", "reproduction_notes.md")).read() if os.path.exists(
        os.path.join(ROOT, "tools", "reproduction_notes.md")) else "")

    # balanced
    if a.balanced and os.path.exists(os.path.join(a.balanced, "points.csv")):
        run([a.bin, "summarize", a.balanced])
        b = pd.read_csv(os.path.join(a.balanced, "summary.csv"))
        b = b[b.ok == 1].copy()
        b["ar"] = b[AR_KEY].astype(float)
        w("## What `balanced` changes\n")
        w("`preset = \"balanced\"` (5e-7 strain per step, 2.5x fewer shear steps) on the same points "
          "(`assets/sweeps/paper_balanced_subset.toml`; the preparation is the same bits), against `paper`:\n")
        w("| point | " + " | ".join(["q/p r1", "q/p r2", "Z r1", "Z r2", "Z loss r1", "Z loss r2", "a_c r1", "loop area (%)"]) + " |")
        w("|---|" + "---|" * 8)
        cols = ["r1_qp", "r2_qp", "r1_Z", "r2_Z", "r1_Z_loss", "r2_Z_loss", "r1_a_c", "loop_area_cycle_1"]
        diffs = {c: [] for c in cols}
        for _, r in b.iterrows():
            p = s[(s.ar == r.ar) & (s.seed == r.seed)]
            if p.empty:
                continue
            p = p.iloc[0]
            cells = []
            for c in cols:
                d = float(r[c]) - float(p[c])
                diffs[c].append(abs(d))
                scale = 100 if "loop" in c else 1
                cells.append("%.4f → %.4f (%+.4f)" % (scale * float(p[c]), scale * float(r[c]), scale * d))
            w("| %s seed %d | %s |" % (label(r.ar), r.seed, " | ".join(cells)))
        w("")
        sc = {c: (100.0 if "loop" in c else 1.0) for c in cols}
        w("Largest change against the seed sd of `paper` (the largest sd over the shapes): " + "; ".join(
            "%s %.4f (sd %.4f)" % (c, sc[c] * max(diffs[c]) if diffs[c] else float("nan"),
                                   sc[c] * max(S(c)[x][1] for x in ovals)) for c in cols) + ".")
        beyond = [(c, d) for c in cols for d in diffs[c] if d > max(S(c)[x][1] for x in ovals)]
        w("Changes beyond that sd: %d of %d%s. The preparation is the same bits, so each difference is the strain "
          "rate's alone.\n" % (len(beyond), sum(len(v) for v in diffs.values()),
                               (" (" + ", ".join("%s %.4f" % (c, sc[c] * d) for c, d in beyond) + ")") if beyond else ""))
        bw = b.wall_s.astype(float)
        w("Wall time of a `balanced` point: %.0f .. %.0f s against %.0f .. %.0f s for `paper` (1 thread, two at a time).\n"
          % (bw.min(), bw.max(), s[s.ar > 1].wall_s.min(), s[s.ar > 1].wall_s.max()))

    # the frictionless void ratio
    if a.void and os.path.exists(a.void):
        v = pd.read_csv(a.void)
        w("## The frictionless void ratio: why AR 1.43 packs densest here\n")
        w("`bench/frictionless_void_ratio.sh`: the preparation without a target (friction 0 to 100 kPa), 2048 "
          "grains each, the factors apart: the shape, the seed, the size distribution (the paper scenes' a in "
          "0.75..3 mm, `wide`, or 1.5..2.5 mm, `narrow`) and the compression rate (the scenes' servo caps, "
          "`paper`, or five times slower, `slow`); the last row has the paper's 8192 grains.\n")
        w("| sizes, rate | " + " | ".join(label(x) for x in sorted(v.aspect_ratio.unique())) + " |")
        w("|---|" + "---|" * len(v.aspect_ratio.unique()))
        for (sz, rt), g in v.groupby(["sizes", "rate"]):
            cells = []
            for x in sorted(v.aspect_ratio.unique()):
                e = g[g.aspect_ratio == x].e
                cells.append(fmt(e.mean(), e.std(ddof=1) if len(e) > 1 else float("nan"), 4) + (" (%d)" % len(e) if len(e) else ""))
            w("| %s, %s | %s |" % (sz, rt, " | ".join(cells)))
        w("")
        w("Mean ± sd over the seeds (their number in brackets). Z of the same packings:\n")
        w("| sizes, rate | " + " | ".join(label(x) for x in sorted(v.aspect_ratio.unique())) + " |")
        w("|---|" + "---|" * len(v.aspect_ratio.unique()))
        for (sz, rt), g in v.groupby(["sizes", "rate"]):
            w("| %s, %s | %s |" % (sz, rt, " | ".join(fmt(g[g.aspect_ratio == x].Z.mean(), g[g.aspect_ratio == x].Z.std(ddof=1), 3)
                                                       for x in sorted(v.aspect_ratio.unique()))))
        w("")
        g = v[(v.sizes == "wide") & (v.rate == "paper")]
        st = {x: (g[g.aspect_ratio == x].e.mean(), g[g.aspect_ratio == x].e.std(ddof=1), len(g[g.aspect_ratio == x]))
              for x in sorted(g.aspect_ratio.unique()) if x > 1}
        if len(st) == 3:
            lo, hi = min(st, key=lambda x: st[x][0]), max(st, key=lambda x: st[x][0])
            sep = lambda x, y: separable(st[x], st[y])[0]  # noqa: E731
            others = [x for x in st if x != hi]
            w("**§5, the paper's remark** *(the frictionless void ratio: AR 1.25 the highest, AR 1.67 the lowest)*.  \n"
              "Verdict: AR 1.25 the highest: **%s**; AR 1.67 the lowest: **%s** (the lowest here is %s, %s).\n" % (
                  "reproduced" if hi == 1.25 and all(sep(1.25, x) for x in others) else "not reproduced",
                  "reproduced" if lo == 1.67 else "not reproduced", label(lo),
                  "beyond the seed scatter" if sep(lo, 1.67 if lo != 1.67 else 1.43) else "within the seed scatter"))
        notes = os.path.join(ROOT, "tools", "reproduction_void_notes.md")
        if os.path.exists(notes):
            w(open(notes).read())

    # LAMMPS
    if a.lammps and os.path.exists(os.path.join(a.lammps, "first_loading.csv")):
        lm = pd.read_csv(os.path.join(a.lammps, "first_loading.csv"))
        fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
        names = {"ovallab": "ovallab", "lammps_x_1rank": "LAMMPS remap x, 1 rank", "lammps_x_2ranks": "LAMMPS remap x, 2 ranks",
                 "lammps_v_1rank": "LAMMPS remap v, 1 rank"}
        for code, g in lm.groupby("code", sort=False):
            for ax, col in zip(axes, ("q_over_p", "Z", "void_ratio")):
                ax.plot(100 * g.eps_1, g[col], label=names.get(code, code), lw=1.4, ls="--" if "2ranks" in code else "-")
        for ax, t in zip(axes, ("q/p", "Z", "e")):
            ax.set_xlabel("axial strain ε₁ (%)")
            ax.set_title(t)
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=9)
        fig.tight_layout()
        path = os.path.join(figdir, "lammps_first_loading.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        def maxdiff(code, col, against="lammps_x_1rank"):
            ref = lm[lm.code == against]
            o = lm[lm.code == code].sort_values("eps_1")
            x = ref.eps_1[(ref.eps_1 >= o.eps_1.min()) & (ref.eps_1 <= o.eps_1.max())]
            y = ref[col][x.index]
            return float(np.max(np.abs(np.interp(x, o.eps_1, o[col]) - y))) if len(x) else float("nan")
        w("## The LAMMPS check: one disk packing, the first loading in both codes\n")
        w("`bash bench/lammps/first_loading.sh out/lammps`: 2048 disks (the disk scene on a 32 x 64 grid) prepared "
          "frictionless at 100 kPa by ovallab and written as a LAMMPS data file (positions, diameters, masses, "
          "velocities); both codes then load it: `gran/hooke/history` with kn = kt = 1e8 N/m, μ = 0.5, no dashpots, "
          "dt = 1e-6 s, y shortened 2e-7 of its length per step (`fix deform ... trate`), x held at 100 kPa "
          "(LAMMPS `press/berendsen`, ovallab's servo), no damping in either (ovallab's stage damping 0).\n")
        w("![LAMMPS against ovallab](%s)\n" % os.path.relpath(path, a.out))
        w("| run | max abs d(q/p) | max abs dZ | max abs de |")
        w("|---|---|---|---|")
        for code, against in (("lammps_x_2ranks", "lammps_x_1rank"), ("lammps_v_1rank", "lammps_x_1rank"),
                              ("ovallab", "lammps_x_1rank"), ("ovallab", "lammps_v_1rank")):
            if (lm.code == code).any() and (lm.code == against).any():
                w("| %s against %s | %.4f | %.3f | %.5f |" % (names[code], names[against], maxdiff(code, "q_over_p", against),
                                                             maxdiff(code, "Z", against), maxdiff(code, "void_ratio", against)))
        w("")
        notes = os.path.join(ROOT, "tools", "reproduction_lammps_notes.md")
        if os.path.exists(notes):
            w(open(notes).read())
    with open(os.path.join(a.out, "reproduction.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print("wrote %s and %s/" % (os.path.join(a.out, "reproduction.md"), figdir))


if __name__ == "__main__":
    sys.exit(main())
