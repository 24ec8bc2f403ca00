#!/usr/bin/env python3
"""Docs.EveryTexelCommandRuns (ctest): every `build/bin/...` command in the fenced `sh`
blocks of README.md and docs/*.md, run as written from a scratch folder that looks like
the project's root (tests/ is the project's, build/bin the build's programs, so outputs
land in the scratch folder). A block preceded by `<!-- doctest: skip: REASON -->` is not
run, and its reason is printed; every other texel command must exit 0.
  python3 tests/docs/doctest.py BUILD_DIR SOURCE_DIR
"""
import os, re, shutil, subprocess, sys
from pathlib import Path


def blocks(path):
    """(line number, skip reason or None, [commands]) per ```sh block."""
    lines = path.read_text().split("\n")
    out, i = [], 0
    while i < len(lines):
        if lines[i].strip() == "```sh":
            skip = None
            m = re.match(r"<!-- doctest: skip: (.+) -->", lines[i - 1].strip()) if i > 0 else None
            if m:
                skip = m.group(1)
            start, i, commands, current = i + 1, i + 1, [], ""
            while i < len(lines) and lines[i].strip() != "```":
                line = lines[i]
                current += line[:-1] + " " if line.endswith("\\") else line
                if not line.endswith("\\"):
                    if current.strip().startswith("build/bin/"):
                        commands.append(current.strip())
                    current = ""
                i += 1
            if commands:
                out.append((start, skip, commands))
        i += 1
    return out


def main():
    build, source = Path(sys.argv[1]).resolve(), Path(sys.argv[2]).resolve()
    scratch = build / "test_output" / "doctest"
    shutil.rmtree(scratch, ignore_errors=True)
    (scratch / "build").mkdir(parents=True)
    (scratch / "tests").symlink_to(source / "tests")
    (scratch / "build" / "bin").symlink_to(build / "bin")
    files = [source / "README.md"] + sorted((source / "docs").glob("*.md"))
    ran = skipped = 0
    failures = []
    for f in files:
        for line, skip, commands in blocks(f):
            where = "%s:%d" % (f.relative_to(source), line)
            if skip:
                skipped += 1
                print("not run, %s (%d commands): %s" % (where, len(commands), skip))
                continue
            for c in commands:
                r = subprocess.run(["bash", "-c", c], cwd=scratch, capture_output=True, text=True,
                                   timeout=600)
                ran += 1
                if r.returncode != 0:
                    failures.append("%s: `%s` exited %d: %s" % (where, c, r.returncode,
                                                             (r.stderr.strip().splitlines() or [""])[-1]))
    print("Docs: %d texel commands ran from %d files, %d blocks not run (reasons above)" %
          (ran, len(files), skipped))
    for f in failures:
        print("FAIL: " + f)
    sys.exit(1 if failures or ran == 0 else 0)


main()
