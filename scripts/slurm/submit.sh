#!/usr/bin/env bash
# Submits an experiment to Slurm as an array of N shards and a report job that runs after all of
# them succeeded (--dependency=afterok), and prints both job ids. Used by make experiment-slurm.
#   scripts/slurm/submit.sh EXP OUT N [PARTITION] [BIN]
# Logs go to OUT/slurm-logs/. The line printed last is "array=ID report=ID".
set -euo pipefail
[[ $# -ge 3 ]] || { echo "usage: scripts/slurm/submit.sh EXP OUT N [PARTITION] [BIN]" >&2; exit 2; }
exp=$1 out=$2 shards=$3 partition=${4:-} bin=${5:-build/bin}
[[ $shards =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: N must be a positive integer, got '$shards'" >&2; exit 2; }
[[ -f $exp ]] || { echo "submit.sh: no experiment file $exp" >&2; exit 2; }
[[ -x $bin/imaginav-experiment ]] || { echo "submit.sh: no $bin/imaginav-experiment (make build)" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out/slurm-logs"
opts=()
[[ -n $partition ]] && opts+=(--partition="$partition")
array=$(sbatch --parsable "${opts[@]}" --array=0-$((shards - 1)) --output="$out/slurm-logs/shard-%A_%a.out" \
  "$here/experiment.sbatch" "$exp" "$out" "$shards" "$bin")
array=${array%%;*}
report=$(sbatch --parsable "${opts[@]}" --dependency=afterok:"$array" --output="$out/slurm-logs/report-%j.out" \
  "$here/report.sbatch" "$exp" "$out" "$bin")
report=${report%%;*}
echo "submitted $exp as $shards shards: array job $array, report job $report (after all shards succeed)"
echo "array=$array report=$report"
