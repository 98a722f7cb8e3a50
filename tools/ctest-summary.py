#!/usr/bin/env python3
"""The end of the test command's output: every skipped test with its reason, every failed test
with the tail of its output (from ctest's --output-junit file), so that a log names them."""
import re
import sys
import xml.etree.ElementTree as ET

SKIP_REASON = [
    re.compile(r"^\[  SKIPPED \] .*$"),             # not the reason itself: GoogleTest's marker
    re.compile(r"^(skip|SKIP)[: ].*$"),             # our scripts: "skip: why"
    re.compile(r"^SKIPPED \[\d+\] .*$"),            # pytest -rs: "SKIPPED [1] file:line: why"
]


def reasons(out):
    lines = out.splitlines()
    found = []
    for k, line in enumerate(lines):
        line = line.strip()
        if line.startswith("[  SKIPPED ]") and k > 0:
            # GoogleTest prints the message of GTEST_SKIP() on the line before its marker
            prev = lines[k - 1].strip()
            if prev and not prev.startswith("["):
                found.append(prev)
        elif SKIP_REASON[1].match(line) or SKIP_REASON[2].match(line):
            found.append(line)
    # keep order, drop repeats
    return list(dict.fromkeys(found))


def main(path):
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        print(f"ctest-summary: cannot read {path}: {e}")
        return 1
    skipped, failed, inner = [], [], []
    for case in root.iter("testcase"):
        name = case.get("name")
        out = "".join(e.text or "" for e in case.iter("system-out"))
        if case.find("skipped") is not None or case.get("status") == "notrun":
            skipped.append((name, reasons(out) or [(case.find("skipped").get("message") if case.find("skipped") is not None else "") or "no reason printed"]))
        elif case.find("failure") is not None or case.get("status") == "fail":
            failed.append((name, out))
        else:
            # a passing test that skips parts of itself (pytest inside one ctest test)
            r = [x for x in reasons(out) if x.startswith("SKIPPED [")]
            if r:
                inner.append((name, r))
    total = len(list(root.iter("testcase")))
    print(f"\n== {total} tests: {total - len(skipped) - len(failed)} passed, {len(skipped)} skipped, {len(failed)} failed ==")
    for name, why in skipped:
        print(f"skipped: {name}: " + "; ".join(why))
    for name, why in inner:
        for w in why:
            print(f"skipped inside {name}: {w}")
    for name, out in failed:
        tail = "\n    ".join(out.strip().splitlines()[-40:])
        print(f"FAILED: {name}\n    {tail}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "build/ctest-junit.xml"))
