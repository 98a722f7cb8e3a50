#!/usr/bin/env python3
"""The paper's Fig. 2 (q/p against eps_1) and Fig. 5 (Z against eps_1) from Python, with a frame
of the first sample at its first reversal drawn into a numpy array.

    # from runs of the command line (bench/paper.sh writes the three paper samples):
    PYTHONPATH=build/python python3 examples/paper_figures.py out/paper/paper_ar1{25,43,67}
    # or stepped here, from the quick scene at the paper's three aspect ratios (about a minute):
    PYTHONPATH=build/python python3 examples/paper_figures.py

Writes paper_figures.png (or --out FILE).
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import ovallab

HERE = os.path.dirname(os.path.abspath(__file__))
QUICK = os.path.join(HERE, "..", "assets", "scenes", "quick.toml")


def column(series, name):
    return np.asarray(series[name], dtype=float)


def shear_rows(series):
    """The sheared rows (stage 1 and on): eps_1 is measured from the start of shear."""
    keep = column(series, "stage") >= 1
    return {k: column(series, k)[keep] for k in ("eps_1", "q_over_p", "Z")}


def from_run_dirs(dirs):
    curves = []
    for d in dirs:
        r = ovallab.read_run(d)
        curves.append((r["scene"]["sample"]["aspect_ratio"], shear_rows(r["series"])))
    # a frame of the first run at its last checkpoint, redrawn from Python
    run = ovallab.Run.resume(dirs[0], write=False)
    frame = (run.render(600, 1000, layout="scene"), f"{run.scene.title}, step {run.step_count} (end of the run)")
    return curves, frame


def stepped_here():
    curves, frame = [], None
    for ar in (1.25, 1.43, 1.67):
        run = ovallab.Run(ovallab.Scene(QUICK, [f"sample.aspect_ratio={ar}"]))
        while not run.done:
            run.until("reversal")
            if frame is None and run.stage == "cyclic shear":
                frame = (run.render(600, 1000, layout="scene"),
                         f"quick scene, AR {ar}, first reversal (step {run.step_count})")
        curves.append((ar, shear_rows(run.series())))
    return curves, frame


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="*", help="run directories of ovallab run (default: step the quick scene here)")
    ap.add_argument("--out", default="paper_figures.png")
    a = ap.parse_args()
    curves, (image, title) = from_run_dirs(a.runs) if a.runs else stepped_here()

    fig, ax = plt.subplots(1, 3, figsize=(15, 5.2), gridspec_kw={"width_ratios": [1, 1, 0.62]})
    for ar, c in sorted(curves, key=lambda x: x[0]):
        ax[0].plot(100 * c["eps_1"], c["q_over_p"], lw=1, label=f"AR {ar:g}")
        ax[1].plot(100 * c["eps_1"], c["Z"], lw=1, label=f"AR {ar:g}")
    ax[0].set(xlabel="axial strain $\\varepsilon_1$ (%)", ylabel="stress ratio q/p", title="Fig. 2: q/p against $\\varepsilon_1$")
    ax[1].set(xlabel="axial strain $\\varepsilon_1$ (%)", ylabel="coordination number Z", title="Fig. 5: Z against $\\varepsilon_1$")
    for a_ in ax[:2]:
        a_.grid(alpha=0.3)
        a_.legend()
    ax[2].imshow(image)
    ax[2].set_axis_off()
    ax[2].set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
