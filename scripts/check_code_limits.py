#!/usr/bin/env python3
"""flexid's code limits, outside tests/: no function over 120 lines, no source file over 600 lines.

    scripts/check_code_limits.py [SOURCE_DIR]

Functions and their extents come from Universal Ctags (`ctags --fields=+ne`, Debian's
universal-ctags); a function is its lines from its first to its last, comments and blank lines
included. Prints every violation and exits 1 when there is one, 0 otherwise.
"""
import os
import subprocess
import sys

MAX_FUNCTION, MAX_FILE = 120, 600
LIBRARIES = ("ancf", "identify", "tracker", "apps", "python")


def sources(root):
    for lib in LIBRARIES:
        for base, _, files in os.walk(os.path.join(root, lib)):
            for f in sorted(files):
                if f.endswith((".cc", ".h", ".cpp", ".hpp")):
                    yield os.path.join(base, f)


def functions(path):
    out = subprocess.run(["ctags", "--language-force=C++", "--kinds-C++=f", "--fields=+ne", "-x",
                          "--_xformat=%N\t%n\t%{end}", path], capture_output=True, text=True, check=True).stdout
    for line in out.splitlines():
        name, start, end = line.split("\t")
        if end and end != "-":
            yield name, int(start), int(end)


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    problems = []
    checked = 0
    for path in sources(root):
        checked += 1
        rel = os.path.relpath(path, root)
        with open(path, encoding="utf-8") as f:
            lines = sum(1 for _ in f)
        if lines > MAX_FILE:
            problems.append("%s: %d lines (at most %d)" % (rel, lines, MAX_FILE))
        for name, start, end in functions(path):
            if end - start + 1 > MAX_FUNCTION:
                problems.append("%s:%d: %s is %d lines (at most %d)" % (rel, start, name, end - start + 1, MAX_FUNCTION))
    for p in problems:
        print(p)
    print("%d files checked, %d over the limits" % (checked, len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
