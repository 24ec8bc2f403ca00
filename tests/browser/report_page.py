#!/usr/bin/env python3
"""Browser.ReportPageLoadsInChromium (ctest): `texel report all --quick` opened in a real
browser. Debian's headless Chromium, driven by playwright-core (the pinned npm package,
installed into BUILD/browser), loads the report's index.html; check_page.mjs fails on a
console error, an image that does not load, a link to a missing file, or a section without
its plot. The checker is first shown a page with one of each defect, and must name all four
(a checker that passes everything fails the test).
  python3 tests/browser/report_page.py BUILD_DIR SOURCE_DIR
"""
import json, os, re, shutil, subprocess, sys
from pathlib import Path

PLAYWRIGHT = "playwright-core@1.66.0"
CHROMIUM = "/usr/bin/chromium"


def skip_or_fail(message):
    print("Browser: " + message)
    sys.exit(1 if os.environ.get("CI") else 77)


def check(checker, pdir, page):
    r = subprocess.run(["node", str(checker), str(pdir), CHROMIUM, str(page)],
                       capture_output=True, text=True, timeout=300)
    lines = r.stdout.strip().splitlines()
    if not lines:
        print(r.stderr)
        sys.exit(1)
    return r.returncode, json.loads(lines[-1])


def main():
    build, source = Path(sys.argv[1]).resolve(), Path(sys.argv[2]).resolve()
    checker = source / "tests" / "browser" / "check_page.mjs"
    if not Path(CHROMIUM).exists():
        skip_or_fail(CHROMIUM + " is missing (cmake/install_deps.sh installs Debian's chromium)")
    pdir = build / "browser"
    if not (pdir / "node_modules" / "playwright-core").is_dir():
        r = subprocess.run(["npm", "install", "--prefix", str(pdir), "--no-audit", "--no-fund",
                            "--loglevel=error", PLAYWRIGHT], capture_output=True, text=True)
        if r.returncode != 0:
            skip_or_fail("cannot install " + PLAYWRIGHT + ": " + r.stderr.strip())

    out = build / "test_output" / "browser"
    shutil.rmtree(out, ignore_errors=True)
    report = out / "report"
    r = subprocess.run([str(build / "bin" / "texel"), "report", "all", "--quick", "--quiet",
                        "-o", str(report)], capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stdout[-2000:], r.stderr[-2000:])
        sys.exit(1)

    # The checker must see each defect: a broken copy of the page beside the real one.
    html = (report / "index.html").read_text()
    broken = html.replace('src="filtering/filtering.png"', 'src="filtering/missing.png"', 1)
    broken = broken.replace('href="ibl/ibl_samples.csv"', 'href="ibl/missing.csv"', 1)
    start = broken.index('<section id="uv-distortion">')
    end = broken.index("</section>", start)
    broken = broken[:start] + re.sub(r"<img [^>]*>", "", broken[start:end]) + broken[end:]
    broken = broken.replace("</body>", "<script>console.error('planted');</script></body>")
    (report / "broken.html").write_text(broken)
    code, verdict = check(checker, pdir, report / "broken.html")
    want = ["image not loaded: filtering/missing.png", "link to a missing file: ibl/missing.csv",
            "section without a plot: uv-distortion", "console error: planted"]
    missed = [w for w in want if not any(p.startswith(w) for p in verdict["problems"])]
    if code == 0 or missed:
        print("Browser: the checker missed planted defects:", missed, verdict)
        sys.exit(1)
    (report / "broken.html").unlink()

    code, verdict = check(checker, pdir, report / "index.html")
    print(json.dumps(verdict))
    if code != 0:
        print("Browser: index.html of texel report all --quick:")
        for p in verdict["problems"]:
            print("  " + p)
        sys.exit(1)


if __name__ == "__main__":
    main()
