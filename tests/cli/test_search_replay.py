"""The searcher the robot runs is the one the evaluation scores: one episode of `gnnav search`
(the evaluation's agent in the simulator) replayed frame by frame through the Python module and
through `gnnav serve` must give the same phase, action and goal on every frame. (The ROS node's
replay is in test_ros_node, with a real rosmaster.)"""
import json
import os
import subprocess
import unittest

import search_replay
from cli_support import BIN, TempDirCase, child_env, need

try:
    import gnnav
except ImportError:
    gnnav = None


def replay_in_python(case, t, model_path, vectors=None):
    """Drives the Python module's searcher through the trace's frames; every decision must match."""
    if gnnav is None:
        case.fail("the gnnav Python module is not importable (PYTHONPATH)")
    model = gnnav.Model(model_path)
    wv = gnnav.WordVectors(vectors) if vectors else None
    mapper = gnnav.LabelMapper(model, wv, ai2thor_aliases=True)
    g = t["grid"]
    grid = gnnav.OccupancyGrid(g["origin_x"], g["origin_z"], g["resolution"], g["width"], g["height"], g["cells"])
    known = search_replay.known_objects(t)
    for k in known:
        k["category"] = mapper.map(k["label"])["category"]
    searcher = gnnav.Searcher(model, grid, known, mapper.map(t["target"])["category"], t["target"],
                              detector=t["detector"], options=t["options"],
                              rooms=gnnav.RoomPrior(model, wv) if wv else None, walls=g.get("walls", []))
    case.assertEqual(searcher.options, t["options"])
    for i, f in enumerate(t["frames"]):
        ds = [{"label": d["label"], "category": mapper.map(d["label"])["category"], "position": d["position"]}
              for d in f["detections"]]
        d = searcher.step(f["pose"], ds)
        got = (d["phase"], d["action"] or "", list(d["goal"]))
        case.assertEqual(got, (f["phase"], f["action"], f["goal"]), f"frame {i}")
    case.assertTrue(searcher.found)


def replay_in_serve(case, t, model_path, vectors=None):
    """The same through `gnnav serve`, one request per frame."""
    requests = [{"op": "set_map", "grid": t["grid"]},
                {"op": "add_objects", "objects": [dict(k, stationary=True) for k in search_replay.known_objects(t)]},
                {"op": "search_start", "target": t["target"], "options": t["options"], "detector": t["detector"]}]
    requests += [{"op": "search_step", "pose": f["pose"], "detections": f["detections"]} for f in t["frames"]]
    args = [BIN, "serve", "--model", model_path, "--ai2thor-aliases"] + (["--vectors", vectors] if vectors else [])
    r = subprocess.run(args, input="".join(json.dumps(q) + "\n" for q in requests), capture_output=True, text=True,
                       timeout=300, env=child_env())
    case.assertEqual(r.returncode, 0, r.stderr)
    answers = [json.loads(line) for line in r.stdout.splitlines()]
    case.assertEqual(len(answers), len(requests))
    for a in answers[:3]:
        case.assertTrue(a["ok"], a)
    case.assertEqual(answers[2]["options"], t["options"])
    for i, (f, a) in enumerate(zip(t["frames"], answers[3:])):
        case.assertTrue(a["ok"], a)
        case.assertEqual((a["phase"], a["action"], a["goal"]), (f["phase"], f["action"], f["goal"]), f"frame {i}")
    case.assertTrue(answers[-1]["found"])


class Replay(TempDirCase):
    @classmethod
    def setUpClass(cls):
        build = os.path.dirname(os.path.dirname(BIN))
        cls.model = need(os.path.join(build, "link-thor101.safetensors"), "the build's default link model (scripts/build.sh)")

    def setUp(self):
        super().setUp()
        self.trace = search_replay.record(self.model, self.tmp)
        s = search_replay.summary(self.trace)
        # The episode exercises the whole policy: areas, an approach, verification, Done.
        self.assertGreater(s["frames"], 20)
        self.assertEqual(s["phases"], ["approaching", "found", "searching", "verifying"])

    def test_python_drives_the_same_searcher(self):
        replay_in_python(self, self.trace, self.model)

    def test_serve_drives_the_same_searcher(self):
        replay_in_serve(self, self.trace, self.model)

    def test_serve_refuses_bad_searcher_options(self):
        t = self.trace
        base = [{"op": "set_map", "grid": t["grid"]},
                {"op": "add_objects", "objects": [dict(k, stationary=True) for k in search_replay.known_objects(t)]}]
        bad = [{"op": "search_start", "target": "Book", "options": {"look_cost": -1}},
               {"op": "search_start", "target": "Book", "options": {"no_such_knob": 1}},
               {"op": "search_start", "target": "Book", "detector_profile": os.path.join(self.tmp, "p.csv")}]
        with open(os.path.join(self.tmp, "p.csv"), "w") as f:
            f.write("class,TP_rate,FP_rate,dist\nBook,0.7,zero,1.5\n")
        r = subprocess.run([BIN, "serve", "--model", self.model], capture_output=True, text=True, timeout=60,
                           input="".join(json.dumps(q) + "\n" for q in base + bad), env=child_env())
        answers = [json.loads(line) for line in r.stdout.splitlines()]
        self.assertIn("look_cost", answers[2]["error"])
        self.assertIn("no_such_knob", answers[3]["error"])
        self.assertRegex(answers[4]["error"], r"p\.csv.*line 2")
        self.assertFalse(any(a["ok"] for a in answers[2:]))


class HomeReplay(TempDirCase):
    """In a whole home the front ends take the walls (they block sight) and the rooms the known
    furniture stands in (the prior weighs them): the same searcher, decision for decision."""

    @classmethod
    def setUpClass(cls):
        build = os.path.dirname(os.path.dirname(BIN))
        cls.model = need(os.path.join(build, "link-thor101.safetensors"), "the build's default link model (scripts/build.sh)")
        cls.vectors = os.environ.get("GNNAV_EMBEDDINGS", "")

    def setUp(self):
        super().setUp()
        if not os.path.exists(self.vectors):
            self.fail("no word vectors at GNNAV_EMBEDDINGS (scripts/build.sh imports them)")
        self.trace = search_replay.record_home(self.model, self.tmp, self.vectors)
        self.assertIn("walls", self.trace["grid"])
        self.assertEqual({k["room"] for k in self.trace["known"]}, {"kitchen", "living room", "bedroom", "bathroom"})
        self.assertGreater(len(self.trace["frames"]), 20)

    def test_python_drives_the_same_searcher_in_a_home(self):
        replay_in_python(self, self.trace, self.model, self.vectors)

    def test_serve_drives_the_same_searcher_in_a_home(self):
        replay_in_serve(self, self.trace, self.model, self.vectors)


if __name__ == "__main__":
    unittest.main()
