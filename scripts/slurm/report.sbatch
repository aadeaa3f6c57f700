#!/usr/bin/env bash
#SBATCH --job-name=imaginav-report
#SBATCH --cpus-per-task=1
# The results of a sharded experiment once its shards have finished (exit 3: some missing):
#   sbatch --dependency=afterok:ARRAY_JOB scripts/slurm/report.sbatch EXP OUT [BIN]
set -euo pipefail
exp=$1 out=$2 bin=${3:-build/bin}
exec "$bin/imaginav-experiment" -e "$exp" --out "$out" --report-only
