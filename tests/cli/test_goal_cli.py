"""`gnnav goal`: training on the real SGL templates (held-out templates, every slot >= 99%), the
one-instruction and --file contracts, and errors. Needs ../shared/data (skips outside CI, fails in CI)."""
import json
import os

from cli_support import TempDirCase, need, run, SANITIZED, scaled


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
                "--robustness", robust, "--steps", "30" if SANITIZED else "3000")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(report) as f:
            d = json.load(f)
        self.assertGreater(d["held_out_templates"], 100)
        self.assertEqual(d["robustness"]["total"], 22)
        # eval goals on the same file, with the saved model: the same parses as the trainer's.
        ev = os.path.join(self.tmp, "ev.json")
        r = run("eval", "goals", "-q", "--set", robust, "--model", model, "--vectors", emb, "--report", ev)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(ev) as f:
            e = json.load(f)
        self.assertEqual(e["overall"]["cases"], 22)
        self.assertEqual(sum(e["tasks"][t]["cases"] for t in ["clean", "cook", "cut", "pick_and_place", "delivery"]), 22)
        self.assertEqual(len(e["misses"]), 22 - d["robustness"]["right"])
        self.assertAlmostEqual(e["overall"]["exact"], d["robustness"]["right"] / 22)
        self.assertTrue(os.path.exists(os.path.join(self.tmp, "ev.md")))
        if SANITIZED:
            return  # a tenth of the steps: the accuracies and parses below need the full training
        for slot in ["action", "object", "subject"]:
            self.assertGreaterEqual(d["test_held_out_templates"][slot], 0.99, slot)
        print(f"\nheld-out templates: {d['test_held_out_templates']}; unseen wording {d['robustness']['right']}/22")

        r = run("goal", "Cut the bread with the knife.", "--model", model)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn("knows the cut task only", r.stderr)
        g = json.loads(r.stdout)
        self.assertEqual((g["action"], g["object"], g["subject"]), ("cut", "bread", "knife"))
        self.assertEqual(g["goal"], "cut bread knife")
        for slot in ["action", "object", "subject"]:
            self.assertTrue(0 < g["confidence"][slot] <= 1)

        # One JSON object per input line, in order: an empty or non-text line gets an error object.
        lines = os.path.join(self.tmp, "lines.txt")
        with open(lines, "wb") as f:
            f.write(b"Pick the apple and place it in the plate.\n\nBring me the mug.\nWash the \xff pan.\nWash the pan.\n")
        r = run("goal", "--file", lines, "--model", model)
        self.assertEqual(r.returncode, 0, r.stderr)
        out = [json.loads(line) for line in r.stdout.splitlines()]
        self.assertEqual(len(out), 5)
        self.assertEqual([o.get("goal") for o in out], ["contain apple plate", None, "contain mug hand", None, "clean pan sink"])
        self.assertEqual((out[1]["line"], out[3]["line"]), (2, 4))
        self.assertIn("empty line", out[1]["error"])
        self.assertIn("UTF-8", out[3]["error"])
        self.assertEqual(out[4]["task"], "clean")

    def test_a_parser_of_the_cut_templates_alone_says_so(self):
        emb = os.environ.get("GNNAV_EMBEDDINGS", "")
        if not os.path.exists(emb):
            self.skipTest("no GloVe cache (build.sh imports it)")
        model = os.path.join(self.tmp, "cut.safetensors")
        r = run("goal", "train", "-q", "--embeddings", emb, "--out", model, "--steps", "30", "--phrasings-per-task", "0")
        self.assertEqual(r.returncode, 0, r.stderr)
        r = run("goal", "Cut the bread with the knife.", "--model", model)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("knows the cut task only", r.stderr)

    def test_errors(self):
        # A malformed evaluation set is refused before any model is read: file, line, what was expected.
        bad_set = os.path.join(self.tmp, "set.tsv")
        for text, expected in [("# comment\nCut the bread.\tcut\tbread\tknife\nWash it\tclean\tmug\n", "line 3: expected sentence<TAB>"),
                               ("Fry it\tfry\tegg\tpan\n", "line 1: expected an action of clean, cook, cut or contain"),
                               ("# only a comment\n", "no sentences")]:
            with open(bad_set, "w") as f:
                f.write(text)
            r = run("eval", "goals", "--set", bad_set)
            self.assertEqual(r.returncode, 1, r.stderr)
            self.assertIn("set.tsv", r.stderr)
            self.assertIn(expected, r.stderr)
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


