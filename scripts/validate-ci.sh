#!/usr/bin/env bash
# CI's fidelity step: the quick suite on a built tree (build/), which must run every check of
# the suite without a crash. Verdicts do not fail it yet: the simulator does not pass the suite
# (issue 11, "Physics and planner v2"); once it does, CI adds --require-pass here.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$root/build/validation-quick"
rm -rf "$out"
"$root/build/bench/fingerbench" validate --quick --jobs 2 --out "$out" "$@"
expected="$("$root/build/bench/fingerbench" validate --list | sed -n 's/^  \([a-z-]*\): .*/\1/p')"
/usr/bin/python3 - "$out/validation.json" $expected <<'PY'
import json, sys
report = json.load(open(sys.argv[1]))
ran = {c["name"]: c for c in report["checks"]}
missing = [n for n in sys.argv[2:] if n not in ran]
crashed = [f'{n}: {c["error"]}' for n, c in ran.items() if c.get("error")]
if missing or crashed:
    print("validate-ci: missing checks:", missing, "crashed:", crashed, file=sys.stderr)
    sys.exit(1)
print(f"validate-ci: all {len(ran)} checks ran; {sum(c['passed'] for c in ran.values())} pass")
PY
