#!/bin/sh
# The kernel-CAN checks, run on a kernel with vcan (inside the qemu guest, or directly):
#   guest-test.sh TEST_HW FINGERBENCH IFACE DATA_DIR [READ_WINDOW_MS]
# 1. test_emu's KernelCan tests: hw backend vs the simulator-driven emulator over IFACE, lock-step,
#    ending as sim::run_trial does.
# 2. Two processes in real time: `fingerbench hand-emu --can IFACE` and `fingerbench hw
#    loop-timing --can IFACE` (percentiles and bus load; no fault may end it), then Ctrl-C
#    (SIGINT) to a running host (it must stop cleanly) and to the emulator.
# 3. The paper's policy in real time: `fingerbench hw run` on the task hand-emu planned, against
#    the emulator; its task must end as the simulator's trial of the same scenario does.
# 4. Faults over the kernel stack: a puck falling silent, a bus-off error frame; safe stops with
#    the right reason.
# Every wait is bounded (timeout, bounded polls), so the script always ends. The hosts use a
# READ_WINDOW_MS read window (default 25): the simulator-driven emulator in a tcg guest answers
# a cycle's requests in up to ~15 ms, beyond the 5 ms a real hand needs.
# POSIX sh (busybox). Exit code 0 when every check passed.
test_emu=$1 fb=$2 iface=$3
export FINGERBENCH_DATA_DIR=${4:-$FINGERBENCH_DATA_DIR}
window=${5:-25}
tmp=${TMPDIR:-/tmp}/kernel-can.$$
mkdir -p "$tmp"
set -f  # option lists are expanded unquoted; `[0,-0.003,0]` must not glob
failures=0
starts=0
scenario_args="--scenario paper-sphere --set path.steps=60"
now() { cut -d' ' -f1 /proc/uptime; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }
fail() { echo "KERNEL-CAN FAIL: $*"; failures=$((failures + 1)); }
# Waits (bounded, in 0.2 s polls) until process $1 has ended; false if it is still alive.
wait_gone() {
  i=0
  while kill -0 "$1" 2>/dev/null && [ $i -lt $(($2 * 5)) ]; do
    i=$((i + 1))
    sleep 0.2
  done
  ! kill -0 "$1" 2>/dev/null
}

t0=$(now)
echo "== 1. KernelCan gtest over $iface"
FINGERBENCH_KERNEL_CAN_IFACE=$iface timeout 300 "$test_emu" --gtest_filter='KernelCan.*' \
  >"$tmp/gtest.log" 2>&1
rc=$?
cat "$tmp/gtest.log"
[ $rc = 0 ] || fail "KernelCan gtest rc $rc"
grep -q '\[  SKIPPED \]' "$tmp/gtest.log" && fail "KernelCan gtest skipped"
# A filter that matches nothing also exits 0: the tests must have run.
grep -q '\[       OK \] KernelCan\.' "$tmp/gtest.log" || fail "no KernelCan test ran in $test_emu"
echo "== 1. took $(since "$t0") s"

# Starts hand-emu with extra arguments in the background; waits (bounded) until it serves. Each
# start has its own log: reusing one let the wait see the previous emulator's "serving" line
# while the new one was still setting up.
start_emulator() {
  starts=$((starts + 1))
  emu_log=$tmp/emu.$starts.log
  "$fb" hand-emu --can "$iface" $scenario_args "$@" >"$emu_log" 2>&1 &
  emu_pid=$!
  i=0
  while ! grep -q 'serving pucks' "$emu_log" 2>/dev/null; do
    i=$((i + 1))
    if [ $i -gt 600 ] || ! kill -0 $emu_pid 2>/dev/null; then
      cat "$emu_log"
      fail "hand-emu did not start serving within 120 s"
      kill -KILL $emu_pid 2>/dev/null
      wait $emu_pid
      return 1
    fi
    sleep 0.2
  done
}
# SIGINT to the emulator: it must end by itself (after the trial's 1 s hold), with status 0.
stop_emulator() {
  kill -INT $emu_pid 2>/dev/null
  if ! wait_gone $emu_pid 30; then
    fail "hand-emu still running 30 s after SIGINT: killed"
    kill -KILL $emu_pid 2>/dev/null
  fi
  wait $emu_pid
  emu_rc=$?
  cat "$emu_log"
  [ $emu_rc = 0 ] || fail "hand-emu exited with $emu_rc after SIGINT"
  grep -q 'host frames handled' "$emu_log" || fail "hand-emu printed no summary"
}
# A host command, bounded by `timeout`; its output in $tmp/$1.log, status in $host_rc.
host() {
  name=$1
  shift
  timeout 120 "$fb" hw "$@" --can "$iface" --no-rt --read-window "$window" >"$tmp/$name.log" 2>&1
  host_rc=$?
}

