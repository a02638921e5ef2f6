#!/bin/bash
# Submits a sweep as a Slurm job array of N shards plus the merge that waits for all of them.
#
#   results/slurm/submit.sh [--cpus C] [--tasks SPEC] SWEEP.yaml N [RESULTS_DIR] [-- SBATCH_ARGS...]
#
# Run it from the checkout (the jobs run in this directory, as sbatch does). It creates the log
# folder RESULTS_DIR/NAME-logs before submitting (Slurm opens a job's log before its script runs),
# submits tasks SPEC (default 1-N) of sweep-array.sh with --cpus-per-task=C (default 2) and then
# merge.sh with --dependency=afterok on that array. --tasks 3 reruns shard 3 alone and queues a
# new merge after it (the recovery of a failed task). SBATCH_ARGS go to both sbatch calls
# (e.g. --partition=short --account=me). Prints the two job ids.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
usage="usage: submit.sh [--cpus C] [--tasks SPEC] SWEEP.yaml N [RESULTS_DIR] [-- SBATCH_ARGS...]"
fail() {
  echo "submit.sh: $*" >&2
  exit 2
}

cpus=2
tasks=
positional=()
while [ $# -gt 0 ]; do
  case $1 in
    --cpus) cpus=${2:?$usage}; shift 2 ;;
    --tasks) tasks=${2:?$usage}; shift 2 ;;
    --) shift; break ;;
    -h | --help) echo "$usage"; exit 0 ;;
    -*) fail "unknown option '$1' ($usage)" ;;
    *) positional+=("$1"); shift ;;
  esac
done
extra=("$@")
[ ${#positional[@]} -ge 2 ] && [ ${#positional[@]} -le 3 ] || fail "$usage"
sweep=${positional[0]}
n=${positional[1]}
results=${positional[2]:-results}
[ -f "$sweep" ] || fail "no sweep file '$sweep' (relative to $(pwd))"
[[ $n =~ ^[1-9][0-9]*$ ]] || fail "N must be a positive integer, got '$n'"
[[ $cpus =~ ^[1-9][0-9]*$ ]] || fail "--cpus must be a positive integer, got '$cpus'"
tasks=${tasks:-1-$n}

# Every index of the --array SPEC (a,b-c,d-e:step, optional %limit) must be a shard 1..N.
spec=${tasks%%\%*}
for part in ${spec//,/ }; do
  [[ $part =~ ^([0-9]+)(-([0-9]+)(:([1-9][0-9]*))?)?$ ]] ||
    fail "--tasks '$tasks': '$part' is not an index, a range a-b or a-b:step"
  first=${BASH_REMATCH[1]} last=${BASH_REMATCH[3]:-${BASH_REMATCH[1]}}
  ((first >= 1 && last <= n && first <= last)) ||
    fail "--tasks '$tasks': '$part' reaches outside the shards 1..$n"
done

name=$(basename "$sweep" .yaml)
logs="$results/$name-logs"
mkdir -p "$logs" "$results/$name-shards"

array=$(sbatch --parsable --array="$tasks" --cpus-per-task="$cpus" --open-mode=append \
  --output="$logs/%x-%A_%a.out" "${extra[@]}" "$here/sweep-array.sh" "$sweep" "$n" "$results")
array=${array%%;*}
merge=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --open-mode=append --output="$logs/%x-%j.out" "${extra[@]}" \
  "$here/merge.sh" "$name" "$n" "$results")
merge=${merge%%;*}
echo "submit.sh: array job $array (shards $tasks of $n, $cpus CPUs each), merge job $merge" \
  "after it; logs in $logs"
echo "$array $merge"
