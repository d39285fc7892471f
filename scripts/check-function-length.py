#!/usr/bin/env python3
"""Lists every function longer than a limit (80 lines) in the project's C++
and GLSL sources, and exits 1 when there is one.

    check-function-length.py [--limit N] [--all] [ROOT [PATH...]]

ROOT is the repository (default: the folder above this script); PATHs are
folders or files under it (default: the code, kCodeFolders). A function's
length is its lines from the first line of its declaration to its closing
brace. --all lists every function with its length, longest first.

How it reads the code: comments, string and character literals and
preprocessor lines are blanked (newlines kept), then braces are matched.
A brace opens a function when the text before it, since the last `;`,
`{` or `}`, ends in a parameter list (optionally followed by qualifiers,
a trailing return type or a constructor's initializer list) and does not
start with a control keyword; at namespace or class scope a lambda counts
as a function too. Everything between a function's braces, lambdas and
local classes included, counts toward that function. Braces in an
initializer (`= {`, `x{...}`) and namespace, class and enum bodies are
scopes, not functions. A file whose braces do not match is reported as an
error (exit 2), so that the check cannot pass by misreading one.
"""

import argparse
import os
import re
import sys

sys.dont_write_bytecode = True  # nothing written into the source tree
from source_text import code_and_comments, line_numbers, source_files

kCodeFolders = ["libpbpr", "batch", "viewer", "bench", "common", "python/src", "fuzz",
                "tests", "tools"]
kControl = {"if", "for", "while", "switch", "catch", "else", "do", "try", "return"}
kScope = {"namespace", "class", "struct", "union", "enum", "extern"}
kQualifiers = {"const", "noexcept", "override", "final", "mutable", "volatile", "&", "&&",
               "constexpr", "throw"}


def tokens(header):
    """Identifiers, `::`, `->`, single punctuation, and (...), [...], {...}
    groups as one token each (their text)."""
    out = []
    i, n = 0, len(header)
    pairs = {"(": ")", "[": "]", "{": "}"}
    while i < n:
        c = header[i]
        if c.isspace():
            i += 1
        elif c.isalnum() or c == "_":
            j = i
            while j < n and (header[j].isalnum() or header[j] == "_"):
                j += 1
            out.append(header[i:j])
            i = j
        elif c in pairs:
            depth, j = 0, i
            while j < n:
                if header[j] in pairs:
                    depth += 1
                elif header[j] in pairs.values():
                    depth -= 1
                    if depth == 0:
                        break
                j += 1
            out.append(header[i:j + 1])
            i = j + 1
        elif header.startswith("::", i) or header.startswith("->", i) or header.startswith("&&", i):
            out.append(header[i:i + 2])
            i += 2
        else:
            out.append(c)
            i += 1
    return out


def classify(header):
    """'function', 'lambda', 'scope', 'control' or 'init' for the brace after
    `header`, and the function's name."""
    toks = tokens(header)
    while toks and toks[0] == "template" and len(toks) > 1 and toks[1] == "<":
        depth, k = 0, 1
        for k in range(1, len(toks)):
            depth += toks[k].count("<") - toks[k].count(">")
            if depth == 0:
                break
        toks = toks[k + 1:]
    if not toks:
        return "init", ""
    if toks[0] in kControl:
        return "control", ""
    if toks[0] in kScope or (toks[0] in ("inline", "export") and len(toks) > 1
                             and toks[1] == "namespace"):
        if "(" not in "".join(t[0] for t in toks if t):
            return "scope", ""
    # A constructor's initializer list: a single ':' after a parameter list.
    params_end = None
    for k, t in enumerate(toks):
        if t == ":" and k > 0 and toks[k - 1].startswith("("):
            params_end = k
            break
    head = toks if params_end is None else toks[:params_end]
    if params_end is not None:
        last = toks[-1]
        if re.match(r"^[\w>]", last) and not last.startswith("("):
            return "init", ""  # a member's braced initializer inside the list
    # Trailing qualifiers and return type.
    if "->" in head:
        arrow = len(head) - 1 - head[::-1].index("->")
        if any(t.startswith("(") for t in head[:arrow]):
            head = head[:arrow]
    while head and (head[-1] in kQualifiers or (head[-1].startswith("(") and len(head) > 1
                                                 and head[-2] in ("noexcept", "throw"))):
        head = head[:-2] if head[-1].startswith("(") else head[:-1]
    if not head:
        return "init", ""
    if head[-1].startswith("["):
        return "lambda", ""
    if head[-1].startswith("("):
        if len(head) > 1 and head[-2].startswith("["):
            return "lambda", ""
        if head[0] in kScope and len(head) < 3:
            return "scope", ""
        before = head[:-1]
        if before and before[-1] == "=":
            return "init", ""
        if before and before[-1].startswith("(") and len(before) > 1 and before[-2] == "operator":
            name = "operator()"
        elif len(before) > 1 and before[-2] == "operator":
            name = "operator" + before[-1]
        else:
            parts = []
            k = len(before) - 1
            while k >= 0 and (re.match(r"^[\w~]+$", before[k]) or before[k] == "::"):
                parts.insert(0, before[k])
                k -= 1
                if k >= 0 and before[k] == "~":
                    parts.insert(0, "~")
                    k -= 1
                if k >= 0 and before[k] != "::" and parts and parts[0] != "::":
                    break
            name = "".join(parts)
        if not name:
            return "init", ""
        if name in ("TEST", "TEST_F", "TEST_P", "TYPED_TEST"):
            name += re.sub(r"\s+", " ", head[-1])
        return "function", name
    return "init", ""


