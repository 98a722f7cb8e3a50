#!/usr/bin/python3
"""docs/data/: the small per-run tables the reproduction pages are made from, extracted from
sweep directories (which are not shipped: a sweep of 8192 grains writes about a gigabyte).

    /usr/bin/python3 tools/paper_data.py --sweep repro out/reproduction            # Figs. 2-5, 5 seeds
    /usr/bin/python3 tools/paper_data.py --sweep equal_dr out/equal_dr_ar125 out/equal_dr_ar167
    /usr/bin/python3 tools/paper_data.py --sweep balanced out/balanced
    /usr/bin/python3 tools/paper_data.py --void-limits out/void_limits
    /usr/bin/python3 tools/paper_data.py --liquefaction out/liq8192
    /usr/bin/python3 tools/paper_data.py --rotation-check out/rerun_p005 out/reproduction/runs/p005

A cyclic-shear sweep gives four files, each with the sweep's name in front:
- NAME_runs.csv: one row per run (point, shape, seed, the keys it varied, the prepared state,
  the loop area of every cycle, the wall time and the commit that ran it);
- NAME_reversals.csv: one row per run and state k (0: the shear start, k = 1.. the k-th
  reversal): the measures of the series row, the fabric, the stress-force-fabric relation in its
  three forms (sff.py) and the grains' rotation over the half cycle that ends at k, computed
  exactly from the snapshots' theta (accumulated per grain);
- NAME_bands.csv: mean, sd and count over the seeds of each measure on a fixed eps_1 grid per
  half cycle (0.02 % apart), per shape: what the figures draw;
- NAME_rotation_hist.csv: the distribution of the grains' rotation per half cycle, per run
  (0.5-degree bins over -30 .. 30 degrees, the tails in the end bins).
Each file is rewritten whole from the directories given; the report (reproduction_report.py)
reads only docs/data/.
"""
import argparse
import json
import math
import os
import re
import sys

import numpy as np
import pandas as pd

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from paperlib import sff  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "docs", "data")
GRID_STEP = 2e-4           # the bands' eps_1 grid (0.02 %)
HIST_EDGES = np.arange(-30.0, 30.0 + 1e-9, 0.5)  # degrees; beyond the ends: the end bins
SERIES_KEEP = ["step", "eps_1", "eps_2", "eps_v", "gamma", "p_Pa", "q_over_p", "void_ratio", "Z", "Z_mech",
               "n_contacts", "n_sliding", "a_c", "theta_c_deg", "a_n", "theta_n_deg", "a_t", "theta_t_deg", "a_l",
               "theta_l_deg", "a_p", "theta_p_deg", "a_c_strong", "a_c_weak", "energy_residual"]
ROT_COLS = ["rot_mean_deg", "rot_mean_abs_deg", "rot_abs_sd_deg", "rot_beyond_5deg"]
BAND_MEASURES = ["q_over_p", "Z", "Z_mech", "eps_v", "gamma", "gamma_dxdy", "void_ratio", "a_c_y", "a_n_y", "a_t_y",
                 "a_l_y", "a_p", "qp_sff1", "qp_sff2", "qp_sff3"]


def write(df, name):
    os.makedirs(DATA, exist_ok=True)
    path = os.path.join(DATA, name)
    df.to_csv(path, index=False, float_format="%.7g")
    print("wrote %s (%d rows, %.0f kB)" % (os.path.relpath(path, ROOT), len(df), os.path.getsize(path) / 1e3))


def rotation_stats(dtheta_deg):
    a = np.abs(dtheta_deg)
    return {"rot_mean_deg": float(dtheta_deg.mean()), "rot_mean_abs_deg": float(a.mean()),
            "rot_abs_sd_deg": float(a.std(ddof=1)), "rot_beyond_5deg": float((a > 5.0).mean()),
            "rot_p90_abs_deg": float(np.percentile(a, 90)), "rot_max_abs_deg": float(a.max())}


def theta_of(run_dir, step):
    p = pd.read_csv(os.path.join(run_dir, "snapshots", str(int(step)), "particles.csv"), usecols=["id", "theta"])
    return p.sort_values("id").theta.to_numpy()


