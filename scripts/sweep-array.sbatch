#!/bin/bash
# One shard of an omnipitch sweep per task of a Slurm job array (docs/sweeps.md, "Sweeps on a
# cluster"):
#
#   sbatch --array=0-15 scripts/sweep-array.sbatch OUT SWEEP-ARGUMENTS...
#
# Task I of an array of N runs `omnipitch sweep SWEEP-ARGUMENTS --shard I/N --resume
# --out OUT/shardI`: the shard count is the array's (SLURM_ARRAY_TASK_COUNT), and a task
# run again (requeued, or the array resubmitted after a time limit) keeps the points it
# finished. Submit from the repository root, or give sbatch --chdir=<the root>.
#SBATCH --job-name=omnipitch-sweep
#SBATCH --cpus-per-task=2
set -euo pipefail
if [ -z "${SLURM_ARRAY_TASK_ID-}" ]; then
  echo "sweep-array.sbatch: not a task of a job array; submit it with sbatch --array=0-(N-1)" >&2
  exit 2
fi
out=$1
shift
exec build/bin/omnipitch sweep "$@" --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
  --resume --out "$out/shard$SLURM_ARRAY_TASK_ID"
