"""`gnnav prior`: the learned prior alone. One query as a table and as JSON, a file of queries
with bad lines among them, the same answer through serve and Python, an unmappable target as an
error, and the open vocabulary: every everyday noun of tests/runtime/labels/household_nouns.txt
(none of them in the model's vocabulary) maps onto a category, and the ones checked by hand map
onto a category a person accepts for them."""
import json
import os
import subprocess
import unittest

from cli_support import BIN, SRC, TempDirCase, child_env, need, run

try:
    import gnnav
except ImportError:
    gnnav = None

NOUNS = os.path.join(SRC, "tests", "runtime", "labels", "household_nouns.txt")
BEDROOM = "Bed,Desk,Shelf,SideTable,Dresser,Window,GarbageCan"


def household_nouns():
    """(noun, accepted categories or None) per line."""
    out = []
    with open(NOUNS) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            noun, _, accepted = line.rstrip("\n").partition("\t")
            out.append((noun, accepted.split("|") if accepted else None))
    return out


class Prior(TempDirCase):
    @classmethod
    def setUpClass(cls):
        build = os.path.dirname(os.path.dirname(BIN))
        cls.model = need(os.path.join(build, "link-thor101.safetensors"), "the build's default link model (scripts/build.sh)")
        cls.vectors = need(os.path.join(build, "wink-glove-100d.gnnv"), "the build's word-vector cache (scripts/build.sh)")

    def prior(self, *args):
        return run("prior", "--model", self.model, "--vectors", self.vectors, *args)

    def test_one_query_ranks_every_receptacle_with_shares_that_sum_to_one(self):
        r = self.prior("--target", "Book", "--receptacles", BEDROOM, "--room", "bedroom", "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        a = json.loads(r.stdout)
        self.assertEqual(a["target"]["category_name"], "book")
        self.assertEqual(sorted(x["receptacle"] for x in a["ranking"]), sorted(BEDROOM.split(",")))
        shares = [x["share"] for x in a["ranking"]]
        self.assertAlmostEqual(sum(shares), 1.0, places=6)
        self.assertEqual(shares, sorted(shares, reverse=True))
        self.assertGreater(shares[0], shares[-1], "areas of different merit must not tie")
        self.assertTrue(all(x["room"] == "bedroom" for x in a["ranking"]))
        self.assertTrue(all(len(x["because"]) > 0 for x in a["ranking"]), "each share names what it leaned on")
        table = self.prior("--target", "Book", "--receptacles", BEDROOM)
        self.assertEqual(table.returncode, 0, table.stderr)
        self.assertIn("target Book -> book", table.stdout)
        self.assertIn(a["ranking"][0]["receptacle"], table.stdout.splitlines()[2])

    def test_an_unmappable_target_is_an_error_that_says_so(self):
        r = self.prior("--target", "zzqxv", "--receptacles", BEDROOM)
        self.assertEqual(r.returncode, 1)
        self.assertIn('the target "zzqxv" maps onto no category', r.stderr)
        self.assertEqual(r.stdout, "")

    def test_a_file_answers_each_line_and_names_the_bad_ones(self):
        path = os.path.join(self.tmp, "queries.jsonl")
        with open(path, "w") as f:
            f.write(json.dumps({"target": "Mug", "receptacles": ["CounterTop", "Sink", "Fridge"]}) + "\n")
            f.write('{"target": 3, "receptacles": ["Bed"]}\n')
            f.write("not json\n")
            f.write(json.dumps({"target": "stapler", "receptacles": ["Desk", {"label": "Bed", "room": "bedroom"}]}) + "\n")
        r = self.prior("--file", path, "-q")
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = [json.loads(x) for x in r.stdout.splitlines()]
        self.assertEqual(len(lines), 4)
        self.assertEqual(len(lines[0]["ranking"]), 3)
        self.assertEqual(lines[1]["line"], 2)
        self.assertIn('"target" must be a string', lines[1]["error"])
        self.assertEqual(lines[2]["line"], 3)
        self.assertIn("line 3", lines[2]["error"])
        self.assertEqual(lines[3]["target"]["mapping"], "wordnet")
        self.assertEqual({x["receptacle"]: x["room"] for x in lines[3]["ranking"]}["Bed"], "bedroom")

    def test_serve_and_python_answer_as_the_command_does(self):
        cmd = self.prior("--target", "toy truck", "--receptacles", BEDROOM, "--json")
        self.assertEqual(cmd.returncode, 0, cmd.stderr)
        want = json.loads(cmd.stdout)
        req = {"id": 1, "op": "prior", "target": "toy truck", "receptacles": BEDROOM.split(",")}
        s = subprocess.run([BIN, "serve", "--model", self.model, "--vectors", self.vectors], input=json.dumps(req) + "\n",
                           capture_output=True, text=True, timeout=120, env=child_env())
        got = json.loads(s.stdout.splitlines()[0])
        self.assertTrue(got["ok"], got)
        self.assertEqual((got["target"], got["ranking"]), (want["target"], want["ranking"]))
        if gnnav is None:
            self.fail("the gnnav Python module is not importable (PYTHONPATH)")
        model = gnnav.Model(self.model)
        wv = gnnav.WordVectors(self.vectors)
        py = gnnav.prior(model, gnnav.LabelMapper(model, wv), "toy truck", BEDROOM.split(","),
                         rooms=gnnav.RoomPrior(model, wv))
        self.assertEqual((py["target"], py["ranking"]), (want["target"], want["ranking"]))

    def test_every_household_noun_maps_and_the_hand_checked_ones_map_where_a_person_would_look(self):
        nouns = household_nouns()
        self.assertGreaterEqual(len(nouns), 200)
        checked = [n for n in nouns if n[1]]
        self.assertGreaterEqual(len(checked), 50)
        path = os.path.join(self.tmp, "nouns.jsonl")
        with open(path, "w") as f:
            for noun, _ in nouns:
                f.write(json.dumps({"target": noun, "receptacles": ["Desk"]}) + "\n")
        r = self.prior("--file", path, "-q")
        self.assertEqual(r.returncode, 0, r.stderr)
        answers = [json.loads(x) for x in r.stdout.splitlines()]
        self.assertEqual(len(answers), len(nouns))
        misses = []
        for (noun, accepted), a in zip(nouns, answers):
            self.assertNotIn("error", a, f"{noun}: {a.get('error')}")
            t = a["target"]
            self.assertNotIn(t["mapping"], ("exact", "normalized"), f"{noun} is in the vocabulary: not an open-vocabulary case")
            self.assertGreaterEqual(t["category"], 0, noun)
            if accepted and t["category_name"] not in accepted:
                misses.append(f"{noun} -> {t['category_name']} ({t['mapping']}: {t['rule']})")
        # Measured: 58 of the 87 checked map onto an accepted category (docs/runtime.md lists the
        # misses); a floor, so that a change that maps worse fails here.
        right = len(checked) - len(misses)
        self.assertGreaterEqual(right, 58, "misses:\n" + "\n".join(misses))


if __name__ == "__main__":
    unittest.main()
