#!/usr/bin/env bash
# Fails (exit 1) when a file depends on a layer or folder its rules do not allow, or on a
# third-party API outside the layer that owns it (Vulkan only in vk/, render/ and session/,
# never in the public render API nor in report/; glslang only in shader/*.cpp, OpenImageIO
# only in the .cpp files of image/ and scene/, tinygltf only in scene/*.cpp and
# scene/gltf_loader_internal.hpp). It reads the dependencies the
# compiler resolved for every object of the build (cmake/check_layers.py), so it needs a
# built Ninja folder: BUILD (default build/). Run by .ci/run and by ctest (Layers.*).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
exec python3 cmake/check_layers.py --build "${1:-build}"
