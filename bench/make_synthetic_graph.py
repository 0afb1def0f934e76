#!/usr/bin/env python3
"""Writes a synthetic pair-count table (`a, b, count`) for trainer speed benchmarks: N categories
and E distinct undirected pairs, each with count 4 (so every pair becomes an edge under the
paper's rule), degrees skewed like a real co-occurrence graph (preferential sampling).
Deterministic for a seed. Names are not English words, so GloVe gives them the documented
random fallback features, like the reference's random features.
Usage: make_synthetic_graph.py OUT.tsv [--nodes 5000] [--edges 300000] [--seed 0]"""
import argparse, os, random

ap = argparse.ArgumentParser()
ap.add_argument("out"); ap.add_argument("--nodes", type=int, default=5000)
ap.add_argument("--edges", type=int, default=300000); ap.add_argument("--seed", type=int, default=0)
a = ap.parse_args()
rng = random.Random(a.seed)
weights = [1.0 / (i + 10) ** 0.6 for i in range(a.nodes)]
cum, t = [], 0.0
for w in weights:
    t += w; cum.append(t)
import bisect
def draw(): return bisect.bisect_left(cum, rng.random() * t)
pairs = set()
while len(pairs) < a.edges:
    u, v = draw(), draw()
    if u != v: pairs.add((min(u, v), max(u, v)))
tmp = a.out + ".tmp"
with open(tmp, "w") as f:
    f.write("a\tb\tcount\n")
    for u, v in sorted(pairs): f.write(f"zq{u:05d}x\tzq{v:05d}x\t4\n")
os.replace(tmp, a.out)
