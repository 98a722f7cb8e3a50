"""Generated blocks in hand-written pages: the text between
    <!-- generated:NAME (tools/reproduction_report.py from docs/data/; do not edit) -->
and
    <!-- generated:NAME:end -->
is replaced by the block NAME."""
import re

BEGIN = "<!-- generated:%s (tools/reproduction_report.py from docs/data/; do not edit) -->"
END = "<!-- generated:%s:end -->"


def fill(text, name, body, path):
    b, e = BEGIN % name, END % name
    if b not in text or e not in text:
        raise SystemExit("%s has no generated block '%s' (its markers %s ... %s)" % (path, name, b, e))
    head, rest = text.split(b, 1)
    _, tail = rest.split(e, 1)
    return head + b + "\n" + body.rstrip() + "\n" + e + tail


def names(text):
    return re.findall(r"<!-- generated:([a-z0-9_-]+) \(", text)


def strip(text):
    """the page without its generated blocks (what is written by hand)"""
    return re.sub(r"<!-- generated:([a-z0-9_-]+) \(.*?<!-- generated:\1:end -->", "", text, flags=re.S)
