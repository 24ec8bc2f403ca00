#!/usr/bin/env python3
"""Browser.Ktx2FilesLoadInThreeJs (ctest): files `texel encode` writes, loaded by another
reader. three.js's KTX2Loader (the pinned npm package, installed into BUILD/browser) reads
them in Debian's headless Chromium (WebGL2 on SwiftShader); ktx2_three.mjs draws every level
with texelFetch into a float target and reads it back. Checked here against the files' own
bytes, which this script parses from the KTX2 level index: 8-bit UNORM levels exactly, sRGB
ones exactly after re-encoding, half floats exactly, the Zstandard file as its plain twin,
BC7 within the encoder's bound of the source. three r187 has no BC6H in its KTX2Loader: the
check expects its refusal by name and, should a later three read it, holds it to a bound.
  python3 tests/browser/ktx2_three.py BUILD_DIR SOURCE_DIR
"""
import json, math, os, shutil, struct, subprocess, sys, zlib
from pathlib import Path

PACKAGES = ["playwright-core@1.66.0", "three@0.187.0"]
CHROMIUM = "/usr/bin/chromium"


def skip_or_fail(message):
    print("Browser: " + message)
    sys.exit(1 if os.environ.get("CI") else 77)


def write_png(path, w, h, pixel):
    """An 8-bit RGBA PNG of pixel(x, y) -> (r, g, b, a)."""
    raw = b"".join(b"\0" + bytes(c for x in range(w) for c in pixel(x, y)) for y in range(h))
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    ihdr = struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw)) +
                     chunk(b"IEND", b""))


