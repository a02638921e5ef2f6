#!/bin/bash
# One task of a sweep spread over a Slurm job array: task K of N runs the deterministic shard K/N
# into RESULTS/NAME-shards/shard-K-of-N.sqlite. Submit through results/slurm/submit.sh, which
# creates the log folder, passes N and queues the merge (results/slurm/README.md); by hand:
#
#   sbatch --array=1-8 results/slurm/sweep-array.sh sweeps/policies-friction.yaml 8
#
# N is an argument, never SLURM_ARRAY_TASK_COUNT, so `sbatch --array=3 ... SWEEP 8` reruns shard 3
# of 8 alone; a task index outside 1..N is refused. Every task runs with --resume: a task that
# was preempted, requeued or resubmitted continues where it stopped.
#SBATCH --job-name=fingerbench-sweep
#SBATCH --cpus-per-task=2
#SBATCH --mem-per-cpu=1G
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=results/slurm/logs/%x-%A_%a.out
set -euo pipefail

usage="usage: sbatch --array=1-N sweep-array.sh SWEEP.yaml N [RESULTS_DIR]"
SWEEP=${1:?$usage}
N=${2:?$usage}
RESULTS=${3:-results}
FINGERBENCH=${FINGERBENCH:-build/bench/fingerbench}
NAME=$(basename "$SWEEP" .yaml)
K=${SLURM_ARRAY_TASK_ID:?run through sbatch --array (task K of N runs shard K/N)}

fail() {
  echo "sweep-array.sh: $*" >&2
  exit 2
}
[[ $N =~ ^[1-9][0-9]*$ ]] || fail "N must be a positive integer, got '$N' ($usage)"
[[ $K =~ ^[0-9]+$ ]] && ((K >= 1 && K <= N)) ||
  fail "array task $K is not a shard of 1..$N: submit --array with indices in 1-$N" \
    "(e.g. --array=1-$N, or --array=3 to rerun shard 3)"

echo "sweep-array.sh: shard $K/$N of $SWEEP on $(hostname), job ${SLURM_ARRAY_JOB_ID:-?}_$K," \
  "attempt $((${SLURM_RESTART_COUNT:-0} + 1)), $(date -u +%FT%TZ)"
mkdir -p "$RESULTS/$NAME-shards"
# FINGERBENCH_SWEEP_ARGS: extra flags, e.g. "--set sensor.noise_std_kpa=0.5" or "--fake-trials".
# shellcheck disable=SC2086
"$FINGERBENCH" sweep "$SWEEP" --jobs "${SLURM_CPUS_PER_TASK:-1}" --shard "$K/$N" --resume \
  --out "$RESULTS/$NAME-shards/shard-$K-of-$N.sqlite" ${FINGERBENCH_SWEEP_ARGS:-}
