#!/usr/bin/env bash
# Slurm (ctest): the Slurm array-job recipe of docs/at-scale.md on a
# one-node cluster this script starts on localhost (munged, slurmctld and slurmd with a
# minimal slurm.conf in the build folder) and stops again. Submitted with `sbatch --wait`
# over the GNU parallel test's models (four good, one corrupt); each task's state and exit
# code are read back with scontrol (sacct needs slurmdbd and a database, which a one-node
# test does not start), and each good output must be bit-identical to a plain
# `texel render` (under the validation layer).
# Daemons that cannot run here make it skip (exit 77) only when CI is unset.
#   bash tests/scale/slurm.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(realpath "$1")
source=$(realpath "$2")
work="$build/test_output/scale/slurm"
skip() {
  echo "Slurm: $1"
  if [ -n "${CI:-}" ]; then exit 1; fi
  exit 77
}
for tool in munged slurmctld slurmd sbatch scontrol; do
  command -v "$tool" > /dev/null || skip "$tool is not installed (cmake/install_deps.sh installs slurm-wlm and munge)"
done
[ "$(id -u)" = 0 ] || skip "the one-node cluster needs root (daemons as root on localhost)"

pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2> /dev/null || true; done
}
trap cleanup EXIT
rm -rf "$work"
mkdir -p "$work"/{models,out,plain,state,spool,munge}
cd "$work"
export PATH="$build/bin:$PATH"

# munge: a key of our own and a socket in the build folder.
dd if=/dev/urandom of=munge/munge.key bs=1024 count=1 status=none
chmod 0400 munge/munge.key
chmod 0711 munge
munged --force --key-file="$work/munge/munge.key" --socket="$work/munge/socket" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" \
  --seed-file="$work/munge/seed" --foreground > munge/munged.out 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S munge/socket ] && break; sleep 0.1; done
[ -S munge/socket ] || skip "munged did not start: $(tail -3 munge/munged.log 2> /dev/null)"

node=$(hostname -s)
cat > slurm.conf << CONF
ClusterName=texel-test
SlurmctldHost=$node
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/socket
CredType=cred/munge
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/filetxt
JobCompLoc=$work/jobcomp.txt
AccountingStorageType=accounting_storage/none
MinJobAge=600
NodeName=$node CPUs=$(nproc) RealMemory=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024)) State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld -D -i -f "$SLURM_CONF" > slurmctld.out 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" > slurmd.out 2>&1 &
pids+=($!)
ready=
for _ in $(seq 100); do
  if scontrol show node "$node" 2> /dev/null | grep -qE 'State=(IDLE|MIXED)'; then ready=1; break; fi
  sleep 0.2
done
[ -n "$ready" ] || skip "the node did not come up: $(tail -3 slurmctld.log slurmd.log 2> /dev/null | tr '\n' ' ')"

# shellcheck source=tests/scale/models.sh
source "$source/tests/scale/models.sh"
scale_models "$source"

# The recipe, verbatim from docs/at-scale.md (between the markers there), with .gltf models.
sed -n '/^#!\/bin\/bash$/,/^```$/p' "$source/docs/at-scale.md" | sed '/^```$/d' | sed 's/\*\.glb/*.gltf/' > render.sbatch
grep -q 'SLURM_ARRAY_TASK_ID' render.sbatch || { echo "FAIL: the Slurm recipe in docs/at-scale.md was not found"; exit 1; }
files=(models/*.gltf)
job=$(sbatch --parsable --wait --array=0-$((${#files[@]} - 1)) -o "slurm-%A_%a.out" render.sbatch) || true
job=${job%%;*}
[ -n "$job" ] || { echo "FAIL: sbatch gave no job id"; exit 1; }

fail=0
for i in "${!files[@]}"; do
  name=$(basename "${files[$i]%.*}")
  info=$(scontrol show job "${job}_$i" 2> /dev/null || true)
  state=$(grep -oE 'JobState=[A-Z_]+' <<< "$info" | cut -d= -f2)
  code=$(grep -oE ' ExitCode=[0-9]+:[0-9]+' <<< "$info" | cut -d= -f2)
  want_state=COMPLETED want_code=0:0
  [ "$name" = broken ] && want_state=FAILED want_code=1:0
  if [ "$state" != "$want_state" ] || [ "$code" != "$want_code" ]; then
    echo "FAIL: task $i ($name): $state $code, expected $want_state $want_code"
    fail=1
  fi
  if [ "$name" = broken ]; then
    [ ! -e "out/$name.png" ] || { echo "FAIL: the bad model left out/$name.png"; fail=1; }
    continue
  fi
  texel render "${files[$i]}" -o "plain/$name.png" --max-memory 5G --validate > /dev/null
  cmp -s "out/$name.png" "plain/$name.png" || { echo "FAIL: out/$name.png differs from a plain render"; fail=1; }
done
[ "$fail" = 0 ] && echo "Slurm: array job $job, ${#files[@]} tasks: 4 COMPLETED 0:0 and bit-identical, the bad one FAILED 1:0 and left nothing"
exit "$fail"
