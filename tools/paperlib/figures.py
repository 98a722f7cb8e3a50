"""The reproduction pages' figures, drawn with Debian's matplotlib from docs/data/ alone. Every
band and bar is one standard deviation over the seeds (the seed scatter), as each caption says."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .stats import OVALS, label, msn  # noqa: E402

COLOURS = {1.0: "#555555", 1.25: "#0072B2", 1.43: "#E69F00", 1.67: "#009E73"}
PNG = {"dpi": 100, "metadata": {"Software": None}}  # no version in the file: the same bits on a rerun


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, **PNG)
    plt.close(fig)
    return path


def _half_cycles(b, ar):
    g = b[b.ar == ar]
    return [g[g.k == k].sort_values("i") for k in sorted(g.k.unique())]


def figs_2_to_5(b, path, title):
    """the paper's four figures, every half cycle, mean and sd over the seeds"""
    kinds = [("eps_1", "q_over_p", "axial strain ε₁ (%)", "q/p", "Fig. 2"),
             ("gamma_dxdy", "q_over_p", "shear strain γ = Δx/Δy (%)", "q/p", "Fig. 3"),
             ("eps_v", "q_over_p", "volumetric strain ε_v (%)", "q/p", "Fig. 4"),
             ("eps_1", "Z", "axial strain ε₁ (%)", "coordination number Z", "Fig. 5")]
    fig, axes = plt.subplots(2, 2, figsize=(13, 10))
    for ax, (x, y, xl, yl, tag) in zip(axes.flat, kinds):
        for ar in sorted(b.ar.unique()):
            c = COLOURS[ar]
            for j, h in enumerate(_half_cycles(b, ar)):
                xm = 100 * (h[x + "_mean"] if x != "eps_1" else h.eps_1)
                ym, ysd = h[y + "_mean"], h[y + "_sd"]
                ax.plot(xm, ym, color=c, lw=1.3, label="%s (%d seeds)" % (label(ar), h.n.iloc[0]) if j == 0 else None)
                if x in ("eps_1", "gamma_dxdy"):
                    ax.fill_between(xm, ym - ysd, ym + ysd, color=c, alpha=0.25, lw=0)
                else:
                    sel = slice(0, None, 10)
                    ax.errorbar(xm.iloc[sel], ym.iloc[sel], xerr=100 * h[x + "_sd"].iloc[sel], yerr=ysd.iloc[sel],
                                fmt="none", ecolor=c, alpha=0.6, lw=0.8)
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.set_title("%s: %s against %s" % (tag, yl.split(" ")[-1], xl.split(" (")[0]), fontsize=10)
        ax.grid(alpha=0.3)
        if y == "q_over_p":
            ax.axhline(0, color="0.6", lw=0.8)
    axes[0, 0].legend(fontsize=9)
    fig.suptitle(title + " (bands and bars: ±1 sd over the seeds)", fontsize=11)
    return save(fig, path)


def per_cycle(r, runs, path, cycles):
    """the measures the verdicts are made of, per reversal and cycle"""
    fig, axes = plt.subplots(1, 4, figsize=(17, 4.2))
    ks = sorted(k for k in r.k.unique() if k > 0)
    for ar in sorted(r.ar.unique()):
        c = COLOURS[ar]
        off = (sorted(r.ar.unique()).index(ar) - 1.5) * 0.08
        st = [msn(runs[runs.ar == ar]["loop_area_cycle_%d" % k]) for k in cycles]
        axes[0].errorbar(np.array(cycles) + off, [100 * s[0] for s in st], yerr=[100 * s[1] for s in st], color=c,
                         marker="o", capsize=3, label=label(ar))
        for ax, col, scale in ((axes[1], "q_over_p", 1), (axes[2], "Z_loss", 1), (axes[3], "eps_v", 100)):
            st = [msn(r[(r.ar == ar) & (r.k == k)][col]) for k in ks]
            ax.errorbar(np.array(ks) + off, [scale * s[0] for s in st], yerr=[scale * s[1] for s in st], color=c,
                        marker="o", capsize=3, lw=1)
    axes[0].set(xlabel="cycle", ylabel="loop area ∮ q/p dε₁ (%)", title="loop area per cycle", xticks=cycles)
    axes[1].set(xlabel="reversal k (odd: end of loading)", ylabel="q/p", title="q/p at every reversal", xticks=ks)
    axes[2].set(xlabel="half cycle k (odd: loading)", ylabel="Z lost in the half cycle",
                title="Z loss per half cycle (negative: gained)", xticks=ks)
    axes[3].set(xlabel="reversal k", ylabel="ε_v (%)", title="ε_v at every reversal (negative: dilated)", xticks=ks)
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.axhline(0, color="0.6", lw=0.6)
    axes[0].legend(fontsize=8)
    fig.suptitle("per cycle, mean ± 1 sd over the seeds", fontsize=10)
    return save(fig, path)


