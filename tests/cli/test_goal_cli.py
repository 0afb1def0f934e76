"""`gnnav goal`: training on the real SGL templates (held-out templates, every slot >= 99%), the
one-instruction and --file contracts, and errors. Needs ../shared/data (skips outside CI, fails in CI)."""
import json
import os

from cli_support import TempDirCase, need, run


class Goal(TempDirCase):
    def test_train_then_parse(self):
        templates = need("instructions/sgl_templates.json")
        emb = os.environ.get("GNNAV_EMBEDDINGS", "")
        if not os.path.exists(emb):
            self.skipTest("no GloVe cache (build.sh imports it)")
        model = os.path.join(self.tmp, "goal.safetensors")
        report = os.path.join(self.tmp, "goal.json")
        robust = os.path.join(os.environ["GNNAV_SOURCE_DIR"], "train", "data", "goal_robustness.tsv")
        r = run("goal", "train", "-q", "--templates", templates, "--embeddings", emb, "--out", model, "--report", report,
                "--robustness", robust)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(report) as f:
            d = json.load(f)
        self.assertGreater(d["held_out_templates"], 100)
        for slot in ["action", "object", "subject"]:
            self.assertGreaterEqual(d["test_held_out_templates"][slot], 0.99, slot)
        self.assertEqual(d["robustness"]["total"], 22)
        print(f"\nheld-out templates: {d['test_held_out_templates']}; unseen wording {d['robustness']['right']}/22")

        r = run("goal", "Cut the bread with the knife.", "--model", model)
        self.assertEqual(r.returncode, 0, r.stderr)
        g = json.loads(r.stdout)
        self.assertEqual((g["action"], g["object"], g["subject"]), ("cut", "bread", "knife"))
        self.assertEqual(g["goal"], "cut bread knife")
        for slot in ["action", "object", "subject"]:
            self.assertTrue(0 < g["confidence"][slot] <= 1)

        lines = os.path.join(self.tmp, "lines.txt")
        with open(lines, "w") as f:
            f.write("Pick the apple and place it in the plate.\n\nBring me the mug.\nWash the pan.\n")
        r = run("goal", "--file", lines, "--model", model)
        self.assertEqual(r.returncode, 0, r.stderr)
        goals = [json.loads(line)["goal"] for line in r.stdout.splitlines()]
        self.assertEqual(goals, ["contain apple plate", "contain mug hand", "clean pan sink"])

    def test_errors(self):
        r = run("goal", "--model", os.path.join(self.tmp, "none.safetensors"), "Cut the bread.")
        self.assertEqual(r.returncode, 1)
        self.assertIn("no goal parser there", r.stderr)
        r = run("goal", "--model", os.path.join(self.tmp, "none.safetensors"))
        self.assertEqual(r.returncode, 1)
        self.assertIn("give one instruction", r.stderr)
        bad = os.path.join(self.tmp, "bad.json")
        with open(bad, "w") as f:
            f.write('{"cook": {"complete": [1]}}')
        r = run("goal", "train", "--templates", bad, "--embeddings", bad, "--out", os.path.join(self.tmp, "m"))
        self.assertEqual(r.returncode, 1)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "m")))
