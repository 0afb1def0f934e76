"""Drives a search from Python through the bindings, as a Python robot stack would."""
import os
import unittest

import gnnav

MODEL = os.path.join(os.environ["GNNAV_SOURCE_DIR"], "tests", "fixtures", "models", "tiny.safetensors")


class PythonSearch(unittest.TestCase):
    def test_search_loop(self):
        self.assertRegex(gnnav.__version__, r"^\d+\.\d+\.\d+$")
        self.assertIn("SearchSession", gnnav.__doc__)
        model = gnnav.Model(MODEL)
        vocab = model.vocabulary
        self.assertIn("bed", vocab)
        self.assertEqual(model.category("no such thing"), -1)
        scene = gnnav.SceneGraph(edge_distance_m=1.0)
        furniture = ["bed", "countertop", "sink", "sofa"]
        for i, name in enumerate(furniture):
            scene.add(name, model.category(name), (3.0 * i, 0.8, 0.0), stationary=True)
        scene.add("pillow", model.category("pillow"), (0.3, 0.9, 0.0))
        self.assertEqual(len(scene), 5)
        self.assertIn([0, 4], [list(e) for e in scene.edges])
        session = gnnav.SearchSession(model, scene, model.category("knife"), max_steps=40)
        visited = []
        while True:
            area = session.next_area()
            if area is None:
                break
            self.assertTrue(0.0 <= area["probability"] <= 1.0)
            self.assertIn(area["label"], furniture)
            visited.append(area["label"])
            session.record_steps(10)
            if area["label"] == "countertop":
                self.assertTrue(session.observe([{"label": "knife", "category": model.category("knife"),
                                                  "position": (3.1, 0.9, 0.1), "parent": area["object"]}]))
            else:
                self.assertFalse(session.observe([]))
        self.assertTrue(session.found or session.steps >= 40)
        self.assertEqual(len(set(visited)), len(visited), "no area twice")
        self.assertEqual(session.visited, [furniture.index(v) for v in visited])
        # With costs: the likeliest area out of reach comes last among what is left.
        first = gnnav.SearchSession(model, scene, model.category("knife")).next_area()
        cost = [1.0] * len(scene)
        cost[first["object"]] = 1e12
        other = gnnav.SearchSession(model, scene, model.category("knife")).next_area(cost=cost)
        self.assertNotEqual(other["object"], first["object"])
        self.assertIn("share", other)

    def test_label_mapping_and_errors(self):
        model = gnnav.Model(MODEL)
        mapper = gnnav.LabelMapper(model)
        m = mapper.map("CounterTop")
        self.assertEqual((m["category_name"], m["how"]), ("countertop", "normalized"))
        self.assertEqual(mapper.map("bed")["how"], "exact")
        self.assertEqual(mapper.map("zzqx")["category"], -1)
        with self.assertRaises(gnnav.Error):
            gnnav.Model("/no/such/model.safetensors")
        scene = gnnav.SceneGraph()
        with self.assertRaises(gnnav.Error):
            gnnav.SearchSession(model, scene, 10 ** 6)

    def test_home_memory(self):
        import tempfile
        model = gnnav.Model(MODEL)
        scene = gnnav.SceneGraph()
        furniture = ["bed", "countertop", "sink", "sofa"]
        for i, name in enumerate(furniture):
            scene.add(name, model.category(name), (3.0 * i, 0.8, 0.0), stationary=True, key=name + "_1")
        knife = model.category("knife")
        memory = gnnav.HomeMemory(scene, prior_strength=0.5, half_life_days=3.0, miss_weight=0.5)
        self.assertEqual(memory.fingerprint, gnnav.home_fingerprint(scene))
        first = gnnav.SearchSession(model, scene, knife).next_area()
        # In this home the knife lives elsewhere than the prior's first guess (found there two days running).
        home = next(f for f in furniture if f != first["label"])
        memory.add("knife", home + "_1", 0.0)
        memory.add("knife", home + "_1", 1.0)
        session = gnnav.SearchSession(model, scene, knife)
        session.use_memory(memory, "knife", 2.0)
        area = session.next_area()
        self.assertEqual(area["label"], home, "memory changed the ranking")
        session.observe([])  # not there today
        records = session.memory_records()
        self.assertEqual(records, [{"label": "knife", "place": home + "_1", "day": 2.0, "missed": True}])
        memory.remember(session)
        self.assertEqual(len(memory), 3)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "home.gnnm")
            memory.save(path)
            back = gnnav.HomeMemory.load(path, scene)
            self.assertEqual(back.records, memory.records)
            other = gnnav.SceneGraph()
            other.add("bed", model.category("bed"), (0.0, 0.8, 0.0), stationary=True, key="bed_9")
            with self.assertRaises(gnnav.Error):
                gnnav.HomeMemory.load(path, other)
        self.assertEqual(memory.forget("knife"), 3)
        self.assertEqual(len(memory), 0)


if __name__ == "__main__":
    unittest.main()
