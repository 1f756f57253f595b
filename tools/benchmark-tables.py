#!/usr/bin/env python3
"""Copy the measured tables of `scissor-xval benchmark` into docs/benchmarks-problems.md.

usage: tools/benchmark-tables.py DIR/benchmark.md [docs/benchmarks-problems.md]

Per problem section of benchmark.md (## NAME) it keeps everything but the published
figures and the plot (those stay in benchmark.md) and writes it, headed **NAME**, between
the markers `<!-- benchmark tables: begin -->` and `<!-- benchmark tables: end -->` of the
doc (written to a temporary file, then renamed). Exit 2 for a missing file or marker."""
import os
import sys

BEGIN, END = "<!-- benchmark tables: begin -->", "<!-- benchmark tables: end -->"


def sections(md):
    out, name, body, skip = [], None, [], False
    for line in md.splitlines() + ["## "]:
        if line.startswith("## "):
            if name:
                while body and body[-1] == "":
                    body.pop()
                out.append((name, body))
            name, body, skip = line[3:].strip(), [], False
            continue
        if name is None or line.startswith("Overall verdict"):
            continue
        if line.startswith("Published figures"):
            skip = True
            continue
        if skip and (line.startswith("- ") or line == ""):
            continue
        skip = False
        if line.startswith("![") or line.startswith("No plot"):
            continue
        if line == "" and body and body[-1] == "":
            continue
        if line == "" and not body:
            continue
        body.append(line)
    return out


def main(argv):
    if len(argv) not in (2, 3):
        sys.stderr.write(__doc__.split("\n\n")[1] + "\n")
        return 2
    src = argv[1]
    doc = argv[2] if len(argv) == 3 else os.path.join(os.path.dirname(__file__), "..", "docs",
                                                      "benchmarks-problems.md")
    try:
        md, text = open(src).read(), open(doc).read()
    except OSError as e:
        sys.stderr.write("benchmark-tables: %s\n" % e)
        return 2
    if BEGIN not in text or END not in text:
        sys.stderr.write("benchmark-tables: %s: no %s ... %s markers\n" % (doc, BEGIN, END))
        return 2
    block = []
    for name, body in sections(md):
        block += ["**%s**" % name, ""] + body + [""]
    head, rest = text.split(BEGIN, 1)
    tail = rest.split(END, 1)[1]
    new = head + BEGIN + "\n\n" + "\n".join(block) + END + tail
    tmp = doc + ".tmp"
    with open(tmp, "w") as f:
        f.write(new)
    os.replace(tmp, doc)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
