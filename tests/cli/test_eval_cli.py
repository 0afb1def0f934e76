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


ALL_METHODS = ["gnn", "gnn-noupdate", "shuffle", "nearest", "vg-count", "oracle",
               "random", "greedy", "target-pomdp", "cos-pomdp", "cos-pomdp-est"]


def known_map(scene, target, mapping):
    """known_map.h's rule, written again from the scene file: furniture and fixtures (not
    pickupable; pushable furniture included), not the Floor, not of the target's type or model
    category."""
    out = []
    for o in scene.values():
        if o.get("pickupable") or o["objectType"] == "Floor":
            continue
        t = o["objectType"]
        if t == target or (mapping.get(target) is not None and mapping.get(t) == mapping[target]):
            continue
        out.append(o)
    return out


class HomesBenchmark(TempDirCase):
    """`eval search --homes`: every method on whole homes (sim/home_world.h), per target room;
    a small home set, with the build's default model."""

    def test_every_method_in_a_home(self):
        thor = os.path.dirname(os.path.dirname(need("thor/scenes/FloorPlan421.json")))
        build = os.path.dirname(os.path.dirname(os.environ["GNNAV_BIN"]))
        model = need(os.path.join(build, "link-thor101.safetensors"), "the build's default link model (scripts/build.sh)")
        report = os.path.join(self.tmp, "h.json")
        methods = ALL_METHODS if not SANITIZED else ["gnn", "nearest", "random", "target-pomdp"]
        r = run("eval", "search", "--model", model, "--data", thor, "--homes", "cos21-21", "--starts", "1",
                "--max-steps", "200", "--methods", ",".join(methods), "--report", report, "-q")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(report) as f:
            d = json.load(f)
        self.assertEqual(d["settings"]["set"], "homes cos21-21")
        self.assertEqual(d["settings"]["max_steps"], 200)
        rooms = {"kitchen", "living_room", "bedroom", "bathroom"}
        episodes = [e for e in d["episodes"] if e["method"] == "gnn"]
        self.assertGreaterEqual(len(episodes), 8)
        self.assertEqual({e["scene"] for e in d["episodes"]}, {"Home21"})
        self.assertEqual({e["target_room"] for e in episodes}, rooms)  # every room's targets, in one home
        for m in methods:
            self.assertEqual(len([e for e in d["episodes"] if e["method"] == m]), len(episodes), m)
        for e in d["episodes"]:
            self.assertLessEqual(e["steps"], 200)
            self.assertGreater(e["known_objects"], 40, "the known map is the whole home's furniture")
        # The product's searcher finds most targets of one home; random does not.
        found = sum(e["success"] for e in episodes)
        self.assertGreaterEqual(found, 0.6 * len(episodes))
        self.assertLess(sum(e["success"] for e in d["episodes"] if e["method"] == "random"), found)
        with open(report[:-5] + ".md") as f:
            self.assertIn("whole homes cos21-21", f.read())

    def test_homes_take_the_budget_prior_weight_and_rooms_chosen_on_homes_1_to_20(self):
        thor = os.path.dirname(os.path.dirname(need("thor/scenes/FloorPlan421.json")))
        build = os.path.dirname(os.path.dirname(os.environ["GNNAV_BIN"]))
        model = need(os.path.join(build, "link-thor101.safetensors"), "the build's default link model (scripts/build.sh)")
        report = os.path.join(self.tmp, "d.json")
        r = run("eval", "search", "--model", model, "--data", thor, "--homes", "cos22-22", "--starts", "1",
                "--methods", "gnn", "--report", report, "-q")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(report) as f:
            d = json.load(f)
        self.assertEqual(d["settings"]["max_steps"], 300)
        self.assertEqual(d["settings"]["searcher"]["prior_weight"], 0.5)
        # The build's word vectors give the prior its rooms (P(room | target)) unless told otherwise.
        self.assertEqual(d["settings"]["room_prior"], {"word_vectors": True, "sharpness": 50, "context_weight": 1})

    def test_memory_days_in_a_whole_home(self):
        thor = os.path.dirname(os.path.dirname(need("thor/scenes/FloorPlan421.json")))
        build = os.path.dirname(os.path.dirname(os.environ["GNNAV_BIN"]))
        model = need(os.path.join(build, "link-thor101.safetensors"), "the build's default link model (scripts/build.sh)")
        report = os.path.join(self.tmp, "m.json")
        r = run("eval", "memory", "--model", model, "--data", thor, "--homes", "2-2", "--days", "2", "--starts", "1",
                "--report", report, "-q")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(report) as f:
            d = json.load(f)
        self.assertEqual(d["settings"]["homes"], "2-2")
        self.assertEqual(d["settings"]["max_steps"], 300)
        self.assertTrue(d["settings"]["room_prior"]["word_vectors"])
        self.assertEqual(d["refused"], [])  # a later day is the same home: its memory applies
        episodes = d["episodes"]
        self.assertEqual({e["scene"] for e in episodes}, {"Home2"})
        # Every room's targets, each searched in the whole home on both days, with and without memory.
        self.assertEqual({e["day"] for e in episodes}, {0, 1})
        targets = {e["target"] for e in episodes}
        self.assertGreaterEqual(len(targets), 8)
        day0 = {(e["target"], e["method"]): e["steps"] for e in episodes if e["day"] == 0}
        for t in targets:  # day 0 has an empty memory: the same search
            self.assertEqual(day0[(t, "memory")], day0[(t, "no-memory")], t)
        self.assertGreater(d["memory_records"]["Home2"], 0)

    def test_a_bad_home_set_is_refused(self):
        thor = os.path.dirname(os.path.dirname(need("thor/scenes/FloorPlan421.json")))
        build = os.path.dirname(os.path.dirname(os.environ["GNNAV_BIN"]))
        model = need(os.path.join(build, "link-thor101.safetensors"), "the build's default link model (scripts/build.sh)")
        r = run("eval", "search", "--model", model, "--data", thor, "--homes", "cos25-40", "-q")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("cos25-40", r.stderr)