def fabric(b, r, path):
    """the anisotropies along y against eps_1, and the grains' rotation at every reversal beside a_p"""
    panels = [("a_c_y", "(a_c)_yy: contact normals"), ("a_n_y", "(a_n)_yy: normal forces"),
              ("a_t_y", "(a_t)_yy: tangential forces"), ("a_l_y", "(a_l)_yy: branches"), ("a_p", "a_p: long axes")]
    fig, axes = plt.subplots(2, 3, figsize=(15, 8.5))
    for ax, (col, title) in zip(axes.flat, panels):
        for ar in sorted(b.ar.unique()):
            c = COLOURS[ar]
            for j, h in enumerate(_half_cycles(b, ar)):
                ax.plot(100 * h.eps_1, h[col + "_mean"], color=c, lw=1.2, label=label(ar) if j == 0 else None)
                ax.fill_between(100 * h.eps_1, h[col + "_mean"] - h[col + "_sd"], h[col + "_mean"] + h[col + "_sd"],
                                color=c, alpha=0.25, lw=0)
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("axial strain ε₁ (%)")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=9)
    ax = axes[1, 2]
    ks = sorted(k for k in r.k.unique() if k > 0)
    for ar in sorted(r.ar.unique()):
        st = [msn(r[(r.ar == ar) & (r.k == k)].rot_mean_abs_deg) for k in ks]
        ax.errorbar(ks, [s[0] for s in st], yerr=[s[1] for s in st], color=COLOURS[ar], marker="o", capsize=3)
    ax.set(title="mean |Δθ| of the grains over each half cycle (deg)", xlabel="half cycle k (odd: loading)", xticks=ks)
    ax.grid(alpha=0.3)
    fig.suptitle("the fabric along the loading axis (bands: ±1 sd over the seeds)", fontsize=11)
    return save(fig, path)


def sff(b, r, path):
    """the stress-force-fabric relation: each form's error against eps_1, and against q/p at the reversals"""
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))
    for ar in sorted(b.ar.unique()):
        c = COLOURS[ar]
        for j, h in enumerate(_half_cycles(b, ar)):
            for ax, f in ((axes[0], "qp_sff1"), (axes[1], "qp_sff2")):
                e = h[f + "_mean"] - h.q_over_p_mean
                ax.plot(100 * h.eps_1, e, color=c, lw=1.1, label=label(ar) if j == 0 else None)
        g = r[(r.ar == ar) & (r.k > 0)]
        axes[2].plot(g.q_over_p, g.qp_sff1 - g.q_over_p, "o", mfc="none", color=c, ms=4, label=label(ar) + ", first order")
        axes[2].plot(g.q_over_p, g.qp_sff2 - g.q_over_p, "x", color=c, ms=4, label=label(ar) + ", second order")
    axes[0].set(title="first order: (a_c+a_n+a_t+a_l)_yy/2 − q/p", xlabel="axial strain ε₁ (%)", ylabel="error")
    axes[1].set(title="second order (the trace's products) − q/p", xlabel="axial strain ε₁ (%)")
    lim = max(abs(axes[0].get_ylim()[0]), abs(axes[0].get_ylim()[1]))
    axes[0].set_ylim(-lim, lim)
    axes[1].set_ylim(-lim, lim)
    axes[2].axhline(0, color="0.5", lw=0.8)
    axes[2].set(title="at every reversal of every run", xlabel="measured q/p", ylabel="error")
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[2].legend(fontsize=6, ncol=2)
    fig.suptitle("the stress-force-fabric relation (curves: the mean over the seeds)", fontsize=10)
    return save(fig, path)


