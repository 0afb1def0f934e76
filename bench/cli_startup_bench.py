#!/usr/bin/env python3
"""How fast gnnav commands start: `gnnav --help`, `gnnav graph --counts` on the VG THOR101 count
table, and `gnnav graph --vg` on the first five VG images against the Python baseline
(../shared/tools/py_vg_counts.py) in the same run. Median of 10 runs each, after one warm-up.
Usage: python3 bench/cli_startup_bench.py [--gnnav build/cli/gnnav] [--json OUT]
Targets: --help at most 30 ms, graph --counts at most 100 ms."""
import argparse
import os
import sys
import tempfile

from bench_support import finish, median_wall

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.environ.get("GNNAV_SHARED_DATA", os.path.join(ROOT, "..", "shared", "data"))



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
        "help_s": median_wall([a.gnnav, "--help"], 10),
        "graph_counts_s": median_wall([a.gnnav, "graph", "-q", "--counts", counts, "--out", os.path.join(out, "g1")], 10),
        "graph_vg_first5_s": median_wall([a.gnnav, "graph", "-q", "--vg", first5, "--out", os.path.join(out, "g2")], 10),
        "py_vg_counts_first5_s": median_wall([sys.executable, os.path.join(DATA, "..", "tools", "py_vg_counts.py"), first5], 10),
    }
    r["first5_speedup_vs_python"] = r["py_vg_counts_first5_s"] / r["graph_vg_first5_s"]
    r["targets_met"] = r["help_s"] <= 0.030 and r["graph_counts_s"] <= 0.100
    print(f"gnnav --help                      {1000 * r['help_s']:7.1f} ms  (target <= 30 ms)")
    print(f"gnnav graph --counts thor101      {1000 * r['graph_counts_s']:7.1f} ms  (target <= 100 ms)")
    print(f"gnnav graph --vg first5           {1000 * r['graph_vg_first5_s']:7.1f} ms")
    print(f"py_vg_counts.py first5 (baseline) {1000 * r['py_vg_counts_first5_s']:7.1f} ms  -> gnnav {r['first5_speedup_vs_python']:.1f}x faster")
    return finish(r, a.json)


if __name__ == "__main__":
    sys.exit(main())
