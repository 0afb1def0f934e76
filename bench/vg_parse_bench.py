#!/usr/bin/env python3
"""Speed and memory of `gnnav graph` against the research-code baseline, in the same run.

Writes (once, cached) the full-scale synthetic relationships.json with
../shared/tools/make_vg_scale.py (108,077 images, 2.26M relationships, 699 MB), then runs
../shared/tools/py_vg_counts.py (json.load + Counter) and `gnnav graph --vg` on it, measuring
wall time and peak RSS of each child with wait4. Both count all predicates here, as the
baseline does. Prints a Markdown table and writes JSON to --json.

Usage: bench/vg_parse_bench.py [--gnnav build/cli/gnnav] [--work /tmp/gnnav-bench] [--repeat 3]
"""
from bench_support import HERE, ROOT, bench_parser, measure
import json
import os
import statistics
import subprocess
import sys
import time

here, root = HERE, ROOT
ap = bench_parser(embeddings=False, work=True)
ap.add_argument("--repeat", type=int, default=3)
a = ap.parse_args()
os.makedirs(a.work, exist_ok=True)
vg = os.path.join(a.work, "vg_scale.json")
if not os.path.exists(vg):
    print("writing the synthetic full-scale file (about 25 s) ...", file=sys.stderr)
    subprocess.run([sys.executable, os.path.join(a.shared, "tools", "make_vg_scale.py"), vg + ".tmp"], check=True)
    os.replace(vg + ".tmp", vg)
size = os.path.getsize(vg)


# Warm the page cache so neither side pays the first read from disk.
with open(vg, "rb") as f:
    while f.read(1 << 24):
        pass
rows = []
base_wall, base_rss, base_out = measure([sys.executable, os.path.join(a.shared, "tools", "py_vg_counts.py"), vg])
base = json.loads(base_out)
runs = {}
for label, extra in [("gnnav graph (all predicates)", ["--predicates", "all"]), ("gnnav graph (default: spatial)", [])]:
    walls, rsss = [], []
    for i in range(a.repeat):
        out = os.path.join(a.work, "graph_out")
        subprocess.run(["rm", "-rf", out])
        w, r, _ = measure([a.gnnav, "graph", "-q", "--vg", vg, "--out", out, *extra])
        walls.append(w)
        rsss.append(r)
    summary = json.load(open(os.path.join(a.work, "graph_out", "summary.json")))
    runs[label] = {"wall_s_median": statistics.median(walls), "wall_s_all": walls, "peak_rss_bytes": max(rsss),
                   "images": summary["images"], "relationships": summary["relationships"],
                   "categories": summary["categories"], "edges": summary["edges"]}
result = {"file_bytes": size, "baseline": {"wall_s": base_wall, "peak_rss_bytes": base_rss, **base}, "gnnav": runs,
          "cpu_count": os.cpu_count()}
print(f"input: {vg}, {size / 1e6:.1f} MB, {base['images']} images, {base['relationships']} relationships\n")
print("| tool | wall (s) | speed-up vs baseline | peak RSS (MB) | RSS / file size |")
print("| --- | --- | --- | --- | --- |")
print(f"| py_vg_counts.py (baseline) | {base_wall:.2f} | 1.0x | {base_rss / 1e6:.0f} | {base_rss / size:.2f} |")
for label, r in runs.items():
    print(f"| {label} | {r['wall_s_median']:.2f} | {base_wall / r['wall_s_median']:.1f}x | "
          f"{r['peak_rss_bytes'] / 1e6:.0f} | {r['peak_rss_bytes'] / size:.2f} |")
if a.json:
    with open(a.json, "w") as f:
        json.dump(result, f, indent=2)
