#!/usr/bin/env bash
# The full fidelity suite (`fingerbench validate`, README "Fidelity"): installs the dependencies,
# builds Release into build/ and writes the report to results/validation/ (validation.json, .md,
# .html, figures/). Extra arguments go to `fingerbench validate` (e.g. --quick, --only NAME).
# Exit 0 when it ran, whatever the verdicts; add --require-pass to fail on a failing check.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$root/build" -j "${FINGERBENCH_JOBS:-2}" --target fingerbench
cd "$root"  # the report records the command; keep its paths relative to the checkout
build/bench/fingerbench validate --jobs "${FINGERBENCH_JOBS:-2}" --out results/validation "$@"
