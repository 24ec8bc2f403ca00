#!/usr/bin/env bash
# Builds texel as it was at an earlier commit, in a worktree (build/bench-compare/REV, kept
# for the next call), and prints the path of that texel. Used by bench_compare.sh and
# picture_compare.sh to measure and compare this tree against REV.
#
#   bash cmake/build_at.sh REV
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
rev="${1:?usage: build_at.sh REV}"
out="$here/build/bench-compare"
base_tree="$out/$(git -C "$here" rev-parse --short "$rev")"
mkdir -p "$out"
if [ ! -d "$base_tree" ]; then
  git -C "$here" worktree add --detach "$base_tree" "$rev" >/dev/null
fi
cmake -S "$base_tree" -B "$base_tree/build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
ninja -C "$base_tree/build" texel texel_shaders texel_oiio >/dev/null
echo "$base_tree/build/bin/texel"
