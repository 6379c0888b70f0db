#!/usr/bin/env bash
# One shard of a helinav Monte Carlo batch per Slurm array task (docs/cluster.md).
#
# The shard is the array task: `helinav montecarlo --shard auto` takes K from
# SLURM_ARRAY_TASK_ID (minus SLURM_ARRAY_TASK_MIN, so --array=0-3 works too) and N from
# SLURM_ARRAY_TASK_COUNT; the array must be contiguous. Every task writes
# $OUT/shard-K-of-N.json; a dependent job merges them:
#
#   export HELINAV=$PWD/target/release/helinav SCENARIO=$PWD/scenarios/curve.toml RUNS=50 \
#          OUT=$PWD/runs/sweep MC_ARGS="--sensor ideal --set disturbance.scale=0,1,2,4"
#   jid=$(sbatch --parsable --array=1-4 cluster/slurm/montecarlo.sbatch)
#   sbatch --dependency=afterok:$jid --kill-on-invalid-dep=yes \
#          --wrap "$HELINAV merge $OUT --json > $OUT/summary.json"
#
# Variables (exported to the job by sbatch's default --export=ALL):
#   HELINAV   the helinav binary (default: helinav on PATH)
#   SCENARIO  the scenario file (required; a path the compute nodes see)
#   RUNS      seeds per grid point (required)
#   OUT       the shared folder of the partial results (required)
#   MC_ARGS   further montecarlo flags, split at spaces (--sensor, --controller, --set ...)
#SBATCH --job-name=helinav-mc
#SBATCH --cpus-per-task=1
#SBATCH --output=helinav-mc-%A_%a.out
set -euo pipefail
: "${SCENARIO:?SCENARIO: the scenario file}"
: "${RUNS:?RUNS: seeds per grid point}"
: "${OUT:?OUT: the shared output folder}"
HELINAV="${HELINAV:-helinav}"
read -r -a extra <<<"${MC_ARGS:-}"
# One rayon thread per CPU Slurm gave the task.
export RAYON_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}"
exec "$HELINAV" montecarlo "$SCENARIO" --runs "$RUNS" "${extra[@]}" --shard auto --out "$OUT"