def rotation(hist, r, path):
    """the distribution of the grains' rotations over the first loading and unloading"""
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.6))
    for ax, k, name in ((axes[0], 1, "first loading"), (axes[1], 2, "first unloading")):
        for ar in sorted(hist.ar.unique()):
            h = hist[(hist.ar == ar) & (hist.k == k)].groupby("bin_lo_deg")["count"].sum()
            total = h.sum()
            ax.step(h.index + 0.25, h / total / 0.5, where="mid", color=COLOURS[ar], label=label(ar))
        ax.set_yscale("log")
        ax.axvline(5, color="0.5", lw=0.8, ls="--")
        ax.axvline(-5, color="0.5", lw=0.8, ls="--")
        ax.set(title="Δθ over the %s (all seeds' grains)" % name, xlabel="rotation Δθ (deg; ±30: beyond)",
               ylabel="probability density (1/deg)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    ax = axes[2]
    for ar in [x for x in OVALS if x in r.ar.unique()]:
        g = r[(r.ar == ar) & (r.k.isin([1, 2]))]
        st = [msn(g[g.k == k].rot_mean_abs_deg) for k in (1, 2)]
        ap = [msn(r[(r.ar == ar) & (r.k == k)].a_p) for k in (0, 1, 2)]
        ax.errorbar([1, 2], [s[0] for s in st], yerr=[s[1] for s in st], color=COLOURS[ar], marker="o", capsize=3,
                    label=label(ar) + ": mean |Δθ| (deg)")
        ax.errorbar([0, 1, 2], [100 * s[0] for s in ap], yerr=[100 * s[1] for s in ap], color=COLOURS[ar], marker="s",
                    ls=":", capsize=3, label=label(ar) + ": 100 a_p")
    ax.set(title="mean |Δθ| beside a_p (bars: ±1 sd over the seeds)", xlabel="0: before shear, 1: end of loading, "
           "2: end of unloading", xticks=[0, 1, 2])
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return save(fig, path)


def roses(ro, path):
    """contact normals by count and the mean normal force per direction, seed 1"""
    ars = sorted(ro.ar.unique())
    fig, axes = plt.subplots(len(ars), 3, figsize=(11, 3.6 * len(ars)), subplot_kw={"projection": "polar"})
    names = {0: "before shear", 1: "end of loading 1", 2: "end of unloading 1"}
    for i, ar in enumerate(ars):
        for j, k in enumerate((0, 1, 2)):
            ax = axes[i, j]
            g = ro[(ro.ar == ar) & (ro.k == k)].sort_values("bin")
            w = np.radians(g.bin_deg.iloc[0])
            th = np.radians(g.bin_deg.iloc[0] * (g.bin + 0.5))
            full = np.concatenate([th, th + np.pi, th[:1]])
            ax.bar(full[:-1], np.tile(g["count"], 2), width=w, color=COLOURS[ar], alpha=0.6, edgecolor="none")
            ax.plot(full, np.concatenate([g.mean_fn, g.mean_fn, g.mean_fn[:1]]), color="k", lw=0.9)
            ax.plot(np.linspace(0, 2 * np.pi, 100), np.ones(100), color="0.3", lw=0.8, ls="--")
            ax.set_ylim(0, 2.2)
            ax.set_yticklabels([])
            ax.set_title("%s, %s" % (label(ar), names[k]), fontsize=9)
    fig.suptitle("contact normals by count (bars) and mean normal force by direction (line), each over its mean; "
                 "seed 1", fontsize=9)
    return save(fig, path)


def lammps(lm, names, path):
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    for code, g in lm.groupby("code", sort=False):
        for ax, col in zip(axes, ("q_over_p", "Z", "void_ratio")):
            ax.plot(100 * g.eps_1, g[col], label=names.get(code, code), lw=1.4, ls="--" if "2ranks" in code else "-")
    for ax, t in zip(axes, ("q/p", "Z", "e")):
        ax.set_xlabel("axial strain ε₁ (%)")
        ax.set_title(t)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=9)
    return save(fig, path)


