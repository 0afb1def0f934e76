#!/usr/bin/env python3
"""Epoch time and peak memory of `gnnav train` against the PyTorch reference
(../shared/tools/torch_gat_linkpred.py), in the same run, on the synthetic graph of
bench/make_synthetic_graph.py (5,000 categories, 300,000 edges), same thread count.
Both train the same model (GAT 8x8 -> 64, MLP predictor, full batch, fresh 1:1 negatives).
gnnav skips the heuristics here (--heuristics none): they are not part of an epoch.
Usage: bench/train_speed.py [--epochs 10] [--threads 2] [--json out.json]"""
from bench_support import HERE, ROOT, bench_parser, measure
import json, os, subprocess, sys, time

here, root = HERE, ROOT
ap = bench_parser(embeddings=True, work=True)
ap.add_argument("--epochs", type=int, default=10)
ap.add_argument("--threads", type=int, default=2)
a = ap.parse_args()
os.makedirs(a.work, exist_ok=True)
tsv = os.path.join(a.work, "synth_5000_300000.tsv")
if not os.path.exists(tsv):
    subprocess.run([sys.executable, os.path.join(here, "make_synthetic_graph.py"), tsv], check=True)
graph = os.path.join(a.work, "synth_graph")
subprocess.run(["rm", "-rf", graph])
subprocess.run([a.gnnav, "graph", "-q", "--counts", tsv, "--no-singularize", "--no-join-compounds", "--out", graph], check=True)


rep = os.path.join(a.work, "speed_report.json")
_, g_rss, _ = measure([a.gnnav, "train", "-q", "--graph", graph, "--out", os.path.join(a.work, "speed.safetensors"),
                       "--embeddings", a.embeddings, "--epochs", str(a.epochs), "--patience", str(a.epochs),
                       "--threads", str(a.threads), "--heuristics", "none", "--features", "glove", "--report", rep])
ours = json.load(open(rep))
_, t_rss, t_out = measure(["/usr/bin/python3", os.path.join(a.shared, "tools", "torch_gat_linkpred.py"), tsv,
                           "--epochs", str(a.epochs), "--threads", str(a.threads)])
ref = json.loads(t_out)
g_epoch, t_epoch = ours["epoch_seconds_median"], ref["epoch_seconds_median"]
print(f"graph: {ref['nodes']} nodes, {ref['edges']} edges; {a.epochs} epochs; {a.threads} threads\n")
print("| | epoch (s, median) | peak RSS (MB) |")
print("| --- | --- | --- |")
print(f"| PyTorch 1.13 reference | {t_epoch:.3f} | {t_rss / 1e6:.0f} |")
print(f"| gnnav train | {g_epoch:.3f} | {g_rss / 1e6:.0f} |")
print(f"| ratio | **{t_epoch / g_epoch:.1f}x faster** | {g_rss / t_rss:.2f}x |")
faults = ours["epoch_page_faults"]
print(f"\ngnnav minor page faults: first epoch {faults['first']}, later epochs {faults['later_median']} (median)")

# The floor under an epoch in the same run: the predictor's three products alone at this graph's
# 510,000 pairs (bench/predictor_floor_bench.cpp), fixed by the model. PyTorch's epoch over it is
# the most any implementation of this model could show on this machine.
floor_bin = os.path.join(os.path.dirname(os.path.dirname(a.gnnav)), "bench", "gnnav_predictor_floor_bench")
floor = None
if os.path.exists(floor_bin):
    out = subprocess.run([floor_bin, f"--benchmark_filter=ThreeProducts/{a.threads}/", "--benchmark_format=json"],
                         check=True, capture_output=True, text=True).stdout
    floor = json.loads(out)["benchmarks"][0]["epoch_s"]
    print(f"the predictor's three products alone: {floor:.3f} s an epoch ({floor / g_epoch:.0%} of gnnav's); "
          f"PyTorch over that: {t_epoch / floor:.1f}x, the ceiling of the ratio on this machine")
if a.json:
    json.dump({"gnnav": {"epoch_seconds_median": g_epoch, "peak_rss_bytes": g_rss, "epochs": [c["seconds"] for c in ours["curve"]],
                         "epoch_page_faults": ours["epoch_page_faults"]},
               "torch": {"epoch_seconds_median": t_epoch, "peak_rss_bytes": t_rss}, "threads": a.threads,
               "predictor_products_floor_seconds": floor}, open(a.json, "w"), indent=1)
