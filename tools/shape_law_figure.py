#!/usr/bin/env python3
"""The shape-law figure of docs/protocols.md: the loops of the reference ovals (AR 1.43), their
seeds and disks with rolling resistance, from the runs/ of one or more `ovallab trade`
directories (bench/shape_law_ar143.sh), read through ovallab's checked series reader; prints
each run's fabric anisotropies (a_c, a_n, a_t) at the first reversal and the end of unloading.
    /usr/bin/python3 tools/shape_law_figure.py OUT.png TRADE_DIR [TRADE_DIR ...]"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "build", "python"))
import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

try:
    import ovallab  # noqa: E402
except ImportError as e:
    sys.exit(f"the ovallab Python module is missing ({e}): build it first (bash tools/quickstart.sh)")

if len(sys.argv) < 3:
    sys.exit(__doc__)
out, dirs = sys.argv[1], sys.argv[2:]
runs = {}
for d in dirs:
    if not os.path.isdir(os.path.join(d, "runs")):
        sys.exit(f"{d}: not a trade directory (runs/ is missing; made by ovallab trade)")
    for f in sorted(os.listdir(os.path.join(d, "runs"))):
        name = f[:-4]
        if f.endswith(".csv") and name != "noise floor" and name not in runs:
            try:
                runs[name] = ovallab.read_series(os.path.join(d, "runs", f))
            except ovallab.Error as e:
                sys.exit(str(e))
if "reference" not in runs:
    sys.exit(f"{dirs[0]}/runs/reference.csv is missing: the trade did not finish")
panels = [("q_over_p", "q/p"), ("Z", "coordination number Z"), ("eps_v", "volumetric strain ε_v (%)")]
fig, axes = plt.subplots(1, 3, figsize=(15, 4.6), dpi=110)
disks = sorted((n for n in runs if n.startswith("disks")), key=lambda n: float(n.split()[-1]))
cmap = plt.get_cmap("plasma")
for ax, (col, label) in zip(axes, panels):
    order = ["reference"] + sorted(n for n in runs if n.startswith("seed")) + disks
    order += [n for n in runs if n not in order]
    for name in order:
        s = runs[name]
        shear = s[s.stage >= 1]
        if name == "reference" or name.startswith("seed"):
            style = dict(color="black" if name == "reference" else "grey", lw=1.6 if name == "reference" else 1.0,
                         label="ovals AR 1.43, " + ("seed 1" if name == "reference" else name))
        elif name in disks:
            k = disks.index(name)
            style = dict(color=cmap(0.1 + 0.8 * k / max(1, len(disks) - 1)), lw=1.0, label=name.replace("mu_r", "μ_r"))
        else:
            style = dict(lw=1.0, ls="--", label=name)
        y = shear[col] * (100 if col == "eps_v" else 1)
        ax.plot(100 * shear.eps_1, y, **style)
    ax.set_xlabel("axial strain ε₁ (%)")
    ax.set_ylabel(label)
    ax.grid(alpha=0.3)
axes[0].legend(fontsize=7, loc="lower right")
fig.suptitle("the paper's AR 1.43 ovals (8192 grains, one cycle) against disks with rolling resistance", fontsize=10)
fig.tight_layout()
fig.savefig(out)
print(f"wrote {out}")
print(f"{'run':24s} {'a_c':>6s} {'a_n':>6s} {'a_t':>6s}   (first reversal)   a_c (end of unloading)")
for name in ["reference"] + sorted(n for n in runs if n.startswith("seed")) + disks:
    shear = runs[name][runs[name].stage >= 1]
    loading, unloading = shear[shear.phase == "loading"], shear[shear.phase == "unloading"]
    if loading.empty or unloading.empty:
        sys.exit(f"{name}: no loading or no unloading rows in its series: not a whole cycle")
    last = loading.iloc[-1]
    print(f"{name:24s} {last.a_c:6.3f} {last.a_n:6.3f} {last.a_t:6.3f}   {unloading.a_c.iloc[-1]:6.3f}")
