#!/bin/sh
# Builds the libFuzzer targets with clang++ directly against the hw sources (plus the few core
# and io sources they need) and runs each for N seconds (default 10).
#   fuzz/run.sh [SECONDS] [BUILD_DIR]
# Exit status is non-zero when a target finds a crash; its input is left in BUILD_DIR.
set -eu
seconds=${1:-10}
root=$(cd "$(dirname "$0")/.." && pwd)
out=${2:-$root/build-fuzz}
mkdir -p "$out"
cxx=${CXX_FUZZ:-clang++}
flags="-std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
  -I$root/hw/include -I$root/core/include -I$root/io/include"
common="$root/hw/src/can_bus.cpp $root/hw/src/decode_result.cpp $root/hw/src/puck_protocol.cpp
  $root/hw/src/tactile_protocol.cpp"
# decode_can_log fills an io::TactileLog, which needs core's tactile layout; the host marks name
# core's faults.
log_sources="$root/hw/src/candump.cpp $root/hw/src/can_log_replay.cpp $root/hw/src/cycle_decoder.cpp
  $root/hw/src/host_marks.cpp $root/core/src/tactile.cpp $root/core/src/names.cpp"
build() {
  name=$1; shift
  echo "building $name"
  # shellcheck disable=SC2086
  $cxx $flags -o "$out/$name" "$root/fuzz/$name.cpp" $common "$@"
}
build fuzz_frame_decoders
build fuzz_candump $log_sources
status=0
for t in fuzz_frame_decoders fuzz_candump; do
  mkdir -p "$out/corpus-$t"
  echo "running $t for $seconds s"
  (cd "$out" && "./$t" -max_total_time="$seconds" -print_final_stats=1 "corpus-$t") || status=1
done
exit $status