class SearchBenchmark(TempDirCase):
    def trained_model(self):
        counts = need("vg/vg_thor101_pair_counts.tsv")
        g = os.path.join(self.tmp, "g")
        self.assertEqual(run("graph", "-q", "--counts", counts, "--out", g).returncode, 0)
        model = os.path.join(self.tmp, "m.safetensors")
        r = run("train", "-q", "--graph", g, "--out", model, "--features", "learned", "--epochs", scaled(100), "--heuristics", "none")
        self.assertEqual(r.returncode, 0, r.stderr)
        return model

    def test_every_method_on_the_cos_set(self):
        thor = os.path.dirname(os.path.dirname(need("thor/scenes/FloorPlan21.json")))
        model = self.trained_model()
        report = os.path.join(self.tmp, "s.json")
        pngs = os.path.join(self.tmp, "png")
        # Under the sanitizers the POMDP planners are some 50 times slower: two floorplans of
        # each room type and one start there, the same code paths.
        episode_set, starts = ("cos21-22", "1") if SANITIZED else ("cos21-30", "3")
        r = run("eval", "search", "--model", model, "--data", thor, "--set", episode_set, "--starts", starts,
                "--methods", ",".join(ALL_METHODS), "--report", report, "--png-dir", pngs, "-q")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stdout, "")
        with open(report) as f:
            d = json.load(f)
        self.assertEqual(d["settings"]["set"], episode_set)
        self.assertEqual(d["settings"]["max_steps"], 100)
        self.assertEqual(d["settings"]["confirmations"], 0)
        self.assertIn("seed", d)
        rooms = ["kitchen", "living_room", "bedroom", "bathroom"]
        for m in ALL_METHODS:
            for room in rooms:
                s = d["methods"][m][room]
                self.assertGreaterEqual(s["episodes"], 3 if SANITIZED else 30, f"{m} {room}")
                self.assertTrue(0 <= s["success_rate"] <= 1 and 0 <= s["spl"] <= s["success_rate"] + 1e-9)
                self.assertEqual(s["successes"], round(s["success_rate"] * s["episodes"]))
        # The same episodes for every method.
        eps = {m: [(e["scene"], e["target"], tuple(e["start"])) for e in d["episodes"] if e["method"] == m] for m in ALL_METHODS}
        for m in ALL_METHODS:
            self.assertEqual(eps[m], eps["gnn"], m)
        # What the robot knows: never the target, checked against the scene files.
        scenes = {}
        for e in d["episodes"]:
            self.assertIs(e["target_known"], False)
            if e["scene"] not in scenes:
                with open(os.path.join(thor, "scenes", e["scene"] + ".json")) as f:
                    scenes[e["scene"]] = json.load(f)
            known = known_map(scenes[e["scene"]], e["target"], d["mapping"])
            self.assertEqual(e["known_objects"], len(known), (e["scene"], e["target"]))
            for o in known:
                self.assertNotEqual(o["objectType"], e["target"])
                self.assertFalse(o.get("pickupable"))
        # No alias maps a fixture onto another object: the Faucet is not a sink.
        self.assertNotEqual(d["mapping"].get("Faucet"), "sink")
        self.assertIn("Faucet", d["fixture_targets"])
        # Searching beats walking at random.
        sr = {m: sum(d["methods"][m][room]["success_rate"] for room in rooms) for m in ["gnn", "random"]}
        if not SANITIZED:  # too few episodes there to compare
            self.assertGreater(sr["gnn"], sr["random"])
        for room in rooms:
            for m in ["gnn", "oracle", "random", "cos-pomdp"]:
                with open(os.path.join(pngs, f"{room}_{m}.png"), "rb") as f:
                    self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        with open(os.path.join(self.tmp, "s.md")) as f:
            md = f.read()
        self.assertIn("| gnn |", md)
        self.assertIn("| oracle |", md)

    def test_the_guard_applies_to_every_method(self):
        thor = os.path.dirname(os.path.dirname(need("thor/scenes/FloorPlan21.json")))
        model = self.trained_model()
        reports = {}
        for k in ["0", "2"]:
            report = os.path.join(self.tmp, f"g{k}.json")
            r = run("eval", "search", "--model", model, "--data", thor, "--set", "cos1-1" if SANITIZED else "cos1-3",
                    "--methods", "gnn,target-pomdp", "--confirm", k, "--report", report, "-q")
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(report) as f:
                reports[k] = json.load(f)
        self.assertEqual(reports["2"]["settings"]["confirmations"], 2)
        for m in ["gnn", "target-pomdp"]:
            steps = {k: [e["steps"] for e in reports[k]["episodes"] if e["method"] == m] for k in reports}
            self.assertNotEqual(steps["0"], steps["2"], m)  # the guard changed how every method stops

    def test_unknown_method_and_set_are_errors(self):
        model = os.path.join(os.environ["GNNAV_SOURCE_DIR"], "tests", "fixtures", "models", "tiny.safetensors")
        thor = os.path.dirname(os.path.dirname(need("thor/scenes/FloorPlan21.json")))
        r = run("eval", "search", "--model", model, "--data", thor, "--methods", "gnn,bogus", "-q")
        self.assertEqual(r.returncode, 1)
        self.assertIn("unknown method \"bogus\"", r.stderr)
        for bad in ["cos1-40", "cos21", "some21-30", "cos30-21"]:
            r = run("eval", "search", "--model", model, "--data", thor, "--set", bad, "-q")
            self.assertEqual(r.returncode, 1, bad)
            self.assertIn(bad[3:] if bad.startswith("cos") else bad, r.stderr)


