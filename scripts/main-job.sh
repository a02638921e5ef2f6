#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs the dependencies, builds Release into
# build/ and runs it. Until the simulator's sweep exists the main job replays the shipped example
# tactile log through the paper's algorithm (README, "The main job").
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$root/build" -j "${FINGERBENCH_JOBS:-2}" --target fingerbench
"$root/build/bench/fingerbench" replay "$root/examples/cylinder-weak-contact.csv" \
  --thresholds "$root/examples/thresholds-cylinder.yaml"