def with_derived(d):
    """the fabric along y, the relation's three forms and the paper's gamma = dx/dy"""
    d = d.copy()
    for k in "cntl":
        d["a_%s_y" % k] = sff.along_y(d["a_" + k], d["theta_%s_deg" % k])
    d["qp_sff1"], d["qp_sff2"], d["qp_sff3"] = sff.forms(d)
    d["gamma_dxdy"] = np.sinh(d.gamma)
    return d


def half_cycles(shear, start):
    """[(k, cycle, phase, rows with the state the half cycle starts from in front)]"""
    out, prev = [], start
    for k, ((c, ph), g) in enumerate(shear.groupby(["cycle", "phase"], sort=False), 1):
        out.append((k, c, ph, pd.concat([prev.to_frame().T, g], ignore_index=True)))
        prev = g.iloc[-1]
    return out


def read_run(sweep_dir, point):
    run_dir = os.path.join(sweep_dir, "runs", point)
    d = pd.read_csv(os.path.join(run_dir, "series.csv"))
    d = with_derived(d)
    prep = d[d.stage == 0]
    shear = d[d.stage == 1].reset_index(drop=True)
    start = prep.iloc[-1].copy()
    # the shear's strains count from its start
    for c in ("eps_1", "eps_2", "eps_v", "gamma", "gamma_dxdy"):
        start[c] = 0.0
    return run_dir, d, prep, shear, start


def cyclic_sweep(name, dirs):
    runs, revs, hist, curves, roses = [], [], [], {}, []
    for sweep_dir in dirs:
        pts = pd.read_csv(os.path.join(sweep_dir, "points.csv"))
        for _, pt in pts.iterrows():
            status = json.load(open(os.path.join(sweep_dir, "runs", pt.id, "status.json")))
            if not status.get("ok"):
                continue
            man = json.load(open(os.path.join(sweep_dir, "runs", pt.id, "manifest.json")))
            run_dir, d, prep, shear, start = read_run(sweep_dir, pt.id)
            run = "%s/%s" % (os.path.basename(os.path.normpath(sweep_dir)), pt.id)
            ar = float(man["scene"]["sample"]["aspect_ratio"])
            seed = int(man["seed"])
            hc = half_cycles(shear, start)
            row = {"sweep": name, "run": run, "ar": ar, "seed": seed, "preset": man["scene"].get("preset", ""),
                   "target_e": man["scene"]["stage"][0].get("target_void_ratio", 0.0),
                   "e0": start.void_ratio, "Z0": start.Z, "prep_steps": int(start.step), "half_cycles": len(hc),
                   "wall_s": float(status["wall_s"]), "started": man.get("started", ""), "ended": man.get("ended", ""),
                   "commit": man.get("commit", ""),
                   "estimated_s": float(pt.estimated_s) if "estimated_s" in pt else float("nan")}
            # the relation's error over the whole shear, every row (each form against q/p)
            for f in ("qp_sff1", "qp_sff2", "qp_sff3"):
                err = (shear[f] - shear.q_over_p).to_numpy()
                row[f + "_rms_error"] = float(np.sqrt(np.mean(err * err)))
                row[f + "_max_error"] = float(np.max(np.abs(err)))
            # the loop of each cycle: the closed integral of q/p d eps_1 over its two half cycles
            for c in sorted(shear.cycle.unique()):
                rows = [h for h in hc if h[1] == c]
                x = np.concatenate([h[3].eps_1.to_numpy() for h in rows])
                y = np.concatenate([h[3].q_over_p.to_numpy() for h in rows])
                x, y = np.append(x, x[0]), np.append(y, y[0])
                row["loop_area_cycle_%d" % c] = float(abs(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x))))
            runs.append(row)
            # the states: the shear start, then every reversal
            states = [(0, 0, "", start)] + [(k, c, ph, h.iloc[-1]) for k, c, ph, h in hc]
            theta_prev = theta_of(run_dir, start.step)
            for k, c, ph, r in states:
                rec = {"sweep": name, "run": run, "ar": ar, "seed": seed, "k": k, "cycle": int(c), "phase_ended": ph}
                for col in SERIES_KEEP + ["a_c_y", "a_n_y", "a_t_y", "a_l_y", "qp_sff1", "qp_sff2", "qp_sff3", "gamma_dxdy"]:
                    rec[col] = float(r[col])
                if k > 0:
                    theta = theta_of(run_dir, r.step)
                    dt = np.degrees(theta - theta_prev)
                    rec.update(rotation_stats(dt))
                    # the series' own rotation columns, when the run wrote them
                    for col in ROT_COLS:
                        if col in r.index:
                            rec["series_" + col] = float(r[col])
                    counts, _ = np.histogram(np.clip(dt, HIST_EDGES[0] + 1e-9, HIST_EDGES[-1] - 1e-9), HIST_EDGES)
                    for lo, n in ((lo, n) for lo, n in zip(HIST_EDGES[:-1], counts) if n):
                        hist.append({"sweep": name, "run": run, "ar": ar, "seed": seed, "k": k, "bin_lo_deg": lo,
                                     "count": int(n)})
                    theta_prev = theta
                revs.append(rec)
            mine = revs[-len(states):]
            for prev, cur in zip(mine, mine[1:]):
                cur["Z_loss"] = prev["Z"] - cur["Z"]
                cur["Z_mech_loss"] = prev["Z_mech"] - cur["Z_mech"]
                cur["a_p_change"] = cur["a_p"] - prev["a_p"]
            curves[run] = (ar, hc)
            # the roses of the first seed: before shear and at the first two reversals
            if seed == 1:
                for k, _, _, r in states[:3]:
                    fj = json.load(open(os.path.join(run_dir, "snapshots", str(int(r.step)), "fabric.json")))
                    rose = fj["rose"]
                    for b, (cnt, fn) in enumerate(zip(rose["count"], rose["mean_fn"])):
                        roses.append({"sweep": name, "run": run, "ar": ar, "k": k, "bin": b, "bin_deg": rose["bin_deg"],
                                      "count": cnt, "mean_fn": fn})
                    for b, o in enumerate(rose.get("orientation", [])):
                        roses[-len(rose["count"]) + b]["orientation"] = o
    runs, revs = pd.DataFrame(runs), pd.DataFrame(revs)
    write(runs.sort_values(["ar", "seed"]), "%s_runs.csv" % name)
    write(revs.sort_values(["ar", "seed", "k"]), "%s_reversals.csv" % name)
    write(pd.DataFrame(hist), "%s_rotation_hist.csv" % name)
    write(bands(name, curves), "%s_bands.csv" % name)
    if roses:
        write(pd.DataFrame(roses), "%s_roses.csv" % name)


