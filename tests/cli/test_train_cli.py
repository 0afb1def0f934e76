"""Command-line tests of `gnnav train` and `gnnav model`: the report contract, the model file
read back by Python's json and numpy alone, bad inputs, and training on the real graphs
(skipped outside CI when ../shared/data or the word vectors are missing; fails in CI)."""
import json
import math
import os
import subprocess
import unittest

from cli_support import BIN, SRC, DATA, SANITIZED, TempDirCase, need, run, scaled

EMB = os.environ.get("GNNAV_EMBEDDINGS", "")
REPORT_KEYS = ["epochs_run", "epoch_seconds_median", "peak_rss_bytes", "val_auc", "test_accuracy", "test_auc",
               "test_ap", "heuristics"]


class Base(TempDirCase):
    def graph(self, *args, name="g"):
        out = os.path.join(self.tmp, name)
        r = run("graph", "-q", "--out", out, *args)
        self.assertEqual(r.returncode, 0, r.stderr)
        return out

    def train(self, graph, *args, name="m"):
        model = os.path.join(self.tmp, name + ".safetensors")
        report = os.path.join(self.tmp, name + ".json")
        r = run("train", "-q", "--graph", graph, "--out", model, "--report", report, *args)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(report) as f:
            return model, json.load(f)


class Contract(Base):
    def test_report_model_and_curve(self):
        g = self.graph("--predicates", "all")
        model, rep = self.train(g, "--features", "learned", "--epochs", "30", "--threads", "2")
        for key in REPORT_KEYS:
            self.assertIn(key, rep)
        self.assertEqual(set(rep["heuristics"]), {"adamic_adar", "common_neighbours", "preferential_attachment", "katz"})
        for h in rep["heuristics"].values():
            self.assertIn("test_accuracy", h)
            self.assertIn("test_auc", h)
        self.assertLessEqual(rep["epochs_run"], 30)
        self.assertTrue(0 <= rep["test_auc"] <= 1)
        with open(rep["training_curve"], "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        r = run("model", "inspect", model)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("gat.0.lin.weight", r.stdout)

    def test_python_reads_the_model_with_json_and_numpy_alone(self):
        g = self.graph("--predicates", "all")
        model, _ = self.train(g, "--features", "learned", "--epochs", "5")
        ours = json.loads(run("model", "inspect", model, "--json", "--tensor", "gat.0.att_src").stdout)
        py = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "tests", "cli", "read_safetensors.py"), model,
                             "gat.0.att_src"], capture_output=True, text=True)
        self.assertEqual(py.returncode, 0, py.stderr)
        theirs = json.loads(py.stdout)
        self.assertEqual(len(theirs["values"]), len(ours["values"]))
        for a, b in zip(theirs["values"], ours["values"]):
            self.assertTrue(math.isclose(a, b, rel_tol=1e-6, abs_tol=1e-7), (a, b))
        for key in ["gnnav_format_version", "gnnav_config", "gnnav_vocabulary", "gnnav_calibration", "gnnav_checksum",
                    "gnnav_training_data_hash", "gnnav_features_source", "gnnav_metrics"]:
            self.assertIn(key, theirs["metadata_keys"])
        self.assertEqual(theirs["shapes"]["gat.0.att_src"], [8, 8])
        self.assertEqual(theirs["config"]["layers"][0]["heads"], 8)
        self.assertIn("knife", theirs["vocabulary"])

    def test_same_seed_same_bytes(self):
        g = self.graph("--predicates", "all")
        a, _ = self.train(g, "--features", "learned", "--epochs", "10", "--seed", "7", "--threads", "2", name="a")
        b, _ = self.train(g, "--features", "learned", "--epochs", "10", "--seed", "7", "--threads", "2", name="b")
        self.assertEqual(open(a, "rb").read(), open(b, "rb").read())

    def test_bad_inputs(self):
        g = self.graph("--predicates", "all")
        bad = os.path.join(self.tmp, "bad.gnng")
        data = bytearray(open(os.path.join(g, "graph.gnng"), "rb").read())
        data[200] ^= 0x55
        open(bad, "wb").write(bytes(data))
        out = os.path.join(self.tmp, "never.safetensors")
        r = run("train", "--graph", bad, "--out", out, "--features", "learned")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("byte", r.stderr)
        self.assertFalse(os.path.exists(out))
        # Without --embeddings or GNNAV_EMBEDDINGS, train uses the build's vectors (the README's
        # command as written); a named file that is not there is an error naming it.
        env_less = dict(os.environ)
        env_less.pop("GNNAV_EMBEDDINGS", None)
        build_vectors = os.path.join(os.path.dirname(os.path.dirname(BIN)), "wink-glove-100d.gnnv")
        if os.path.exists(build_vectors):
            ok = os.path.join(self.tmp, "default_vectors.safetensors")
            r = subprocess.run([BIN, "train", "-q", "--graph", g, "--out", ok, "--epochs", "3", "--heuristics", "none"],
                               capture_output=True, text=True, env=env_less)
            self.assertEqual(r.returncode, 0, r.stderr)
        env_less["GNNAV_EMBEDDINGS"] = os.path.join(self.tmp, "no_such_vectors.gnnv")
        r = subprocess.run([BIN, "train", "--graph", g, "--out", out], capture_output=True, text=True, env=env_less)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("no_such_vectors.gnnv", r.stderr)
        r = run("model", "inspect", bad)
        self.assertNotEqual(r.returncode, 0)
        r = run("train", "--graph", g, "--out", out, "--features", "learned", "--lr", "1e30", "--epochs", "20")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("diverged", r.stderr)
        self.assertFalse(os.path.exists(out))