def liquefaction(liq, path, small=None):
    """CSR against N_L: every packing, and the mean of log N_L over the seeds with its sd"""
    fig, ax = plt.subplots(figsize=(7.5, 5))
    for ar, g in liq.groupby("ar"):
        c = COLOURS[ar]
        ok = g[g.N_L.notna()]
        ax.plot(ok.N_L, ok.csr, "o", mfc="none", color=c, alpha=0.5, ms=5)
        cens = g[g.N_L.isna()]
        ax.plot(cens.cycles_run, cens.csr, ">", color=c, alpha=0.5, ms=6)
        xs, lo, hi, ys = [], [], [], []
        for csr, h in g.groupby("csr"):
            if h.N_L.notna().all():
                lg = np.log10(h.N_L)
                m, s = lg.mean(), lg.std(ddof=1)
                xs.append(10 ** m), lo.append(10 ** m - 10 ** (m - s)), hi.append(10 ** (m + s) - 10 ** m), ys.append(csr)
        ax.errorbar(xs, ys, xerr=[lo, hi], color=c, marker="s", capsize=3, label="%s: geometric mean ± 1 sd of log N_L"
                    % label(ar))
    ax.set_xscale("log")
    ax.set(xlabel="cycles to liquefaction N_L (r_u ≥ 0.95)", ylabel="CSR = q_cyc / p₀",
           title="8192 grains, 5 packings a shape (open: each; ▷: not liquefied at 100 cycles)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    return save(fig, path)


def density(v, same_e, same_dr, targets, path):
    """each shape's densest and loosest packing, and |q/p| at the reversals at one e and at one D_r"""
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.6))
    ax = axes[0]
    for i, ar in enumerate(sorted(v.ar.unique())):
        lo, hi = msn(v[(v.ar == ar) & (v.friction == 0)].e), msn(v[(v.ar == ar) & (v.friction == 0.5)].e)
        ax.errorbar([i - 0.1], [lo[0]], yerr=[lo[1]], fmt="v", color=COLOURS[ar], capsize=3)
        ax.errorbar([i + 0.1], [hi[0]], yerr=[hi[1]], fmt="^", color=COLOURS[ar], capsize=3)
        ax.plot([i - 0.1, i + 0.1], [lo[0], hi[0]], color=COLOURS[ar], lw=3, alpha=0.3)
        if ar in targets:
            ax.plot([i - 0.25, i + 0.25], [targets[ar]] * 2, color=COLOURS[ar], ls="--", lw=1.2)
    ax.axhline(0.1214, color="k", lw=0.8, ls=":")
    ax.set_xticks(range(len(v.ar.unique())), [label(a) for a in sorted(v.ar.unique())])
    ax.set(ylabel="void ratio e", title="▽ e_min (friction 0), △ e_max (friction 0.5), ± 1 sd; dotted: 0.1214; "
           "dashed: one D_r", )
    ax.title.set_fontsize(9)
    ax.grid(alpha=0.3)
    ax = axes[1]
    for ar in OVALS:
        for tab, ls, tag in ((same_e, "-", "e = 0.1214"), (same_dr, "--", "one D_r")):
            st = [msn(tab[(tab.ar == ar) & (tab.k == k)].q_over_p.abs()) for k in range(1, 7)]
            ax.errorbar(np.arange(1, 7) + (0.05 if ls == "--" else -0.05), [s[0] for s in st], yerr=[s[1] for s in st],
                        color=COLOURS[ar], ls=ls, marker="o", capsize=3, label="%s, %s" % (label(ar), tag))
    ax.set(xlabel="reversal k", ylabel="|q/p|", title="|q/p| at the reversals, ± 1 sd over the seeds")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    return save(fig, path)


def shape_law(cv, path):
    """the shape-law trade's loops: the ovals' three seeds and the disks at every mu_r"""
    runs = list(dict.fromkeys(cv.run))
    disks = sorted([r for r in runs if r.startswith("disks")], key=lambda r: float(r.split("mu_r ")[1]))
    ovals = [r for r in runs if not r.startswith("disks") and r != "noise floor"]
    cmap = plt.get_cmap("plasma")
    fig, axes = plt.subplots(1, 3, figsize=(16.5, 5))
    for ax, col, yl in zip(axes, ("q_over_p", "Z", "eps_v"), ("q/p", "coordination number Z", "volumetric strain ε_v (%)")):
        for i, r in enumerate(ovals):
            g = cv[cv.run == r]
            ax.plot(100 * g.eps_1, (100 if col == "eps_v" else 1) * g[col], color="k" if i == 0 else "0.5",
                    lw=1.8 if i == 0 else 1.2, label="ovals AR 1.43, %s" % r)
        for j, r in enumerate(disks):
            g = cv[cv.run == r]
            ax.plot(100 * g.eps_1, (100 if col == "eps_v" else 1) * g[col], color=cmap(0.1 + 0.8 * j / max(1, len(disks) - 1)),
                    lw=1.1, label=r.replace("mu_r", "μ_r"))
        ax.set(xlabel="axial strain ε₁ (%)", ylabel=yl)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("the paper's AR 1.43 ovals (8192 grains, one cycle) against disks with rolling resistance; "
                 "the ovals' three seeds are the seed scatter", fontsize=10)
    return save(fig, path)
