#!/usr/bin/env bash
# Whether a change keeps every picture: renders a matrix of option combinations (environment
# methods, IBL, skybox, probes, mip paths, texture levels, light cubes and projectors,
# surface detail, MSAA, compressed glTF) with texel at an earlier commit (cmake/build_at.sh)
# and with this tree's, at 96^2, and compares each pair of PNGs pixel for pixel (texel diff
# --max-abs 0: the encoder's settings may change the files' bytes, not the pictures). Prints one
# line per difference and a total; exits 1 when any picture differs or a render failed.
#
#   bash cmake/picture_compare.sh REV     (outputs in build/picture-compare/{base,new})
set -uo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
rev="${1:?usage: picture_compare.sh REV}"
new="$here/build/bin/texel"
[ -x "$new" ] || { echo "picture_compare: build texel first (bash cmake/bootstrap.sh)" >&2; exit 1; }
base="$(bash "$here/cmake/build_at.sh" "$rev")" || exit 1
helmet="$here/tests/assets/gltf/DamagedHelmet/DamagedHelmet.gltf"
env="$here/tests/assets/env/venice_sunset_1k.hdr"
lamp="$here/tests/assets/gltf-compressed/AnisotropyBarnLamp-KTX2-BasisU/AnisotropyBarnLamp.gltf"
duck="$here/tests/assets/gltf-compressed/Duck-Draco/Duck.gltf"
out="$here/build/picture-compare"
rm -rf "$out"
mkdir -p "$out/base" "$out/new"
export TEXEL_DEVICE="${TEXEL_DEVICE:-llvmpipe}"
cases=0 differ=0 failed=0
compare() {
  cases=$((cases + 1))
  for which in base new; do
    bin=$base; [ "$which" = new ] && bin=$new
    if ! TEXEL_CACHE_DIR="$out/cache_$which" MESA_SHADER_CACHE_DIR="$out/mesa_$which" \
      "$bin" render "$@" --size 96x96 -o "$out/$which/$cases.png" >/dev/null 2>"$out/$which/$cases.err"; then
      failed=$((failed + 1))
      echo "picture_compare: case $cases ($which) failed: $* ($(tail -1 "$out/$which/$cases.err"))"
    fi
  done
  if ! "$new" diff "$out/base/$cases.png" "$out/new/$cases.png" --max-abs 0 >/dev/null 2>&1; then
    differ=$((differ + 1))
    echo "picture_compare: case $cases differs: $*"
  fi
}
compare
compare "$helmet"
compare "$helmet" --msaa 4
compare "$helmet" --environment "$env"
compare "$helmet" --environment "$env" --ibl off
compare "$helmet" --environment "$env" --background environment
compare "$helmet" --environment "$env" --material mirror
compare "$helmet" --environment "$env" --material mirror --env-method sphere
compare "$helmet" --environment "$env" --material mirror --env-method paraboloid
compare builtin:room --env-method dynamic
compare builtin:cube --env-method dynamic --environment builtin:sky --material mirror
compare "$helmet" --mips blit
compare "$helmet" --texture-levels all --filter aniso-8
compare "$helmet" --highlights cube
compare builtin:sphere --surface displacement
compare builtin:sphere --surface relief
compare "$helmet" --projector omni:builtin:faces,0,1,1 --highlights cube
compare "$helmet" --environment "$env" --material mirror --background environment --msaa 4
compare "$lamp"
compare "$lamp" --basis-target rgba8
compare "$duck"
compare "$helmet" --background 0.2,0.3,0.4
compare "$helmet" --background 0,0,0,0 --msaa 4
compare "$lamp" --msaa 4 --background 1,1,1,0.5
compare "$helmet" --msaa 4 --tonemap pbr-neutral --exposure 1
echo "picture_compare: $((cases - differ)) of $cases pictures identical to $rev's, $differ differ, $failed renders failed"
[ "$differ" -eq 0 ] && [ "$failed" -eq 0 ]
