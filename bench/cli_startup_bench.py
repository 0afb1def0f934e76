#!/usr/bin/env python3
"""How fast gnnav commands start: `gnnav --help`, `gnnav graph --counts` on the VG THOR101 count
table, and `gnnav graph --vg` on the first five VG images against the Python baseline
(../shared/tools/py_vg_counts.py) in the same run. Median of 10 runs each, after one warm-up.
Usage: python3 bench/cli_startup_bench.py [--gnnav build/cli/gnnav] [--json OUT]
Targets: --help at most 30 ms, graph --counts at most 100 ms."""
import argparse
import json
import os
import statistics
import sys
import tempfile

from bench_support import measure

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.environ.get("GNNAV_SHARED_DATA", os.path.join(ROOT, "..", "shared", "data"))


def median_wall(cmd, runs=10):
    measure(cmd)  # warm the page cache
    return statistics.median(measure(cmd)[0] for _ in range(runs))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gnnav", default=os.path.join(ROOT, "build", "cli", "gnnav"))
    ap.add_argument("--json", help="write the results here as JSON")
    a = ap.parse_args()
    counts = os.path.join(DATA, "vg", "vg_thor101_pair_counts.tsv")
    first5 = os.path.join(DATA, "vg", "official_first5", "relationships_first5.json")
    for f in (counts, first5):
        if not os.path.exists(f):
            sys.exit(f"{f}: missing (set GNNAV_SHARED_DATA)")
    out = tempfile.mkdtemp(prefix="gnnav-startup-")
    r = {
        "help_s": median_wall([a.gnnav, "--help"]),
        "graph_counts_s": median_wall([a.gnnav, "graph", "-q", "--counts", counts, "--out", os.path.join(out, "g1")]),
        "graph_vg_first5_s": median_wall([a.gnnav, "graph", "-q", "--vg", first5, "--out", os.path.join(out, "g2")]),
        "py_vg_counts_first5_s": median_wall([sys.executable, os.path.join(DATA, "..", "tools", "py_vg_counts.py"), first5]),
    }
    r["first5_speedup_vs_python"] = r["py_vg_counts_first5_s"] / r["graph_vg_first5_s"]
    r["targets_met"] = r["help_s"] <= 0.030 and r["graph_counts_s"] <= 0.100
    print(f"gnnav --help                      {1000 * r['help_s']:7.1f} ms  (target <= 30 ms)")
    print(f"gnnav graph --counts thor101      {1000 * r['graph_counts_s']:7.1f} ms  (target <= 100 ms)")
    print(f"gnnav graph --vg first5           {1000 * r['graph_vg_first5_s']:7.1f} ms")
    print(f"py_vg_counts.py first5 (baseline) {1000 * r['py_vg_counts_first5_s']:7.1f} ms  -> gnnav {r['first5_speedup_vs_python']:.1f}x faster")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(r, f, indent=2)
    return 0 if r["targets_met"] else 1


if __name__ == "__main__":
    sys.exit(main())
