"""`gnnav eval linkpred-thor` on the real AI2-THOR floorplans with a model trained on the VG counts
between THOR classes (needs ../shared/data: skips outside CI, fails in CI), and its errors."""
import json
import os

from cli_support import TempDirCase, need, run, SANITIZED, scaled


class LinkPredThor(TempDirCase):
    def test_report_on_the_real_floorplans(self):
        counts = need("vg/vg_thor101_pair_counts.tsv")
        thor = os.path.dirname(need("thor/scenes/FloorPlan1.json"))
        thor = os.path.dirname(thor)
        g = os.path.join(self.tmp, "g")
        self.assertEqual(run("graph", "-q", "--counts", counts, "--out", g).returncode, 0)
        model = os.path.join(self.tmp, "m.safetensors")
        r = run("train", "-q", "--graph", g, "--out", model, "--features", "learned", "--epochs", scaled(100), "--heuristics", "none")
        self.assertEqual(r.returncode, 0, r.stderr)
        report = os.path.join(self.tmp, "r.json")
        r = run("eval", "linkpred-thor", "--model", model, "--data", thor, "--graph", g, "--report", report, "-q")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stdout, "")
        with open(report) as f:
            d = json.load(f)
        for key in ["accuracy", "balanced_accuracy", "auc", "accuracy_balanced_sample"]:
            self.assertGreaterEqual(d[key], 0.0)
            self.assertLessEqual(d[key], 1.0)
        self.assertEqual(sorted(d["per_room_type"]), ["bathroom", "bedroom", "kitchen", "living_room"])
        self.assertEqual(d["scenes"], 120)
        self.assertIn("Floor", d["dropped_structure"])
        self.assertNotIn("Floor", d["categories"])
        self.assertGreater(len(d["categories"]), 90)
        for m in ["gnn", "gnn_isolated", "vg_count", "common_neighbours", "adamic_adar", "katz"]:
            self.assertIn(m, d["methods"])
        # The built-in aliases map AI2-THOR 5.0 names onto the old class list.
        self.assertEqual(d["mapping"]["DiningTable"]["category"], "tabletop")
        # vg_count is the graph itself: its positives are exactly the THOR pairs that are VG edges.
        vg = d["methods"]["vg_count"]["all"]
        self.assertGreater(vg["linked"], 0)
        self.assertEqual(vg["pairs"], d["pairs"])
        with open(os.path.join(self.tmp, "r.md")) as f:
            md = f.read()
        self.assertIn("| gnn |", md)
        self.assertIn("kitchen", md)

    def test_a_directory_without_floorplans_is_an_error(self):
        model = os.path.join(os.environ["GNNAV_SOURCE_DIR"], "tests", "fixtures", "models", "tiny.safetensors")
        r = run("eval", "linkpred-thor", "--model", model, "--data", self.tmp, "--counts",
                os.path.join(os.environ["GNNAV_SOURCE_DIR"], "tests", "fixtures", "models", "tiny.safetensors"))
        self.assertEqual(r.returncode, 1)
        self.assertIn("scenes", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "r.json")))

    def test_help(self):
        r = run("eval", "linkpred-thor", "--help")
        self.assertEqual(r.returncode, 0)
        self.assertIn("--report", r.stdout)


class SearchBenchmark(TempDirCase):
    def test_cos_set_with_gnn_and_random(self):
        counts = need("vg/vg_thor101_pair_counts.tsv")
        thor = os.path.dirname(os.path.dirname(need("thor/scenes/FloorPlan21.json")))
        g = os.path.join(self.tmp, "g")
        self.assertEqual(run("graph", "-q", "--counts", counts, "--out", g).returncode, 0)
        model = os.path.join(self.tmp, "m.safetensors")
        r = run("train", "-q", "--graph", g, "--out", model, "--features", "learned", "--epochs", scaled(100), "--heuristics", "none")
        self.assertEqual(r.returncode, 0, r.stderr)
        report = os.path.join(self.tmp, "s.json")
        pngs = os.path.join(self.tmp, "png")
        r = run("eval", "search", "--model", model, "--data", thor, "--set", "cos21-30", "--methods", "gnn,random",
                "--report", report, "--png-dir", pngs, "-q")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(report) as f:
            d = json.load(f)
        self.assertEqual(d["settings"]["set"], "cos21-30")
        self.assertEqual(d["settings"]["max_steps"], 100)
        self.assertIn("seed", d)
        rooms = ["kitchen", "living_room", "bedroom", "bathroom"]
        sr = {}
        for m in ["gnn", "random"]:
            for room in rooms:
                s = d["methods"][m][room]
                self.assertGreaterEqual(s["episodes"], 30, f"{m} {room}")
                self.assertTrue(0 <= s["success_rate"] <= 1 and 0 <= s["spl"] <= s["success_rate"] + 1e-9)
            sr[m] = sum(d["methods"][m][room]["success_rate"] for room in rooms)
        # The same episodes for every method.
        eps = {m: [(e["scene"], e["target"], tuple(e["start"])) for e in d["episodes"] if e["method"] == m] for m in sr}
        self.assertEqual(eps["gnn"], eps["random"])
        # The learned prior beats random walking.
        if not SANITIZED:  # a tenth of the training there
            self.assertGreater(sr["gnn"], sr["random"])
        for room in rooms:
            for m in ["gnn", "random"]:
                with open(os.path.join(pngs, f"{room}_{m}.png"), "rb") as f:
                    self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        with open(os.path.join(self.tmp, "s.md")) as f:
            self.assertIn("| gnn |", f.read())

    def test_unknown_method_and_set_are_errors(self):
        model = os.path.join(os.environ["GNNAV_SOURCE_DIR"], "tests", "fixtures", "models", "tiny.safetensors")
        thor = os.path.dirname(os.path.dirname(need("thor/scenes/FloorPlan21.json")))
        r = run("eval", "search", "--model", model, "--data", thor, "--methods", "gnn,oracle", "-q")
        self.assertEqual(r.returncode, 1)
        self.assertIn("unknown method \"oracle\"", r.stderr)
        r = run("eval", "search", "--model", model, "--data", thor, "--set", "cos1-5", "-q")
        self.assertEqual(r.returncode, 1)
        self.assertIn("unknown episode set", r.stderr)