class PriorBenchmark(TempDirCase):
    def test_every_ordering_on_the_test_floorplans(self):
        thor = os.path.dirname(os.path.dirname(need("thor/scenes/FloorPlan21.json")))
        model = SearchBenchmark.trained_model(self)
        report = os.path.join(self.tmp, "p.json")
        r = run("eval", "prior", "--data", thor, "--floorplans", "21-30", "--model", model, "--report", report, "-q")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(report) as f:
            d = json.load(f)
        rooms = ["kitchen", "living_room", "bedroom", "bathroom", "overall"]
        for name in ["gnn", "shuffle", "nearest", "vg-count", "oracle"]:
            for room in rooms:
                s = d["priors"][name][room]
                self.assertTrue(0 <= s["hit1"] <= s["hit3"] <= 1, (name, room))
                self.assertTrue(s["hit1"] <= s["mrr"] <= 1, (name, room))
            self.assertEqual(d["priors"][name]["overall"]["cases"], sum(d["priors"][name][room]["cases"] for room in rooms[:4]))
        self.assertEqual(d["priors"]["gnn"]["overall"]["cases"], len(d["cases"]))
        self.assertGreater(len(d["cases"]), 200)
        # Every case's right types hold the target in its scene, and each case's ranks agree with its orders.
        for c in d["cases"]:
            with open(os.path.join(thor, "scenes", c["scene"] + ".json")) as f:
                scene = json.load(f)
            holders = set()
            for o in scene.values():
                if o["objectType"] == c["target"]:
                    for p in o.get("parentReceptacles") or []:
                        if p in scene and not scene[p].get("pickupable"):
                            holders.add(scene[p]["objectType"])
            self.assertTrue(set(c["right"]) <= holders, c)
            first = min(i for i, t in enumerate(c["order"]["oracle"]) if t in c["right"]) + 1
            self.assertEqual(c["rank"]["oracle"], first)
        # The in-domain reference is far above a random order; a random order's hit@1 is about 1 in 10.
        self.assertGreater(d["priors"]["oracle"]["overall"]["hit1"], 0.5)
        self.assertLess(d["priors"]["shuffle"]["overall"]["hit1"], 0.2)
        # The hard cases are those whose most popular holder is wrong: popular scores 0 there by
        # construction, and they are some of the cases, not all.
        hard = [c for c in d["cases"] if c["rank"]["popular"] > 1]
        self.assertEqual(d["priors"]["popular"]["hard_overall"]["cases"], len(hard))
        self.assertTrue(0 < len(hard) < len(d["cases"]))
        self.assertEqual(d["priors"]["popular"]["hard_overall"]["hit1"], 0)
        self.assertEqual(d["priors"]["gnn"]["hard_overall"]["cases"], len(hard))
        self.assertGreater(d["priors"]["popular"]["overall"]["hit1"], d["priors"]["shuffle"]["overall"]["hit1"])
        # Calibration: the reliability bins are those of every case's (type share, holds it) pairs,
        # and the ECE is their count-weighted gap.
        for name in ["gnn", "vg-support", "oracle"]:
            cal = d["calibration"][name]
            bins = [[0, 0.0, 0] for _ in cal["bins"]]
            for c in d["cases"]:
                # A table's shares are a distribution; this model (no support head) gives link probabilities.
                if name != "gnn":
                    self.assertAlmostEqual(sum(c["shares"][name]), 1.0, places=5, msg=(name, c["scene"], c["target"]))
                self.assertTrue(all(0 <= x <= 1 for x in c["shares"][name]), (name, c["scene"], c["target"]))
                for t, share in zip(c["order"][name], c["shares"][name]):
                    b = bins[min(int(share * len(bins)), len(bins) - 1)]
                    b[0] += 1
                    b[1] += share
                    b[2] += t in c["right"]
            self.assertEqual([b[0] for b in bins], [b["count"] for b in cal["bins"]], name)
            ece = sum(b[0] * abs(b[2] / b[0] - b[1] / b[0]) for b in bins if b[0]) / sum(b[0] for b in bins)
            self.assertAlmostEqual(cal["ece"], ece, places=6, msg=name)
        self.assertTrue(os.path.getsize(os.path.join(self.tmp, "p.png")) > 1000, "the reliability diagram")
        with open(os.path.join(self.tmp, "p.md")) as f:
            md = f.read()
            self.assertIn("| oracle |", md)
            self.assertIn("The hard cases", md)
            self.assertIn("reliability diagram", md)

    def test_a_bad_range_is_an_error(self):
        model = os.path.join(os.environ["GNNAV_SOURCE_DIR"], "tests", "fixtures", "models", "tiny.safetensors")
        thor = os.path.dirname(os.path.dirname(need("thor/scenes/FloorPlan21.json")))
        r = run("eval", "prior", "--data", thor, "--floorplans", "21-31", "--model", model, "-q")
        self.assertEqual(r.returncode, 1)
        self.assertIn("21-31", r.stderr)


