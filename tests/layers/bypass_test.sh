#!/usr/bin/env bash
# The seven ways an include used to get past the layer check, each tried in a scratch copy
# of the source tree (never the real one): each must either fail to compile with the
# layer's own include roots (cmake/TexelHelpers.cmake) or be reported by
# cmake/check_layers.py from the dependencies the compiler resolved. A legal include is
# tried too, so the test cannot pass by rejecting everything.
# Usage: bypass_test.sh SOURCE_DIR CXX
set -uo pipefail
source_dir=$(cd "$1" && pwd)
cxx=${2:-c++}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp -r "$source_dir/engine" "$source_dir/samples" "$tmp/"
mkdir -p "$tmp/tests/gpu" "$tmp/tests/scenes" "$tmp/build/header_checks/image" "$tmp/third_party"
for layer in core math image scene shader vk render session report; do
  mkdir -p "$tmp/include/layers/$layer"
  ln -s "$tmp/engine/$layer" "$tmp/include/layers/$layer/$layer"
done
# The image layer's include roots: what texel::image's dependents and its own files see.
image_roots=(-I "$tmp/include/layers/core" -I "$tmp/include/layers/math" -I "$tmp/include/layers/image")
all_roots=("${image_roots[@]}")
for layer in scene shader vk render; do all_roots+=(-I "$tmp/include/layers/$layer"); done
# Leaf headers to reach for: they compile on their own, so only the rules can stop them.
printf '#pragma once\ninline int render_leaf() { return 1; }\n' > "$tmp/engine/render/probe_leaf.hpp"
printf '#pragma once\ninline int gpu_leaf() { return 2; }\n' > "$tmp/tests/gpu/probe_fixture.hpp"
printf '#pragma once\ninline int cli_leaf() { return 3; }\n' > "$tmp/samples/texel/probe_cli.hpp"
printf '#pragma once\ninline int session_leaf() { return 4; }\n' > "$tmp/samples/common/probe_session.hpp"
printf '#pragma once\ntypedef int VkResult;\n' > "$tmp/third_party/volk.h"

failures=0
fail() { echo "FAIL: $1"; failures=$((failures + 1)); }

