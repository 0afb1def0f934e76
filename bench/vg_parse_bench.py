#!/usr/bin/env python3
"""Speed and memory of `gnnav graph` against the research-code baseline, in the same run.

Writes (once, cached) the full-scale synthetic relationships.json with
../shared/tools/make_vg_scale.py (108,077 images, 2.26M relationships, 699 MB), then runs
../shared/tools/py_vg_counts.py (json.load + Counter) and `gnnav graph --vg` on it, measuring
wall time and peak RSS of each child with wait4. Both count all predicates here, as the
baseline does; the DOM row is the same command with the reference JSON front end
(`--json-parser dom`), and the 10k-image row a 64 MB file of the same generator (issue 33's
second size). Prints a Markdown table and writes JSON to --json.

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


def scale_file(name, images):
    path = os.path.join(a.work, name)
    if not os.path.exists(path):
        print(f"writing the synthetic file {path} ({images} images) ...", file=sys.stderr)
        extra = [] if images is None else ["--images", str(images)]
        subprocess.run([sys.executable, os.path.join(a.shared, "tools", "make_vg_scale.py"), path + ".tmp", *extra],
                       check=True)
        os.replace(path + ".tmp", path)
    # Warm the page cache so neither side pays the first read from disk.
    with open(path, "rb") as f:
        while f.read(1 << 24):
            pass
    return path


vg = scale_file("vg_scale.json", None)
vg10k = scale_file("vg_scale_10k.json", 10000)
size = os.path.getsize(vg)
rows = []
base_wall, base_rss, base_out = measure([sys.executable, os.path.join(a.shared, "tools", "py_vg_counts.py"), vg])
base = json.loads(base_out)
runs = {}
for label, path, extra in [("gnnav graph (all predicates)", vg, ["--predicates", "all"]),
                           ("gnnav graph (all predicates, --json-parser dom)", vg,
                            ["--predicates", "all", "--json-parser", "dom"]),
                           ("gnnav graph (default: spatial)", vg, []),
                           ("gnnav graph (all predicates), 10k images", vg10k, ["--predicates", "all"])]:
    walls, rsss = [], []
    for i in range(a.repeat):
        out = os.path.join(a.work, "graph_out")
        subprocess.run(["rm", "-rf", out])
        w, r, _ = measure([a.gnnav, "graph", "-q", "--vg", path, "--out", out, *extra])
        walls.append(w)
        rsss.append(r)
    summary = json.load(open(os.path.join(a.work, "graph_out", "summary.json")))
    runs[label] = {"file_bytes": os.path.getsize(path), "wall_s_median": statistics.median(walls), "wall_s_all": walls,
                   "peak_rss_bytes": max(rsss),
                   "images": summary["images"], "relationships": summary["relationships"],
                   "categories": summary["categories"], "edges": summary["edges"]}
result = {"file_bytes": size, "baseline": {"wall_s": base_wall, "peak_rss_bytes": base_rss, **base}, "gnnav": runs,
          "cpu_count": os.cpu_count()}
print(f"input: {vg}, {size / 1e6:.1f} MB, {base['images']} images, {base['relationships']} relationships\n")
print("| tool | wall (s) | speed-up vs baseline | peak RSS (MB) | RSS / file size |")
print("| --- | --- | --- | --- | --- |")
print(f"| py_vg_counts.py (baseline) | {base_wall:.2f} | 1.0x | {base_rss / 1e6:.0f} | {base_rss / size:.2f} |")
for label, r in runs.items():
    speedup = f"{base_wall / r['wall_s_median']:.1f}x" if r["file_bytes"] == size else "(smaller file)"
    print(f"| {label} | {r['wall_s_median']:.3f} | {speedup} | "
          f"{r['peak_rss_bytes'] / 1e6:.0f} | {r['peak_rss_bytes'] / r['file_bytes']:.2f} |")
if a.json:
    with open(a.json, "w") as f:
        json.dump(result, f, indent=2)