def bands(name, curves):
    """mean, sd and n over the runs of each shape, on a fixed eps_1 grid per half cycle"""
    out = []
    by_ar = {}
    for run, (ar, hc) in curves.items():
        by_ar.setdefault(ar, []).append(hc)
    for ar, hcs in sorted(by_ar.items()):
        for k in range(1, min(len(h) for h in hcs) + 1):
            lo = max(min(h[k - 1][3].eps_1.min() for h in hcs), -0.005)
            hi = min(max(h[k - 1][3].eps_1.max() for h in hcs), 0.005)
            grid = np.arange(math.ceil(lo / GRID_STEP - 1e-6), math.floor(hi / GRID_STEP + 1e-6) + 1) * GRID_STEP
            loading = hcs[0][k - 1][2] == "loading"
            if not loading:
                grid = grid[::-1]
            vals = {m: [] for m in BAND_MEASURES + ROT_COLS}
            for h in hcs:
                g = h[k - 1][3].sort_values("eps_1")
                for m in vals:
                    if m in g:
                        vals[m].append(np.interp(grid, g.eps_1.astype(float), g[m].astype(float)))
            for i, e in enumerate(grid):
                rec = {"sweep": name, "ar": ar, "k": k, "phase": "loading" if loading else "unloading", "i": i,
                       "eps_1": round(float(e), 6)}
                for m, v in vals.items():
                    if not v:
                        continue
                    a = np.array([x[i] for x in v])
                    rec[m + "_mean"] = float(a.mean())
                    rec[m + "_sd"] = float(a.std(ddof=1)) if len(a) > 1 else float("nan")
                rec["n"] = len(hcs)
                out.append(rec)
    return pd.DataFrame(out)


