"""What the source checks (check-function-length.py, check-history-comments.py)
share: the project's source files, and a file's text split into its code
and its comments.

code_and_comments(text, style) returns two strings as long as `text`, with
its newlines where they were: the code with comments, string and character
literals and preprocessor lines blanked (a literal keeps its quotes), and the
comments alone (everything else blanked). style "c" reads C, C++ and GLSL
(// and /* */, R"(...)" raw strings, digit separators); style "hash" reads
CMake, shell and Python (# to the end of the line, outside quotes).
"""

import os
import re

kCStyle = (".cpp", ".cc", ".h", ".hpp", ".h.in", ".vert", ".frag", ".geom", ".comp", ".glsl")
kHashStyle = (".cmake", ".sh", ".py", ".supp", ".in")
kHashNames = ("CMakeLists.txt", "Makefile")
kSkipFolders = {"third_party", ".git", "__pycache__", "node_modules"}


def style_of(name):
    """"c", "hash" or None (not a source file) for a file name."""
    if name.endswith(kCStyle):
        return "c"
    if name.endswith(kHashStyle) or name in kHashNames:
        return "hash"
    return None


def source_files(root, paths, styles=("c", "hash")):
    """The source files under `root`/`paths` (folders or files), relative to
    `root`, in name order; folders named build* and kSkipFolders are left out."""
    for p in paths:
        full = os.path.join(root, p)
        if os.path.isfile(full):
            yield p
            continue
        for folder, dirs, files in os.walk(full):
            dirs[:] = sorted(d for d in dirs if d not in kSkipFolders and not d.startswith("build"))
            for f in sorted(files):
                if style_of(f) in styles:
                    yield os.path.relpath(os.path.join(folder, f), root)


def _blank(s):
    return re.sub(r"[^\n]", " ", s)


def _c_style(text):
    code, comments = [], []
    i, n = 0, len(text)
    line_start = True

    def put(code_part, comment_part=None):
        code.append(code_part)
        comments.append(_blank(code_part) if comment_part is None else comment_part)

    while i < n:
        c = text[i]
        if line_start and c in " \t":
            put(c)
            i += 1
            continue
        if line_start and c == "#":
            # A preprocessor directive, with its continuation lines; a //
            # comment at its end is a comment.
            j = i
            while j < n and text[j] != "\n":
                if text[j] == "\\" and j + 1 < n and text[j + 1] == "\n":
                    j += 2
                    continue
                if text.startswith("//", j):
                    break
                j += 1
            put(_blank(text[i:j]), _blank(text[i:j]))
            i = j
            line_start = False
            continue
        line_start = False
        if c == "\n":
            put(c)
            line_start = True
            i += 1
        elif text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            put(_blank(text[i:j]), text[i:j])
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            put(_blank(text[i:j]), text[i:j])
            i = j
        elif c == "R" and text.startswith('R"', i) and not (i > 0 and (text[i - 1].isalnum()
                                                                     or text[i - 1] == "_")):
            m = re.match(r'R"([^()\\ ]{0,16})\(', text[i:])
            if not m:
                put(c)
                i += 1
                continue
            j = text.find(")" + m.group(1) + '"', i + len(m.group(0)))
            j = n if j < 0 else j + len(m.group(1)) + 2
            put(" " + '"' + _blank(text[i + 2:j - 1]) + '"')
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():
                put(" ")  # a digit separator (1'000'000)
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j, n)
            put(c + " " * (j - i - 1) + (c if j < n and text[j] == c else ""))
            i = j + 1 if j < n and text[j] == c else j
        else:
            put(c)
            i += 1
    return "".join(code), "".join(comments)


def _hash_style(text):
    code, comments = [], []
    for line in text.split("\n"):
        quote, cut = None, len(line)
        for k, ch in enumerate(line):
            if quote:
                if ch == "\\":
                    continue
                if ch == quote and (k == 0 or line[k - 1] != "\\"):
                    quote = None
            elif ch in "\"'":
                quote = ch
            elif ch == "#" and (k == 0 or line[k - 1] in " \t(;"):
                cut = k
                break
        code.append(line[:cut] + " " * (len(line) - cut))
        comments.append(" " * cut + line[cut:])
    return "\n".join(code), "\n".join(comments)


def code_and_comments(text, style="c"):
    return _c_style(text) if style == "c" else _hash_style(text)


def line_numbers(text):
    """For each offset of `text`, its line (from 1)."""
    out, line = [], 1
    for ch in text:
        out.append(line)
        if ch == "\n":
            line += 1
    return out
