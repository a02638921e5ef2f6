#!/bin/bash
# The Slurm test: results/slurm/{submit,sweep-array,merge}.sh on a real single-node cluster.
#
#   tests/slurm/run.sh --fingerbench BIN --sweep SWEEP.yaml [--timeout SECONDS] [--keep]
#
# As root, starts munged (own key and socket), slurmctld and slurmd (own state, spool, log and pid
# files; proctrack/linuxproc, no cgroups, one node with 2 CPUs) on localhost from a configuration
# generated in a temporary folder, then:
#   1. submit.sh refuses task indices outside the shards, before submitting anything;
#   2. a 4-shard array (1 CPU per task) whose shard 3 fails: its log says why, the merge queued
#      after the array is cancelled, and merge.sh by hand refuses, naming the missing shard;
#   3. the documented recovery, submit.sh --tasks 3, reruns shard 3 and merges;
#   4. the merged export equals an unsharded sweep's, apart from wall times and experiment ids;
#   5. a task index outside 1..N submitted by hand fails with the reason in its log;
#   6. a shard resubmitted with nothing left to run (resumed) leaves the merge unchanged;
#   7. a requeued task appends to its log: both attempts are in it.
# Every daemon it started is stopped on exit, also on failure. Exit 77 (skip) with the reason
# when not root or a package is missing.
set -euo pipefail

src=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
fingerbench=
sweep=
timeout=400
keep=
while [ $# -gt 0 ]; do
  case $1 in
    --fingerbench) fingerbench=$(realpath "$2"); shift 2 ;;
    --sweep) sweep=$(realpath "$2"); shift 2 ;;
    --timeout) timeout=$2; shift 2 ;;
    --keep) keep=1; shift ;;
    *) echo "run.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[ -x "$fingerbench" ] && [ -f "$sweep" ] || {
  echo "usage: run.sh --fingerbench BIN --sweep SWEEP.yaml [--timeout S] [--keep]" >&2
  exit 2
}

skip() {
  echo "SKIP: $*"
  exit 77
}
[ "$(id -u)" -eq 0 ] || skip "the Slurm test must run as root (slurmd starts jobs as their user)"
for cmd in munged mungekey munge slurmctld slurmd sbatch squeue scontrol sinfo scancel python3; do
  command -v "$cmd" >/dev/null ||
    skip "'$cmd' not found: scripts/install-deps.sh installs slurm-wlm, slurm-client and munge"
done

T=$(mktemp -d /tmp/fingerbench-slurm.XXXXXX)
chmod 700 "$T"
mkdir -p "$T"/{munge,state,spool,log,work}
daemons=()
step() { echo "=== $*"; }
fail() {
  echo "FAIL: $*" >&2
  exit 1
}

