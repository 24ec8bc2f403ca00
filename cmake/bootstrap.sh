#!/usr/bin/env bash
# One-step set-up used by both README commands: installs the Debian packages texel needs
# (root or sudo; skipped when present), configures a Release build in ./build and builds
# everything (engine, texel CLI, tests). Safe to run again: each step is incremental.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash cmake/install_deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DTEXEL_WERROR="${TEXEL_WERROR:-OFF}"
cmake --build build --parallel "$(nproc)"