class MemoryBenchmark(TempDirCase):
    """`gnnav eval memory` on floorplans 1 (tuning floorplans): its schema, day 0 equal with and
    without memory, the generator's layouts, and a memory of another home refused."""

    def run_memory(self, model, thor, *extra):
        report = os.path.join(self.tmp, "r%d.json" % len(os.listdir(self.tmp)))
        r = run("eval", "memory", "--model", model, "--data", thor, "--floorplans", "1-1", "--days", "3", "--starts", "1",
                "--report", report, "-q", *extra)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stdout, "")
        with open(report) as f:
            return json.load(f), report

    def test_days_with_and_without_memory(self):
        thor = os.path.dirname(os.path.dirname(need("thor/scenes/FloorPlan1.json")))
        model = SearchBenchmark.trained_model(self)
        layouts = os.path.join(self.tmp, "layouts")
        d, report = self.run_memory(model, thor, "--write-layouts", layouts)
        rooms = ["kitchen", "living_room", "bedroom", "bathroom", "all"]
        for method in ["memory", "no-memory"]:
            for room in rooms:
                days = d["methods"][method][room]
                self.assertEqual([x["day"] for x in days], [0, 1, 2])
                for x in days:
                    self.assertTrue(0 <= x["success_rate"] <= 1 and 0 <= x["spl"] <= 1 and x["mean_steps"] > 0, x)
                    self.assertGreater(x["episodes"], 0)
        # Day 0: the memory is empty, the episodes are the same: every number is the same.
        for room in rooms:
            self.assertEqual(d["methods"]["memory"][room][0], d["methods"]["no-memory"][room][0], room)
        day0 = {}
        for e in d["episodes"]:
            if e["day"] == 0:
                day0.setdefault((e["scene"], e["target"], e["start"]), []).append((e["success"], e["spl"], e["steps"]))
        self.assertTrue(all(len(v) == 2 and v[0] == v[1] for v in day0.values()), day0)
        # The paired differences are the episodes' own: zero on day 0, and each day's mean is
        # the difference of the two methods' means over the same pairs.
        for room in rooms:
            p = d["paired"][room]
            self.assertEqual((p[0]["spl"], p[0]["spl_lo"], p[0]["spl_hi"]), (0, 0, 0), room)
            for day in (1, 2):
                diff = d["methods"]["memory"][room][day]["spl"] - d["methods"]["no-memory"][room][day]["spl"]
                self.assertAlmostEqual(p[day]["spl"], diff, places=9, msg=room)
                self.assertLessEqual(p[day]["spl_lo"], p[day]["spl"])
                self.assertGreaterEqual(p[day]["spl_hi"], p[day]["spl"])
        self.assertGreater(sum(d["memory_records"].values()), 0)
        self.assertEqual(d["refused"], [])
        self.assertTrue(os.path.getsize(report.replace(".json", ".png")) > 1000)
        # The layouts: day 0 is the floorplan itself; later days move small things, never furniture.
        with open(os.path.join(thor, "scenes", "FloorPlan1.json")) as f:
            home = json.load(f)
        with open(os.path.join(layouts, "FloorPlan1_ep2.json")) as f:
            later = json.load(f)
        self.assertEqual(set(home), set(later))
        moved = [k for k in home if home[k]["position"] != later[k]["position"]]
        self.assertTrue(moved)
        self.assertTrue(all(home[k]["pickupable"] for k in moved), moved)

    def test_an_oracle_memory_is_a_bound(self):
        # --oracle-memory: the memory after a day is its true layout. With nothing moving and an
        # ideal detector, day 1's memory holds every movable target where it is: no room does
        # worse than without memory, and overall the SPL is higher. (Fixed targets such as the
        # television are places, not memories: the two methods search for them alike.)
        thor = os.path.dirname(os.path.dirname(need("thor/scenes/FloorPlan1.json")))
        model = SearchBenchmark.trained_model(self)
        d, report = self.run_memory(model, thor, "--oracle-memory", "--move-probability", "0", "--ideal")
        self.assertTrue(d["settings"]["oracle_memory"])
        for room in ["kitchen", "living_room", "bedroom", "bathroom", "all"]:
            mem, none = d["methods"]["memory"][room], d["methods"]["no-memory"][room]
            self.assertEqual(mem[0], none[0], room)
            for day in [1, 2]:
                self.assertGreaterEqual(mem[day]["success_rate"], none[day]["success_rate"], room)
                self.assertGreaterEqual(mem[day]["spl"], none[day]["spl"], room)
        for day in [1, 2]:
            self.assertGreater(d["methods"]["memory"]["all"][day]["spl"], d["methods"]["no-memory"]["all"][day]["spl"] + 0.1)
        self.assertGreater(sum(d["memory_records"].values()), 0)
        with open(report.replace(".json", ".md")) as f:
            self.assertIn("Oracle memory", f.read())

    def test_a_memory_of_another_home_is_refused(self):
        # Layouts of floorplans 2 given as floorplans 1's days: other furniture, another home.
        # Memory is refused on every day, so the memory agent is the memoryless one throughout.
        thor = os.path.dirname(os.path.dirname(need("thor/scenes/FloorPlan2.json")))
        model = SearchBenchmark.trained_model(self)
        other = os.path.join(self.tmp, "other")
        r = run("eval", "memory", "--model", model, "--data", thor, "--floorplans", "2-2", "--days", "3", "--starts", "1",
                "--write-layouts", other, "-q")
        self.assertEqual(r.returncode, 0, r.stderr)
        given = os.path.join(self.tmp, "given")
        os.makedirs(given)
        for n in [1, 201, 301, 401]:
            for k in range(3):
                os.rename(os.path.join(other, "FloorPlan%d_ep%d.json" % (n + 1, k)), os.path.join(given, "FloorPlan%d_ep%d.json" % (n, k)))
        d, _ = self.run_memory(model, thor, "--layouts", given)
        self.assertEqual(len(d["refused"]), 12, d["refused"])
        for room in ["kitchen", "living_room", "bedroom", "bathroom", "all"]:
            self.assertEqual(d["methods"]["memory"][room], d["methods"]["no-memory"][room], room)
        self.assertEqual(sum(d["memory_records"].values()), 0)
        # A missing day is an error that names the file.
        os.remove(os.path.join(given, "FloorPlan1_ep2.json"))
        r = run("eval", "memory", "--model", model, "--data", thor, "--floorplans", "1-1", "--days", "3", "--layouts", given, "-q")
        self.assertEqual(r.returncode, 1)
        self.assertIn("FloorPlan1_ep2.json", r.stderr)
