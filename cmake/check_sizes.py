#!/usr/bin/env python3
"""Checks texel's size rules (issue 30): no source file over 600 lines and no function over
80 lines in engine/ and samples/, no test function over 120 lines in tests/.

A function is found as a line that starts at column 0 with a name and '(' and ends its
signature with '{' within 12 lines; its length runs to the brace that closes it. String
literals (raw ones too), character literals and // comments are blanked first, so braces
inside them do not count. Exit 1 with one line per violation.

Usage: check_sizes.py [--source-dir DIR]
"""
import argparse
import os
import re
import sys

FILE_LIMIT = 600
LIMITS = {"engine": 80, "samples": 80, "tests": 120}
SKIP = re.compile(r"\s*(#|//|\}|namespace|struct|class|enum|union|extern|template|using|typedef|"
                  r"static_assert)")


def code_lines(text):
    """The file's lines with literals and line comments blanked (line count kept)."""
    text = re.sub(r'R"([^(\s]*)\((.*?)\)\1"', lambda m: '""' + "\n" * m.group(0).count("\n"),
                  text, flags=re.S)
    out = []
    for line in text.split("\n"):
        line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
        line = re.sub(r"'(\\.|[^'\\])'", "''", line)
        out.append(re.sub(r"//.*", "", line))
    return out


def long_functions(lines, limit):
    found, i = [], 0
    while i < len(lines):
        line = lines[i]
        if (not line or line[0].isspace() or "(" not in line or SKIP.match(line)
                or "=" in line.split("(")[0]):
            i += 1
            continue
        k, opens = i, False
        while k < len(lines) and k < i + 12:
            tail = lines[k].rstrip()
            if tail.endswith(";"):
                break
            if tail.endswith("{"):
                opens = True
                break
            k += 1
        if not opens:
            i += 1
            continue
        depth, j = 0, k
        while j < len(lines):
            depth += lines[j].count("{") - lines[j].count("}")
            if depth <= 0:
                break
            j += 1
        if j - i + 1 > limit:
            found.append((i + 1, j - i + 1, line.strip()[:60]))
        i = j + 1
    return found


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source-dir", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    args = ap.parse_args()
    problems = []
    for top, limit in LIMITS.items():
        for d, _, files in os.walk(os.path.join(args.source_dir, top)):
            for f in sorted(files):
                if not f.endswith((".cpp", ".hpp", ".h", ".inl")):
                    continue
                path = os.path.join(d, f)
                rel = os.path.relpath(path, args.source_dir)
                with open(path, encoding="utf-8", errors="replace") as fh:
                    lines = code_lines(fh.read())
                if top != "tests" and len(lines) - 1 > FILE_LIMIT:
                    problems.append(f"{rel}: {len(lines) - 1} lines (at most {FILE_LIMIT})")
                for at, n, what in long_functions(lines, limit):
                    problems.append(f"{rel}:{at}: {what} is {n} lines (at most {limit})")
    for p in problems:
        print("check_sizes: " + p, file=sys.stderr)
    if problems:
        return 1
    print("check_sizes: every file and function within its size")
    return 0


if __name__ == "__main__":
    sys.exit(main())
