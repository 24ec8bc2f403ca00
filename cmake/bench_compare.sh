#!/usr/bin/env bash
# A change's cost against an earlier commit, measured interleaved in one run (the machines
# are noisy: only ratios from one run mean anything). Builds texel at REV in a worktree
# (build/bench-compare/REV, cmake/build_at.sh), then alternates the two programs ROUNDS times:
#   bench_msaa4 / bench_msaa1  texel bench, DamagedHelmet 512^2, lookat:0,0,3,0,0,0, 5 warm-up
#                              and 30 timed frames: median and IQR of the wall time per frame,
#                              then of each pass's GPU time (bench_msaa4_scene, _tonemap ...)
#   cold_single_shot_s         texel render with empty caches (MESA_SHADER_CACHE_DISABLE)
# and says whether the two cold renders are bit-identical.
#
#   bash cmake/bench_compare.sh REV [ROUNDS]     (default 3; writes build/bench-compare/compare.csv)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
rev="${1:?usage: bench_compare.sh REV [ROUNDS]}"
rounds="${2:-3}"
new="$here/build/bin/texel"
[ -x "$new" ] || { echo "bench_compare: build texel first (bash cmake/bootstrap.sh)" >&2; exit 1; }
helmet="$here/tests/assets/gltf/DamagedHelmet/DamagedHelmet.gltf"
out="$here/build/bench-compare"
mkdir -p "$out"
base="$(bash "$here/cmake/build_at.sh" "$rev")"

export TEXEL_DEVICE="${TEXEL_DEVICE:-llvmpipe}"
csv="$out/compare.csv"
echo "round,build,what,median,iqr" > "$csv"
view=(--size 512x512 --camera lookat:0,0,3,0,0,0)
for round in $(seq 1 "$rounds"); do
  for which in base new; do
    bin=$base; [ "$which" = new ] && bin=$new
    export TEXEL_CACHE_DIR="$out/cache_$which" MESA_SHADER_CACHE_DIR="$out/mesa_$which"
    for msaa in 4 1; do
      "$bin" bench "$helmet" "${view[@]}" --msaa "$msaa" --warmup 5 --frames 30 2>/dev/null |
        python3 -c 'import json, sys
j = json.load(sys.stdin)
rows = [("", j["wall_ms"])] + [("_" + k, v) for k, v in sorted(j["passes"].items())]
for name, d in rows:
    print("'"$round,$which,bench_msaa$msaa"'%s,%.2f,%.2f" % (name, d["median"], d["iqr"]))' >> "$csv"
    done
    rm -rf "$out/cold_$which"
    start=$(date +%s.%N)
    TEXEL_CACHE_DIR="$out/cold_$which/cache" MESA_SHADER_CACHE_DISABLE=true \
      "$bin" render "$helmet" "${view[@]}" --msaa 4 -o "$out/cold_$which.png" >/dev/null 2>&1
    end=$(date +%s.%N)
    python3 -c "print('$round,$which,cold_single_shot_s,%.3f,' % ($end - $start))" >> "$csv"
  done
done
column -s, -t < "$csv"
if "$new" diff "$out/cold_base.png" "$out/cold_new.png" --max-abs 0 >/dev/null 2>&1; then
  echo "bench_compare: the cold renders of $rev and of this tree are bit-identical"
else
  echo "bench_compare: the cold renders of $rev and of this tree differ"
fi
