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
        runs = found = visible = 0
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
                where = f"FloorPlan{n} {target}"
                # The first ranking covers the known furniture, best first, with probabilities
                # (this model has no support head: its shares are the link probabilities).
                shares = [a["share"] for a in d["ranking"]]
                self.assertGreater(len(shares), 1, where)
                self.assertEqual(shares, sorted(shares, reverse=True), where)
                self.assertTrue(all(0 <= p <= 1 for p in shares), where)
                # SPL is the shortest path over the path driven, on a success only.
                if d["found"]:
                    self.assertGreaterEqual(d["path_m"] + 1e-6, d["shortest_m"], where)
                    longest = max(d["path_m"], d["shortest_m"])
                    self.assertAlmostEqual(d["spl"], d["shortest_m"] / longest if longest > 0 else 1.0, places=6, msg=where)
                else:
                    self.assertEqual(d["spl"], 0, where)
                runs += 1
                found += d["found"]
                visible += "inside a closed container" not in r.stderr
        self.assertGreater(runs, 3 * len(kitchens), "most kitchens hold these objects")
        # Ideal detection: the searcher finds nearly every target that is not shut in (the
        # model, 150 epochs of learned features, matters little for that: the searcher looks on).
        self.assertGreaterEqual(found, 0.85 * visible, f"{found} found of {visible} visible")
        print(f"\n{runs} searches, {visible} with a visible target, {found} found")
        with open(os.path.join(self.tmp, "1_Knife.png"), "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")


class Homes(TempDirCase):
    """`gnnav search --home N`: the same searcher in a whole home of four floorplans
    (sim/home_world.h), with its picture; a bad home or a missing --data is refused."""

    @classmethod
    def setUpClass(cls):
        build = os.path.dirname(os.path.dirname(os.environ["GNNAV_BIN"]))
        cls.model = need(os.path.join(build, "link-thor101.safetensors"), "the build's default link model (scripts/build.sh)")
        cls.data = os.path.dirname(os.path.dirname(need("thor/scenes/FloorPlan421.json")))
        cls.profile = need("thor/cos_pomdp/detector_params.csv")

    def test_a_search_in_a_home_of_four_rooms(self):
        png = os.path.join(self.tmp, "home.png")
        found = 0
        for target, seed in [("Knife", 2), ("AlarmClock", 2), ("RemoteControl", 2), ("SoapBar", 2)]:
            r = run("search", "--model", self.model, "--home", "22", "--data", self.data, "--target", target,
                    "--seed", str(seed), "--detector-profile", self.profile, "--max-steps", "300", "--json",
                    "--png", png)
            self.assertEqual(r.returncode, 0, r.stderr)
            d = json.loads(r.stdout)
            self.assertEqual(d["scene"], "Home22")
            # The known map is the furniture of all four rooms: far more than one room's.
            self.assertGreater(len(d["ranking"]), 40, target)
            self.assertLessEqual(d["steps"], 300)
            found += d["found"]
        self.assertGreaterEqual(found, 3)  # the same searcher, now across walls and doors
        with open(png, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_bad_homes_are_refused(self):
        r = run("search", "--model", self.model, "--home", "31", "--data", self.data, "--target", "Knife")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("--home", r.stderr)
        r = run("search", "--model", self.model, "--home", "3", "--target", "Knife")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("--data", r.stderr)
        empty = os.path.join(self.tmp, "thor")
        os.makedirs(os.path.join(empty, "scenes"))
        r = run("search", "--model", self.model, "--home", "3", "--data", empty, "--target", "Knife")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("FloorPlan3.json", r.stderr)
        r = run("search", "--model", self.model, "--home", "3", "--data", self.data, "--target", "Spaceship")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("no object of type Spaceship in this home", r.stderr)
