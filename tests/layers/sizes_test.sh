#!/usr/bin/env bash
# cmake/check_sizes.py on a scratch tree: a function of 81 lines in engine/ and a file of 601
# lines in samples/ are reported; a 79-line function whose raw string holds unbalanced
# braces, and a 110-line test function, are not.
# Usage: sizes_test.sh SOURCE_DIR
set -uo pipefail
source_dir=$(cd "$1" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/engine/core" "$tmp/samples/demo" "$tmp/tests/unit"
# function NAME BODY_LINES: a function whose whole length is BODY_LINES + 2.
function_of() {
  echo "int $1() {"
  for ((i = 0; i < $2; ++i)); do echo "    ++x;"; done
  echo "}"
}
{
  echo "int x = 0;"
  function_of too_long 79
  echo 'const char* text() {'
  echo '    return R"({ { { {)";'
  for ((i = 0; i < 76; ++i)); do echo "    ++x;"; done
  echo '}'
} > "$tmp/engine/core/long.cpp"
for ((i = 0; i < 601; ++i)); do echo "// line $i"; done > "$tmp/samples/demo/big.cpp"
function_of fine_test 108 > "$tmp/tests/unit/test.cpp"
out=$(python3 "$source_dir/cmake/check_sizes.py" --source-dir "$tmp" 2>&1)
status=$?
failures=0
expect() { if ! grep -qF "$1" <<< "$out"; then echo "FAIL: not reported: $1"; failures=$((failures + 1)); fi; }
refuse() { if grep -qF "$1" <<< "$out"; then echo "FAIL: reported: $1"; failures=$((failures + 1)); fi; }
[ "$status" -eq 1 ] || { echo "FAIL: exit $status, not 1"; failures=$((failures + 1)); }
expect "engine/core/long.cpp:2: int too_long() { is 81 lines (at most 80)"
expect "samples/demo/big.cpp: 601 lines (at most 600)"
refuse "text()"
refuse "fine_test"
echo "$out"
[ "$failures" -eq 0 ] && echo "every size violation is reported, and only those"
exit $((failures != 0))
