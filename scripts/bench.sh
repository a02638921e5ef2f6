#!/usr/bin/env bash
# Runs every Google Benchmark program of a build (BUILD/bench/bench_*), 5 repetitions each, and
# keeps one JSON file per program in results/bench/<name>.json (written to a temporary file and
# renamed, so an interrupted run leaves no half-written result). The console shows the
# aggregates (mean, median, stddev, cv); the JSON keeps every repetition.
#
#   scripts/bench.sh [--build DIR] [--out DIR] [--repetitions N] [--callgrind] [--loop-timing S]
#                    [NAME...]
#
#   --build DIR      build folder (default: build); configure it with -DCMAKE_BUILD_TYPE=Release
#   --out DIR        where the JSON files go (default: results/bench)
#   --repetitions N  default 5
#   --callgrind      also run one paper-cylinder trial under valgrind's callgrind and print the
#                    instruction shares (Bullet stepping, planner, tactile model, rest), which do
#                    not depend on the machine's load; the profile is kept as
#                    BUILD/sim_trial.callgrind (callgrind_annotate --inclusive=yes FILE)
#   --loop-timing S  also run `fingerbench loop-timing --backend sim --seconds S --json` (the 30 Hz
#                    loop in real time) into OUT/loop_timing_sim.json
#   NAME...          only these programs (e.g. sim_trial core_tick); default: all
#
# Compare two runs with results/tools/bench_ratio.py A.json B.json.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build"
out="$root/results/bench"
repetitions=5
callgrind=0
loop_seconds=""
names=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --repetitions) repetitions="$2"; shift 2 ;;
    --callgrind) callgrind=1; shift ;;
    --loop-timing) loop_seconds="$2"; shift 2 ;;
    -h|--help) sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "bench.sh: unknown option $1" >&2; exit 2 ;;
    *) names+=("$1"); shift ;;
  esac
done

bench_dir="$build/bench"
if [[ ${#names[@]} -eq 0 ]]; then
  for program in "$bench_dir"/bench_*; do
    [[ -x "$program" ]] && names+=("$(basename "$program" | sed 's/^bench_//')")
  done
fi
if [[ ${#names[@]} -eq 0 ]]; then
  echo "bench.sh: no bench_* programs in $bench_dir (build them first:" \
       "cmake --build $build --target bench_core_tick bench_sim_tactile bench_sim_step bench_sim_trial)" >&2
  exit 2
fi
mkdir -p "$out"

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')," \
     "load average $(cut -d' ' -f1-3 /proc/loadavg)"
for name in "${names[@]}"; do
  program="$bench_dir/bench_$name"
  if [[ ! -x "$program" ]]; then
    echo "bench.sh: $program not built" >&2
    exit 2
  fi
  tmp="$out/.$name.json.tmp"
  echo "== bench_$name"
  "$program" --benchmark_repetitions="$repetitions" --benchmark_display_aggregates_only=true \
    --benchmark_out="$tmp" --benchmark_out_format=json
  mv "$tmp" "$out/$name.json"
done

if [[ $callgrind -eq 1 ]]; then
  program="$bench_dir/bench_sim_trial"
  profile="$build/sim_trial.callgrind"
  echo "== callgrind: one paper-cylinder trial (slow: about 50x)"
  valgrind --tool=callgrind --callgrind-out-file="$profile.tmp" "$program" \
    --benchmark_filter='BM_PaperCylinderTrial' >/dev/null 2>"$profile.log"
  mv "$profile.tmp" "$profile"
  # Inclusive instruction counts that split a trial without overlap: Bullet's stepSimulation,
  # the tactile model (SimHand::sample), the rest of the stepping (Scene::step_until minus those:
  # contact sweep, drives, recorder) and everything outside stepping (scenario, planner, world
  # construction, metrics), of which the planner's plan_path is shown.
  callgrind_annotate --inclusive=yes --threshold=100 "$profile" 2>/dev/null | awk '
    function count(s) { gsub(",", "", s); return s + 0 }
    /fingerbench::sim::run_trial\(/ && !trial { trial = count($1) }
    /fingerbench::sim::Scene::step_until\(/ && !stepping { stepping = count($1) }
    /btDiscreteDynamicsWorld::stepSimulation\(/ && !bullet { bullet = count($1) }
    /fingerbench::sim::plan_path\(/ && !plan { plan = count($1) }
    /fingerbench::sim::SimHand::sample\(\)/ && !tactile { tactile = count($1) }
    END {
      if (trial == 0 || bullet == 0 || stepping == 0) { print "callgrind: symbols not found"; exit 1 }
      printf "instructions per run: trial %.4g = Bullet %.1f %% + tactile model %.1f %% +" \
             " other stepping %.1f %% + outside stepping %.1f %% (planner plan_path %.1f %%)\n",
             trial, 100 * bullet / trial, 100 * tactile / trial,
             100 * (stepping - bullet - tactile) / trial, 100 * (trial - stepping) / trial,
             100 * plan / trial
      printf "framework overhead (trial - Bullet) / Bullet = %.1f %%\n", 100 * (trial - bullet) / bullet
    }'
fi

if [[ -n "$loop_seconds" ]]; then
  echo "== fingerbench loop-timing --backend sim --seconds $loop_seconds (real time)"
  tmp="$out/.loop_timing_sim.json.tmp"
  "$build/bench/fingerbench" loop-timing --backend sim --seconds "$loop_seconds" --json >"$tmp"
  mv "$tmp" "$out/loop_timing_sim.json"
  /usr/bin/python3 - "$out/loop_timing_sim.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
print(f"{j['cycles']} cycles at {j['rate_hz']} Hz in {j['trials']} trial(s), "
      f"deadline misses {j['deadline_misses']}, tasks {j['tasks']}")
print(f"{'us':14s} {'p50':>10s} {'p99':>10s} {'p99.9':>10s} {'max':>10s}")
for name, p in j["timing"].items():
    print(f"{name[:-3]:14s} {p['p50']:10.1f} {p['p99']:10.1f} {p['p99.9']:10.1f} {p['max']:10.1f}")
PY
fi
