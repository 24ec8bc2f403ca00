#!/usr/bin/env bash
# Remakes the reference crops in this folder from the AnisotropyBarnLamp sample model's
# KTX2 textures with the Basis Universal transcoder of three.js 0.187.0 (npm). Crops:
# a 16x16 one around the first block of each UASTC mode the textures use (0-15, 18; the
# lamp has no mode 16 or 17 block), and a 32x32 one inside each texture. Then the ETC1S
# test files: encoded here by the Basis Universal encoder of ktx2-encoder 0.6.0 (npm),
# and every level of each decoded whole by the same transcoder.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
assets="${TEXEL_ASSETS_DIR:-$here/../../assets}/gltf-compressed/AnisotropyBarnLamp-KTX2-BasisU"
three="${THREE_DIR:-/tmp/texel-three}"
[ -d "$three/node_modules/three" ] || npm install --prefix "$three" three@0.187.0
[ -d "$three/node_modules/ktx2-encoder" ] || npm install --prefix "$three" ktx2-encoder@0.6.0
a="$assets/AnisotropyBarnLamp_anisotropy.ktx2"
b="$assets/AnisotropyBarnLamp_basecolor.ktx2"
n="$assets/AnisotropyBarnLamp_normalbump.ktx2"
o="$assets/AnisotropyBarnLamp_occlusionroughnessmetal.ktx2"
rm -f "$here"/*.rgba
node "$here/decode_reference.cjs" "$three" "$here" \
  "$a@0,0,16" "$a@1216,0,16" "$a@1120,0,16" "$a@1792,0,16" "$a@1860,8,16" "$a@1124,0,16" \
  "$a@600,80,16" "$a@132,0,16" "$a@1996,0,16" "$a@1260,0,16" "$a@1132,0,16" "$a@1408,0,16" \
  "$a@1160,0,16" "$a@1592,44,16" "$a@1676,0,16" "$b@1588,400,16" \
  "$a@1000,1000,32" "$b@1000,1000,32" "$n@1000,1000,32" "$o@1000,1000,32"
rm -f "$here"/etc1s_*.ktx2
node "$here/encode_etc1s.mjs" "$three" "$here" > /dev/null
node "$here/decode_reference.cjs" "$three" "$here" "$here"/etc1s_*.ktx2
