#!/usr/bin/env bash
# The sanitizer and fuzzing build (issue 16), in build-sanitize with clang:
#   bash cmake/sanitize.sh [FUZZ_SECONDS]      (default 60 per fuzzer; 0 skips fuzzing)
# 1. builds everything with AddressSanitizer + LeakSanitizer + UndefinedBehaviorSanitizer
#    (TEXEL_SANITIZE) and libFuzzer coverage (TEXEL_FUZZ);
# 2. runs the unit tests, the loader and CLI tests (texel_gpu_tests' Cli* and GltfScene*
#    suites: the texel program as a child process, sanitized too) and the in-process
#    texture, upload and IBL tests (GpuTest, TextureTest, IblTest) under them;
# 3. runs each fuzz target (fuzz-gltf, fuzz-image, fuzz-cli, fuzz-ktx2, fuzz-header,
#    fuzz-jobs) for FUZZ_SECONDS from a
#    generated seed corpus (tests/fuzz/make_corpus.sh); findings land in
#    build-sanitize/fuzz/<target>/ as crash-* files.
# Any sanitizer report or fuzzer finding fails the script.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
fuzz_seconds="${1:-60}"

bash cmake/install_deps.sh
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_FLAGS="-gline-tables-only" \
  -DTEXEL_SANITIZE=ON -DTEXEL_FUZZ=ON -DTEXEL_WERROR=ON >/dev/null
cmake --build build-sanitize --parallel "$(nproc)"

# Mesa's lavapipe, the Vulkan loader and the validation layer are not instrumented; their
# allocations that live until exit are not texel's leaks (cmake/lsan.supp).
asan="abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
export ASAN_OPTIONS="detect_leaks=1:$asan"
export LSAN_OPTIONS="suppressions=$PWD/cmake/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export TEXEL_DEVICE=llvmpipe
export TEXEL_CACHE_DIR="$PWD/build-sanitize/test_cache/texel"
export MESA_SHADER_CACHE_DIR="$PWD/build-sanitize/test_cache/mesa"

echo "sanitize: unit tests"
build-sanitize/bin/texel_unit_tests --gtest_brief=1
echo "sanitize: loader and CLI tests"
# Leak checking is off for processes that open a Vulkan device: the loader unloads
# lavapipe and the layer before exit, so what they keep until then is reported from
# unknown modules, which no suppression can name. The unit tests and the fuzz targets
# (the loaders in process) keep it on.
ASAN_OPTIONS="detect_leaks=0:$asan" \
  build-sanitize/bin/texel_gpu_tests --gtest_brief=1 --gtest_filter='Cli*:GltfScene*'
echo "sanitize: texture, upload and IBL tests in process on lavapipe"
ASAN_OPTIONS="detect_leaks=0:$asan" \
  build-sanitize/bin/texel_gpu_tests --gtest_brief=1 --gtest_filter='GpuTest.*:TextureTest.*:IblTest.*'

if [ "$fuzz_seconds" -gt 0 ]; then
  corpus=build-sanitize/fuzz/seeds
  bash tests/fuzz/make_corpus.sh build-sanitize "$corpus" >/dev/null
  # Each target and its seeds: the KTX2 and header targets start from the image seeds,
  # the job-list target from the CLI's.
  for pair in gltf:gltf image:image cli:cli ktx2:image header:image jobs:cli; do
    target="${pair%%:*}" seeds="${pair##*:}"
    work="build-sanitize/fuzz/$target"
    mkdir -p "$work/corpus"
    echo "sanitize: fuzz-$target for ${fuzz_seconds} s"
    # The corpus grows in $work/corpus; the seeds are read, never changed.
    (cd "$work" && "../../bin/fuzz-$target" -max_total_time="$fuzz_seconds" -timeout=10 \
      -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 corpus "../seeds/$seeds" \
      2>fuzz.log) || { tail -50 "$work/fuzz.log"; exit 1; }
    grep -E "stat::number_of_executed_units|cov:" "$work/fuzz.log" | tail -2
  done
fi
echo "sanitize: clean"
