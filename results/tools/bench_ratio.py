#!/usr/bin/python3
"""Compare two Google Benchmark JSON files (--benchmark_out_format=json) benchmark by benchmark.

    results/tools/bench_ratio.py BEFORE.json AFTER.json [--metric cpu_time|real_time|COUNTER]

For every benchmark name present in both files it prints the median of A, the median of B and
B/A (below 1: B is faster, for times), each benchmark in its own time unit. The median is taken
over the repetitions' iteration rows; a file written with --benchmark_report_aggregates_only has
only aggregates, and then its "median" aggregate is used. Names found in one file only are listed
after the table. Exit status 2 on unreadable input.
"""
import argparse
import json
import statistics
import sys

TIME_METRICS = ("cpu_time", "real_time")
NS_PER_UNIT = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def fail(message):
    print(f"bench_ratio: {message}", file=sys.stderr)
    sys.exit(2)


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        fail(f"{path}: {e}")
    if not isinstance(doc.get("benchmarks"), list):
        fail(f"{path}: no 'benchmarks' list (not a Google Benchmark JSON file)")
    return doc["benchmarks"]


def value(row, metric):
    """The metric of one row; times in nanoseconds. None when the row lacks it."""
    if metric in TIME_METRICS:
        if metric not in row:
            return None
        return float(row[metric]) * NS_PER_UNIT.get(row.get("time_unit", "ns"), 1.0)
    v = row.get(metric)
    return float(v) if isinstance(v, (int, float)) else None


def medians(rows, metric):
    """{benchmark name: median} from iteration rows, else from "median" aggregates."""
    samples, aggregate = {}, {}
    for row in rows:
        if row.get("error_occurred"):
            continue
        name = row.get("run_name", row.get("name"))
        v = value(row, metric)
        if v is None:
            continue
        if row.get("run_type", "iteration") == "iteration":
            samples.setdefault(name, []).append(v)
        elif row.get("aggregate_name") == "median":
            aggregate[name] = v
    out = {name: statistics.median(vs) for name, vs in samples.items()}
    for name, v in aggregate.items():
        out.setdefault(name, v)
    return out


def units(rows):
    """{benchmark name: time unit of its rows} (each benchmark keeps its own unit)."""
    out = {}
    for row in rows:
        out.setdefault(row.get("run_name", row.get("name")), row.get("time_unit", "ns"))
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("a", help="baseline JSON (A)")
    p.add_argument("b", help="JSON to compare (B)")
    p.add_argument("--metric", default="cpu_time",
                   help="cpu_time (default; robust on a loaded machine), real_time, or a counter")
    args = p.parse_args()
    rows_a, rows_b = load(args.a), load(args.b)
    ma, mb = medians(rows_a, args.metric), medians(rows_b, args.metric)
    time_metric = args.metric in TIME_METRICS
    unit_by_name = units(rows_a)
    common = [n for n in ma if n in mb]
    width = max([len("benchmark")] + [len(n) for n in common])
    print(f"{'benchmark':<{width}}  {'A ' + args.metric:>18}  {'B ' + args.metric:>18}  {'B/A':>7}")
    for name in common:
        unit = unit_by_name.get(name, "ns") if time_metric else ""
        scale = NS_PER_UNIT.get(unit, 1.0) if time_metric else 1.0
        a, b = ma[name] / scale, mb[name] / scale
        ratio = f"{b / a:7.3f}" if a != 0 else "    inf"
        print(f"{name:<{width}}  {a:15.4g} {unit:<2}  {b:15.4g} {unit:<2}  {ratio}")
    only_a = [n for n in ma if n not in mb]
    only_b = [n for n in mb if n not in ma]
    if only_a:
        print("only in A: " + ", ".join(only_a))
    if only_b:
        print("only in B: " + ", ".join(only_b))
    return 0


if __name__ == "__main__":
    sys.exit(main())
