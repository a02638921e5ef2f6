#!/bin/bash
# Merges the N shard databases of sweep NAME and writes its report (queued by sweep-array.sh;
# can be run by hand: results/slurm/merge.sh NAME N [RESULTS_DIR]).
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
set -euo pipefail

NAME=${1:?usage: merge.sh NAME N [RESULTS_DIR]}
N=${2:?usage: merge.sh NAME N [RESULTS_DIR]}
RESULTS=${3:-results}
FINGERBENCH=${FINGERBENCH:-build/bench/fingerbench}

shards=()
for K in $(seq 1 "$N"); do shards+=("$RESULTS/$NAME-shards/shard-$K-of-$N.sqlite"); done
rm -f "$RESULTS/$NAME.sqlite.new"
"$FINGERBENCH" merge "$RESULTS/$NAME.sqlite.new" "${shards[@]}"
mv "$RESULTS/$NAME.sqlite.new" "$RESULTS/$NAME.sqlite"
"$FINGERBENCH" report "$RESULTS/$NAME.sqlite" --out "$RESULTS/$NAME-report"
