#!/usr/bin/env python3
"""Lists the comments in the project's code that carry its history instead
of saying what the code does, and exits 1 when there is one.

    check-history-comments.py [ROOT [PATH...]]

ROOT is the repository (default: the folder above this script); PATHs are
folders or files under it (default: kCodeFolders and the top-level build
files). Only comments are read (C, C++, GLSL, CMake, shell, Python; see
source_text.py), never strings or prose in docs/.

What it looks for are the unmistakable signs, so that it does not cry
wolf: a comment that names an issue by number ("issue 14", "issue #3"),
says which fuzz target found something ("found by the ply fuzz target",
"(pcd fuzz target)"), or measures against a fix ("before the fix").
Which issue, what the code used to do and which fuzzer found it belong in
the commit message and the test's name; the comment says what the code
does and why, as it is.
"""

import argparse
import os
import re
import sys

sys.dont_write_bytecode = True  # nothing written into the source tree
from source_text import code_and_comments, line_numbers, source_files, style_of

kCodeFolders = ["libpbpr", "batch", "viewer", "bench", "common", "python", "fuzz", "tests",
                "tools", "cmake", "scripts", "CMakeLists.txt", "Makefile"]
kSigns = [
    (re.compile(r"\bissues?\s*#?\d+", re.I), "names an issue"),
    (re.compile(r"\bfound\s+by\s+(?:the\s+|a\s+)?(?:[\w-]+\s+)?fuzz", re.I),
     "says which fuzzer found it"),
    (re.compile(r"\(\s*[\w-]+\s+fuzz\s+target\s*\)", re.I), "says which fuzzer found it"),
    (re.compile(r"\bbefore\s+(?:the|its|this|these)\s+fix(?:es)?\b", re.I),
     "measures against a fix"),
]


def findings(text, style):
    _, comments = code_and_comments(text, style)
    lines = line_numbers(comments)
    # A comment's words may break across lines: the markers that open each
    # line of it (//, #, *) become spaces, so that a sign reads across them.
    joined = re.sub(r"(?m)^([ \t]*)(//+|#+|\*+)",
                    lambda m: m.group(1) + " " * len(m.group(2)), comments)
    for pattern, why in kSigns:
        for m in pattern.finditer(joined):
            yield lines[m.start()], why, re.sub(r"\s+", " ", m.group(0))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("root", nargs="?",
                        default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    parser.add_argument("paths", nargs="*")
    args = parser.parse_args()
    paths = args.paths or [p for p in kCodeFolders if os.path.exists(os.path.join(args.root, p))]
    rows = []
    files = 0
    for rel in source_files(args.root, paths):
        if rel.startswith(os.path.join("tests", "fuzz-regressions")):
            continue  # inputs, not code
        files += 1
        with open(os.path.join(args.root, rel), encoding="utf-8", errors="replace") as f:
            text = f.read()
        for line, why, words in findings(text, style_of(os.path.basename(rel))):
            rows.append((rel, line, why, words))
    for rel, line, why, words in sorted(set(rows)):
        print("%s:%d: a comment %s: '%s'" % (rel, line, why, words))
    if rows:
        print("%d comment(s) carry history: say what the code does and why; the history goes "
              "into the commit message" % len(set(rows)), file=sys.stderr)
        return 1
    print("no history in the comments (%d files read)" % files)
    return 0


if __name__ == "__main__":
    sys.exit(main())
