#!/usr/bin/env bash
# Fails (exit 1) when a C++ file of the tree (tracked or new, not ignored) differs from what clang-format makes of it with
# the committed .clang-format, and names the files. `bash cmake/check_format.sh --fix`
# formats them instead. Run by .ci/run before the build.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

if ! command -v clang-format >/dev/null; then
  echo "check_format: clang-format is not installed (cmake/install_deps.sh installs it)" >&2
  exit 1
fi
mapfile -t files < <(git ls-files --cached --others --exclude-standard '*.cpp' '*.hpp')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  if ! clang-format --dry-run --Werror "$f" >/dev/null 2>&1; then
    bad+=("$f")
  fi
done
if [ "${#bad[@]}" -ne 0 ]; then
  echo "check_format: ${#bad[@]} file(s) are not clang-formatted (bash cmake/check_format.sh --fix):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files clang-formatted"
