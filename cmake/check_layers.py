#!/usr/bin/env python3
"""Checks texel's layering against what the compiler resolved, not against the text of
#include lines: every object file's dependency list (ninja's dependency log, or make-style
.d files) is mapped to the folders the files really live in (links resolved), and each
folder may depend only on the folders its rules allow. Relative includes ("../render/x"),
odd spellings (indented "#  include", <...>), .h/.inl headers and third-party headers are
all seen the same way, because the compiler already followed them.

The engine's layers and what each may depend on are read from LAYERS below, which mirrors
engine/CMakeLists.txt (each layer's DEPS, transitively). Every header of a layer is also
compiled alone by texel_check_headers (cmake/TexelHelpers.cmake); those translation units,
build/header_checks/LAYER/HEADER.cpp, stand for the header, so a header that only another
layer includes is still checked against its own layer.

Usage: check_layers.py [--build DIR] [--source-dir DIR] [--deps-file F.d ...]
Exit 1 with one line per violation; 0 when everything is within its rules.
"""
import argparse
import os
import re
import subprocess
import sys

# layer -> the engine layers it may depend on (itself included).
LAYERS = {
    "core": {"core"},
    "math": {"core", "math"},
    "image": {"core", "math", "image"},
    "scene": {"core", "math", "image", "scene"},
    "shader": {"core", "shader"},
    "vk": {"core", "math", "image", "vk"},
    "render": {"core", "math", "image", "scene", "shader", "vk", "render"},
    "session": {"core", "math", "image", "scene", "shader", "vk", "render", "session"},
    # The reports measure through the renderer and render::GpuLab: no vk/, no Vulkan.
    "report": {"core", "math", "image", "scene", "shader", "render", "session", "report"},
}
ENGINE = {"engine/" + layer for layer in LAYERS}
# Folders outside the engine: what each may depend on besides the engine's layers.
# The programs (samples/) may use every engine layer but vk/, and never Vulkan itself.
OUTSIDE = {
    "samples/common": {"samples/common"},
    "samples/texel": {"samples/common", "samples/texel"},
    "tests/scenes": {"tests/scenes"},
}
SAMPLE_RULE = {"samples/common"}  # a technique's program: the shared options and sheet, itself
TEST_RULE = {"samples/common", "samples/texel", "tests/scenes"}  # a test folder, plus itself

# Third-party APIs: (name, predicate on the resolved path, engine units allowed to use it).
# A unit is "engine/LAYER" for sources and "engine/LAYER/header" for headers compiled alone.
# The render API a program uses (the renderer, its settings, results and statistics) holds
# no Vulkan type: these headers may not depend on Vulkan even though render/ may.
VULKAN_FREE = {
    "engine/render/renderer.hpp",
    "engine/render/debug_view.hpp",
    "engine/render/render_stats.hpp",
    "engine/render/tonemap.hpp",
    "engine/render/ibl.hpp",
    "engine/render/env_method.hpp",
    "engine/render/gpu_lab.hpp",
    "engine/session/session.hpp",
    "engine/session/device.hpp",
    "engine/session/scene_policy.hpp",
}
def is_vulkan(p):
    return (p.startswith(("/usr/include/vulkan/", "/usr/include/vk_video/"))
            or os.path.basename(p) in ("volk.h", "vulkan.h", "vulkan.hpp"))


THIRD_PARTY = [
    ("Vulkan", is_vulkan,
     lambda unit, src: unit in ("engine/vk", "engine/render", "engine/session")
     and src not in VULKAN_FREE),
    ("glslang", lambda p: "/glslang/" in p,
     lambda unit, src: unit == "engine/shader" and src.endswith(".cpp")),
    ("OpenImageIO", lambda p: "/OpenImageIO/" in p,
     lambda unit, src: unit in ("engine/image", "engine/scene") and src.endswith(".cpp")),
    ("tinygltf", lambda p: os.path.basename(p) == "tiny_gltf.h",
     lambda unit, src: unit == "engine/scene"
     and (src.endswith(".cpp") or src.endswith("/gltf_loader_internal.hpp"))),
]


CODE = (".cpp", ".hpp", ".h", ".hh", ".inl")


def unit_of(rel):
    """The folder a source-tree path belongs to, e.g. engine/image or samples/texel."""
    parts = rel.split("/")
    if len(parts) >= 3 and parts[0] in ("engine", "samples", "tests"):
        return parts[0] + "/" + parts[1]
    return None


