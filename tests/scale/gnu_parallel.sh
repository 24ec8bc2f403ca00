#!/usr/bin/env bash
# GnuParallel (ctest): the GNU parallel recipe of docs/at-scale.md, run as
# written over a folder of the project's test models plus one deliberately corrupt model.
# Checks: the joblog records exit 0 for every good model and 1 for the bad one; every
# good output is bit-identical to a plain `texel render` with the same options (under the
# validation layer); the bad model left no file.
#   bash tests/scale/gnu_parallel.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(realpath "$1")
source=$(realpath "$2")
work="$build/test_output/scale/gnu_parallel"
rm -rf "$work"
mkdir -p "$work/models" "$work/out" "$work/plain"
cd "$work"
command -v parallel > /dev/null || { echo "GNU parallel is not installed (cmake/install_deps.sh installs it)"; exit 1; }
export PATH="$build/bin:$PATH"
# shellcheck source=tests/scale/models.sh
source "$source/tests/scale/models.sh"
scale_models "$source"

# The recipe, verbatim from docs/at-scale.md.
find models \( -name '*.glb' -o -name '*.gltf' \) | parallel -j2 --joblog render.log \
  'LP_NUM_THREADS=1 texel render {} -o out/{/.}.png --size 512x512 --max-memory 4G' || true

fail=0
# Joblog columns: Seq Host Starttime JobRuntime Send Receive Exitval Signal Command.
while IFS=$'\t' read -r _ _ _ _ _ _ exitval signal command; do
  model=$(sed -E 's/.* render ([^ ]+) -o .*/\1/' <<< "$command")
  name=$(basename "${model%.*}")
  want=0
  [ "$name" = broken ] && want=1
  if [ "$exitval" != "$want" ] || [ "$signal" != 0 ]; then
    echo "FAIL: $model exited $exitval (signal $signal), expected $want"
    fail=1
  fi
done < <(tail -n +2 render.log)
jobs=$(($(wc -l < render.log) - 1))
[ "$jobs" -eq 5 ] || { echo "FAIL: $jobs jobs in the joblog, expected 5"; fail=1; }

for model in models/*.gltf; do
  name=$(basename "${model%.*}")
  if [ "$name" = broken ]; then
    [ ! -e "out/$name.png" ] || { echo "FAIL: the bad model left out/$name.png"; fail=1; }
    continue
  fi
  # The plain render runs under the validation layer (any message fails it).
  LP_NUM_THREADS=1 texel render "$model" -o "plain/$name.png" --size 512x512 --max-memory 4G \
    --validate > /dev/null
  cmp -s "out/$name.png" "plain/$name.png" || { echo "FAIL: out/$name.png differs from a plain render"; fail=1; }
done
[ "$fail" = 0 ] && echo "GnuParallel: 4 good models rendered bit-identically, the bad one exited 1 and left nothing"
exit "$fail"
