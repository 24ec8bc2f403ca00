#!/usr/bin/env bash
# Image-based lighting against the Khronos glTF Sample Renderer, beside three.js: each
# model rendered by the three from the same camera (its bounding sphere framed from +Z,
# 45 degrees), 512^2, no tone mapping, black background, and the PSNR of texel and of
# three.js against Khronos (its gamma-2.2 output re-encoded as sRGB first).
#   bash cmake/compare_ibl_peers.sh HDR [MSAA] [MODEL ...]   (models in tests/assets/gltf, or
#   paths to .gltf files; PEERS_OUT=DIR puts the pictures there; PEERS_TIMEOUT_MS=N gives a
#   slow model's page N ms instead of the peers' 300000)
# Needs the peers in build/peers (../shared/peers/README.md) and a built texel. Prints a
# Markdown table; the pictures stay in build/ibl_peers/ (or PEERS_OUT).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
hdr=$(realpath "$1")
msaa=${2:-4}
# The Khronos renderer's own prefilter settings (full: 256^2 cube, 1024 GGX and 2048 Lambertian
# samples, LUT 1024^2), as the peers' README advises for reference images; its reduced
# default blurs rough lobes (a coarser mip per sample). KHRONOS_IBL=default for that.
khronos_ibl=${KHRONOS_IBL:-full}
shift $(( $# >= 2 ? 2 : 1 ))
models=("$@")
[ ${#models[@]} -gt 0 ] || models=(DamagedHelmet WaterBottle Avocado BoxTextured NormalTangentTest Suzanne)
out=${PEERS_OUT:-build/ibl_peers}
mkdir -p "$out"
aa=$([ "$msaa" = 1 ] && echo 0 || echo 1)
echo "| model | texel vs Khronos (dB) | three.js vs Khronos (dB) |"
echo "|---|---|---|"
for m in "${models[@]}"; do
  if [[ $m == */* ]]; then
    gltf=$m
    m=$(basename "${m%.*}")
  else
    gltf=tests/assets/gltf/$m/$m.gltf
  fi
  # The camera: the scene's bounds (node transforms applied to each POSITION min/max).
  read -r eye target < <(python3 - "$gltf" <<'PY'
import json, math, sys
g = json.load(open(sys.argv[1]))
def mul(a, b): return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]
def local(n):
    if 'matrix' in n:
        m = n['matrix']; return [[m[j * 4 + i] for j in range(4)] for i in range(4)]
    t = n.get('translation', [0, 0, 0]); x, y, z, w = n.get('rotation', [0, 0, 0, 1]); s = n.get('scale', [1, 1, 1])
    r = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    return [[r[i][0] * s[0], r[i][1] * s[1], r[i][2] * s[2], t[i]] for i in range(3)] + [[0, 0, 0, 1]]
pts = []
def walk(i, m):
    n = g['nodes'][i]; m = mul(m, local(n))
    if 'mesh' in n:
        for p in g['meshes'][n['mesh']]['primitives']:
            a = g['accessors'][p['attributes']['POSITION']]
            for c in range(8):
                v = [a['max'][k] if c >> k & 1 else a['min'][k] for k in range(3)] + [1]
                pts.append([sum(m[r][k] * v[k] for k in range(4)) for r in range(3)])
    for c in n.get('children', []): walk(c, m)
for r in g['scenes'][g.get('scene', 0)]['nodes']: walk(r, [[float(i == j) for j in range(4)] for i in range(4)])
lo = [min(p[k] for p in pts) for k in range(3)]; hi = [max(p[k] for p in pts) for k in range(3)]
c = [(lo[k] + hi[k]) / 2 for k in range(3)]; d = 1.1 * math.dist(lo, hi) / 2 / math.sin(math.radians(22.5))
print("%g,%g,%g %g,%g,%g" % (c[0], c[1], c[2] + d, c[0], c[1], c[2]))
PY
)
  near=$(python3 -c "print(max(1e-4, 0.01 * float('${eye##*,}') - 0.01 * float('${target##*,}')))")
  peer=(--width 512 --height 512 --eye "$eye" --target "$target" --up 0,1,0 --yfov 45
        --near "$near" --far 1000 --angle vulkan --env "$hdr" --frames 1 --aa "$aa"
        ${PEERS_TIMEOUT_MS:+--timeout "$PEERS_TIMEOUT_MS"})
  build/peers/render.sh khronos "$gltf" "$out/$m.khronos.png" "${peer[@]}" $([ "$khronos_ibl" = default ] || echo --ibl "$khronos_ibl") > /dev/null
  build/peers/render.sh three "$gltf" "$out/$m.three.png" "${peer[@]}" > /dev/null
  build/bin/texel render "$gltf" --environment "$hdr" --camera "lookat:$eye,$target" --fov 45 \
    --size 512x512 --msaa "$msaa" --tonemap none --background 0,0,0 -o "$out/$m.texel.png" > /dev/null
  oiiotool "$out/$m.khronos.png" --ch R,G,B --powc 2.2 --iscolorspace linear --tocolorspace sRGB \
    -d uint8 -o "$out/$m.khronos_srgb.png"
  psnr() { node build/peers/web/compare.mjs "$1" "$out/$m.khronos_srgb.png" | grep -o '"psnr_db":[0-9.]*' | cut -d: -f2; }
  echo "| $m | $(psnr "$out/$m.texel.png") | $(psnr "$out/$m.three.png") |"
done
