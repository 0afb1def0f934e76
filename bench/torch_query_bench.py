#!/usr/bin/python3
"""The runtime query's anchor in PyTorch: what `BM_ObserveThenNextArea` (bench/runtime_bench.cpp)
does, written the way a PyTorch user would run the model on a robot. A scene graph of 96-105
objects (95 known, 55 of them stationary, plus one detection per query at a random place in an
8 m x 8 m room, joined within 1 m), the default shape (GloVe 100-d + a learned 64-d embedding,
8 heads x 8 -> 64, MLP 64), random weights, one thread, inference mode. Each query adds the
detection, encodes the whole graph (two GATConv layers, PyG's formulas in plain torch ops), scores
the target against every stationary candidate and sorts. Prints JSON: p50_us, p99_us, queries.

Run: /usr/bin/python3 bench/torch_query_bench.py [--queries 5000]  (Debian's python3-torch)"""
import argparse
import json
import time
import warnings

import numpy as np
import torch
import torch.nn.functional as F


def gat_layer(x, src, dst, w, att_src, att_dst, bias, heads, concat, elu):
    """alpha_ij = softmax_j(LeakyReLU(a_s . W x_j + a_d . W x_i)); x_i' = sum_j alpha_ij W x_j + b."""
    n = x.shape[0]
    h = (x @ w).view(n, heads, -1)
    e = F.leaky_relu((h * att_src).sum(-1)[src] + (h * att_dst).sum(-1)[dst], 0.2)  # [E, H]
    e = e - torch.full((n, heads), -1e30).scatter_reduce(0, dst[:, None].expand(-1, heads), e, "amax")[dst]
    p = e.exp()
    alpha = p / torch.zeros(n, heads).index_add_(0, dst, p)[dst]
    out = torch.zeros(n, heads, h.shape[2]).index_add_(0, dst, alpha[:, :, None] * h[src])
    out = out.reshape(n, -1) if concat else out.mean(1)
    out = out + bias
    return F.elu(out) if elu else out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--queries", type=int, default=5000)
    a = ap.parse_args()
    torch.set_num_threads(1)
    warnings.filterwarnings("ignore", message="scatter_reduce")
    g = torch.Generator().manual_seed(1)
    rnd = lambda *s: 0.2 * (torch.rand(*s, generator=g) - 0.5)
    vocab = 150
    glove, emb = torch.randn(vocab, 100, generator=g), rnd(vocab, 64)
    w0, a0s, a0d, b0 = rnd(164, 64), rnd(8, 8), rnd(8, 8), rnd(64)
    w1, a1s, a1d, b1 = rnd(64, 64), rnd(1, 64), rnd(1, 64), rnd(64)
    fc1, fb1, fc2, fb2 = rnd(64, 64), rnd(64), rnd(64, 1), rnd(1)
    rng = np.random.default_rng(7)

    def known():
        return ([int(c) for c in rng.integers(0, vocab, 95)], [tuple(p) for p in rng.random((95, 2)) * 8],
                [i < 55 for i in range(95)])

    cats, pos, stationary = known()
    us = []
    with torch.inference_mode():
        for q in range(a.queries):
            if q % 10 == 0:
                cats, pos, stationary = known()
            t0 = time.perf_counter()
            cats.append(int(rng.integers(4, vocab)))
            pos.append(tuple(rng.random(2) * 8))
            stationary.append(False)
            p = np.array(pos)
            d = ((p[:, None, :] - p[None, :, :]) ** 2).sum(-1)
            i, j = np.nonzero(d < 1.0)  # both directions and the self loops
            src, dst = torch.from_numpy(j), torch.from_numpy(i)
            nodes = torch.tensor(cats + [3])  # the target, joined to nothing but itself
            src = torch.cat([src, torch.tensor([len(cats)])])
            dst = torch.cat([dst, torch.tensor([len(cats)])])
            x = torch.cat([glove[nodes], emb[nodes]], 1)
            h = gat_layer(x, src, dst, w0, a0s, a0d, b0, 8, True, True)
            h = gat_layer(h, src, dst, w1, a1s, a1d, b1, 1, False, False)
            cand = torch.tensor([k for k, s in enumerate(stationary) if s])
            z = h[cand] * h[-1]
            logits = (F.relu(z @ fc1 + fb1) @ fc2 + fb2)[:, 0]
            order = torch.argsort(logits, descending=True)
            int(cand[order[0]])
            us.append((time.perf_counter() - t0) * 1e6)
    us.sort()
    print(json.dumps({"p50_us": us[len(us) // 2], "p99_us": us[min(len(us) - 1, len(us) * 99 // 100)],
                      "queries": len(us)}))


if __name__ == "__main__":
    main()
