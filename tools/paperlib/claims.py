"""The paper's claims, each tested per cycle on one sweep's tables (NAME_reversals.csv, its k-th
state: 0 before shear, 2c - 1 the end of cycle c's loading, 2c the end of its unloading; and
NAME_runs.csv for the loop areas). Each claim gives, per cycle, a verdict and the numbers it
was made from; the tests are stated in words by TESTS (the page prints them)."""
from .stats import NOT, OVALS, REPRODUCED, WITHIN, apart, by_shape, label, msn, num, ordering, pm, positive, se, worst

HUGE_FRACTION = 0.10  # "huge": a loss of at least a tenth of Z before shear

TESTS = [
    ("an ordering over the aspect ratios",
     "reproduced when each step between neighbouring aspect ratios (1.25 → 1.43 → 1.67) goes the paper's way "
     "by more than twice the standard error of the difference of the two means (SE = √(s₁²/n₁ + s₂²/n₂), "
     "s the standard deviation over the seeds, n = 5 seeds a shape; with about 8 degrees of freedom a difference "
     "of 2 SE is a two-sided p of about 0.08); *within the seed scatter* when a step is within 2 SE; "
     "**not reproduced** when a step goes the other way by more than 2 SE"),
    ("a change that \"continues\", a loss, a dilation",
     "its mean over the seeds is beyond twice its standard error (SE = s/√n) on the paper's side of zero"),
    ("\"huge\"",
     "the paper gives no number; here a loss is huge when it is at least a tenth of Z before shear beyond "
     "2 SE (mean − 2 SE ≥ 0.10 Z₀) for every shape"),
    ("\"higher during unloading than during loading\"",
     "per seed, the loss in the cycle's unloading minus the loss in its loading; their mean beyond 2 SE above 0"),
    ("\"significant influence\" of the aspect ratio",
     "AR 1.25 and AR 1.67 more than 2 SE apart in every measure named (a step-free version of the ordering test)"),
]


def rev(r, k):
    return r[r.k == k]


