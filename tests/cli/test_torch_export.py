"""`gnnav model export --torch`, read by PyTorch: a plain torch module with PyTorch Geometric's
parameter names (GATConv's lin/att_src/att_dst/bias, nn.Linear's [out, in] weights) loads the
exported state dict with strict=True, and its link logits on a real graph (the build's VG graph
and default link model, scripts/build.sh) equal gnnav's to 1e-5. Run with Debian's
/usr/bin/python3 and python3-torch (scripts/setup.sh installs it). No gnnav code on the torch
side: the file is read with json and struct, the model written from the formulas in
models/include/gnnav/models/gat_model.h."""
import json
import os
import struct
import unittest

import numpy as np

from cli_support import IN_CI, TempDirCase, need, run

try:
    import torch
except ImportError:  # the rule for real data: skip outside CI, fail in CI
    torch = None

DTYPES = {"F32": np.float32, "F64": np.float64, "I64": np.int64}


def read_safetensors(path):
    with open(path, "rb") as f:
        data = f.read()
    (n,) = struct.unpack("<Q", data[:8])
    header = json.loads(data[8:8 + n])
    meta = header.pop("__metadata__")
    body = data[8 + n:]
    tensors = {}
    for name, t in header.items():
        b, e = t["data_offsets"]
        tensors[name] = torch.from_numpy(np.frombuffer(body[b:e], dtype=DTYPES[t["dtype"]]).reshape(t["shape"]).copy())
    return meta, tensors


class GATLayer(torch.nn.Module if torch else object):
    """PyG's GATConv (add_self_loops, LeakyReLU 0.2): alpha_ij = softmax_j(LeakyReLU(a_src . W x_j
    + a_dst . W x_i)) over i's incoming edges and itself; out_i = sum_j alpha_ij W x_j, heads
    concatenated or averaged, plus the bias; ELU where the config says so."""

    def __init__(self, cfg, in_dim, slope):
        super().__init__()
        self.h, self.f, self.concat, self.elu, self.slope = cfg["heads"], cfg["channels"], cfg["concat"], cfg["elu"], slope
        self.lin = torch.nn.Linear(in_dim, self.h * self.f, bias=False)
        self.att_src = torch.nn.Parameter(torch.zeros(1, self.h, self.f))
        self.att_dst = torch.nn.Parameter(torch.zeros(1, self.h, self.f))
        self.bias = torch.nn.Parameter(torch.zeros(self.h * self.f if self.concat else self.f))

    def forward(self, x, src, dst):
        n = x.shape[0]
        z = self.lin(x).view(n, self.h, self.f)
        e = torch.nn.functional.leaky_relu((z * self.att_src).sum(-1)[src] + (z * self.att_dst).sum(-1)[dst], self.slope)
        top = torch.full((n, self.h), -torch.inf, dtype=e.dtype).scatter_reduce(0, dst[:, None].expand_as(e), e, "amax")
        w = torch.exp(e - top[dst])
        alpha = w / torch.zeros(n, self.h, dtype=e.dtype).index_add(0, dst, w)[dst]
        out = torch.zeros(n, self.h, self.f, dtype=z.dtype).index_add(0, dst, alpha[:, :, None] * z[src])
        out = out.reshape(n, self.h * self.f) if self.concat else out.mean(1)
        out = out + self.bias
        return torch.nn.functional.elu(out) if self.elu else out


class LinkModel(torch.nn.Module if torch else object):
    """GAT encoder over GloVe node features, MLP link predictor on h_u * h_v, and the support
    head's parameters (loaded, not used for link logits)."""

    def __init__(self, config):
        super().__init__()
        assert config["features"] == "glove", "this test covers GloVe features"
        self.self_loops = config["self_loops"]
        dims, layers = [config["glove_dim"]], []
        for layer in config["layers"]:
            layers.append(GATLayer(layer, dims[-1], config["negative_slope"]))
            dims.append(layer["heads"] * layer["channels"] if layer["concat"] else layer["channels"])
        self.gat = torch.nn.ModuleList(layers)
        hidden, out = config["predictor_hidden"], dims[-1]
        self.predictor = torch.nn.Module()
        self.predictor.fc1, self.predictor.fc2 = torch.nn.Linear(out, hidden), torch.nn.Linear(hidden, 1)
        if config.get("support_hidden", 0) > 0:
            s = config["support_hidden"]
            self.support = torch.nn.Module()
            self.support.fc1 = torch.nn.Linear(out, s)
            self.support.fc2 = torch.nn.Linear(s, 1, bias=False)
            self.support.holder = torch.nn.Linear(out, 1, bias=False)

    def forward(self, x, edge_index, pairs):
        src, dst = edge_index
        if self.self_loops:  # GATConv's add_self_loops
            loops = torch.arange(x.shape[0])
            src, dst = torch.cat([src, loops]), torch.cat([dst, loops])
        h = x
        for layer in self.gat:
            h = layer(h, src, dst)
        z = h[pairs[0]] * h[pairs[1]]
        return self.predictor.fc2(torch.relu(self.predictor.fc1(z))).squeeze(1)