def functions(text):
    """(name, first line, last line) of each function of a source text."""
    code, _ = code_and_comments(text, "c")
    line_of = line_numbers(code)
    found = []
    stack = []  # (kind, name, first offset)
    header_start = 0
    in_function = 0  # depth of braces since the outermost function's
    for i, c in enumerate(code):
        if c == ";" and not in_function and not any(k == "init" for k, _, _ in stack):
            header_start = i + 1
        elif c == "{":
            if in_function:
                stack.append(("block", "", i))
                in_function += 1
                continue
            if any(k == "init" for k, _, _ in stack):
                stack.append(("init", "", i))
                continue
            kind, name = classify(code[header_start:i])
            if kind == "lambda":
                m = re.search(r"(\w+)\s*=\s*[^=]*$", code[header_start:i])
                kind, name = "function", (m.group(1) if m else "lambda")
            header = code[header_start:i]
            label = re.match(r"\s*(?:(?:public|private|protected)\s*:(?!:))?\s*", header)
            first = header_start + label.end()
            stack.append((kind, name, first))
            if kind == "function":
                in_function = 1
            elif kind != "init":
                header_start = i + 1
        elif c == "}":
            if not stack:
                raise ValueError("a '}' without its '{' at line %d" % line_of[i])
            kind, name, first = stack.pop()
            if in_function:
                in_function -= 1
                if kind == "function":
                    found.append((name, line_of[first], line_of[i]))
            if kind != "init":
                header_start = i + 1
    if stack:
        raise ValueError("a '{' at line %d is never closed" % line_of[stack[-1][2]])
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("root", nargs="?",
                        default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    parser.add_argument("paths", nargs="*")
    parser.add_argument("--limit", type=int, default=80)
    parser.add_argument("--all", action="store_true", help="list every function, longest first")
    args = parser.parse_args()
    paths = args.paths or [p for p in kCodeFolders if os.path.exists(os.path.join(args.root, p))]
    rows, errors = [], []
    for rel in source_files(args.root, paths, styles=("c",)):
        with open(os.path.join(args.root, rel), encoding="utf-8", errors="replace") as f:
            text = f.read()
        try:
            for name, first, last in functions(text):
                rows.append((last - first + 1, rel, first, name))
        except ValueError as e:
            errors.append("%s: %s" % (rel, e))
    rows.sort(key=lambda r: (-r[0], r[1], r[2]))
    long_ones = [r for r in rows if r[0] > args.limit]
    for length, rel, first, name in (rows if args.all else long_ones):
        print("%s:%d: %s is %d lines" % (rel, first, name, length))
    for e in errors:
        print("error: " + e, file=sys.stderr)
    if errors:
        return 2
    if long_ones:
        print("%d function(s) over %d lines (split them by what they do)" %
              (len(long_ones), args.limit), file=sys.stderr)
        return 1
    print("no function over %d lines (%d functions read)" % (args.limit, len(rows)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