def builds_model(name):
    """A default model scripts/build.sh trains into the build tree (next to cli/gnnav)."""
    build = os.path.dirname(os.path.dirname(os.environ["GNNAV_BIN"]))
    return need(os.path.join(build, name), "the build's default model (scripts/build.sh)")


def builds_goal_parser():
    return builds_model("goal-parser.safetensors")


class Plan(TempDirCase):
    def test_plans_with_search_steps_in_a_real_kitchen(self):
        scene = need("thor/scenes/FloorPlan1.json")
        emb = os.environ.get("GNNAV_EMBEDDINGS", "")
        if not os.path.exists(emb):
            self.skipTest("no GloVe cache (build.sh imports it)")
        # The build's default parser (scripts/build.sh trains it on the same templates; under the
        # sanitizers the plain build's, copied by scripts/sanitize.sh): `Goal` trains one at full
        # scale, and another training here would add only time.
        model = builds_goal_parser()

        def plan(text, *extra):
            r = run("plan", text, "--scene", scene, "--model", model, "--json", *extra)
            return r.returncode, json.loads(r.stdout)

        rc, d = plan("Cut the bread with the knife.")
        self.assertEqual(rc, 0)
        self.assertEqual(d["goal"], "cut bread knife")
        # The robot knows the furniture, not where the knife and the bread are: it searches first.
        self.assertEqual(d["plan"][0], "(search start knife)")
        self.assertEqual(d["plan"][-1], "(slice bread knife)")
        self.assertEqual(d["search_steps"], 2)
        # Knowing where everything is, no search: the knife is in a closed drawer (FloorPlan1).
        rc, d = plan("Cut the bread with the knife.", "--items-seen")
        self.assertEqual(rc, 0)
        self.assertEqual(d["search_steps"], 0)
        self.assertTrue(any(s.startswith("(open drawer") for s in d["plan"]), d["plan"])
        rc, d = plan("Wash the mug.")
        self.assertEqual(rc, 0)
        self.assertEqual(d["plan"][-1].split()[0], "(rinse")
        # FloorPlan1 has a toaster and a microwave but plans are optimal: the shortest cook.
        rc, d = plan("Cook the egg in the microwave.")
        self.assertEqual(rc, 0)
        self.assertEqual(d["goal"], "cook egg microwave")
        self.assertEqual(d["plan"][-1], "(cook egg microwave)")
        # A goal with nothing to act on is refused, with the reason, and exit 1.
        rc, d = plan("I am tired today.")
        self.assertEqual(rc, 1)
        self.assertFalse(d["found"])
        self.assertIn("reason", d)