cleanup() {
  local rc=$?
  set +e
  if [ -n "${SLURM_CONF:-}" ] && [ -S "$T/munge/munge.socket" ]; then
    scancel --quiet --full -u root 2>/dev/null
    for _ in $(seq 20); do [ -z "$(squeue -h 2>/dev/null)" ] && break; sleep 0.5; done
  fi
  for ((i = ${#daemons[@]} - 1; i >= 0; i--)); do kill "${daemons[i]}" 2>/dev/null; done
  for pid in "${daemons[@]}"; do
    for _ in $(seq 20); do kill -0 "$pid" 2>/dev/null || break; sleep 0.25; done
    kill -9 "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 77 ]; then
    for f in "$T"/log/*.log "$T"/munge/munged.log "$T"/work/results/*-logs/*; do
      [ -f "$f" ] && { echo "--- $f (last lines)"; tail -n 25 "$f"; }
    done
  fi
  if [ -n "$keep" ]; then echo "kept $T"; else rm -rf "$T"; fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# Waits up to $1 seconds for the command after it to succeed.
wait_for() {
  local limit=$1
  shift
  local deadline=$((SECONDS + limit))
  until "$@"; do
    ((SECONDS < deadline)) || return 1
    sleep 0.5
  done
}

step "munged on $T/munge/munge.socket"
mungekey --create --keyfile="$T/munge/munge.key"
munged --foreground --force --socket="$T/munge/munge.socket" --key-file="$T/munge/munge.key" \
  --pid-file="$T/munge/munged.pid" --log-file="$T/munge/munged.log" \
  --seed-file="$T/munge/munged.seed" 2>>"$T/munge/munged.stderr" &
daemons+=($!)
wait_for 20 test -S "$T/munge/munge.socket" || fail "munged did not create its socket"
munge -n -S "$T/munge/munge.socket" >/dev/null || fail "munge cannot encode a credential"

read -r ctld_port slurmd_port < <(python3 -c '
import socket
ss = [socket.socket() for _ in range(2)]
for s in ss: s.bind(("127.0.0.1", 0))
print(*(s.getsockname()[1] for s in ss))')
host=$(hostname -s)
export SLURM_CONF="$T/slurm.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=fbtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
# A requeued job waits one credential lifetime before it runs again (120 s by default).
AuthInfo=socket=$T/munge/munge.socket,cred_expire=10
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool/slurmd-%n
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd-%n.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
MinJobAge=600
KillWait=5
NodeName=fbnode NodeHostname=$host NodeAddr=127.0.0.1 CPUs=2 RealMemory=2048 State=UNKNOWN
PartitionName=fbtest Nodes=fbnode Default=YES MaxTime=INFINITE State=UP
EOF

step "slurmctld (port $ctld_port) and slurmd (port $slurmd_port)"
slurmctld -D -f "$SLURM_CONF" 2>>"$T/log/slurmctld.stderr" &
daemons+=($!)
slurmd -D -N fbnode -f "$SLURM_CONF" 2>>"$T/log/slurmd.stderr" &
daemons+=($!)
node_idle() { [ "$(sinfo -h -n fbnode -o %T 2>/dev/null)" = idle ]; }
wait_for 60 node_idle || fail "node fbnode did not become idle: $(sinfo -h -o '%T %E' 2>&1)"

job_state() { scontrol show job -o "$1" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort -u; }
# Waits until every task of job $1 has ended; prints the states.
finished() {
  local states
  states=$(job_state "$1")
  [ -n "$states" ] && ! grep -qE 'PENDING|RUNNING|CONFIGURING|COMPLETING|REQUEUED' <<<"$states"
}
wait_job() {
  wait_for "$timeout" finished "$1" || fail "job $1 did not finish in $timeout s: $(job_state "$1")"
  job_state "$1"
}

cd "$T/work"
export FINGERBENCH="$fingerbench" FINGERBENCH_REPORT_ARGS="--no-plots"
name=$(basename "$sweep" .yaml)
submit="$src/results/slurm/submit.sh"

step "1. submit.sh refuses shard indices outside 1..4"
for spec in 0-3 1-8:2 5; do
  if out=$("$submit" --tasks "$spec" "$sweep" 4 results 2>&1); then
    fail "submit.sh accepted --tasks $spec of 4"
  fi
  grep -q "outside the shards 1..4" <<<"$out" || fail "--tasks $spec: unclear refusal: $out"
done
[ -z "$(squeue -h)" ] || fail "a refused submission queued a job"

step "2. a 4-shard array whose shard 3 fails: the merge is cancelled, merge.sh refuses"
# A directory where shard 3's database belongs: that task fails, the others succeed.
mkdir -p "results/$name-shards/shard-3-of-4.sqlite"
read -r array merge < <("$submit" --cpus 1 "$sweep" 4 results | tail -n 1)
wait_job "$array" >/dev/null
for k in 1 2 3 4; do
  want=COMPLETED
  [ "$k" = 3 ] && want=FAILED
  [ "$(job_state "${array}_$k")" = "$want" ] || fail "task $k: $(job_state "${array}_$k")"
  grep -q "shard $k/4" "results/$name-logs/fingerbench-sweep-${array}_$k.out" ||
    fail "no log of shard $k in results/$name-logs"
done
grep -q "shard-3-of-4.sqlite: is a folder" "results/$name-logs/fingerbench-sweep-${array}_3.out" ||
  fail "the failed task's log does not say why"
[ "$(wait_job "$merge")" = CANCELLED ] || fail "merge after a failed task: $(job_state "$merge")"
rmdir "results/$name-shards/shard-3-of-4.sqlite"
if out=$("$src/results/slurm/merge.sh" "$name" 4 results 2>&1); then
  fail "merge.sh merged without shard 3"
fi
grep -q "shard results/$name-shards/shard-3-of-4.sqlite: missing" <<<"$out" ||
  fail "merge.sh without shard 3: $out"
[ ! -e "results/$name.sqlite" ] || fail "a refused merge wrote results/$name.sqlite"

step "3. recovery: submit.sh --tasks 3 reruns shard 3 alone and merges"
read -r array3 merge3 < <("$submit" --cpus 1 --tasks 3 "$sweep" 4 results | tail -n 1)
[ "$(wait_job "$array3")" = COMPLETED ] || fail "shard 3 rerun: $(job_state "$array3")"
[ "$(wait_job "$merge3")" = COMPLETED ] || fail "merge after the rerun: $(job_state "$merge3")"
[ -f "results/$name-report/report.md" ] || fail "the merge wrote no report"

step "4. merged export equals the unsharded sweep's"
"$fingerbench" sweep "$sweep" --jobs 2 --out whole.sqlite 2>/dev/null
"$fingerbench" export whole.sqlite --csv whole.csv
"$fingerbench" export "results/$name.sqlite" --csv merged.csv
compare_exports() {
  python3 - "$1" "$2" <<'PY'
import csv, sys
def rows(path):
    with open(path, newline="") as f:
        r = list(csv.DictReader(f))
    # Wall times and the experiment a trial was run in differ between runs by design.
    keep = [c for c in r[0] if "wall" not in c and c != "experiment_id"]
    return keep, sorted((tuple(row[c] for c in keep) for row in r))
(ca, a), (cb, b) = rows(sys.argv[1]), rows(sys.argv[2])
if ca != cb: sys.exit(f"columns differ: {ca} vs {cb}")
if a != b:
    diff = [(x, y) for x, y in zip(a, b) if x != y][:1]
    sys.exit(f"{len(a)} vs {len(b)} rows; first difference: {diff}")
print(f"{len(a)} trials x {len(ca)} columns identical")
PY
}
compare_exports whole.csv merged.csv
[ "$(python3 -c 'import csv,sys; print(len(list(csv.DictReader(open(sys.argv[1])))))' merged.csv)" \
  = 8 ] || fail "the merged database does not hold the sweep's 8 trials"

step "5. a task index outside 1..N fails, saying why"
bad=$(sbatch --parsable --array=5 --cpus-per-task=1 --output="$T/work/bad-%a.out" \
  "$src/results/slurm/sweep-array.sh" "$sweep" 4 results)
[ "$(wait_job "$bad")" = FAILED ] || fail "task 5 of 4 did not fail: $(job_state "$bad")"
grep -q "array task 5 is not a shard of 1..4" bad-5.out || fail "task 5 of 4: $(cat bad-5.out)"

step "6. a shard resubmitted when nothing is left to run changes nothing"
read -r array3 merge3 < <("$submit" --cpus 1 --tasks 2 "$sweep" 4 results | tail -n 1)
[ "$(wait_job "$array3")" = COMPLETED ] || fail "shard 2 rerun: $(job_state "$array3")"
[ "$(wait_job "$merge3")" = COMPLETED ] || fail "second merge: $(job_state "$merge3")"
"$fingerbench" export "results/$name.sqlite" --csv remerged.csv
compare_exports merged.csv remerged.csv

step "7. a requeued task keeps its first attempt's log"
scontrol requeue "${array}_2"
log="results/$name-logs/fingerbench-sweep-${array}_2.out"
wait_for "$timeout" grep -q "attempt 2," "$log" || fail "the requeued task did not start again"
[ "$(wait_job "${array}_2")" = COMPLETED ] || fail "requeued task: $(job_state "${array}_2")"
grep -q "attempt 1," "$log" || fail "the requeued task's log lost its first attempt: $(cat "$log")"

echo "PASS: 4-shard array, merge, recovery and requeue on a real slurmd"