def claims(r, runs, cycles):
    """[(where, paper's words, {cycle: (verdict, numbers)}, scope note)]"""
    out = []
    S = lambda k, col, shapes=None: by_shape(rev(r, k), col, shapes)  # noqa: E731

    def line(st, shapes, digits=3, scale=1.0):
        return ", ".join("%s %s" % (label(x), pm(st[x], digits, scale)) for x in shapes)

    # §5: the loop area grows with the aspect ratio
    cells = {}
    for c in cycles:
        st = by_shape(runs, "loop_area_cycle_%d" % c, OVALS)
        v, steps = ordering(st, OVALS, decreasing=False, scale=100)
        cells[c] = (v, "loop area (∮ q/p dε₁, %%): %s; %s" % (line(st, OVALS, 4, 100), steps))
    out.append(("§5", "The higher the aspect ratio of particle, the higher the area covered by the stress-strain cyclic loop.",
                cells, ""))

    # §5: lower AR, higher q/p at the end of loading and of unloading
    for phase, off, sign, word in (("loading", 1, 1, "q/p"), ("unloading", 0, -1, "−q/p")):
        cells = {}
        for c in cycles:
            k = 2 * c - off
            g = rev(r, k).copy()
            g["x"] = sign * g.q_over_p
            st = by_shape(g, "x", OVALS)
            v, steps = ordering(st, OVALS, decreasing=True)
            cells[c] = (v, "%s at r%d: %s; %s" % (word, k, line(st, OVALS), steps))
        out.append(("§5", "Particles with lower aspect ratio yield the higher stress ratio at the end of %s." % phase, cells, ""))

    # §5, Fig. 4: unloading dilates
    cells = {}
    for c in cycles:
        k = 2 * c
        a, b = rev(r, k - 1).set_index("run"), rev(r, k).set_index("run")
        d = (b.eps_v - a.eps_v).rename("d").to_frame().join(b.ar)
        parts, txt = [], []
        for ar in [1.0] + OVALS:
            st = msn(d[d.ar == ar].d)
            if ar > 1:
                parts.append(REPRODUCED if positive((-st[0], st[1], st[2])) else
                             NOT if positive(st) else WITHIN)
            txt.append("%s %s" % (label(ar), pm(st, 3, 100)))
        cells[c] = (worst(parts), "Δε_v over unloading %d (%%, negative: dilation): %s" % (c, ", ".join(txt)))
    out.append(("§5 (Fig. 4)", "Dilation is dominant than the compression during unloading.", cells,
                "the disks are shown, not tested: the paper has none"))

    # §6: the highest Z for AR 1.67, above AR 1.25
    cells = {}
    for c in cycles:
        vs, txt = [], []
        for k in ([0] if c == cycles[0] else []) + [2 * c - 1, 2 * c]:
            st = S(k, "Z", OVALS)
            v, steps = ordering(st, OVALS, decreasing=False)
            vs.append(v)
            txt.append("Z at %s: %s (%s)" % ("the shear start" if k == 0 else "r%d" % k, line(st, OVALS), steps))
        cells[c] = (worst(vs), "; ".join(txt))
    out.append(("§6", "The highest values of coordination number are noticed for AR 1.67, above AR 1.25.", cells, ""))

    # §6: huge reduction in the first loading
    z0 = S(0, "Z", OVALS)
    cells = {}
    for c in cycles:
        k = 2 * c - 1
        st = S(k, "Z_loss", OVALS)
        ok = all(st[x][0] - 2 * se(st[x]) >= HUGE_FRACTION * z0[x][0] for x in OVALS)
        gain = all(st[x][0] + 2 * se(st[x]) < 0 for x in OVALS)
        frac = ", ".join("%s %s (%s %% of Z₀)" % (label(x), pm(st[x]), num(100 * st[x][0] / z0[x][0], 0)) for x in OVALS)
        if c == 1:
            cells[c] = (REPRODUCED if ok else NOT, "Z loss in loading 1: " + frac)
        else:
            cells[c] = ("– (gain)" if gain else "–", "loading %d: Z %s: %s" % (c, "rises" if gain else "changes", frac))
    out.append(("§6", "Huge reduction in the coordination number is noticed at the first cycle of loading irrespective of "
                "the aspect ratio.", cells, "about the first cycle: later loadings are shown, not judged"))

    # §6: the reduction continues in the (first) unloading
    cells = {}
    for c in cycles:
        st = S(2 * c, "Z_loss", OVALS)
        v = REPRODUCED if all(positive(st[x]) for x in OVALS) else WITHIN
        cells[c] = (v, "Z loss in unloading %d: %s" % (c, line(st, OVALS)))
    out.append(("§6", "During the first unloading, the reduction of coordination number further continues.", cells,
                "about the first unloading: later ones shown with the same test"))

    # conclusion (iii): lower AR, higher loss in loading and in unloading
    for phase, off in (("loading", 1), ("unloading", 0)):
        for col, name in (("Z_loss", "Z"), ("Z_mech_loss", "Z_mech")):
            cells = {}
            for c in cycles:
                k = 2 * c - off
                st = S(k, col, OVALS)
                v, steps = ordering(st, OVALS, decreasing=True)
                cells[c] = (v, "%s loss in %s %d: %s; %s" % (name, phase, c, line(st, OVALS), steps))
            out.append(("conclusion (iii)", "Lower the values of aspect ratio higher the loss in %s during %s (same initial "
                        "void ratio)." % (name, phase), cells, "Z_mech: without rattlers" if name == "Z_mech" else ""))

    # conclusion (iv): more loss in unloading than in loading
    cells = {}
    for c in cycles:
        a, b = rev(r, 2 * c - 1).set_index("run"), rev(r, 2 * c).set_index("run")
        d = (b.Z_loss - a.Z_loss).rename("d").to_frame().join(b.ar)
        parts, txt = [], []
        for ar in [1.0] + OVALS:
            g = d[d.ar == ar].d
            st = msn(g)
            v = REPRODUCED if positive(st) else NOT if positive((-st[0], st[1], st[2])) else WITHIN
            if ar > 1:
                parts.append(v)
            txt.append("%s %s (%d of %d seeds higher in unloading%s)" % (label(ar), pm(st), int((g > 0).sum()), len(g),
                                                                          "" if ar > 1 else ", not in the paper"))
        cells[c] = (worst(parts), "unloading loss − loading loss, cycle %d: %s; per shape: %s" % (
            c, "; ".join(txt), ", ".join("%s %s" % (label(x), v) for x, v in zip(OVALS, parts))))
    out.append(("conclusion (iv)", "The reduction in coordination number is higher during unloading than during loading "
                "regardless of the aspect ratio.", cells, ""))

    # conclusion (i): a significant influence on the stress-strain-dilative response
    cells = {}
    for c in cycles:
        txt, ok = [], True
        for what, st in (("q/p at r%d" % (2 * c - 1), S(2 * c - 1, "q_over_p", OVALS)),
                         ("q/p at r%d" % (2 * c), S(2 * c, "q_over_p", OVALS)),
                         ("loop area %d" % c, by_shape(runs, "loop_area_cycle_%d" % c, OVALS)),
                         ("ε_v at r%d" % (2 * c), S(2 * c, "eps_v", OVALS))):
            sep = apart(st[1.25], st[1.67])
            ok &= sep
            txt.append("%s %s" % (what, "apart" if sep else "within 2 SE"))
        cells[c] = (REPRODUCED if ok else WITHIN, "AR 1.25 against 1.67: " + ", ".join(txt))
    out.append(("conclusion (i)", "Aspect ratio has significant influence on the evolution of stress-strain-dilative responses "
                "during cyclic loading.", cells, ""))

    # conclusion (ii): the coordination number's evolution
    cells = {}
    for c in cycles:
        ks = [2 * c - 1, 2 * c]
        seps = [apart(S(k, "Z", OVALS)[1.25], S(k, "Z", OVALS)[1.67]) for k in ks]
        cells[c] = (REPRODUCED if all(seps) else WITHIN, "Z at r%d, r%d: AR 1.25 against 1.67 %s" % (
            ks[0], ks[1], ", ".join("apart" if s else "within 2 SE" for s in seps)))
    out.append(("conclusion (ii)", "The evolution of the coordination number is affected by the aspect ratio during loading "
                "and unloading.", cells, ""))
    return out


def verdict_table(cl, cycles):
    """the verdict per claim and cycle, as markdown"""
    rows = ["| claim | " + " | ".join("cycle %d" % c for c in cycles) + " |", "|---|" + "---|" * len(cycles)]
    for where, text, cells, note in cl:
        vs = []
        for c in cycles:
            v = cells[c][0]
            vs.append("**%s**" % v if v in (REPRODUCED, NOT) else ("*%s*" % v if v == WITHIN else v))
        rows.append("| %s: %s%s | %s |" % (where, text, " (%s)" % note if note else "", " | ".join(vs)))
    return rows

