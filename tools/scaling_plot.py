#!/usr/bin/env python3
"""The scaling plot of docs/speed.md, drawn from the table above it (one source of the numbers):
particle-steps/s against the number of grains on 1 and 2 threads.
    /usr/bin/python3 tools/scaling_plot.py [docs/speed.md] [docs/scaling.png]"""
import re
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

src = sys.argv[1] if len(sys.argv) > 1 else "docs/speed.md"
out = sys.argv[2] if len(sys.argv) > 2 else "docs/scaling.png"
rows, inside = [], False
for line in open(src, encoding="utf-8"):
    if line.startswith("| grains (tiles) |"):
        inside = True
        continue
    if inside and line.startswith("|---"):
        continue
    if inside and not line.startswith("|"):
        break
    if inside:
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        first = lambda s: float(re.match(r"[0-9.e+]+", s).group(0))
        rows.append((int(cells[0].split("(")[0].replace(" ", "")), first(cells[3]), first(cells[4])))
if not rows:
    sys.exit(f"{src}: no table starting with '| grains (tiles) |': the plot is drawn from it")
n = [r[0] for r in rows]
fig, ax = plt.subplots(figsize=(6, 3.6), dpi=120)
ax.plot(n, [r[1] for r in rows], "o-", label="1 thread")
ax.plot(n, [r[2] for r in rows], "s-", label="2 threads")
for k, r in enumerate((rows[1][1], rows[1][2])):
    ax.axhspan(0.8 * r, 1.2 * r, color=f"C{k}", alpha=0.12, lw=0)
ax.set_xscale("log")
ax.set_ylim(0, None)
ax.set_xlabel("grains (tiled copies of the sheared quick state, AR 1.43)")
ax.set_ylabel("particle-steps / s")
ax.set_title("cost per grain from 2k to 1M (bands: ±20 % of the 8k value)", fontsize=9)
ax.grid(True, which="both", alpha=0.3)
ax.legend()
fig.tight_layout()
fig.savefig(out)
print(out)
