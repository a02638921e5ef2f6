#!/bin/bash
# The install test: `cmake --install BUILD --prefix TMP`, then the installed binary, run from
# another folder with FINGERBENCH_DATA_DIR unset, must find its installed data (not the source
# tree it was built from): list the scenarios, run a short trial of one with its figure, dry-run
# an installed sweep; the bash completion is installed.
#   tests/install/run.sh BUILD_DIR
set -euo pipefail
build=${1:?usage: run.sh BUILD_DIR}
T=$(mktemp -d /tmp/fingerbench-install.XXXXXX)
trap 'rm -rf "$T"' EXIT
fail() {
  echo "FAIL: $*" >&2
  exit 1
}

cmake --install "$build" --prefix "$T/prefix" >"$T/install.log" || {
  cat "$T/install.log"
  fail "cmake --install failed"
}
fb="$T/prefix/bin/fingerbench"
data="$T/prefix/share/fingerbench"
[ -x "$fb" ] || fail "no $fb"
[ -f "$T/prefix/share/bash-completion/completions/fingerbench" ] || fail "no bash completion"
for f in scenarios/paper-cylinder.yaml objects/tin.yaml thresholds/tin.yaml sweeps/quick.yaml \
  results/plots/figure6.py results/report/plots.py; do
  [ -f "$data/$f" ] || fail "not installed: share/fingerbench/$f"
done

mkdir "$T/elsewhere"
cd "$T/elsewhere"
unset FINGERBENCH_DATA_DIR
"$fb" --help | grep -qF "now: $data (installed)" || fail "--help does not name $data: $("$fb" --help)"
"$fb" list scenarios --names | grep -qx paper-cylinder || fail "list scenarios: $("$fb" list scenarios)"
"$fb" list objects --names | grep -qx tin || fail "list objects: $("$fb" list objects)"

"$fb" run --scenario paper-cylinder --set 'path.translate_m=[0, 0, 0.005]' --out trial
python3 - "$data" trial/summary.json <<'PY'
import json, sys
data, summary = sys.argv[1], json.load(open(sys.argv[2]))
source = summary["params"]["scenario_source"]
assert source.startswith(data + "/scenarios/"), f"scenario read from {source}, not {data}"
assert summary["build"]["git_revision"], "no build revision in summary.json"
PY
[ -s trial/figure.png ] || fail "no figure.png: the installed figure6.py was not found or failed"
"$fb" view trial --out trial/replay.html >/dev/null || fail "view: the installed viewer assets"
grep -q "replay" trial/replay.html || fail "view wrote no page"
"$fb" run --scenario paper-cylinder --set thresholds_file=thresholds/tin.yaml \
  --set 'path.translate_m=[0, 0, 0.002]' --no-figure --out trial2 >/dev/null ||
  fail "thresholds/tin.yaml not found in the installed data"
"$fb" sweep "$data/sweeps/quick.yaml" --dry-run | grep -q "8 trials" || fail "installed sweep"

# An unknown scenario names the installed folder it looked in.
if "$fb" run --scenario nope --out x 2>err.txt; then fail "an unknown scenario ran"; fi
grep -qF "$data/scenarios/nope.yaml" err.txt || fail "unknown scenario: $(cat err.txt)"
echo "PASS: installed into $T/prefix; the installed binary ran paper-cylinder from $(pwd)"
