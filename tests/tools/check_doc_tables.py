#!/usr/bin/python3
"""Every cell of a Markdown table in the given files is at most 300 characters (issue 16:
docs/architecture.md keeps a module's row short; the detail goes into its paragraph).

usage: check_doc_tables.py [FILE...]   (default: docs/architecture.md of this source tree)
Prints FILE:LINE: the cell's first words and its length for each cell over the limit, and
exits 1 if there is one (2 if a file cannot be read)."""

import os
import re
import sys

LIMIT = 300


def cells(line):
    """The cells of a table row: split at the pipes that are not escaped (`\\|`)."""
    body = line.strip()
    if body.startswith("|"):
        body = body[1:]
    if body.endswith("|") and not body.endswith("\\|"):
        body = body[:-1]
    return [c.strip() for c in re.split(r"(?<!\\)\|", body)]


def check(path):
    problems = []
    fence = None
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            stripped = line.lstrip()
            mark = re.match(r"(`{3,}|~{3,})", stripped)
            if mark:
                if fence is None:
                    fence = mark.group(1)[0] * 3
                elif stripped.startswith(fence):
                    fence = None
                continue
            if fence is not None or not stripped.startswith("|"):
                continue
            for index, cell in enumerate(cells(line), 1):
                if len(cell) > LIMIT:
                    words = " ".join(cell.split()[:6])[:60]
                    problems.append(
                        "%s:%d: cell %d (\"%s ...\") is %d characters, over %d"
                        % (path, number, index, words, len(cell), LIMIT))
    return problems


def main(argv):
    paths = argv[1:]
    if not paths:
        root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
        paths = [os.path.join(root, "docs", "architecture.md")]
    problems = []
    for path in paths:
        try:
            problems += check(path)
        except OSError as e:
            print("check_doc_tables: %s: %s" % (path, e.strerror), file=sys.stderr)
            return 2
    for p in problems:
        print(p)
    if problems:
        print("check_doc_tables: %d cell(s) over %d characters" % (len(problems), LIMIT))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
