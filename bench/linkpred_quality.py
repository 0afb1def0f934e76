#!/usr/bin/env python3
"""Link-prediction quality of `gnnav train` against the PyTorch reference
(../shared/tools/torch_gat_linkpred.py, GloVe features) and the classic heuristics, on the two
real count tables, averaged over seeds. Every seed s builds the graph with `gnnav graph --seed s`
(the 85/5/10 RandomLinkSplit protocol), trains with `gnnav train --seed s`, and runs the
reference with `--seed s` (it draws its own split with the same protocol). The heuristics are
scored by gnnav on gnnav's split.

Usage: bench/linkpred_quality.py [--seeds 5] [--json out.json] [-- extra gnnav train flags]"""
import json, os, statistics, struct, subprocess, sys, tempfile
from bench_support import HERE, ROOT, bench_parser
import numpy as np  # Debian's python3-numpy: run this with /usr/bin/python3

here, root = HERE, ROOT
ap = bench_parser(embeddings=True, work=False)
ap.add_argument("--seeds", type=int, default=5)
ap.add_argument("--threads", type=int, default=2)
ap.add_argument("train_flags", nargs="*", help="extra flags for gnnav train (after --)")
a = ap.parse_args()
work = tempfile.mkdtemp(prefix="gnnav_quality_")
datasets = [("VG150", "vg150_train_triplet_counts.tsv", ["--predicates", "all"]), ("THOR101", "vg_thor101_pair_counts.tsv", [])]


def load_vectors(path):
    data = open(path, "rb").read()
    dim, count = struct.unpack("<IQ", data[12:24])
    vec = np.frombuffer(data, dtype="<f4", count=count * dim, offset=32).reshape(count, dim)
    off_at = 32 + count * dim * 4
    offs = np.frombuffer(data, dtype="<u8", count=count + 1, offset=off_at)
    blob = data[off_at + (count + 1) * 8:]
    return {blob[offs[i]:offs[i + 1]].decode("utf-8"): i for i in range(count)}, vec


def tokens(name):
    out, cur = [], ""
    for i, c in enumerate(name):
        if c in " -_/\t":
            if cur: out.append(cur)
            cur = ""
            continue
        if c.isupper() and cur:
            prev = name[i - 1]
            nxt = name[i + 1] if i + 1 < len(name) else ""
            if prev.islower() or prev.isdigit() or (prev.isupper() and nxt.islower()):
                out.append(cur); cur = ""
        cur += c.lower()
    if cur: out.append(cur)
    return out


def reference_features(tsv, index, vec, path):
    """GloVe means in the reference's node order (first appearance of the lower-cased name)."""
    order, original = {}, {}
    for line in open(tsv):
        p = line.rstrip("\n").split("\t")
        if not p[-1].isdigit(): continue
        for n in (p[0], p[-2] if len(p) > 3 else p[1]):
            if p[0].lower() == (p[-2] if len(p) > 3 else p[1]).lower(): break
            if n.lower() not in order:
                order[n.lower()] = len(order); original[n.lower()] = n
    rng = np.random.default_rng(0)
    x = np.zeros((len(order), vec.shape[1]), dtype=np.float32)
    for low, i in order.items():
        rows = [index[t] for t in tokens(original[low]) if t in index]
        x[i] = vec[rows].mean(0) if rows else rng.standard_normal(vec.shape[1])
    np.save(path, x)


index, vec = load_vectors(a.embeddings)
results = {}
for label, tsv_name, graph_flags in datasets:
    tsv = os.path.join(a.shared, "data", "vg", tsv_name)
    feats = os.path.join(work, label + ".npy")
    reference_features(tsv, index, vec, feats)
    rows = []
    for s in range(a.seeds):
        g = os.path.join(work, f"{label}_g{s}")
        subprocess.run([a.gnnav, "graph", "-q", "--counts", tsv, *graph_flags, "--seed", str(s), "--out", g], check=True)
        rep = os.path.join(work, f"{label}_r{s}.json")
        subprocess.run([a.gnnav, "train", "-q", "--graph", g, "--out", os.path.join(work, f"{label}_m{s}.safetensors"),
                        "--embeddings", a.embeddings, "--seed", str(s), "--threads", str(a.threads), "--report", rep,
                        *a.train_flags], check=True)
        ours = json.load(open(rep))
        ref = json.loads(subprocess.run(["/usr/bin/python3", os.path.join(a.shared, "tools", "torch_gat_linkpred.py"), tsv,
                                         "--features", feats, "--seed", str(s), "--threads", str(a.threads)],
                                        check=True, capture_output=True, text=True).stdout)
        rows.append({"seed": s, "gnnav": ours, "torch": ref})
        print(f"{label} seed {s}: gnnav acc {ours['test_accuracy']:.3f} auc {ours['test_auc']:.3f} | torch acc "
              f"{ref['test_accuracy']:.3f} auc {ref['test_auc']:.3f} | AA {ours['heuristics']['adamic_adar']['test_accuracy']:.3f}"
              f"/{ours['heuristics']['adamic_adar']['test_auc']:.3f} Katz {ours['heuristics']['katz']['test_accuracy']:.3f}"
              f"/{ours['heuristics']['katz']['test_auc']:.3f}", file=sys.stderr)
    results[label] = rows

def mean_sd(xs): return statistics.mean(xs), (statistics.stdev(xs) if len(xs) > 1 else 0.0)
summary = {}
print(f"\n{a.seeds} seeds; gnnav train flags: {' '.join(a.train_flags) or '(defaults)'}\n")
print("| graph | method | test accuracy | test AUC |")
print("| --- | --- | --- | --- |")
for label, rows in results.items():
    methods = {"gnnav GAT": ([r["gnnav"]["test_accuracy"] for r in rows], [r["gnnav"]["test_auc"] for r in rows]),
               "PyTorch GAT (reference, GloVe)": ([r["torch"]["test_accuracy"] for r in rows], [r["torch"]["test_auc"] for r in rows])}
    for h in ["adamic_adar", "katz", "common_neighbours", "preferential_attachment"]:
        methods[h] = ([r["gnnav"]["heuristics"][h]["test_accuracy"] for r in rows], [r["gnnav"]["heuristics"][h]["test_auc"] for r in rows])
    summary[label] = {}
    for m, (acc, auc) in methods.items():
        (am, asd), (um, usd) = mean_sd(acc), mean_sd(auc)
        summary[label][m] = {"accuracy_mean": am, "accuracy_sd": asd, "auc_mean": um, "auc_sd": usd}
        print(f"| {label} | {m} | {am:.3f} ± {asd:.3f} | {um:.3f} ± {usd:.3f} |")
if a.json:
    json.dump({"summary": summary, "runs": results, "train_flags": a.train_flags}, open(a.json, "w"), indent=1)