def void_limits(d):
    pts = pd.read_csv(os.path.join(d, "points.csv"))
    out = []
    for _, pt in pts.iterrows():
        run_dir = os.path.join(d, "runs", pt.id)
        st = json.load(open(os.path.join(run_dir, "status.json")))
        if not st.get("ok"):
            continue
        man = json.load(open(os.path.join(run_dir, "manifest.json")))
        r = pd.read_csv(os.path.join(run_dir, "series.csv")).iloc[-1]
        out.append({"run": "%s/%s" % (os.path.basename(os.path.normpath(d)), pt.id),
                    "ar": float(man["scene"]["sample"]["aspect_ratio"]), "seed": int(man["seed"]),
                    "friction": float(man["scene"]["stage"][0]["friction"]), "e": r.void_ratio, "Z": r.Z,
                    "Z_mech": r.Z_mech, "p_Pa": r.p_Pa, "unbalanced": r.unbalanced, "steps": int(r.step),
                    "wall_s": float(st["wall_s"]), "commit": man.get("commit", "")})
    return pd.DataFrame(out).sort_values(["friction", "ar", "seed"])


def liquefaction(d):
    """one row per point (N_L, r_u_max, the prepared packing), and the rows of its reversals and its end"""
    pts = pd.read_csv(os.path.join(d, "points.csv"))
    res = pd.read_csv(os.path.join(d, "results.csv")) if os.path.exists(os.path.join(d, "results.csv")) else None
    fails = pd.read_csv(os.path.join(d, "failures.csv")) if os.path.exists(os.path.join(d, "failures.csv")) else None
    out, revs = [], []
    for _, pt in pts.iterrows():
        run_dir = os.path.join(d, "runs", pt.id)
        if not os.path.exists(os.path.join(run_dir, "status.json")):
            continue
        st = json.load(open(os.path.join(run_dir, "status.json")))
        man = json.load(open(os.path.join(run_dir, "manifest.json")))
        s = pd.read_csv(os.path.join(run_dir, "series.csv"))
        prep, test = s[s.stage == 0].iloc[-1], s[s.stage == 1]
        run = "%s/%s" % (os.path.basename(os.path.normpath(d)), pt.id)
        rec = {"run": run, "ar": float(man["scene"]["sample"]["aspect_ratio"]), "seed": int(man["seed"]),
               "grains": int(man.get("grains", 0)), "csr": float(man["scene"]["stage"][1]["csr"]),
               "ok": int(bool(st.get("ok"))), "e0": prep.void_ratio, "Z0": prep.Z, "p0_Pa": prep.p_Pa,
               "cycles_run": int(test.cycle.max()) if len(test) else 0,
               "r_u_max": float(test.r_u.max()) if len(test) else float("nan"),
               "Z_min": float(test.Z.min()) if len(test) else float("nan"),
               "qp0_max": float((test.q_Pa / prep.p_Pa).max()) if len(test) else float("nan"),
               "wall_s": float(st.get("wall_s", float("nan"))), "commit": man.get("commit", ""),
               "failure": ""}
        rec["N_L"] = float("nan")
        if res is not None and (res.id == pt.id).any():
            v = res[res.id == pt.id].iloc[0]
            rec["N_L"] = float(v.N_L) if not pd.isna(v.N_L) else float("nan")
        if fails is not None and (fails.id == pt.id).any():
            rec["failure"] = str(fails[fails.id == pt.id].iloc[0].message)[:300]
        out.append(rec)
        for k, ((c, ph), g) in enumerate(test.groupby(["cycle", "phase"], sort=False), 1):
            r = g.iloc[-1]
            revs.append({"run": run, "ar": rec["ar"], "seed": rec["seed"], "csr": rec["csr"], "k": k, "cycle": int(c),
                         "phase": ph, "step": int(r.step), "eps_1": r.eps_1, "max_abs_eps_1": float(g.eps_1.abs().max()),
                         "p_Pa": r.p_Pa, "q_Pa": r.q_Pa, "r_u": r.r_u, "Z": r.Z, "n_contacts": int(r.n_contacts),
                         "void_ratio": r.void_ratio})
    return pd.DataFrame(out).sort_values(["ar", "csr", "seed"]), pd.DataFrame(revs)


