#!/usr/bin/env bash
# Submits a sharded run to Slurm and a merge job that runs when every shard succeeded.
# Usage: scripts/slurm/submit.sh CONFIG OUT SHARDS   e.g. scripts/slurm/submit.sh benchmarks/table2.yaml /scratch/t2 8
# Build first (scripts/build) on a node image that has the project's Debian packages.
set -euo pipefail
config=$1 out=$2 shards=$3
root=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$out"
job=$(CONFIG=$config OUT=$out SYMGRASP_ROOT=$root sbatch --parsable --export=ALL --array=1-"$shards" \
      "$root/scripts/slurm/bench-array.sbatch")
sbatch --dependency=afterok:"$job" --job-name=symgrasp-merge --output="$out/merge.log" \
       --wrap "cd '$root' && build/bin/bench merge $(for k in $(seq 1 "$shards"); do printf '%s ' "$out/shard-$k"; done) --out '$out/merged'"
echo "submitted array $job ($shards shards) and its merge; results in $out/merged"