def allowed_units(unit):
    if unit in ENGINE:
        return {"engine/" + d for d in LAYERS[unit.split("/")[1]]}
    engine_all = set(ENGINE)
    # The programs (the CLI, the samples) use the engine through its Vulkan-free interface:
    # the renderer, the session and the layers below, never vk/ (nor Vulkan, THIRD_PARTY).
    programs = engine_all - {"engine/vk"}
    if unit in OUTSIDE:
        return (programs if unit.startswith("samples/") else engine_all) | OUTSIDE[unit]
    if unit.startswith("samples/"):
        return programs | SAMPLE_RULE | {unit}
    if unit.startswith("tests/"):
        return engine_all | TEST_RULE | {unit}
    return set()


def ninja_deps(build):
    out = subprocess.run(["ninja", "-C", build, "-t", "deps"], check=True,
                         capture_output=True, text=True).stdout
    objects, current = [], None
    for line in out.splitlines():
        if not line.strip():
            continue
        if not line.startswith(" "):
            m = re.match(r"(.*): #deps \d+, deps mtime \d+ \((\w+)\)", line)
            current = (m.group(1), m.group(2), []) if m else None
            if current:
                objects.append(current)
        elif current:
            current[2].append(line.strip())
    return objects


def make_deps(path):
    text = open(path).read().replace("\\\n", " ")
    target, _, rest = text.partition(": ")
    return (target.strip(), "VALID", rest.split())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--source-dir", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap.add_argument("--deps-file", nargs="*", default=None,
                    help="make-style dependency files to check instead of the build's log")
    args = ap.parse_args()
    src = os.path.realpath(args.source_dir)
    build = os.path.realpath(args.build)
    problems = []

    def rel(path, base):
        full = os.path.realpath(os.path.join(base, path))
        return full, (os.path.relpath(full, src) if full.startswith(src + os.sep) else None)

    # Every file under engine/ belongs to a declared layer.
    listed = sorted(os.path.relpath(os.path.join(d, f), src)
                    for d, _, files in os.walk(os.path.join(src, "engine")) for f in files
                    if f.endswith(CODE))
    for f in listed:
        if unit_of(f) not in ENGINE:
            problems.append(f"{f}: {os.path.dirname(f)} is not a layer of engine/CMakeLists.txt "
                            "(a new layer needs its target, its rule in cmake/check_layers.py and its header checks)")

    if args.deps_file is not None:
        objects = [make_deps(f) for f in args.deps_file]
        base = os.getcwd()
    else:
        if not os.path.exists(os.path.join(build, "build.ninja")):
            print(f"check_layers: {args.build} is not a Ninja build folder (run cmake/bootstrap.sh first)",
                  file=sys.stderr)
            return 2
        objects = ninja_deps(build)
        base = build

    header_checks = os.path.join(build, "header_checks") + os.sep
    compiled = set()
    for obj, state, deps in objects:
        if not deps:
            continue
        source_full, source = rel(deps[0], base)
        if not os.path.exists(source_full):
            continue  # a source removed since; ninja no longer builds it
        if source_full.startswith(header_checks):
            source = "engine/" + source_full[len(header_checks):][:-len(".cpp")]
        if source is None:
            continue  # a generated or foreign source
        if state != "VALID":
            problems.append(f"{obj}: out of date; build first (cmake --build {args.build})")
            continue
        compiled.add(source)
        unit = unit_of(source)
        allowed = allowed_units(unit)
        if unit is None or (unit.startswith("engine/") and unit not in ENGINE):
            problems.append(f"{source}: {unit or source} is not a layer or program folder")
            continue
        for dep in deps[1:]:
            full, dep_rel = rel(dep, base)
            dep_unit = unit_of(dep_rel) if dep_rel is not None else None
            if dep_unit is not None:
                if dep_unit != unit and dep_unit not in allowed:
                    problems.append(f"{source} depends on {dep_rel}: {unit} may not use {dep_unit}")
                continue
            if unit.startswith("samples/") and is_vulkan(full):
                problems.append(f"{source} depends on {full} (Vulkan): not allowed in the "
                                "programs (samples/), which use the engine's Vulkan-free API")
                continue
            for name, matches, may_use in THIRD_PARTY:
                if unit.startswith("engine/") and matches(full) and not may_use(unit, source):
                    where = ("the public render API (VULKAN_FREE)" if source in VULKAN_FREE
                             else unit + (" headers" if not source.endswith(".cpp") else ""))
                    problems.append(f"{source} depends on {full} ({name}): not allowed in {where}")

    if args.deps_file is None:
        # Nothing in the engine escapes the check by not being compiled.
        for f in listed:
            if unit_of(f) in ENGINE and f not in compiled:
                problems.append(f"{f}: compiled by no target of {args.build}, so its includes are unchecked")

    for p in dict.fromkeys(problems):
        print("check_layers: " + p, file=sys.stderr)
    if problems:
        return 1
    print(f"check_layers: {len(compiled)} files checked; every resolved include stays within its rules")
    return 0


if __name__ == "__main__":
    sys.exit(main())
