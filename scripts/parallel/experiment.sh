#!/usr/bin/env bash
# An experiment sharded with GNU parallel, for labs without Slurm: N shards, J at a time on this
# machine or on the hosts of an --sshloginfile (each with the same build and OUT on a shared
# folder), then the report. The joblog makes a rerun resume: finished shards are skipped, failed
# or killed ones run again.
#   scripts/parallel/experiment.sh EXP OUT N [J] [SSHLOGINFILE] [BIN]
set -euo pipefail
[[ $# -ge 3 ]] || { echo "usage: scripts/parallel/experiment.sh EXP OUT N [J] [SSHLOGINFILE] [BIN]" >&2; exit 2; }
exp=$1 out=$2 shards=$3 jobs=${4:-$(nproc)} hosts=${5:-} bin=${6:-build/bin}
[[ $shards =~ ^[1-9][0-9]*$ ]] || { echo "experiment.sh: N must be a positive integer, got '$shards'" >&2; exit 2; }
mkdir -p "$out"
remote=()
[[ -n $hosts ]] && remote=(--sshloginfile "$hosts" --workdir "$PWD")
parallel --will-cite --joblog "$out/parallel.joblog" --resume-failed -j "$jobs" "${remote[@]}" \
  "$bin/imaginav-experiment" -e "$exp" --out "$out" --shard {}/"$shards" --jobs 1 \
  ::: $(seq 0 $((shards - 1)))
exec "$bin/imaginav-experiment" -e "$exp" --out "$out" --report-only
