#!/usr/bin/env bash
# Issue 15's performance goals, measured side by side in one run (interleaved, RUNS times):
#   1. cold single shot  (empty texel cache, MESA_SHADER_CACHE_DISABLE=true)
#   2. warm single shot  (caches filled by the run before)
#   3. steady frame      (texel bench against three.js's frame_ms_median at MSAA 4 and at
#                         MSAA 1, three.js with --aa 0; and against the floor: the same view
#                         with a constant shader, texel bench --floor), and a turntable of 36
#                         views written as PNGs (wall time / 36, readback and write included)
#   4. a small scene     (one-texture unlit glTF, cold, and its pipeline count)
#   5. memory            (peak RSS from /usr/bin/time, device memory from --stats)
# DamagedHelmet at 512^2, --msaa 4, camera lookat:0,0,3,0,0,0; three.js r187 through the peer
# harness (../shared/peers, installed into build/peers) on the same lavapipe when it is there.
#
#   bash cmake/bench_perf.sh [RUNS] [OUT_DIR]      (default 3, build/bench_perf)
# Writes OUT_DIR/bench_perf.csv (one row per measurement) and prints a summary table.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
runs="${1:-3}"
out="${2:-$here/build/bench_perf}"
texel="$here/build/bin/texel"
assets="$here/tests/assets"
helmet="$assets/gltf/DamagedHelmet/DamagedHelmet.gltf"
peers="$here/build/peers"
[ -x "$texel" ] || { echo "bench_perf: build texel first (bash cmake/bootstrap.sh)" >&2; exit 1; }
[ -f "$helmet" ] || { echo "bench_perf: $helmet is missing" >&2; exit 1; }
command -v /usr/bin/time >/dev/null || { echo "bench_perf: needs /usr/bin/time (apt-get install time)" >&2; exit 1; }
mkdir -p "$out"
csv="$out/bench_perf.csv"
echo "run,what,wall_s,peak_rss_kb,extra" > "$csv"

view=(--size 512x512 --msaa 4 --camera lookat:0,0,3,0,0,0)
# The small scene: the project's base-colour test quad, made unlit.
"$here/build/bin/texel-test-scenes" "$out/scenes" >/dev/null
small="$out/scenes/base_color/unlit.gltf"
sed 's/"name": "base colour",/"name": "base colour", "extensions": {"KHR_materials_unlit": {}},/' \
    "$out/scenes/base_color/base_color.gltf" > "$small"

# One texel render: wall seconds and peak RSS (KB), --stats kept in $out/last_stats.txt.
timed() {  # timed LABEL RUN ENV... -- ARGS...
    local label="$1" run="$2"; shift 2
    local envs=()
    while [ "$1" != "--" ]; do envs+=("$1"); shift; done
    shift
    /usr/bin/time -f "%e %M" -o "$out/time.txt" env "${envs[@]}" "$texel" "$@" --stats \
        > "$out/last_stats.txt" 2>&1
    read -r wall rss < "$out/time.txt"
    local extra=""
    # The first render's figures (a turntable prints a block per view).
    extra="device_memory=$(sed -n 's/^device memory: \([0-9]*\) bytes.*/\1/p' "$out/last_stats.txt" | head -1)"
    extra="$extra pipelines=$(sed -n 's/^pipelines: \([0-9]*\).*/\1/p' "$out/last_stats.txt" | head -1)"
    echo "$run,$label,$wall,$rss,$extra" >> "$csv"
}

