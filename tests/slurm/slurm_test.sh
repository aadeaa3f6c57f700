#!/usr/bin/env bash
# The sharded runner on a real single-node Slurm (scripts/slurm/localhost.sh) and with GNU
# parallel, on experiments/quick.yaml:
#   1. a 4-shard array plus the report job equals an unsharded run (wall-clock columns aside);
#   2. one shard's task cancelled mid-run (scancel) leaves the report incomplete (exit 3), and
#      resubmitting that shard gives the same result again;
#   3. the GNU parallel recipe with 3 shards equals it too.
# Starts the daemons and stops them at the end. Run from the repository root after make build:
#   tests/slurm/slurm_test.sh [BIN]     (make test-slurm)
set -uo pipefail
cd "$(dirname "$0")/../.." || exit 1
BIN=${1:-build/bin}
EXP=experiments/quick.yaml
export IMAGINAV_SLURM_DIR=${IMAGINAV_SLURM_DIR:-/tmp/imaginav-slurm-test}
tmp=$(mktemp -d /tmp/imaginav-slurm-test.XXXXXX)
passed=0 failed=0
cleanup() { scripts/slurm/localhost.sh stop >/dev/null; [[ -n ${KEEP:-} ]] || rm -rf "$tmp"; }
trap cleanup EXIT
check() {  # name, command...
  local name=$1
  shift
  if "$@"; then
    echo "slurm test: $name: ok"
    passed=$((passed + 1))
  else
    echo "slurm test: $name: FAILED" >&2
    failed=$((failed + 1))
  fi
}
gone() {  # waits until job $1 (or array task) has left the queue, at most $2 s
  for _ in $(seq $(($2 * 2))); do
    [[ -z $(squeue -h -j "$1" 2>/dev/null) ]] && return 0
    sleep 0.5
  done
  return 1
}
same() { "$BIN/imaginav-compare" "$tmp/single" "$1" >"$tmp/compare.txt" || { cat "$tmp/compare.txt" >&2; return 1; }; }

scripts/slurm/localhost.sh start || exit 1
eval "$(scripts/slurm/localhost.sh env)"

"$BIN/imaginav-experiment" -e "$EXP" --out "$tmp/single" --jobs 2 2>/dev/null || exit 1

# 1. the array and the report job.
line=$(scripts/slurm/submit.sh "$EXP" "$tmp/array" 4 "" "$BIN" | tail -1)
array="" report=""
eval "$line"  # array=ID report=ID
gone "$report" 300
check "4-shard array + report job equals the unsharded run" same "$tmp/array"
check "each shard ran its share only" test "$(grep -l 'episodes to run' "$tmp"/array/slurm-logs/shard-*.out | wc -l)" -eq 4

# 2. cancel shard 0 (the costliest: the model agent on the longer path) while it runs.
array=$(sbatch --parsable --array=0-3 --output="$tmp/cut-%a.out" scripts/slurm/experiment.sbatch "$EXP" "$tmp/cut" 4 "$BIN")
array=${array%%;*}
for _ in $(seq 600); do
  [[ $(squeue -h -j "${array}_0" -o %T 2>/dev/null) == RUNNING ]] && break
  sleep 0.1
done
sleep 1
scancel "${array}_0"
gone "$array" 300
"$BIN/imaginav-experiment" -e "$EXP" --out "$tmp/cut" --report-only 2>"$tmp/report.err"
rc=$?
check "the report after a cancelled shard exits 3 and names what is missing" \
  test "$rc" -eq 3 -a -n "$(grep -o 'missing' "$tmp/report.err")"
sbatch --wait --array=0 --output="$tmp/again-%a.out" scripts/slurm/experiment.sbatch "$EXP" "$tmp/cut" 4 "$BIN" >/dev/null
sbatch --wait --output="$tmp/report-%j.out" scripts/slurm/report.sbatch "$EXP" "$tmp/cut" "$BIN" >/dev/null
check "the resubmitted shard completes the same result" same "$tmp/cut"
check "no temporaries are left behind" test -z "$(find "$tmp/cut" -name '.*.tmp~*')"

# 3. GNU parallel.
scripts/parallel/experiment.sh "$EXP" "$tmp/parallel" 3 2 "" "$BIN" 2>/dev/null
check "3 shards with GNU parallel equal the unsharded run" same "$tmp/parallel"

echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
