#!/usr/bin/python3
"""Fails when a number written by hand in the pages' checked sections disagrees with the data,
or is not accounted for: docs/data/page_numbers.toml names each checked section (a page and a
heading; the section runs to the next heading of its level or above) with

- `inputs`: the numbers that are the lab's settings or the paper's (a sample size, an aspect
  ratio, a strain increment), not results;
- `claims`: text the page holds that repeats values of docs/data/, each a template with {} for
  every value and the Python expressions that give them (over the tables, `helpers` below).

Outside the generated blocks, code, link targets and HTML comments, every number of a checked
section must be an input or inside a claim's rendered text, and every claim must be in its
section as rendered from today's data. `ctest -R page_numbers` runs this.

    /usr/bin/python3 tools/page_numbers.py          # exit 1 naming each unaccounted or wrong number
"""
import os
import re
import sys
import tomllib

import numpy as np
import pandas as pd

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from paperlib import blocks  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "docs", "data")
NUMBER = re.compile(r"(?<![\w.])[−-]?\d+(?:\.\d+)?(?:e[−-]?\d+)?(?![\w])")


class Tables:
    """what a claim's expression may use: t(name) a table, mean/sd/lo/hi/val of a column with filters"""

    def __init__(self):
        self.cache = {}

    def t(self, name):
        if name not in self.cache:
            p = os.path.join(DATA, name + ".csv")
            if not os.path.exists(p):
                p = os.path.join(ROOT, "docs", name + ".csv")
            self.cache[name] = pd.read_csv(p)
        return self.cache[name]

    def rows(self, name, **where):
        d = self.t(name)
        for k, v in where.items():
            d = d[np.isclose(d[k], v)] if isinstance(v, float) else d[d[k] == v]
        if len(d) == 0:
            raise KeyError("no rows of %s where %s" % (name, where))
        return d

    def env(self):
        return {"t": self.t, "rows": self.rows, "np": np,
                "mean": lambda n, c, **w: float(self.rows(n, **w)[c].mean()),
                "sd": lambda n, c, **w: float(self.rows(n, **w)[c].std(ddof=1)),
                "lo": lambda n, c, **w: float(self.rows(n, **w)[c].min()),
                "hi": lambda n, c, **w: float(self.rows(n, **w)[c].max()),
                "val": lambda n, c, **w: float(self.rows(n, **w)[c].iloc[0])}


def sections(text):
    """{heading: its text} of a markdown page"""
    out, cur, level, buf = {}, None, 0, []
    for line in text.splitlines():
        m = re.match(r"^(#+)\s+(.*)", line)
        if m:
            if cur is not None:
                out[cur] = "\n".join(buf)
            cur, level, buf = m.group(2).strip(), len(m.group(1)), [line]
        elif cur is not None:
            buf.append(line)
    if cur is not None:
        out[cur] = "\n".join(buf)
    return out


def section_text(page_text, heading):
    """the section from the heading to the next heading of its level or above"""
    lines = page_text.splitlines()
    start = None
    for i, line in enumerate(lines):
        m = re.match(r"^(#+)\s+(.*)", line)
        if m and m.group(2).strip() == heading:
            start, level = i, len(m.group(1))
            break
    if start is None:
        return None
    end = len(lines)
    for j in range(start + 1, len(lines)):
        m = re.match(r"^(#+)\s", lines[j])
        if m and len(m.group(1)) <= level:
            end = j
            break
    return "\n".join(lines[start:end])


def hand_written(text):
    """the prose a person wrote: without generated blocks, code, link targets, comments"""
    text = blocks.strip(text)
    text = re.sub(r"```.*?```", " ", text, flags=re.S)
    text = re.sub(r"`[^`]*`", " ", text)
    text = re.sub(r"\]\([^)]*\)", "]", text)
    text = re.sub(r"<!--.*?-->", " ", text, flags=re.S)
    return text


def norm(x):
    return x.replace("−", "-")


def check(config=os.path.join(DATA, "page_numbers.toml")):
    cfg = tomllib.load(open(config, "rb"))
    tables = Tables()
    env = tables.env()
    problems = []
    global_inputs = set(norm(x) for x in cfg.get("inputs", []))
    for sec in cfg["section"]:
        page = sec["page"]
        text = open(os.path.join(ROOT, page)).read()
        body = section_text(text, sec["heading"])
        if body is None:
            problems.append("%s: no section '%s' (page_numbers.toml names it)" % (page, sec["heading"]))
            continue
        prose = hand_written(body)
        covered = prose
        for claim in sec.get("claims", []):
            try:
                values = [eval(expr, env) for expr in claim["values"]]  # noqa: S307 (our own file)
                rendered = claim["text"].format(*values)
            except Exception as e:  # noqa: BLE001
                problems.append("%s, '%s': claim %r cannot be computed: %s" % (page, sec["heading"], claim["text"], e))
                continue
            if rendered not in prose:
                problems.append("%s, '%s': the data give \"%s\", the page does not say it (a hand-written number that "
                                "disagrees with docs/data/, or a claim changed in one place only)" % (
                                    page, sec["heading"], rendered))
            covered = covered.replace(rendered, " ")
        inputs = global_inputs | set(norm(x) for x in sec.get("inputs", []))
        for m in NUMBER.finditer(covered):
            n = norm(m.group(0)).lstrip("-")
            if n not in inputs and norm(m.group(0)) not in inputs:
                ctx = covered[max(0, m.start() - 50):m.end() + 30].replace("\n", " ")
                problems.append("%s, '%s': %s is written by hand and is no input or claim of page_numbers.toml "
                                "(…%s…): generate it, or make it a claim of the data" % (page, sec["heading"], m.group(0), ctx))
    return problems


def main():
    problems = check()
    for p in problems:
        print(p)
    if problems:
        print("\n%d number(s) of the pages are not what docs/data/ says (tools/page_numbers.py)" % len(problems))
        return 1
    print("every hand-written number of the checked sections is an input or a claim the data give")
    return 0


if __name__ == "__main__":
    sys.exit(main())
