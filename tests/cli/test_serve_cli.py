"""`gnnav serve`: the JSON-lines protocol round trip, bad requests answered with errors while the
server keeps running, oversized lines, and a clean exit when stdin closes."""
import json
import os
import subprocess
import unittest

from cli_support import BIN, SRC, need

MODEL = os.path.join(SRC, "tests", "fixtures", "models", "tiny.safetensors")


def serve(lines, timeout=60):
    p = subprocess.run([BIN, "serve", "--model", MODEL], input="".join(l + "\n" for l in lines), capture_output=True,
                       text=True, timeout=timeout)
    return p.returncode, [json.loads(l) for l in p.stdout.splitlines()], p.stderr


class Protocol(unittest.TestCase):
    def test_round_trip(self):
        rc, out, err = serve([
            json.dumps({"id": 1, "op": "add_objects", "objects": [
                {"label": "Bed", "position": [0, 0.5, 0], "stationary": True},
                {"label": "CounterTop", "position": [4, 0.9, 0], "stationary": True},
                {"label": "Pillow", "position": [0.2, 0.7, 0], "parent": 0}]}),
            json.dumps({"id": 2, "op": "map_label", "label": "Knives"}),
            json.dumps({"id": 3, "op": "start", "target": "Knife", "max_steps": 50}),
            json.dumps({"id": 4, "op": "next_area"}),
            json.dumps({"id": 5, "op": "observe", "steps": 9, "detections": []}),
            json.dumps({"id": 6, "op": "next_area"}),
            json.dumps({"id": 7, "op": "observe", "steps": 4, "detections": [{"label": "knife", "position": [4, 1, 0]}]}),
            json.dumps({"id": 8, "op": "next_area"}),
        ])
        self.assertEqual(rc, 0, err)
        self.assertEqual([r["id"] for r in out], list(range(1, 9)))
        self.assertTrue(all(r["ok"] for r in out), out)
        self.assertEqual([o["category_name"] for o in out[0]["objects"]], ["bed", "countertop", "pillow"])
        self.assertEqual(out[1]["category_name"], "knife")
        self.assertEqual(out[2]["target"]["category_name"], "knife")
        first, second = out[3]["area"]["label"], out[5]["area"]["label"]
        self.assertEqual({first, second}, {"Bed", "CounterTop"}, "both pieces of furniture, each once")
        self.assertTrue(0 <= out[3]["area"]["probability"] <= 1)
        self.assertTrue(out[6]["found"])
        self.assertEqual(out[6]["steps"], 13)
        self.assertTrue(out[7]["done"])

    def test_memory_round_trip(self):
        # Day 1: the knife is found on the sofa. Saved, loaded by a new server, day 2's search
        # goes to the sofa first; a file of another home, or a corrupt one, is refused and the
        # search goes on with the prior alone.
        import tempfile
        home = [{"label": "Bed", "position": [0, 0.5, 0], "stationary": True, "key": "bed_1"},
                {"label": "CounterTop", "position": [4, 0.9, 0], "stationary": True, "key": "counter_1"},
                {"label": "Sofa", "position": [8, 0.5, 0], "stationary": True, "key": "sofa_1"}]
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "home.gnnm")
            rc, out, err = serve([
                json.dumps({"id": 1, "op": "add_objects", "objects": home}),
                json.dumps({"id": 2, "op": "start", "target": "Knife", "day": 1}),
                json.dumps({"id": 3, "op": "next_area"}),
                json.dumps({"id": 4, "op": "remember", "label": "Knife", "object": 2, "day": 1}),
                json.dumps({"id": 5, "op": "remember", "label": "Knife", "object": 2, "day": 0}),
                json.dumps({"id": 6, "op": "remember", "label": "Knife", "object": 2, "day": 1.5}),
                json.dumps({"id": 7, "op": "observe", "detections": [{"label": "Book", "position": [0.1, 0.6, 0]}]}),
                json.dumps({"id": 8, "op": "remember"}),
                json.dumps({"id": 9, "op": "save_memory", "path": path}),
            ])
            self.assertEqual(rc, 0, err)
            self.assertTrue(all(r["ok"] for r in out), out)
            self.assertEqual(out[1]["memory"], "used")
            self.assertEqual(out[1]["memory_records"], 0)
            first = out[2]["area"]["label"]
            self.assertEqual(out[5]["memory_records"], 3)
            self.assertGreaterEqual(out[7]["added"], 1, "the search's own records: what it saw and where the knife was not")
            saved = out[8]["memory_records"]
            # `gnnav memory inspect` shows the knife's likeliest place first.
            r = subprocess.run([BIN, "memory", "inspect", path, "--json"], capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 0, r.stderr)
            shown = json.loads(r.stdout)
            self.assertEqual(shown["records"], saved)
            self.assertEqual(shown["types"]["Knife"][0]["place"], "sofa_1")
            self.assertEqual(shown["types"]["Knife"][0]["found"], 3)
            r = subprocess.run([BIN, "memory", "inspect", path], capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("sofa_1", r.stdout)
            with open(os.path.join(d, "junk.gnnm"), "wb") as f:
                f.write(b"GNNAVMEM" + bytes(20))
            r = subprocess.run([BIN, "memory", "inspect", os.path.join(d, "junk.gnnm")], capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 1)
            self.assertIn("junk.gnnm: byte", r.stderr)
            rc, out, err = serve([
                json.dumps({"id": 1, "op": "add_objects", "objects": home}),
                json.dumps({"id": 2, "op": "load_memory", "path": path}),
                json.dumps({"id": 3, "op": "start", "target": "Knife", "day": 2}),
                json.dumps({"id": 4, "op": "next_area"}),
                json.dumps({"id": 5, "op": "forget", "label": "Knife"}),
                json.dumps({"id": 6, "op": "start", "target": "Knife", "day": 2}),
                json.dumps({"id": 7, "op": "next_area"}),
            ])
            self.assertEqual(rc, 0, err)
            self.assertTrue(all(r["ok"] for r in out), out)
            self.assertEqual(out[1]["memory_records"], saved)
            self.assertEqual(out[3]["area"]["label"], "Sofa", "memory of the last two days")
            self.assertGreaterEqual(out[4]["removed"], 3)
            self.assertEqual(out[6]["area"]["label"], first, "forgotten: the prior alone again")
            # Another home: its furniture differs, so the file is refused; so is a corrupt file.
            with open(path, "rb") as f:
                data = bytearray(f.read())
            bad = os.path.join(d, "bad.gnnm")
            data[30] ^= 0xFF
            with open(bad, "wb") as f:
                f.write(data)
            rc, out, err = serve([
                json.dumps({"id": 1, "op": "add_objects", "objects": home[:2]}),
                json.dumps({"id": 2, "op": "load_memory", "path": path}),
                json.dumps({"id": 3, "op": "load_memory", "path": bad}),
                json.dumps({"id": 4, "op": "start", "target": "Knife"}),
                json.dumps({"id": 5, "op": "next_area"}),
            ])
            self.assertEqual(rc, 0, err)
            self.assertFalse(out[1]["ok"])
            self.assertIn("another home", out[1]["error"])
            self.assertFalse(out[2]["ok"])
            self.assertIn("checksum", out[2]["error"])
            self.assertIn("bad.gnnm: byte", out[2]["error"])
            self.assertTrue(out[3]["ok"] and out[4]["ok"], out)
            self.assertEqual(out[3]["memory_records"], 0)

    def test_next_area_weighs_the_cost_of_getting_there(self):
        # Without a support head the share is the link probability; an area that costs far more
        # to reach loses to a near one with a share not much smaller, and a bad cost is refused.
        objects = [{"label": "Bed", "position": [0, 0.5, 0], "stationary": True},
                   {"label": "CounterTop", "position": [4, 0.9, 0], "stationary": True}]
        rc, out, err = serve([
            json.dumps({"id": 1, "op": "add_objects", "objects": objects}),
            json.dumps({"id": 2, "op": "start", "target": "Knife"}),
            json.dumps({"id": 3, "op": "next_area"}),
        ])
        self.assertEqual(rc, 0, err)
        best = out[2]["area"]["object"]
        self.assertAlmostEqual(out[2]["area"]["share"], out[2]["area"]["probability"])
        cost = [0.0, 0.0]
        cost[best] = 1e9  # the likeliest area is out of reach: the other one comes first
        rc, out, err = serve([
            json.dumps({"id": 1, "op": "add_objects", "objects": objects}),
            json.dumps({"id": 2, "op": "start", "target": "Knife"}),
            json.dumps({"id": 3, "op": "next_area", "cost": cost}),
            json.dumps({"id": 4, "op": "next_area", "cost": [1, -2]}),
            json.dumps({"id": 5, "op": "next_area", "cost": "near"}),
        ])
        self.assertEqual(rc, 0, err)
        self.assertEqual(out[2]["area"]["object"], 1 - best)
        self.assertFalse(out[3]["ok"])
        self.assertIn("finite number >= 0", out[3]["error"])
        self.assertFalse(out[4]["ok"])
        self.assertIn("must be an array", out[4]["error"])

    def test_map_and_path(self):
        reachable = need("thor/reachable/FloorPlan1.json")
        rc, out, err = serve([
            json.dumps({"id": 1, "op": "plan_path", "from": [0, 0, 0], "position": [1, 0, 1]}),
            json.dumps({"id": 2, "op": "set_map", "thor_reachable": reachable}),
            json.dumps({"id": 3, "op": "add_objects", "objects": [{"label": "CounterTop", "position": [-0.08, 1.15, 0.0], "stationary": True}]}),
            json.dumps({"id": 4, "op": "plan_path", "from": [1.5, -1.75, 2], "object": 0}),
            json.dumps({"id": 5, "op": "plan_path", "from": [1.5, -1.75, 2], "position": [99, 0, 99]}),
            json.dumps({"id": 6, "op": "set_map", "thor_reachable": "/no/such/file.json"}),
        ])
        self.assertEqual(rc, 0, err)
        self.assertFalse(out[0]["ok"])
        self.assertIn("no map", out[0]["error"])
        self.assertTrue(out[1]["ok"] and out[1]["free_cells"] > 100, out[1])
        self.assertTrue(out[3]["ok"] and out[3]["found"], out[3])
        self.assertTrue(set(out[3]["actions"]) <= {"MoveAhead", "RotateLeft", "RotateRight"})
        self.assertGreater(len(out[3]["actions"]), 0)
        self.assertTrue(out[4]["ok"])
        self.assertFalse(out[4]["found"])
        self.assertFalse(out[5]["ok"])

    def test_bad_requests_get_errors_and_the_server_goes_on(self):
        rc, out, _ = serve([
            "not json",
            "[1, 2]",
            json.dumps({"id": "a", "op": "fly"}),
            json.dumps({"id": "b"}),
            json.dumps({"id": "c", "op": "next_area"}),
            json.dumps({"id": "d", "op": "start", "target": "zzqx"}),
            json.dumps({"id": "e", "op": "add_objects", "objects": [{"label": "Bed", "position": [0, "x", 0]}]}),
            json.dumps({"id": "f", "op": "add_objects", "objects": [{"label": "Bed", "position": [0, 0, 0], "parent": 99}]}),
            "[" * 200,
            "x" * (2 << 20),
            json.dumps({"id": "g", "op": "map_label", "label": "bed"}),
        ])
        self.assertEqual(rc, 0)
        self.assertEqual(len(out), 11, "one response per request")
        self.assertTrue(all(not r["ok"] for r in out[:10]), out)
        self.assertIn("byte 0", out[0]["error"])
        self.assertIn("unknown op", out[2]["error"])
        self.assertEqual(out[2]["id"], "a")
        self.assertIn("missing \"op\"", out[3]["error"])
        self.assertIn("no search started", out[4]["error"])
        self.assertIn("does not map", out[5]["error"])
        self.assertIn("position", out[6]["error"])
        self.assertIn("parent", out[7]["error"])
        self.assertIn("nesting", out[8]["error"])
        self.assertIn("1 MiB", out[9]["error"])
        self.assertTrue(out[10]["ok"])

    def test_closing_stdin_ends_the_server_cleanly(self):
        p = subprocess.Popen([BIN, "serve", "--model", MODEL], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        p.stdin.write(json.dumps({"id": 1, "op": "map_label", "label": "bed"}) + "\n")
        p.stdin.flush()
        self.assertTrue(json.loads(p.stdout.readline())["ok"])
        p.stdin.write('{"id": 2, "op": "map_la')  # killed mid-request
        p.stdin.close()
        self.assertEqual(p.wait(timeout=30), 0)
        rest = p.stdout.read().strip()
        self.assertIn("\"ok\":false", rest, "the half request is answered with an error, then the server exits")

    def test_answers_are_valid_utf8_even_for_bytes_that_are_not(self):
        # Found by the serve_protocol fuzz target: a parse error quoted the offending byte raw,
        # so the answer itself was not valid UTF-8 (and not valid JSON for a strict reader).
        p = subprocess.run([BIN, "serve", "--model", MODEL], input=b'\xb0{"op": "reset"}\n{"op": "map_label", "label": "\xff"}\n',
                           capture_output=True, timeout=60)
        self.assertEqual(p.returncode, 0)
        answers = [json.loads(l) for l in p.stdout.decode("utf-8").splitlines()]  # strict decode
        self.assertEqual(len(answers), 2)
        self.assertIn("unexpected byte 0xB0", answers[0]["error"])
        self.assertIn("invalid UTF-8", answers[1]["error"])

    def test_a_client_killed_mid_request_ends_the_server_cleanly(self):
        # The client dies with a request half sent: both pipe ends close at once. The server
        # must notice the closed input, fail to answer into the closed output, and exit 0
        # with a message, not die of SIGPIPE.
        p = subprocess.Popen([BIN, "serve", "--model", MODEL], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE)
        p.stdin.write(b'{"id": 1, "op": "map_label", "label": "bed"}\n')
        p.stdin.flush()
        self.assertTrue(json.loads(p.stdout.readline())["ok"])
        p.stdout.close()
        p.stdin.write(b'{"id": 2, "op": "add_obj')
        p.stdin.close()
        self.assertEqual(p.wait(timeout=30), 0)
        self.assertIn(b"client closed", p.stderr.read())

    def test_a_reader_that_goes_away_ends_the_server_cleanly(self):
        # A producer that never stops and a consumer that quits after one answer, as a robot
        # stack's process would when it is killed: the server must end, with status 0.
        script = ('yes \'{"op": "map_label", "label": "bed"}\' | "$0" serve --model "$1" | head -n 1; '
                  'echo "status=${PIPESTATUS[1]}"')
        p = subprocess.run(["bash", "-c", script, BIN, MODEL], capture_output=True, text=True, timeout=60)
        lines = p.stdout.splitlines()
        self.assertTrue(json.loads(lines[0])["ok"])
        self.assertEqual(lines[-1], "status=0", p.stderr)


if __name__ == "__main__":
    unittest.main()
