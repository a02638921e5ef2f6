#!/bin/bash
# A sweep spread over a Slurm job array: task K of N runs the deterministic shard K/N into its own
# database; a dependent job merges them and writes the report.
#
#   sbatch --array=1-8 results/slurm/sweep-array.sh sweeps/policies-friction.yaml
#   (prints "Submitted batch job 1234"; then, or let the script submit it itself, see below)
#
# Every task runs with --resume, so a task that was preempted or timed out continues where it
# stopped when it is requeued or resubmitted (`sbatch --array=3 ...` for task 3 alone).
#SBATCH --job-name=fingerbench-sweep
#SBATCH --cpus-per-task=4
#SBATCH --mem-per-cpu=1G
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --output=results/slurm/logs/%x-%A_%a.out
set -euo pipefail

SWEEP=${1:?usage: sbatch --array=1-N sweep-array.sh SWEEP.yaml [RESULTS_DIR]}
RESULTS=${2:-results}
FINGERBENCH=${FINGERBENCH:-build/bench/fingerbench}
NAME=$(basename "$SWEEP" .yaml)
K=${SLURM_ARRAY_TASK_ID:?run through sbatch --array}
N=${SLURM_ARRAY_TASK_COUNT:?run through sbatch --array}
mkdir -p "$RESULTS/$NAME-shards" results/slurm/logs

# FINGERBENCH_SWEEP_ARGS: extra flags, e.g. "--set sensor.noise_std_kpa=0.5" or "--fake-trials".
# shellcheck disable=SC2086
"$FINGERBENCH" sweep "$SWEEP" --jobs "${SLURM_CPUS_PER_TASK:-1}" --shard "$K/$N" --resume \
  --out "$RESULTS/$NAME-shards/shard-$K-of-$N.sqlite" ${FINGERBENCH_SWEEP_ARGS:-}

# The first task queues the merge, to start once every task of the array has succeeded.
if [ "$K" = "${SLURM_ARRAY_TASK_MIN:-1}" ] && [ -z "${FINGERBENCH_NO_MERGE:-}" ]; then
  sbatch --dependency="afterok:${SLURM_ARRAY_JOB_ID}" --job-name=fingerbench-merge \
    --output="results/slurm/logs/fingerbench-merge-${SLURM_ARRAY_JOB_ID}.out" \
    "$(dirname "$0")/merge.sh" "$NAME" "$N" "$RESULTS"
fi
