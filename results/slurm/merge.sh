#!/bin/bash
# Merges the N shard databases of sweep NAME into RESULTS/NAME.sqlite and writes its report to
# RESULTS/NAME-report. Queued by submit.sh to start once every array task has succeeded; also
# runs by hand: results/slurm/merge.sh NAME N [RESULTS_DIR]. Refuses (exit 1, nothing written)
# while a shard is missing or short of trials, naming the shard and the command that reruns it.
#SBATCH --job-name=fingerbench-merge
#SBATCH --cpus-per-task=1
#SBATCH --mem-per-cpu=2G
#SBATCH --time=00:30:00
#SBATCH --open-mode=append
set -euo pipefail

usage="usage: merge.sh NAME N [RESULTS_DIR]"
NAME=${1:?$usage}
N=${2:?$usage}
RESULTS=${3:-results}
FINGERBENCH=${FINGERBENCH:-build/bench/fingerbench}
[[ $N =~ ^[1-9][0-9]*$ ]] || {
  echo "merge.sh: N must be a positive integer, got '$N' ($usage)" >&2
  exit 2
}

shards=()
for K in $(seq 1 "$N"); do shards+=("$RESULTS/$NAME-shards/shard-$K-of-$N.sqlite"); done

# Every shard must hold every trial of its part of the plan (trial i belongs to shard i % N + 1).
python3 - "$N" "${shards[@]}" <<'PY'
import os, sqlite3, sys
n, paths = int(sys.argv[1]), sys.argv[2:]
bad = []
for k, path in enumerate(paths, start=1):
    if not os.path.isfile(path):
        bad.append(f"{path}: missing")
        continue
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    total = int(db.execute("SELECT value FROM meta WHERE key = 'plan_trials'").fetchone()[0])
    have = db.execute("SELECT count(*) FROM trials").fetchone()[0]
    want = len(range(k - 1, total, n))
    if have != want:
        bad.append(f"{path}: {have} of its {want} trials")
for line in bad:
    print(f"merge.sh: shard {line}", file=sys.stderr)
if bad:
    print("merge.sh: rerun those shards (results/slurm/README.md, 'A failed task'), then merge",
          file=sys.stderr)
    sys.exit(1)
PY

rm -f "$RESULTS/$NAME.sqlite.new"
"$FINGERBENCH" merge "$RESULTS/$NAME.sqlite.new" "${shards[@]}"
mv "$RESULTS/$NAME.sqlite.new" "$RESULTS/$NAME.sqlite"
echo "merge.sh: $RESULTS/$NAME.sqlite from $N shards"
# FINGERBENCH_REPORT_ARGS: extra report flags, e.g. "--no-figures"; FINGERBENCH_NO_REPORT=1 skips it.
if [ -z "${FINGERBENCH_NO_REPORT:-}" ]; then
  # shellcheck disable=SC2086
  "$FINGERBENCH" report "$RESULTS/$NAME.sqlite" --out "$RESULTS/$NAME-report" \
    ${FINGERBENCH_REPORT_ARGS:-}
fi
