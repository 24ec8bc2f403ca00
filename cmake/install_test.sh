#!/usr/bin/env bash
# Installs the build in ./build into build/install-test/prefix (cmake --install) and checks
# the install: a separate project (tests/install) finds the package with find_package(texel),
# links texel::render and renders builtin:sphere, links texel::session and renders a glTF
# file through it; the installed texel CLI renders too.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root="$PWD/build/install-test"
rm -rf "$root"
cmake --install build --prefix "$root/prefix" >/dev/null
cmake -S tests/install -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$root/prefix" >/dev/null
cmake --build "$root/build" >/dev/null
export TEXEL_DEVICE="${TEXEL_DEVICE:-llvmpipe}" TEXEL_CACHE_DIR="$root/cache"
"$root/build/render_builtin" "$root/sphere.png" 64
"$root/build/render_gltf" tests/assets/gltf/DamagedHelmet/DamagedHelmet.gltf "$root/helmet.png" 64
"$root/prefix/bin/texel" render -o "$root/cli.png" --size 64x64 --validate
test -s "$root/sphere.png" && test -s "$root/helmet.png" && test -s "$root/cli.png"
echo "install_test: find_package(texel) with texel::render and texel::session, and the installed CLI, all rendered"