t0=$(now)
echo "== 2. hand-emu + hw loop-timing over $iface (real time, two processes)"
if start_emulator; then
  host timing loop-timing --cycles 300
  cat "$tmp/timing.log"
  [ $host_rc = 0 ] || fail "hw loop-timing rc $host_rc (a fault ended the loop?)"
  grep -q 'bus per cycle:' "$tmp/timing.log" || fail "no bus load in the table"
  echo "-- Ctrl-C to a running host"
  "$fb" hw loop-timing --can "$iface" --no-rt --read-window "$window" --cycles 100000 \
    >"$tmp/ctrlc.log" 2>&1 &
  host_pid=$!
  i=0
  while ! grep -q 'read window' "$tmp/ctrlc.log" 2>/dev/null && [ $i -lt 150 ]; do
    i=$((i + 1))
    sleep 0.2
  done
  sleep 1
  kill -INT $host_pid
  wait_gone $host_pid 10 || { fail "hw loop-timing still running 10 s after SIGINT"; kill -KILL $host_pid; }
  wait $host_pid
  rc=$?
  tail -4 "$tmp/ctrlc.log"
  [ $rc = 0 ] || fail "hw loop-timing after SIGINT: rc $rc, expected 0"
  grep -q '^cycles ' "$tmp/ctrlc.log" || fail "hw loop-timing printed no table after SIGINT"
  stop_emulator
fi
echo "== 2. took $(since "$t0") s"

t0=$(now)
echo "== 3. the paper's policy: hw run against hand-emu vs the simulator's trial (the tin)"
# A task whose simulated outcome is robust: the tin, squeezed harder (0.6 N*m), moved 1 mm
# over 45 frames with low thresholds completes with the object held, under FMA and non-FMA libm
# alike (glibc picks its sin/atan2 by CPU feature; the guest's emulated CPU has no FMA, and
# marginal endings flip between them: with the PID drive, 3 mm ends on an F1 pressure change
# with FMA and drops without). A host that does nothing cannot reproduce it: it must command every
# waypoint.
low_thresholds=""
for f in F1 F2 F3; do
  low_thresholds="$low_thresholds --set thresholds.$f.readjust_kpa=3 --set thresholds.$f.safety_kpa=1.5"
done
scenario_args="--scenario paper-cylinder --set path.steps=45 --set path.translate_m=[0,-0.001,0]
  --set hand.grasp_torque_nm=0.6 $low_thresholds"
timeout 300 "$fb" run $scenario_args --set hand.tactile_layout=bh8-280 --no-figure \
  --out "$tmp/reference" >"$tmp/reference.log" 2>&1 || { cat "$tmp/reference.log"; fail "fingerbench run failed"; }
head -1 "$tmp/reference.log"
expected=$(sed -n 's/.*"outcome": *"\([a-z_]*\)".*/\1/p' "$tmp/reference/summary.json" | head -1)
expected_finger=$(sed -n 's/.*"stop_finger": *\([0-9]*\).*/\1/p' "$tmp/reference/summary.json" | head -1)
if start_emulator --task-out "$tmp/task"; then
  host run run $(cat "$tmp/task/host-options")
  cat "$tmp/run.log"
  stop_emulator
  task_end=$(sed -n 's/^outcome: \([a-z_]*\).*/\1/p' "$tmp/run.log")
  task_finger=$(sed -n 's/^outcome: .*(finger F\([0-9]\)).*/\1/p' "$tmp/run.log")
  held=$(sed -n 's/.*after the hold: \([a-z]*\).*/\1/p' "$emu_log")
  echo "hw backend: task $task_end F${task_finger:--}, object $held;" \
    "simulator: $expected F${expected_finger:--}"
  case "$expected" in
    dropped) [ "$held" = dropped ] || fail "the simulator drops the object, the hw run did not" ;;
    completed | weak_contact_stop | pressure_change_stop)
      [ "$task_end" = "$expected" ] || fail "hw run ended '$task_end', the simulator '$expected'"
      [ "$task_finger" = "$expected_finger" ] ||
        fail "hw run stopped on finger '$task_finger', the simulator on '$expected_finger'"
      [ "$held" = held ] || fail "the object dropped in the hw run, not in the simulator" ;;
    *) fail "unexpected simulator outcome '$expected'" ;;
  esac
fi
scenario_args="--scenario paper-sphere --set path.steps=60"
echo "== 3. took $(since "$t0") s"

t0=$(now)
echo "== 4a. a puck falls silent (hand-emu --fault silent:F2)"
if start_emulator --fault silent:F2 --fault-after 150; then
  host silent loop-timing --cycles 300
  tail -3 "$tmp/silent.log"
  [ $host_rc = 1 ] || fail "loop-timing with a silent puck: rc $host_rc, expected 1"
  grep -q 'ended by fault: puck_silent (motor 1)' "$tmp/silent.log" ||
    fail "no PuckSilent fault on motor 1"
  stop_emulator
fi
echo "== 4b. bus-off (hand-emu --fault bus-off: an error frame on $iface)"
if start_emulator --fault bus-off --fault-after 150; then
  host busoff loop-timing --cycles 300
  tail -3 "$tmp/busoff.log"
  stop_emulator
  if grep -q 'refused the bus-off error frame' "$emu_log"; then
    echo "NOTE: this kernel does not let a raw socket send error frames; bus-off not injectable here"
  else
    [ $host_rc = 1 ] || fail "loop-timing with bus-off: rc $host_rc, expected 1"
    grep -q 'ended by fault: bus_off' "$tmp/busoff.log" || fail "no BusOff fault"
  fi
fi
echo "== 4. took $(since "$t0") s"

rm -rf "$tmp"
echo "kernel-CAN checks: $failures failure(s)"
[ $failures = 0 ]
