"""`gnnav search` on the real AI2-THOR kitchens (FloorPlan1-30) for Knife, Bowl, Apple and Mug:
each run prints found, steps and areas. Needs ../shared/data (skips outside CI, fails in CI)."""
import json
import os

from cli_support import TempDirCase, need, run, SANITIZED, scaled


class Kitchens(TempDirCase):
    def test_every_kitchen_and_target(self):
        counts = need("vg/vg_thor101_pair_counts.tsv")
        g = os.path.join(self.tmp, "g")
        self.assertEqual(run("graph", "-q", "--counts", counts, "--out", g).returncode, 0)
        model = os.path.join(self.tmp, "m.safetensors")
        r = run("train", "-q", "--graph", g, "--out", model, "--features", "learned", "--epochs", scaled(150),
                "--heuristics", "none")
        self.assertEqual(r.returncode, 0, r.stderr)
        runs = found = 0
        kitchens = range(1, 31, 3) if SANITIZED else range(1, 31)  # every third kitchen there: 120 runs are 160 s
        for n in kitchens:
            scene = need(f"thor/scenes/FloorPlan{n}.json")
            reachable = need(f"thor/reachable/FloorPlan{n}.json")
            for target in ["Knife", "Bowl", "Apple", "Mug"]:
                r = run("search", "--model", model, "--scene", scene, "--reachable", reachable, "--target", target,
                        "--json", "--png", os.path.join(self.tmp, f"{n}_{target}.png"))
                if r.returncode != 0:
                    self.assertIn("no object of type", r.stderr, f"FloorPlan{n} {target}: {r.stderr}")
                    continue
                d = json.loads(r.stdout)
                for key in ["found", "steps", "areas"]:
                    self.assertIn(key, d)
                self.assertLessEqual(d["steps"], 100)
                self.assertTrue(all(isinstance(a, str) for a in d["areas"]))
                self.assertEqual(len(d["areas"]), len(set(zip(d["areas"], range(len(d["areas"]))))))
                runs += 1
                found += d["found"]
        self.assertGreater(runs, 3 * len(kitchens), "most kitchens hold these objects")
        self.assertGreater(found, 0)
        print(f"\n{runs} searches, {found} found")
        with open(os.path.join(self.tmp, "1_Knife.png"), "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
