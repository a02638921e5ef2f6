#!/usr/bin/env bash
# The six Figure-6 plots of the paper scenarios in results/figures/ (README, "Paper experiments"):
# each scenario with its own policy and with open-loop, run with `fingerbench run` into a scratch
# folder and its figure.png copied. Each run takes seconds.
#   scripts/paper-figures.sh [BUILD_DIR]      (default build/)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
fingerbench="${1:-$root/build}/bench/fingerbench"
[ -x "$fingerbench" ] || { echo "paper-figures: no $fingerbench (build first)" >&2; exit 1; }
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
for name in cylinder sphere box; do
  for policy in scenario open-loop; do
    out="$scratch/$name-$policy"
    if [ "$policy" = scenario ]; then
      "$fingerbench" run --scenario "paper-$name" --out "$out"
      figure="paper-$name.png"
    else
      "$fingerbench" run --scenario "paper-$name" --policy "$policy" --out "$out"
      figure="paper-$name-$policy.png"
    fi
    cp "$out/figure.png" "$root/results/figures/$figure.tmp"
    mv "$root/results/figures/$figure.tmp" "$root/results/figures/$figure"
    echo "paper-figures: results/figures/$figure"
  done
done