def ramp(w, h):
    return lambda x, y: (x * 255 // (w - 1), y * 255 // (h - 1), 255 if (x + y) % 9 < 4 else 26,
                         (x * 7 % 32) * 255 // 31)


def ktx2_levels(path):
    """(width, height, vkFormat, [level bytes]) of an uncompressed, unsupercompressed file."""
    b = path.read_bytes()
    vk, _, w, h = struct.unpack_from("<4I", b, 12)
    count = struct.unpack_from("<I", b, 40)[0]
    levels = []
    for l in range(count):
        offset, length, _ = struct.unpack_from("<3Q", b, 80 + 24 * l)
        levels.append(b[offset:offset + length])
    return w, h, vk, levels


def srgb_encode(v):
    v = min(max(v, 0.0), 1.0)
    return 12.92 * v if v <= 0.0031308 else 1.055 * v ** (1 / 2.4) - 0.055


def check_bytes(name, levels, readback, decode):
    """Every level's read-back texels against the file's stored bytes."""
    problems = []
    for l, (stored, got) in enumerate(zip(levels, readback)):
        want = decode(stored)
        have = got["px"]
        if len(want) != len(have):
            problems.append(f"{name} level {l}: {len(have)} values, the file holds {len(want)}")
            continue
        wrong = sum(1 for a, b in zip(want, have) if a != b)
        if wrong:
            problems.append(f"{name} level {l}: {wrong} of {len(want)} values differ")
    if len(levels) != len(readback):
        problems.append(f"{name}: three read {len(readback)} levels, the file has {len(levels)}")
    return problems


def main():
    build, source = Path(sys.argv[1]).resolve(), Path(sys.argv[2]).resolve()
    if not Path(CHROMIUM).exists():
        skip_or_fail(CHROMIUM + " is missing (cmake/install_deps.sh installs Debian's chromium)")
    pdir = build / "browser"
    modules = pdir / "node_modules"
    if not ((modules / "playwright-core").is_dir() and (modules / "three").is_dir()):
        r = subprocess.run(["npm", "install", "--prefix", str(pdir), "--no-audit", "--no-fund",
                            "--loglevel=error"] + PACKAGES, capture_output=True, text=True)
        if r.returncode != 0:
            skip_or_fail("cannot install " + " ".join(PACKAGES) + ": " + r.stderr.strip())

    out = build / "test_output" / "browser_ktx2"
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    # 37 x 21: partial blocks and odd levels; 40 x 24 for BC (WebGL refuses a BC texture
    # whose base level is not a multiple of 4 on both sides).
    write_png(out / "odd.png", 37, 21, ramp(37, 21))
    write_png(out / "even.png", 40, 24, ramp(40, 24))
    jobs = {"unorm.ktx2": ["odd.png", "--linear", "--mips"],
            "zstd.ktx2": ["odd.png", "--linear", "--mips", "--zstd", "19"],
            "srgb.ktx2": ["odd.png"],
            "half.ktx2": ["odd.png", "--format", "rgba16f"],
            "bc7.ktx2": ["even.png", "--format", "bc7", "--linear", "--mips"],
            "bc6h.ktx2": ["even.png", "--format", "bc6h"]}
    for name, args in jobs.items():
        r = subprocess.run([str(build / "bin" / "texel"), "encode", str(out / args[0]), "-o",
                            str(out / name)] + args[1:], capture_output=True, text=True)
        if r.returncode != 0:
            print(f"texel encode {name}: {r.stderr}")
            sys.exit(1)
    # A planted defect the check must see: unorm.ktx2 with its descriptor's transfer
    # function made sRGB, which a reader that honours the descriptor decodes differently.
    planted = bytearray((out / "unorm.ktx2").read_bytes())
    planted[struct.unpack_from("<I", planted, 48)[0] + 14] = 2
    (out / "planted.ktx2").write_bytes(bytes(planted))
    r = subprocess.run(["node", str(source / "tests" / "browser" / "ktx2_three.mjs"), str(modules),
                        CHROMIUM, str(out)] + list(jobs) + ["planted.ktx2"], capture_output=True,
                       text=True, timeout=300)
    lines = r.stdout.strip().splitlines()
    if r.returncode != 0 or not lines:
        print(r.stdout[-2000:], r.stderr[-2000:])
        sys.exit(1)
    result = json.loads(lines[-1])
    files = result["files"]
    problems = list(result["problems"])
    for name in jobs:
        if name != "bc6h.ktx2" and not files.get(name, {}).get("ok"):
            problems.append(f"{name}: three did not load it: {files.get(name, {}).get('error')}")
    if problems:
        print("Browser: " + json.dumps(problems, indent=1))
        sys.exit(1)

    _, _, _, unorm = ktx2_levels(out / "unorm.ktx2")
    as_bytes = [{"px": [round(255 * v) for v in l["px"]]} for l in files["unorm.ktx2"]["levels"]]
    problems += check_bytes("unorm.ktx2", unorm, as_bytes, lambda b: list(b))
    as_bytes = [{"px": [round(255 * v) for v in l["px"]]} for l in files["planted.ktx2"]["levels"]]
    if not check_bytes("planted.ktx2", unorm, as_bytes, lambda b: list(b)):
        problems.append("the check missed the planted sRGB descriptor on linear texels")
    if files["zstd.ktx2"]["levels"] != files["unorm.ktx2"]["levels"]:
        problems.append("zstd.ktx2 reads differently from its uncompressed twin")
    _, _, _, srgb = ktx2_levels(out / "srgb.ktx2")
    if files["srgb.ktx2"]["colorSpace"] != "srgb":
        problems.append(f"srgb.ktx2: three's colour space is {files['srgb.ktx2']['colorSpace']}")
    reencoded = [{"px": [round(255 * (srgb_encode(v) if i % 4 != 3 else v))
                         for i, v in enumerate(files["srgb.ktx2"]["levels"][0]["px"])]}]
    problems += check_bytes("srgb.ktx2", srgb, reencoded, lambda b: list(b))
    _, _, _, half = ktx2_levels(out / "half.ktx2")
    problems += check_bytes("half.ktx2", half, files["half.ktx2"]["levels"],
                            lambda b: [v for (v,) in struct.iter_unpack("<e", b)])

    even = ramp(40, 24)
    want = [c / 255 for y in range(24) for x in range(40) for c in even(x, y)]
    bc7 = files["bc7.ktx2"]["levels"]
    rms = math.sqrt(sum((a - b) ** 2 for a, b in zip(want, bc7[0]["px"])) / len(want)) * 255
    if len(bc7) != 6 or not rms < 10.0:  # the bound of EncodeCli.BlockFormatsAreTheEncodersBlocks
        problems.append(f"bc7.ktx2: {len(bc7)} levels, RMS {rms:.2f}/255 from the source")
    bc6h = files["bc6h.ktx2"]
    bc6h_text = bc6h.get("error")
    if not bc6h.get("ok"):
        if "Unsupported vkFormat: 143" not in (bc6h_text or ""):
            problems.append(f"bc6h.ktx2: refused for another reason: {bc6h_text}")
    else:
        linear = [v / 12.92 if v <= 0.04045 else ((v + 0.055) / 1.055) ** 2.4 for v in want]
        px = bc6h["levels"][0]["px"]
        err = [(linear[i] - px[i]) ** 2 for i in range(len(px)) if i % 4 != 3]
        bc6h_text = f"read, RMS {math.sqrt(sum(err) / len(err)):.4f}"
        if not math.sqrt(sum(err) / len(err)) < 0.06:
            problems.append("bc6h.ktx2: " + bc6h_text)
    summary = {"files": {n: {"levels": len(f.get("levels", [])), "format": f.get("format"),
                             "colorSpace": f.get("colorSpace")} for n, f in files.items()},
               "bc7_rms_255": round(rms, 3), "bc6h": bc6h_text, "bptc": result["bptc"]}
    print(json.dumps(summary))
    if problems:
        print("Browser: " + json.dumps(problems, indent=1))
        sys.exit(1)


if __name__ == "__main__":
    main()
