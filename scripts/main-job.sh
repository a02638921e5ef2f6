#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs the dependencies, builds Release into
# build/ and runs the main job: the default sweep and its report (README, "The main job").
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$root/build" -j "${FINGERBENCH_JOBS:-2}" --target fingerbench
# The default sweep (sweeps/default.yaml, 720 trials) into results/default.sqlite and its report
# into results/default/. --resume: an interrupted main job continues where it stopped.
"$root/build/bench/fingerbench" sweep "$root/sweeps/default.yaml" --jobs "${FINGERBENCH_JOBS:-2}" \
  --out "$root/results/default.sqlite" --resume --report "$root/results/default"
