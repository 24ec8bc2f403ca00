#!/usr/bin/env bash
# Fails (exit 1) when an engine file includes a layer its own layer does not depend on
# (engine/CMakeLists.txt), or a third-party API outside the layer that owns it: Vulkan
# only in vk/ and render/, glslang only in shader/*.cpp, OpenImageIO only in the .cpp files
# of image/ and scene/ (never in a header), tinygltf only in scene/*.cpp and the loader's
# private header (scene/gltf_loader_internal.hpp, included by nothing outside the loader).
# Run by .ci/run.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

declare -A allowed=(
  [core]="core"
  [math]="core math"
  [image]="core math image"
  [scene]="core math image scene"
  [shader]="core shader"
  [vk]="core image vk"
  [render]="core image math scene shader vk render"
)
status=0
report() {
  echo "check_layers: $1" >&2
  status=1
}
for layer in "${!allowed[@]}"; do
  while IFS= read -r file; do
    while IFS= read -r inc; do
      target=${inc%%/*}
      if [[ " ${allowed[$layer]} " != *" $target "* ]]; then
        report "$file includes \"$inc\": the $layer layer does not depend on $target"
      fi
    done < <(grep -oE '^#include "[a-z_]+/[^"]+"' "$file" | sed -E 's/#include "(.*)"/\1/')
  done < <(git ls-files --cached --others --exclude-standard "engine/$layer/*.cpp" "engine/$layer/*.hpp")
done
third_party() {  # PATTERN ALLOWED-REGEX WHAT
  while IFS= read -r file; do
    [[ "$file" =~ $2 ]] || report "$file includes $3 (allowed only in: $2)"
  done < <(git ls-files --cached --others --exclude-standard 'engine/*.cpp' 'engine/*.hpp' |
    xargs grep -lE "^#include [<\"]$1" || true)
}
third_party 'vulkan/' '^engine/(vk|render)/' "Vulkan"
third_party 'glslang/' '^engine/shader/.*\.cpp$' "glslang"
third_party 'OpenImageIO/' '^engine/(image|scene)/.*\.cpp$' "OpenImageIO"
third_party 'tiny_gltf' '^engine/scene/(.*\.cpp|gltf_loader_internal\.hpp)$' "tinygltf"
if [ "$status" -eq 0 ]; then
  echo "check_layers: every engine include stays within its layer's dependencies"
fi
exit "$status"
