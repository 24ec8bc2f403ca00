#!/usr/bin/env bash
# Seed corpus for the fuzz targets, generated (never downloaded):
#   bash tests/fuzz/make_corpus.sh BUILD_DIR OUT_DIR
# writes OUT_DIR/{gltf,image,cli} with texel-fuzz-seeds from BUILD_DIR.
set -euo pipefail
build="${1:?usage: make_corpus.sh BUILD_DIR OUT_DIR}"
out="${2:?usage: make_corpus.sh BUILD_DIR OUT_DIR}"
rm -rf "$out"
"$build/bin/texel-fuzz-seeds" "$out"
