#!/usr/bin/env bash
# Installs the exact Debian 12 package list texel builds, tests and renders with.
# Idempotent and non-interactive: packages already installed are skipped, and
# apt-get runs only when something is missing. Must run as root (or via sudo).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers
  glslang-dev glslang-tools  # the CMake package references /usr/bin/glslangValidator
  libglm-dev
  libtinygltf-dev nlohmann-json3-dev
  libopenimageio-dev openimageio-tools  # the CMake package references /usr/bin/iconvert etc.
  libpng-dev libjpeg62-turbo-dev libimath-dev  # PNG and JPEG read directly; half floats
  libdraco-dev libmeshoptimizer-dev libzstd-dev  # compressed glTF: Draco, meshopt, KTX2 zstd
  libgtest-dev
  libcli11-dev
  fonts-dejavu-core
  clang-format  # cmake/check_format.sh, run by .ci/run
  clang libclang-rt-14-dev  # cmake/sanitize.sh: ASan/UBSan/LSan and libFuzzer, run by .ci/run
  parallel  # tests/scale/gnu_parallel.sh: the GNU parallel recipe of docs/at-scale.md
  slurm-wlm munge  # tests/scale/slurm.sh: the Slurm array job of docs/at-scale.md, one-node cluster
  chromium  # tests/browser: texel report all's index.html checked in a real browser
)

# tests/validator: Node.js and npm run the Khronos glTF-Validator (its npm package goes into
# build/validator); the machine's own are used when present, else Debian's.
if ! command -v node > /dev/null || ! command -v npm > /dev/null; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install_deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
