#!/usr/bin/env bash
# The material modules (KHR_materials_clearcoat, _specular, _ior, _anisotropy, _iridescence)
# against the Khronos glTF Sample Renderer, beside three.js: the project's own material
# scenes (texel-test-scenes)
# and the shared models that use the extensions, each under HDR with the file's lights,
# 512^2, MSAA 4, scored as cmake/compare_ibl_peers.sh scores them (PSNR against Khronos).
#   bash cmake/compare_material_peers.sh HDR
# Needs the peers in build/peers (../shared/peers/README.md) and a built texel. Prints a
# Markdown table; the pictures stay in build/material_peers/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
hdr=$(realpath "$1")
out=build/material_peers
rm -rf "$out/scenes"
mkdir -p "$out/scenes"
build/bin/texel-test-scenes "$out/scenes" > /dev/null
models=()
for s in clearcoat clearcoat_normal specular ior anisotropy iridescence; do
  models+=("$out/scenes/$s/$s.gltf")
done
models+=(tests/assets/gltf-compressed/AnisotropyBarnLamp-KTX2-BasisU/AnisotropyBarnLamp.gltf)
# The barn lamp's transmission takes the Khronos renderer over the peers' five minutes.
PEERS_OUT=$out PEERS_TIMEOUT_MS=${PEERS_TIMEOUT_MS:-1800000} bash cmake/compare_ibl_peers.sh "$hdr" 4 "${models[@]}"