for run in $(seq 1 "$runs"); do
    cold="$out/cache_cold_$run"
    rm -rf "$cold" "$out/mesa_cold"
    timed texel_cold "$run" TEXEL_CACHE_DIR="$cold" MESA_SHADER_CACHE_DISABLE=true -- \
        render "$helmet" -o "$out/helmet.png" "${view[@]}"
    # The first run after the cold one fills Mesa's shader cache; the next is warm.
    timed texel_fill "$run" TEXEL_CACHE_DIR="$cold" MESA_SHADER_CACHE_DIR="$out/mesa_warm" -- \
        render "$helmet" -o "$out/helmet.png" "${view[@]}"
    timed texel_warm "$run" TEXEL_CACHE_DIR="$cold" MESA_SHADER_CACHE_DIR="$out/mesa_warm" -- \
        render "$helmet" -o "$out/helmet.png" "${view[@]}"
    rm -rf "$out/cache_small"
    timed small_cold "$run" TEXEL_CACHE_DIR="$out/cache_small" MESA_SHADER_CACHE_DISABLE=true -- \
        render "$small" -o "$out/small.png" --size 512x512 --msaa 4
    if [ -x "$peers/render.sh" ]; then
        three=("$peers/render.sh" three "$helmet" "$out/three.png" --width 512 --height 512
               --eye 0,0,3 --target 0,0,0 --up 0,1,0 --yfov 45 --angle vulkan)
        # The harness's own single shot (as issue 15 measured it: it renders its default
        # 20 frames), one frame alone, and the median of 30 frames.
        for frames in default 1; do
            args=()
            [ "$frames" = default ] || args=(--frames "$frames")
            line=$("${three[@]}" "${args[@]}" 2>/dev/null | tail -1)
            wall=$(echo "$line" | sed -n 's/.*"wall_ms":\([0-9.]*\).*/\1/p')
            echo "$run,three_single_shot_$frames,$(awk -v w="$wall" 'BEGIN{print w/1000}'),," >> "$csv"
        done
        for aa in 1 0; do
            line=$("${three[@]}" --frames 30 --aa "$aa" 2>/dev/null | tail -1)
            frame=$(echo "$line" | sed -n 's/.*"frame_ms_median":\([0-9.]*\).*/\1/p')
            name=three_frames; [ "$aa" = 0 ] && name=three_frames_aa0
            echo "$run,$name,,,frame_ms_median=$frame" >> "$csv"
        done
    fi
    TEXEL_CACHE_DIR="$cold" MESA_SHADER_CACHE_DIR="$out/mesa_warm" "$texel" bench "$helmet" \
        "${view[@]}" --frames 30 --floor > "$out/bench.json"
    # The frame's wall median, the floor's (texel bench --floor) and their ratio.
    read -r frame floor < <(python3 -c 'import json,sys; d=json.load(open(sys.argv[1]));
print(d["wall_ms"]["median"], d["floor"]["wall_ms"]["median"])' "$out/bench.json")
    echo "$run,texel_bench_frame,,,frame_ms_median=$frame floor_ms_median=$floor" >> "$csv"
    TEXEL_CACHE_DIR="$cold" MESA_SHADER_CACHE_DIR="$out/mesa_warm" "$texel" bench "$helmet" \
        --size 512x512 --msaa 1 --camera lookat:0,0,3,0,0,0 --frames 30 --floor > "$out/bench1.json"
    read -r frame floor < <(python3 -c 'import json,sys; d=json.load(open(sys.argv[1]));
print(d["wall_ms"]["median"], d["floor"]["wall_ms"]["median"])' "$out/bench1.json")
    echo "$run,texel_bench_frame_msaa1,,,frame_ms_median=$frame floor_ms_median=$floor" >> "$csv"
    # A turntable: 36 views, each read back and written (the orbit of the automatic camera).
    rm -rf "$out/turntable" && mkdir -p "$out/turntable"
    timed texel_turntable "$run" TEXEL_CACHE_DIR="$cold" MESA_SHADER_CACHE_DIR="$out/mesa_warm" -- \
        render "$helmet" --size 512x512 --msaa 4 --turntable 36 -o "$out/turntable/t_%02d.png"
done

# Summary: medians over the runs.
python3 - "$csv" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
def values(what, key="wall_s"):
    return [float(r[key]) for r in rows if r["what"] == what and r[key]]
def extra(what, name):
    out = []
    for r in rows:
        if r["what"] == what:
            for kv in r["extra"].split():
                k, _, v = kv.partition("=")
                if k == name and v:
                    out.append(float(v))
    return out
med = lambda v: statistics.median(v) if v else float("nan")
cold, warm = med(values("texel_cold")), med(values("texel_warm"))
small = med(values("small_cold"))
three = med(values("three_single_shot_default"))
three_one = med(values("three_single_shot_1"))
three_frame = med(extra("three_frames", "frame_ms_median"))
three_frame1 = med(extra("three_frames_aa0", "frame_ms_median"))
frame = med(extra("texel_bench_frame", "frame_ms_median"))
floor = med(extra("texel_bench_frame", "floor_ms_median"))
frame1 = med(extra("texel_bench_frame_msaa1", "frame_ms_median"))
floor1 = med(extra("texel_bench_frame_msaa1", "floor_ms_median"))
turn = med(values("texel_turntable")) * 1000 / 36
print("| goal | texel | reference | ratio | target |")
print("|---|---|---|---|---|")
print(f"| 1 cold single shot | {cold:.2f} s | three.js {three:.2f} s (1 frame: {three_one:.2f} s) | {cold/three:.3f} ({cold/three_one:.3f}) | <= 1/7 = 0.143 |")
print(f"| 2 warm single shot | {warm:.2f} s | three.js {three:.2f} s (1 frame: {three_one:.2f} s) | {warm/three:.3f} ({warm/three_one:.3f}) | <= 1/14 = 0.071 |")
print(f"| 3 steady frame, MSAA 4 | {frame:.1f} ms | three.js {three_frame:.1f} ms | {frame/three_frame:.2f} | <= 0.5 |")
print(f"| 3 steady frame, MSAA 1 | {frame1:.1f} ms | three.js --aa 0 {three_frame1:.1f} ms | {frame1/three_frame1:.2f} | <= 0.5 |")
print(f"| 3 turntable, per view (36, PNGs written) | {turn:.1f} ms | three.js {three_frame:.1f} ms | {turn/three_frame:.2f} | <= 0.6 |")
print(f"| 3b frame over the floor, MSAA 4 | {frame:.1f} ms | floor {floor:.1f} ms (texel bench --floor) | {frame/floor:.2f} | <= 2 |")
print(f"| 3b frame over the floor, MSAA 1 | {frame1:.1f} ms | floor {floor1:.1f} ms | {frame1/floor1:.2f} | <= 2 |")
print(f"| 4 small scene cold | {small:.2f} s ({med(extra('small_cold','pipelines')):.0f} pipelines) | DamagedHelmet cold {cold:.2f} s | {small/cold:.2f} | <= 0.40, <= 2 pipelines |")
mb = lambda kib: kib * 1024 / 1e6
print(f"| 5 peak RSS | {mb(med(values('texel_cold','peak_rss_kb'))):.0f} MB cold, {mb(med(values('texel_warm','peak_rss_kb'))):.0f} MB warm; device memory {med(extra('texel_warm','device_memory'))/1e6:.0f} MB | | | <= 400 MB |")
PY
echo "rows: $csv"
