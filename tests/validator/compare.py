#!/usr/bin/env python3
"""GltfValidator (ctest): texel's glTF checker against the Khronos glTF-Validator.

Runs the validator (the pinned npm package, installed into BUILD/validator) and
`texel render` over the project's hostile glTF cases and every sample model in
tests/assets, then holds them to one rule each way:
  - a file with a validator error (or one that crashes the validator) is refused by texel
    with a message naming the file, unless every one of its errors is a deliberate
    leniency (tests/validator/leniencies.tsv: CODE or CODE@POINTER with * wildcards; the
    README's table says the same);
  - a file the validator passes renders, unless texel's refusal is listed with its reason
    (tests/validator/stricter.tsv).
Writes the whole table to BUILD/test_output/validator/table.md.
  python3 tests/validator/compare.py BUILD_DIR SOURCE_DIR
"""
import fnmatch, json, os, subprocess, sys
from pathlib import Path

VALIDATOR = "gltf-validator@2.0.0-dev.3.10"


def read_table(path):
    rows = {}
    for line in path.read_text().splitlines():
        if line and not line.startswith("#"):
            key, reason = line.split("\t", 1)
            rows[key] = reason
    return rows


def main():
    build, source = Path(sys.argv[1]).resolve(), Path(sys.argv[2]).resolve()
    out = build / "test_output" / "validator"
    out.mkdir(parents=True, exist_ok=True)
    vdir = build / "validator"
    if not (vdir / "node_modules" / "gltf-validator").is_dir():
        r = subprocess.run(["npm", "install", "--prefix", str(vdir), "--no-audit", "--no-fund",
                            "--loglevel=error", VALIDATOR], capture_output=True, text=True)
        if r.returncode != 0:
            print("GltfValidator: cannot install " + VALIDATOR + ": " + r.stderr.strip())
            sys.exit(1 if os.environ.get("CI") else 77)
    leniencies = read_table(source / "tests" / "validator" / "leniencies.tsv")
    stricter = read_table(source / "tests" / "validator" / "stricter.tsv")

    hostile_dir = out / "hostile"
    listing = subprocess.run([str(build / "bin" / "texel-test-scenes"), "--hostile", str(hostile_dir)],
                             capture_output=True, text=True, check=True).stdout
    files = [Path(line.split("\t")[0]) for line in listing.splitlines() if line]
    assets = source / "tests" / "assets"
    for sub in ("gltf", "gltf-compressed"):
        files += sorted(p for p in (assets / sub).rglob("*") if p.suffix in (".gltf", ".glb"))

    rows, failures = [], []
    for f in files:
        name = str(f.relative_to(hostile_dir)) if hostile_dir in f.parents else str(f.relative_to(assets))
        v = subprocess.run(["node", str(source / "tests" / "validator" / "validate_one.mjs"), str(vdir), str(f)],
                           capture_output=True, text=True)
        if v.returncode != 0:
            errors, codes = -1, ["validator crashed: " + (v.stderr.strip().splitlines() or ["?"])[-1][:80]]
        else:
            verdict = json.loads(v.stdout.strip().splitlines()[-1])
            errors, codes = verdict["errors"], verdict["codes"]
        t = subprocess.run([str(build / "bin" / "texel"), "render", str(f), "-o", str(out / "render.png"),
                            "--size", "16x16", "--no-cache"], capture_output=True, text=True)
        message = next((l for l in t.stderr.splitlines() if "error" in l), "")
        refused = t.returncode != 0
        bare = [c.split("@")[0] for c in codes]
        if errors != 0 and not refused:
            # A leniency names a code, or CODE@POINTER with * wildcards.
            unexplained = [c for c in codes if not any(fnmatch.fnmatchcase(c, k) or c.split("@")[0] == k
                                                        for k in leniencies)] if errors > 0 else ["crash"]
            verdict = "lenient: " + ", ".join(sorted(set(bare))) if not unexplained else "DISAGREE"
            if unexplained:
                failures.append(f"{name}: the validator reports {', '.join(codes)}; texel renders it")
        elif errors == 0 and refused:
            verdict = "stricter: " + stricter[name] if name in stricter else "DISAGREE"
            if name not in stricter:
                failures.append(f"{name}: the validator passes it; texel refuses: {message}")
        else:
            verdict = "both refuse" if refused else "both accept"
            if refused and f.name not in message and str(f) not in message:
                failures.append(f"{name}: texel's message does not name the file: {message}")
        rows.append((name, "crash" if errors < 0 else str(errors), " ".join(codes[:2]),
                     "exit %d" % t.returncode, verdict))

    with open(out / "table.md", "w") as table:
        table.write("| file | validator errors | first codes | texel | verdict |\n|---|---|---|---|---|\n")
        for r in rows:
            table.write("| " + " | ".join(x.replace("|", "/") for x in r) + " |\n")
    counts = {}
    for r in rows:
        key = r[4].split(":")[0]
        counts[key] = counts.get(key, 0) + 1
    print("GltfValidator: %d files: %s (table: %s)" % (len(rows), ", ".join(
        "%s %d" % kv for kv in sorted(counts.items())), out / "table.md"))
    for f in failures:
        print("FAIL: " + f)
    sys.exit(1 if failures else 0)


main()
