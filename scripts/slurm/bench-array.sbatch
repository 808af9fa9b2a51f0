#!/usr/bin/env bash
# Slurm job array: one shard of a symgrasp run per array task, then `bench merge` (submit.sh).
#   CONFIG=benchmarks/table2.yaml OUT=/scratch/$USER/table2 sbatch --array=1-8 scripts/slurm/bench-array.sbatch
# Each task runs `bench run --shard K/N` (K = task id, N = the array's size): a deterministic slice
# of the trials, identical whatever the node or thread count; a task that dies can be resubmitted
# alone and continues from its journal (--resume).
#SBATCH --job-name=symgrasp
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=symgrasp-%A_%a.log
set -euo pipefail
: "${CONFIG:?set CONFIG to the experiment config}" "${OUT:?set OUT to a folder every node can write}"
root=${SYMGRASP_ROOT:-$SLURM_SUBMIT_DIR}
k=${SLURM_ARRAY_TASK_ID:?run as a job array (sbatch --array=1-N)}
n=${SLURM_ARRAY_TASK_COUNT:-$(( SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1 ))}
cd "$root"
exec "$root/build/bin/bench" run --config "$CONFIG" --shard "$k/$n" --threads "${SLURM_CPUS_PER_TASK:-0}" \
    --resume --out "$OUT/shard-$k"