# preprocess NAME FILE ROOTS...: writes $tmp/NAME.d; returns the compiler's status.
preprocess() {
  local name=$1 file=$2
  shift 2
  "$cxx" -std=c++20 -M -MF "$tmp/$name.d" -MT "$name.o" "$@" "$file" 2> "$tmp/$name.err"
}
# expect_no_compile NAME PATH TEXT ROOTS...: the include must not even be found.
expect_no_compile() {
  local name=$1 path=$2 text=$3
  shift 3
  printf '%s\n' "$text" > "$tmp/$path"
  if preprocess "$name" "$tmp/$path" "$@"; then
    fail "$name: '$text' in $path compiled"
  elif ! grep -q 'No such file' "$tmp/$name.err"; then
    fail "$name: failed for another reason: $(head -1 "$tmp/$name.err")"
  else
    echo "ok: $name does not compile ($(grep -o '[^ ]*: No such file' "$tmp/$name.err" | head -1))"
  fi
  rm -f "$tmp/$path"
}
# expect_reported NAME PATH TEXT WHAT ROOTS...: it compiles, and check_layers names it.
expect_reported() {
  local name=$1 path=$2 text=$3 what=$4
  shift 4
  printf '%s\n' "$text" > "$tmp/$path"
  local source="$tmp/$path"
  if [[ "$path" != *.cpp ]]; then  # a header: compiled alone, as texel_check_headers does
    local layer=${path#engine/}
    layer=${layer%%/*}
    mkdir -p "$tmp/build/header_checks/$layer"
    source="$tmp/build/header_checks/$layer/$(basename "$path").cpp"
    printf '#include "%s/%s"\n' "$layer" "$(basename "$path")" > "$source"
  fi
  if ! preprocess "$name" "$source" "$@"; then
    fail "$name: did not compile: $(head -1 "$tmp/$name.err")"
  else
    local out
    out=$(python3 "$source_dir/cmake/check_layers.py" --source-dir "$tmp" --build "$tmp/build" \
          --deps-file "$tmp/$name.d" 2>&1)
    if [[ $? -ne 0 && "$out" == *"$what"* ]]; then
      echo "ok: $name reported: $(grep -m1 -F "$what" <<< "$out")"
    else
      fail "$name: check_layers did not report '$what': $out"
    fi
  fi
  rm -f "$tmp/$path" "$source"
}

# 1. An angle-bracket include of a layer image does not depend on.
expect_no_compile angle engine/image/probe.cpp '#include <render/probe_leaf.hpp>' "${image_roots[@]}"
# 2. A relative include reaching into render.
expect_reported relative engine/image/probe.cpp '#include "../render/probe_leaf.hpp"' \
  'engine/image may not use engine/render' "${image_roots[@]}"
# 3. An indented include.
expect_no_compile indented engine/image/probe.cpp '#  include "render/probe_leaf.hpp"' "${image_roots[@]}"
# 4. Vulkan through volk.h.
expect_reported volk engine/image/probe.cpp '#include <volk.h>' '(Vulkan): not allowed in engine/image' \
  "${image_roots[@]}" -I "$tmp/third_party"
# 5. .h and .inl headers: compiled alone in their layer.
expect_no_compile header-h engine/image/probe.h '#include "render/probe_leaf.hpp"' "${image_roots[@]}"
printf '#include "image/probe.h"\n' > "$tmp/build/header_checks/image/probe.h.cpp"
printf '#include "render/probe_leaf.hpp"\n' > "$tmp/engine/image/probe.h"
if preprocess header-h-check "$tmp/build/header_checks/image/probe.h.cpp" "${image_roots[@]}"; then
  fail "header-h-check: a .h header including render compiled in the image layer"
else
  echo "ok: header-h-check: the .h header's check does not compile"
fi
rm -f "$tmp/engine/image/probe.h" "$tmp/build/header_checks/image/probe.h.cpp"
expect_reported header-inl engine/image/probe.inl '#include "../render/probe_leaf.hpp"' \
  'engine/image may not use engine/render' "${image_roots[@]}"
# 6. A new folder under engine/.
mkdir -p "$tmp/engine/ui"
printf 'int widget() { return 0; }\n' > "$tmp/engine/ui/widget.cpp"
expect_reported new-folder engine/image/probe.cpp '#include "core/result.hpp"' \
  'engine/ui is not a layer' "${image_roots[@]}"
expect_no_compile new-folder-include engine/render/probe.cpp '#include "ui/widget.hpp"' "${all_roots[@]}"
rm -rf "$tmp/engine/ui"
# 7. samples/ and tests/: a program reaching into the tests, the engine into a program, a
#    technique's sample into the CLI.
expect_reported sample-uses-tests samples/magnification/probe.cpp '#include "../../tests/gpu/probe_fixture.hpp"' \
  'samples/magnification may not use tests/gpu' "${all_roots[@]}"
expect_reported engine-uses-samples engine/image/probe.cpp '#include "../../samples/common/probe_session.hpp"' \
  'engine/image may not use samples/common' "${image_roots[@]}"
expect_reported sample-uses-cli samples/magnification/probe.cpp '#include "../texel/probe_cli.hpp"' \
  'samples/magnification may not use samples/texel' "${all_roots[@]}"

# 8. The public render API (renderer.hpp and the headers it includes) holds no Vulkan type.
cp "$tmp/engine/render/debug_view.hpp" "$tmp/debug_view.hpp.orig"
expect_reported vulkan-api engine/render/debug_view.hpp $'#pragma once\n#include <vulkan/vulkan.h>' \
  '(Vulkan): not allowed in the public render API' "${all_roots[@]}"
mv "$tmp/debug_view.hpp.orig" "$tmp/engine/render/debug_view.hpp"

# 9. The reports measure through the renderer and render::GpuLab: vk/ and Vulkan are out of
#    reach, directly or through a header; the lab itself is in reach.
report_roots=("${all_roots[@]}" -I "$tmp/include/layers/session" -I "$tmp/include/layers/report")
expect_reported report-uses-vk engine/report/probe.cpp '#include "vk/texture.hpp"' \
  'engine/report may not use engine/vk' "${report_roots[@]}"
expect_reported report-uses-vulkan engine/report/probe.cpp '#include <vulkan/vulkan.h>' \
  '(Vulkan): not allowed in engine/report' "${report_roots[@]}"
expect_reported report-through-render engine/report/probe.cpp '#include "render/environment_maps.hpp"' \
  'engine/report may not use engine/vk' "${report_roots[@]}"
printf '#include "render/gpu_lab.hpp"\n#include "session/device.hpp"\n' > "$tmp/engine/report/probe.cpp"
if ! preprocess report-legal "$tmp/engine/report/probe.cpp" "${report_roots[@]}"; then
  fail "report-legal: did not compile: $(head -1 "$tmp/report-legal.err")"
elif ! out=$(python3 "$source_dir/cmake/check_layers.py" --source-dir "$tmp" --build "$tmp/build" \
       --deps-file "$tmp/report-legal.d" 2>&1); then
  fail "report-legal: check_layers rejected a report including the lab and the device: $out"
else
  echo "ok: a report including render/gpu_lab.hpp and session/device.hpp passes"
fi
rm -f "$tmp/engine/report/probe.cpp"

# 10. The programs (samples/: the CLI and every technique's sample) use the engine's
#     Vulkan-free interface: vk/ and Vulkan are out of their reach.
expect_reported cli-uses-vk samples/texel/probe.cpp '#include "vk/context.hpp"' \
  'samples/texel may not use engine/vk' "${report_roots[@]}"
expect_reported sample-uses-vulkan samples/magnification/probe.cpp '#include <vulkan/vulkan.h>' \
  '(Vulkan): not allowed in the programs' "${report_roots[@]}"

# The control: a legal include compiles and passes.
printf '#include "core/result.hpp"\n#include "image/image.hpp"\n' > "$tmp/engine/image/probe.cpp"
if ! preprocess legal "$tmp/engine/image/probe.cpp" "${image_roots[@]}"; then
  fail "legal: did not compile: $(head -1 "$tmp/legal.err")"
elif ! python3 "$source_dir/cmake/check_layers.py" --source-dir "$tmp" --build "$tmp/build" \
       --deps-file "$tmp/legal.d" > /dev/null 2>&1; then
  fail "legal: check_layers rejected image including core and image"
else
  echo "ok: legal includes compile and pass"
fi

if [ "$failures" -ne 0 ]; then
  echo "$failures bypass(es) got through"
  exit 1
fi
echo "every bypass fails"
