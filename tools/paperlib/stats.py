"""The statistics the reproduction pages state their verdicts with: mean, sd and n over the seeds,
the 2-SE rule between two shapes, orderings over the aspect ratios, and numbers as the pages
print them."""
import math

import numpy as np

OVALS = [1.25, 1.43, 1.67]
SHAPES = [1.0, 1.25, 1.43, 1.67]
REPRODUCED, WITHIN, NOT = "reproduced", "within the seed scatter", "not reproduced"


def label(ar):
    return "disks (AR 1)" if float(ar) == 1.0 else "AR %.2f" % float(ar)


def msn(values):
    """(mean, sd, n) of the finite values"""
    v = np.asarray([x for x in values if x == x], dtype=float)
    if len(v) == 0:
        return (float("nan"), float("nan"), 0)
    return (float(v.mean()), float(v.std(ddof=1)) if len(v) > 1 else float("nan"), len(v))


def by_shape(df, col, shapes=None):
    """{ar: (mean, sd, n)} of a column"""
    out = {}
    for ar, g in df.groupby("ar"):
        if shapes is None or ar in shapes:
            out[float(ar)] = msn(g[col])
    return out


def se(a):
    return a[1] / math.sqrt(a[2]) if a[2] > 1 else float("nan")


def se_diff(a, b):
    """the standard error of the difference of two means (Welch)"""
    return math.sqrt(a[1] ** 2 / a[2] + b[1] ** 2 / b[2])


def apart(a, b):
    """two means more than twice the standard error of their difference apart"""
    return abs(b[0] - a[0]) > 2 * se_diff(a, b)


def positive(a):
    """a mean above zero by more than twice its standard error"""
    return a[0] - 2 * se(a) > 0


def ordering(st, ars, decreasing, scale=1.0, digits=4):
    """the verdict on an ordering over `ars` (each step between neighbours beyond 2 SE the
    paper's way: reproduced; a step within 2 SE: within the seed scatter; a step beyond 2 SE
    the other way: not reproduced), and the steps as text"""
    steps, against, within = [], False, False
    for a, b in zip(ars, ars[1:]):
        d = st[b][0] - st[a][0]
        s2 = 2 * se_diff(st[a], st[b])
        right = d < 0 if decreasing else d > 0
        if abs(d) <= s2:
            within = True
        elif not right:
            against = True
        steps.append("%s → %s %s (2 SE %s)" % (label(a).replace("AR ", ""), label(b).replace("AR ", ""),
                                                num(scale * d, digits, True), num(scale * s2, digits)))
    v = NOT if against else WITHIN if within else REPRODUCED
    return v, "; ".join(steps)


def num(x, digits=3, sign=False):
    if x != x:
        return "–"
    s = ("%+.*f" if sign else "%.*f") % (digits, x)
    return s.replace("-", "−")


def pm(a, digits=3, scale=1.0):
    """mean ± sd"""
    m, sd, n = a
    if m != m:
        return "–"
    if sd != sd:
        return num(scale * m, digits)
    return "%s ± %s" % (num(scale * m, digits), num(scale * sd, digits))


def bold(v):
    return "**%s**" % v if v in (REPRODUCED, NOT) else "*%s*" % v


def worst(verdicts):
    """the verdict of a claim made of parts: not reproduced if one part is, else within the
    scatter if one is, else reproduced"""
    if NOT in verdicts:
        return NOT
    if WITHIN in verdicts:
        return WITHIN
    return REPRODUCED