def single_run(run_dir):
    """the reversal rows of one run (a scene run on its own)"""
    s = pd.read_csv(os.path.join(run_dir, "series.csv"))
    out = []
    for st in sorted(s.stage.unique()):
        g0 = s[s.stage == st]
        if (g0.cycle == 0).all():
            r = g0.iloc[-1]
            out.append({"stage": int(st), "k": 0, "cycle": 0, "phase": "", "step": int(r.step), "eps_1": r.eps_1,
                        "p_Pa": r.p_Pa, "q_Pa": r.q_Pa, "r_u": r.r_u, "Z": r.Z, "n_contacts": int(r.n_contacts),
                        "void_ratio": r.void_ratio, "q_over_p": r.q_over_p})
            continue
        for k, ((c, ph), g) in enumerate(g0.groupby(["cycle", "phase"], sort=False), 1):
            r = g.iloc[-1]
            out.append({"stage": int(st), "k": k, "cycle": int(c), "phase": ph, "step": int(r.step), "eps_1": r.eps_1,
                        "p_Pa": r.p_Pa, "q_Pa": r.q_Pa, "r_u": r.r_u, "Z": r.Z, "n_contacts": int(r.n_contacts),
                        "void_ratio": r.void_ratio, "q_over_p": r.q_over_p})
    return pd.DataFrame(out)


def rotation_check(rerun, original):
    """the series' rotation columns of a rerun against the snapshots of the original run"""
    a = pd.read_csv(os.path.join(rerun, "series.csv"))
    # the original's columns, byte for byte: each line of the rerun cut to as many fields
    lo = open(os.path.join(original, "series.csv")).read().splitlines()
    lb = open(os.path.join(rerun, "series.csv")).read().splitlines()
    n = len(lo[0].split(","))
    same = len(lo) == len(lb) and all(x == ",".join(y.split(",")[:n]) for x, y in zip(lo, lb))
    o = pd.read_csv(os.path.join(original, "series.csv"), nrows=1)
    b = a
    man = json.load(open(os.path.join(rerun, "manifest.json")))
    resumed = int(man["step"]) - int(man["steps_this_process"])  # the step the last process started from
    out = []
    shear = a[a.stage == 1]
    start = a[a.stage == 0].iloc[-1]
    prev = theta_of(original, start.step)
    for k, ((c, ph), g) in enumerate(shear.groupby(["cycle", "phase"], sort=False), 1):
        r = g.iloc[-1]
        th = theta_of(original, r.step)
        st = rotation_stats(np.degrees(th - prev))
        prev = th
        rec = {"k": k, "step": int(r.step), "earlier_columns_identical": int(same), "rows": len(b),
               "earlier_columns": len(o.columns), "resumed_at_step": resumed}
        for col in ROT_COLS:
            rec["series_" + col] = float(r[col])
            rec["snapshots_" + col] = st[col]
        out.append(rec)
    return pd.DataFrame(out)


def series_states(d, extra=()):
    """the shear start and every reversal of a series (stage 1 the test), with the fabric along y"""
    d = with_derived(d)
    prep, shear = d[d.stage == 0], d[d.stage == 1]
    out = [(0, prep.iloc[-1])]
    for k, (_, g) in enumerate(shear.groupby(["cycle", "phase"], sort=False), 1):
        out.append((k, g.iloc[-1]))
    cols = ["step", "eps_1", "eps_v", "q_over_p", "void_ratio", "Z", "Z_mech", "a_c", "a_n", "a_t", "a_l", "a_p",
            "a_c_y", "a_n_y", "a_t_y", "a_l_y", "qp_sff1", "qp_sff2"] + list(extra)
    rows = []
    for k, r in out:
        rec = {"k": k}
        rec.update({c: float(r[c]) for c in cols})
        if k == 0:
            rec["eps_1"] = rec["eps_v"] = 0.0
        rows.append(rec)
    # q/p early in the first loading, at eps_1 = 0.1 %
    g = shear[shear.cycle == shear.cycle.min()]
    g = g[g.phase == "loading"]
    qp_01 = float(np.interp(0.001, g.eps_1, g.q_over_p))
    return rows, qp_01, shear


