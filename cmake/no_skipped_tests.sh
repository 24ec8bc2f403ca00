#!/usr/bin/env bash
# Fails when the last ctest run skipped any test: a skip is a hidden failure for a clone
# (every model and environment the tests read is in tests/assets). Reads ctest's own log.
#   bash cmake/no_skipped_tests.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
log="${1:-build}/Testing/Temporary/LastTest.log"
[ -f "$log" ] || { echo "no_skipped_tests: $log is absent (run ctest first)" >&2; exit 1; }
skipped=$(grep -E '^\[  SKIPPED \] [A-Za-z]' "$log" | sort -u || true)
if [ -n "$skipped" ]; then
  echo "no_skipped_tests: the last ctest run skipped these:" >&2
  echo "$skipped" >&2
  exit 1
fi
echo "no_skipped_tests: no test skipped ($(grep -c '^Test Passed\.' "$log" || true) passed)"