class Instructions(TempDirCase):
    def test_table_two_on_the_kitchens(self):
        counts = need("vg/vg_thor101_pair_counts.tsv")
        scene = need("thor/scenes/FloorPlan1.json")
        thor = os.path.dirname(os.path.dirname(scene))
        emb = os.environ.get("GNNAV_EMBEDDINGS", "")
        if not os.path.exists(emb):
            self.skipTest("no GloVe cache (build.sh imports it)")
        goal = builds_goal_parser()  # the parser `gnnav eval instructions` uses by default
        g = os.path.join(self.tmp, "g")
        self.assertEqual(run("graph", "-q", "--counts", counts, "--out", g).returncode, 0)
        model = os.path.join(self.tmp, "m.safetensors")
        r = run("train", "-q", "--graph", g, "--out", model, "--features", "learned", "--epochs", scaled(100), "--heuristics", "none")
        self.assertEqual(r.returncode, 0, r.stderr)

        # One plan carried out: the robot knows the sink and the faucet (fixtures) and searches
        # for the mug (a movable receptacle is never known in advance).
        r = run("plan", "Wash the mug.", "--scene", scene, "--model", goal, "--simulate", "--link-model", model, "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        d = json.loads(r.stdout)
        if not SANITIZED:
            self.assertTrue(d["exe_success"], d)
            self.assertTrue(d["trace"][-1].startswith("(rinse mug"), d["trace"])

        report = os.path.join(self.tmp, "i.json")
        # 30 episodes per task there, not 60, and shorter searches: the checks are relations
        # between rates on the same episodes, which hold at any budget.
        quick = ["--per-kitchen", "1", "--search-steps", "30"] if SANITIZED else []
        r = run("eval", "instructions", "--model", model, "--goal-model", goal, "--data", thor, "--report", report, "-q", *quick)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(report) as f:
            d = json.load(f)
        for task in ["cook", "clean", "cut", "pick_and_place"]:
            a, b = d["without_opening"][task], d["with_opening"][task]
            self.assertGreaterEqual(a["episodes"], 30, task)
            for rate in ["nav_success_rate", "exe_success_rate"]:
                self.assertTrue(0 <= a[rate] <= 1)
                # Opening containers only adds chances after a failed search, on the same episodes.
                self.assertGreaterEqual(b[rate], a[rate], task)
            self.assertLessEqual(a["exe_success_rate"], a["nav_success_rate"] + 1e-9, task)
            # Every task names a movable object, which starts unseen: each episode searches.
            self.assertEqual(a["search_rate"], 1.0, task)
            if not SANITIZED:
                self.assertGreater(a["parse_rate"], 0.9, task)
        with open(os.path.join(self.tmp, "i.md")) as f:
            self.assertIn("pick and place", f.read())

    def test_the_contract_commands_use_the_builds_models(self):
        # scripts/build.sh trains build/goal-parser.safetensors and build/link-thor101.safetensors
        # when ../shared/data is there; the commands of the CLI contract need no model option.
        scene = need("thor/scenes/FloorPlan1.json")
        thor = os.path.dirname(os.path.dirname(scene))
        for f in ["goal-parser.safetensors", "link-thor101.safetensors"]:
            builds_model(f)
        r = run("goal", "Cut the bread with the knife.")
        self.assertEqual(r.returncode, 0, r.stderr)
        # The goal parser's acceptance line, on the natural requests written by hand (never trained on).
        emb = os.environ.get("GNNAV_EMBEDDINGS", "")
        test_set = os.path.join(os.environ["GNNAV_SOURCE_DIR"], "train", "data", "goal_natural_eval.tsv")
        report = os.path.join(self.tmp, "goals.json")
        e = run("eval", "goals", "-q", "--set", test_set, "--report", report, *(["--vectors", emb] if os.path.exists(emb) else []))
        self.assertEqual(e.returncode, 0, e.stderr)
        with open(report) as f:
            d = json.load(f)
        self.assertEqual(d["overall"]["cases"], 363)
        if os.path.exists(emb):
            self.assertGreaterEqual(d["overall"]["exact"], 0.95, d["overall"])
            for task, score in d["tasks"].items():
                self.assertGreaterEqual(score["exact"], 0.90, task)
        self.assertEqual(json.loads(r.stdout)["goal"], "cut bread knife")
        r = run("plan", "Wash the mug.", "--scene", scene, "--simulate", "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("trace", json.loads(r.stdout))
        report = os.path.join(self.tmp, "r.json")
        r = run("eval", "instructions", "--data", thor, "--report", report, "-q",
                *(["--per-kitchen", "1", "--search-steps", "30"] if SANITIZED else []))
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(report) as f:
            self.assertIn("without_opening", json.load(f))