@unittest.skipIf(torch is None and not IN_CI, "python3-torch is not installed (scripts/setup.sh installs it)")
class TorchExport(TempDirCase):
    def test_pytorch_reads_the_weights_and_its_logits_equal_gnnavs(self):
        self.assertIsNotNone(torch, "CI=true but python3-torch is missing")
        build = os.path.dirname(os.path.dirname(os.environ["GNNAV_BIN"]))
        model = need(os.path.join(build, "link-thor101.safetensors"), "the build's default link model (scripts/build.sh)")
        graph = need(os.path.join(build, "graph-thor101"), "the build's VG graph (scripts/build.sh)")
        out = os.path.join(self.tmp, "torch.safetensors")
        r = run("model", "export", model, "--torch", "--graph", graph, "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        meta, t = read_safetensors(out)
        config = json.loads(meta["gnnav_config"])
        self.assertEqual(list(t["gat.0.lin.weight"].shape), [64, 100])  # PyG's [out, in]
        self.assertEqual(list(t["gat.0.att_src"].shape), [1, 8, 8])
        self.assertEqual(list(t["gat.0.bias"].shape), [64])

        net = LinkModel(config)
        state = {k: v for k, v in t.items() if not (k.startswith("check.") or k in ("edge_index", "node_features"))}
        net.load_state_dict(state, strict=True)  # every name and shape as PyTorch expects them
        with torch.no_grad():
            logits = net(t["node_features"], t["edge_index"], t["check.pairs"]).double()
        want = t["check.logits"]
        self.assertGreater(len(want), 100)
        # Both sides compute in float32, whose spacing at |logit| 128-256 is 1.5e-5: the rule is
        # 1e-5 absolute for |logit| <= 1 and 1e-5 relative above.
        diff = (logits - want).abs()
        worst = (diff / want.abs().clamp(min=1.0)).max().item()
        print(f"{len(want)} test pairs, logits in [{want.min().item():.2f}, {want.max().item():.2f}]: largest difference "
              f"{diff.max().item():.2e} absolute, {worst:.2e} relative (of max(1, |logit|))")
        self.assertLess(worst, 1e-5)

    def test_a_transposed_square_weight_would_be_caught(self):
        # The failure the layout exists to prevent: a square weight loads either way round, and
        # only the logits tell. Transposing gat.1.lin.weight back must move them.
        self.assertIsNotNone(torch, "CI=true but python3-torch is missing")
        build = os.path.dirname(os.path.dirname(os.environ["GNNAV_BIN"]))
        model = need(os.path.join(build, "link-thor101.safetensors"), "the build's default link model (scripts/build.sh)")
        graph = need(os.path.join(build, "graph-thor101"), "the build's VG graph (scripts/build.sh)")
        out = os.path.join(self.tmp, "torch.safetensors")
        self.assertEqual(run("model", "export", model, "--torch", "--graph", graph, "--out", out).returncode, 0)
        meta, t = read_safetensors(out)
        net = LinkModel(json.loads(meta["gnnav_config"]))
        state = {k: v for k, v in t.items() if not (k.startswith("check.") or k in ("edge_index", "node_features"))}
        state["gat.1.lin.weight"] = state["gat.1.lin.weight"].t().contiguous()
        net.load_state_dict(state, strict=True)
        with torch.no_grad():
            logits = net(t["node_features"], t["edge_index"], t["check.pairs"]).double()
        self.assertGreater((logits - t["check.logits"]).abs().max().item(), 1e-3)

    def test_a_model_of_another_graph_is_refused(self):
        tiny = os.path.join(os.environ["GNNAV_SOURCE_DIR"], "tests", "fixtures", "models", "tiny.safetensors")
        build = os.path.dirname(os.path.dirname(os.environ["GNNAV_BIN"]))
        graph = need(os.path.join(build, "graph-thor101"), "the build's VG graph (scripts/build.sh)")
        r = run("model", "export", tiny, "--torch", "--graph", graph, "--out", os.path.join(self.tmp, "x.safetensors"))
        self.assertEqual(r.returncode, 1)
        self.assertIn("not the model's vocabulary", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "x.safetensors")))


if __name__ == "__main__":
    unittest.main()
