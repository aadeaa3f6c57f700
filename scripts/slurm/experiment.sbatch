#!/usr/bin/env bash
#SBATCH --job-name=imaginav-shard
#SBATCH --cpus-per-task=1
# One shard of an experiment per array task; SLURM_ARRAY_TASK_ID becomes --shard K/N:
#   sbatch --array=0-$((N - 1)) scripts/slurm/experiment.sbatch EXP OUT N [BIN]
# Every node runs the same build (BIN, default build/bin, relative to the submit folder) and
# writes into OUT on a folder that all nodes share. make experiment-slurm submits this array and
# the report job (report.sbatch) after it.
set -euo pipefail
exp=$1 out=$2 shards=$3 bin=${4:-build/bin}
exec "$bin/imaginav-experiment" -e "$exp" --out "$out" --shard "${SLURM_ARRAY_TASK_ID:?not an array task}/$shards" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}"
