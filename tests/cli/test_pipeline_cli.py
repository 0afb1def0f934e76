"""`gnnav pipeline`: the embedded default end to end, a sweep with its comparison table, a
restarted job keeping finished runs, the real-data job, and config errors with line and column."""
import json
import os
import subprocess
import unittest

from cli_support import BIN, SANITIZED, TempDirCase, need, run

EMB = os.environ.get("GNNAV_EMBEDDINGS", "")


def need_embeddings():
    if not EMB or not os.path.exists(EMB):
        raise unittest.SkipTest("no word-vector cache (GNNAV_EMBEDDINGS)")


class EmbeddedDefault(TempDirCase):
    def test_whole_pipeline_on_the_sample(self):
        need_embeddings()
        out = os.path.join(self.tmp, "job")
        p = run("pipeline", "--out", out, timeout=900)
        self.assertEqual(p.returncode, 0, p.stderr)
        lines = p.stdout.strip().splitlines()
        self.assertLessEqual(len(lines), 24, "the summary fits one screen")
        for word in ("graph", "model", "search", "plan", "record"):
            self.assertTrue(any(l.strip().startswith(word) for l in lines), f"no {word} line in:\n{p.stdout}")
        record = json.load(open(os.path.join(out, "pipeline.json")))
        self.assertEqual(record["runs"], 1)
        self.assertGreater(record["graph"]["categories"], 50)
        # The exported model is a whole, loadable model file.
        inspect = run("model", "inspect", os.path.join(out, "model.safetensors"))
        self.assertEqual(inspect.returncode, 0, inspect.stderr)
        comparison = json.load(open(os.path.join(out, "comparison.json")))
        self.assertEqual(len(comparison["runs"]), 1)
        # The embedded default is large enough to judge, and the learned model beats the counting
        # heuristics on its held-out test edges; the summary shows both.
        self.assertGreaterEqual(record["graph"]["test_edges"], 100)
        train = json.load(open(os.path.join(comparison["runs"][0]["dir"], "train.json")))
        best_h = max(train["heuristics"].values(), key=lambda h: h["test_auc"])
        self.assertGreater(train["test_auc"], best_h["test_auc"])
        self.assertGreater(train["test_accuracy"], best_h["test_accuracy"])
        self.assertTrue(any(l.strip().startswith("baseline") for l in lines), p.stdout)
        # A search for an object the robot does not know, with the explained ranking.
        search = json.load(open(os.path.join(out, "search.json")))
        self.assertEqual(search["target"], "Book")
        self.assertGreaterEqual(len(search["areas"]), 1)
        self.assertGreaterEqual(len(search["ranking"]), 10, "enough furniture that the order matters")
        # Ranked by the support head's shares, which are a distribution and do not all tie.
        shares = [r["share"] for r in search["ranking"]]
        self.assertEqual(shares, sorted(shares, reverse=True))
        self.assertAlmostEqual(sum(shares), 1.0, places=5)
        self.assertGreater(shares[0], 2 * shares[3], "the first area stands out: " + str(shares[:4]))
        self.assertTrue(all(0 <= r["probability"] <= 1 for r in search["ranking"]))
        self.assertTrue(any(r["because"] for r in search["ranking"]), "some candidate is explained by its neighbours")
        self.assertNotIn("Book", [r["type"] for r in search["ranking"]])
        with open(os.path.join(out, "search.png"), "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        plan = json.load(open(os.path.join(out, "plan.json")))
        self.assertEqual(plan["goal"], "cut bread knife")
        self.assertTrue(plan["found"])
        self.assertGreaterEqual(plan["search_steps"], 1, "the knife is in a closed drawer, unseen: the plan searches for it")
        sim = json.load(open(os.path.join(out, "plan-simulated.json")))
        self.assertIn("exe_success", sim)
        self.assertGreater(len(sim["trace"]), 0)


class Sweeps(TempDirCase):
    def config(self, text):
        path = os.path.join(self.tmp, "job.yaml")
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_sweep_writes_a_run_per_point_and_a_comparison(self):
        need_embeddings()
        cfg = self.config(f"name: sw\nout: sw\nembeddings: {EMB}\ngraph: {{source: sample}}\n"
                          f"train: {{epochs: {5 if SANITIZED else 30}, heuristics: none}}\nsweep:\n  seed: [1, 2]\n  lr: [0.01, 0.003]\n")
        p = run("pipeline", "--config", cfg, timeout=900)
        self.assertEqual(p.returncode, 0, p.stderr)
        out = os.path.join(self.tmp, "sw")
        comparison = json.load(open(os.path.join(out, "comparison.json")))
        names = [r["name"] for r in comparison["runs"]]
        self.assertEqual(names, ["seed=1,lr=0.01", "seed=1,lr=0.003", "seed=2,lr=0.01", "seed=2,lr=0.003"])
        best = max(comparison["runs"], key=lambda r: r["val_auc"])
        self.assertEqual(comparison["best_run"], best["run"], "the best run is chosen by validation AUC")
        for r in comparison["runs"]:
            report = json.load(open(os.path.join(r["dir"], "train.json")))
            self.assertEqual(report["seed"], int(r["options"]["seed"]))
            self.assertAlmostEqual(report["optimizer"]["lr"], float(r["options"]["lr"]), places=6)
        with open(os.path.join(out, "comparison.md")) as f:
            md = f.read()
        self.assertIn("| seed | lr |", md)
        self.assertEqual(md.count("(best)"), 1)
        # The exported model is the best run's, byte for byte.
        with open(os.path.join(out, "model.safetensors"), "rb") as a, open(os.path.join(best["dir"], "model.safetensors"), "rb") as b:
            self.assertEqual(a.read(), b.read())
        # The runs trained side by side (one per core), each on one thread, so that their
        # weights do not depend on the machine.
        record = json.load(open(os.path.join(out, "pipeline.json")))
        self.assertEqual(record["jobs"], max(1, min(4, len(os.sched_getaffinity(0)))))
        for r in comparison["runs"]:
            self.assertEqual(json.load(open(os.path.join(r["dir"], "train.json")))["threads"], 1)
        # Run again: every finished run is kept, none retrained.
        p = run("pipeline", "--config", cfg, timeout=900)
        self.assertEqual(p.returncode, 0, p.stderr)
        again = json.load(open(os.path.join(out, "comparison.json")))
        self.assertTrue(all(r["reused"] for r in again["runs"]))
        self.assertEqual([r["val_auc"] for r in again["runs"]], [r["val_auc"] for r in comparison["runs"]])
        # One after another, the same runs give the same weights as side by side.
        weights = [open(os.path.join(r["dir"], "model.safetensors"), "rb").read() for r in comparison["runs"]]
        p = run("pipeline", "--config", cfg, "--jobs", "1", "--force", "-q", timeout=900)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(json.load(open(os.path.join(out, "pipeline.json")))["jobs"], 1)
        serial = json.load(open(os.path.join(out, "comparison.json")))
        self.assertFalse(any(r["reused"] for r in serial["runs"]))
        self.assertEqual([open(os.path.join(r["dir"], "model.safetensors"), "rb").read() for r in serial["runs"]], weights)

    def test_a_failing_run_beside_others_fails_the_job(self):
        need_embeddings()
        # The second run's learning rate is refused by the trainer; the first still finishes,
        # and the job exits 1 with the failing run's log, exporting nothing.
        cfg = self.config(f"name: bad\nout: bad\nembeddings: {EMB}\ngraph: {{source: sample}}\n"
                          "train: {epochs: 3, heuristics: none}\nsweep:\n  lr: [0.01, -1]\n")
        p = run("pipeline", "--config", cfg, "--jobs", "2", timeout=900)
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn("the train lr=-1 stage exited with status", p.stderr)
        out = os.path.join(self.tmp, "bad")
        self.assertTrue(os.path.exists(os.path.join(out, "runs", "001", "model.safetensors")))
        self.assertFalse(os.path.exists(os.path.join(out, "model.safetensors")))

    def test_config_errors_name_the_line_and_column(self):
        cases = [
            ("name: x\ntrian: {epochs: 3}\n", ":2:1:", "unknown key 'trian'"),
            ("train:\n  epochs: 3\n  learning_rate: 0.1\n", ":3:3:", "not a gnnav train option"),
            ("sweep:\n  seed: 3\n", ":2:9:", "expected a list"),
            ("graph:\n  source: vg\n", ":2:3:", "needs files"),
            ("graph: {source: wikipedia}\n", ":1:17:", "expected sample, vg or counts"),
            ("train: [1, 2\n", ":2:", "not valid YAML"),
            ("train: {epochs: 3}\nsweep: {epochs: [1, 2]}\n", ":2:9:", "also fixed under train"),
            ("home_search: {home: 31, data: ., target: Book}\n", ":1:21:", "expected a home from 1 to 30"),
            ("home_search: {home: 2}\n", ":1:14:", "home_search: needs data:"),
        ]
        for text, where, what in cases:
            with self.subTest(text=text):
                cfg = self.config(text)
                p = run("pipeline", "--config", cfg, "--out", os.path.join(self.tmp, "never"))
                self.assertEqual(p.returncode, 1, p.stderr)
                self.assertIn(cfg + where, p.stderr)
                self.assertIn(what, p.stderr)
                self.assertFalse(os.path.exists(os.path.join(self.tmp, "never", "model.safetensors")))

    def test_a_failing_stage_is_reported_with_its_log(self):
        need_embeddings()
        cfg = self.config(f"embeddings: {EMB}\ngraph: {{source: counts, files: [missing.tsv]}}\n")
        p = run("pipeline", "--config", cfg, "--out", os.path.join(self.tmp, "job"))
        self.assertEqual(p.returncode, 1)
        self.assertIn("the graph stage exited with status 1", p.stderr)
        self.assertIn("missing.tsv", p.stderr)


class RealData(TempDirCase):
    def test_thor101_job_with_zero_shot_evaluation(self):
        need_embeddings()
        counts = need("vg/vg_thor101_pair_counts.tsv")
        thor = need("thor")
        cfg = os.path.join(self.tmp, "job.yaml")
        with open(cfg, "w") as f:
            f.write(f"name: real\nembeddings: {EMB}\ngraph: {{source: counts, files: [{counts}]}}\n"
                    f"evaluate: {{thor: {thor}}}\nsearch: {{scene: {thor}/scenes/FloorPlan1.json, target: Mug}}\n"
                    f"home_search: {{home: 1, data: {thor}, target: SoapBar}}\n"
                    + ("train: {epochs: 20, heuristics: cheap}\n" if SANITIZED else ""))  # a tenth of the epochs there
        p = run("pipeline", "--config", cfg, "--out", os.path.join(self.tmp, "job"), timeout=900)
        self.assertEqual(p.returncode, 0, p.stderr)
        comparison = json.load(open(os.path.join(self.tmp, "job", "comparison.json")))
        r = comparison["runs"][0]
        if not SANITIZED:  # the thresholds need the full training
            self.assertGreater(r["thor_accuracy_balanced_sample"], 0.5)
            self.assertGreater(r["test_auc"], 0.6)
        self.assertIn("THOR", p.stdout)
        search = json.load(open(os.path.join(self.tmp, "job", "search.json")))
        self.assertEqual(search["scene"], "FloorPlan1")
        # The summary shows one search in a whole home too, with its picture.
        home = json.load(open(os.path.join(self.tmp, "job", "home-search.json")))
        self.assertEqual(home["scene"], "Home1")
        self.assertIn("home      SoapBar in Home1:", p.stdout)
        self.assertTrue(os.path.exists(os.path.join(self.tmp, "job", "home-search.png")))


if __name__ == "__main__":
    unittest.main()