class RealGraphs(Base):
    def test_train_on_both_real_graphs(self):
        emb = need(EMB or "/nonexistent/wink-glove-100d.gnnv", "the word-vector cache (scripts/build.sh imports it)")
        for tsv, extra in [("vg150_train_triplet_counts.tsv", ["--predicates", "all"]), ("vg_thor101_pair_counts.tsv", [])]:
            with self.subTest(tsv=tsv):
                g = self.graph("--counts", need(os.path.join("vg", tsv)), *extra, name=tsv)
                quick = ["--epochs", scaled(300), "--heuristics", "cheap"] if SANITIZED else []
                _, rep = self.train(g, "--embeddings", emb, *quick, name=tsv)
                for key in REPORT_KEYS:
                    self.assertIn(key, rep)
                if not SANITIZED:
                    self.assertGreater(rep["test_auc"], 0.7, tsv)
                self.assertEqual(len(rep["features"]["missing"]) < 5, True, rep["features"]["missing"])


if __name__ == "__main__":
    unittest.main()


def model_checksum(path):
    """The FNV-1a checksum of a model's tensors and its calibration: equal for equal weights."""
    import struct
    with open(path, "rb") as f:
        data = f.read()
    (n,) = struct.unpack("<Q", data[:8])
    meta = json.loads(data[8:8 + n])["__metadata__"]
    return meta["gnnav_checksum"], meta["gnnav_calibration"]


class KillAndResume(Base):
    def test_sigkill_at_a_random_epoch_then_resume_gives_the_same_weights(self):
        import random
        import signal
        import time
        counts = need("vg/vg150_train_triplet_counts.tsv")
        g = self.graph("--counts", counts, "--predicates", "all")
        n = scaled(400)
        common = ["--features", "learned", "--epochs", n, "--patience", n, "--heuristics", "none", "--seed", "3"]
        full, _ = self.train(g, *common, name="full")
        cp = os.path.join(self.tmp, "cp")
        killed = os.path.join(self.tmp, "killed.safetensors")
        p = subprocess.Popen([BIN, "train", "-q", "--graph", g, "--out", killed, "--checkpoint-dir", cp,
                              "--checkpoint-every", "5", *common], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        ckpt = os.path.join(cp, "checkpoint.safetensors")
        deadline = time.time() + 120
        while not os.path.exists(ckpt) and p.poll() is None and time.time() < deadline:
            time.sleep(0.02)
        time.sleep(random.Random().uniform(0.0, 1.5))  # a random epoch
        p.send_signal(signal.SIGKILL)
        p.wait()
        self.assertEqual(p.returncode, -signal.SIGKILL, "training ended before it could be killed: make it longer")
        self.assertFalse(os.path.exists(killed), "a killed run left a model file")
        self.assertTrue(os.path.exists(ckpt))
        # A kill during a checkpoint write may leave that write's temporary beside it (the next
        # writer clears it); the checkpoint itself is the last whole one, as the resume shows.
        others = [f for f in os.listdir(cp) if f != "checkpoint.safetensors"]
        self.assertTrue(all(f.startswith("checkpoint.safetensors.tmp-") for f in others), others)
        self.assertLessEqual(len(others), 1, others)
        resumed = os.path.join(self.tmp, "resumed.safetensors")
        r = run("train", "-q", "--graph", g, "--out", resumed, "--resume", cp, *common)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(model_checksum(resumed), model_checksum(full))

    def test_a_checkpoint_of_other_options_is_refused(self):
        g = self.graph()
        cp = os.path.join(self.tmp, "cp")
        base = ["--features", "learned", "--epochs", "20", "--heuristics", "none", "--checkpoint-dir", cp, "--checkpoint-every", "5"]
        self.train(g, *base)
        r = run("train", "-q", "--graph", g, "--out", os.path.join(self.tmp, "x.safetensors"), "--features", "learned",
                "--epochs", "20", "--heuristics", "none", "--lr", "0.01", "--resume", cp)
        self.assertEqual(r.returncode, 1)
        self.assertIn("made with other data or options", r.stderr)