def trade(name, d):
    """an ovallab trade directory: its table, and each run's states and curves"""
    t = pd.read_csv(os.path.join(d, "trade.csv"))
    write(t, "%s_trade.csv" % name)
    revs, curves = [], []
    for f in sorted(os.listdir(os.path.join(d, "runs"))):
        if not f.endswith(".csv"):
            continue
        run = f[:-4]
        s = pd.read_csv(os.path.join(d, "runs", f))
        rows, qp01, shear = series_states(s)
        for r in rows:
            r.update({"run": run, "qp_at_0.1%": qp01})
            revs.append(r)
        sh = shear.reset_index(drop=True)
        keep = sh[(sh.index % 4 == 0) | sh.groupby(["cycle", "phase"]).cumcount(ascending=False).eq(0)]
        for _, r in keep.iterrows():
            curves.append({"run": run, "cycle": int(r.cycle), "phase": r.phase, "eps_1": r.eps_1, "q_over_p": r.q_over_p,
                           "Z": r.Z, "eps_v": r.eps_v})
    write(pd.DataFrame(revs), "%s_reversals.csv" % name)
    write(pd.DataFrame(curves), "%s_curves.csv" % name)


def small(name, d, log):
    """bench/shape_law_small.sh: each run's states, and ovallab compare's errors from its log"""
    revs = []
    for run in sorted(os.listdir(d)):
        p = os.path.join(d, run, "series.csv")
        if not os.path.exists(p):
            continue
        rows, qp01, _ = series_states(pd.read_csv(p))
        for r in rows:
            r.update({"run": run, "qp_at_0.1%": qp01})
            revs.append(r)
    write(pd.DataFrame(revs), "%s_reversals.csv" % name)
    cmp, cur = [], None
    for line in open(log):
        m = re.match(r"^(\S+) against (\S+), (\d+) half cycles", line)
        if m:
            cur = {"run": os.path.basename(m.group(1)), "against": os.path.basename(m.group(2))}
            cmp.append(cur)
            continue
        m = re.match(r"^(q/p|Z|eps_v)\(eps_1\)\s+RMS (\S+)\s+max (\S+)", line)
        if m and cur is not None:
            key = {"q/p": "qp", "Z": "Z", "eps_v": "epsv"}[m.group(1)]
            cur[key + "_rms"], cur[key + "_max"] = float(m.group(2)), float(m.group(3))
    write(pd.DataFrame(cmp), "%s_compare.csv" % name)


def main():
    global DATA
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sweep", nargs="+", metavar=("NAME", "DIR"), help="a cyclic-shear sweep: its name and directories")
    ap.add_argument("--void-limits")
    ap.add_argument("--liquefaction", nargs=2, metavar=("NAME", "DIR"), help="a liquefaction sweep: NAME.csv, NAME_reversals.csv")
    ap.add_argument("--run", nargs=2, metavar=("NAME", "DIR"), help="one run's reversal rows: NAME.csv")
    ap.add_argument("--rotation-check", nargs=2, metavar=("RERUN", "ORIGINAL"))
    ap.add_argument("--trade", nargs=2, metavar=("NAME", "DIR"), help="an ovallab trade directory")
    ap.add_argument("--small", nargs=3, metavar=("NAME", "DIR", "LOG"), help="bench/shape_law_small.sh's runs and log")
    ap.add_argument("--void-limits-as", default="void_limits", help="the file name of --void-limits")
    ap.add_argument("--data", default=DATA, help="the directory the tables go to (default docs/data/)")
    a = ap.parse_args()
    DATA = a.data
    if a.sweep:
        cyclic_sweep(a.sweep[0], a.sweep[1:])
    if a.void_limits:
        write(void_limits(a.void_limits), "%s.csv" % a.void_limits_as)
    if a.liquefaction:
        liq, revs = liquefaction(a.liquefaction[1])
        write(liq, "%s.csv" % a.liquefaction[0])
        write(revs, "%s_reversals.csv" % a.liquefaction[0])
    if a.run:
        write(single_run(a.run[1]), "%s.csv" % a.run[0])
    if a.rotation_check:
        write(rotation_check(*a.rotation_check), "rotation_check.csv")
    if a.trade:
        trade(*a.trade)
    if a.small:
        small(*a.small)


if __name__ == "__main__":
    main()
