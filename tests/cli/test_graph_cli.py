"""Command-line tests of `gnnav graph`: the contract the evaluation scripts rely on, broken
inputs, and the real data (skipped outside CI when ../shared/data is missing; fails in CI)."""
import collections
import json
import os
import subprocess
import sys

from cli_support import BIN, DATA, SRC, TempDirCase, need, run

BROKEN = os.path.join(SRC, "tests", "fixtures", "broken")


class Base(TempDirCase):
    def build(self, *args, out="g"):
        out_dir = os.path.join(self.tmp, out)
        r = run("graph", "-q", "--out", out_dir, *args)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(out_dir, "summary.json"), encoding="utf-8") as f:
            return out_dir, json.load(f)


class BrokenInputs(Base):
    DOCUMENTS = ["truncated.json", "not_json.json", "empty_array.json", "empty_file.json", "non_utf8.json",
                 "trailing_garbage.json", "missing_colon.json", "trailing_comma.json", "top_level_object.json",
                 "wrong_closing_bracket.json", "bad_escape.json", "invalid_literal.json"]
    RECORDS = ["record_wrong_type.json", "record_missing_subject.json", "record_empty_name.json",
               "record_image_not_object.json"]

    def check_refused(self, args, name):
        out_dir = os.path.join(self.tmp, "out_" + name)
        r = run("graph", "-q", "--out", out_dir, *args)
        self.assertNotEqual(r.returncode, 0, f"{name}: accepted")
        self.assertRegex(r.stderr, r"(byte \d+|line \d+)", f"{name}: no position in {r.stderr!r}")
        self.assertIn(name, r.stderr)
        self.assertFalse(os.path.exists(out_dir), f"{name}: left output behind")
        leftovers = [p for p in os.listdir(self.tmp) if p.startswith("out_" + name)]
        self.assertEqual(leftovers, [], f"{name}: left temporary files")

    def test_broken_documents_exit_nonzero_with_offset_and_no_output(self):
        for name in self.DOCUMENTS:
            with self.subTest(name=name):
                self.check_refused(["--vg", os.path.join(BROKEN, name)], name)

    def test_bad_records_are_skipped_or_refused_with_strict(self):
        for name in self.RECORDS:
            with self.subTest(name=name):
                _, s = self.build("--vg", os.path.join(BROKEN, name), out="ok_" + name)
                self.assertGreater(s["skipped"]["total"], 0)
                self.assertEqual(s["counted_relationships"], 1, "the one good record is counted")
                self.check_refused(["--strict", "--vg", os.path.join(BROKEN, name)], name)

    def test_broken_count_table(self):
        path = os.path.join(self.tmp, "bad.tsv")
        with open(path, "w") as f:
            f.write("a\tb\tcount\nknife\tcountertop\tmany\n")
        self.check_refused(["--counts", path], "bad.tsv")

    def test_failed_run_keeps_the_previous_output(self):
        out_dir, _ = self.build(out="keep")
        before = open(os.path.join(out_dir, "graph.gnng"), "rb").read()
        r = run("graph", "-q", "--out", out_dir, "--vg", os.path.join(BROKEN, "truncated.json"))
        self.assertNotEqual(r.returncode, 0)
        self.assertEqual(open(os.path.join(out_dir, "graph.gnng"), "rb").read(), before)
        self.assertEqual(sorted(os.listdir(out_dir)), ["categories.tsv", "graph.gnng", "predicates.tsv", "summary.json"])


class Contract(Base):
    def test_help_documents_every_option(self):
        r = run("graph", "--help")
        self.assertEqual(r.returncode, 0)
        for opt in ["--vg", "--counts", "--out", "--object-aliases", "--predicate-aliases", "--map", "--vocab",
                    "--category-key", "--min-category-count", "--predicates", "--min-count", "--edge-rule", "--merge",
                    "--split", "--seed", "--strict", "inspect"]:
            self.assertIn(opt, r.stdout)

    def test_embedded_sample_is_the_default(self):
        r = run("graph", "--out", os.path.join(self.tmp, "s"))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("embedded default", r.stderr)
        s = json.load(open(os.path.join(self.tmp, "s", "summary.json")))
        for key in ["images", "relationships", "skipped", "categories", "edges", "density", "degree"]:
            self.assertIn(key, s)
        self.assertEqual(s["images"], 40)  # the household sample's; the VG150 counts are a table
        self.assertEqual(sorted(src["path"] for src in s["sources"]),
                         ["embedded:household_relationships.json", "embedded:vg150_spatial_counts.tsv"])
        self.assertGreater(s["edges"], 3000)
        self.assertGreater(s["edges"], 30)

    def test_same_input_same_bytes(self):
        a, _ = self.build(out="a")
        b, _ = self.build(out="b")
        self.assertEqual(open(os.path.join(a, "graph.gnng"), "rb").read(), open(os.path.join(b, "graph.gnng"), "rb").read())

    def test_thread_count_does_not_change_the_output(self):
        path = os.path.join(SRC, "dataset", "sample", "household_relationships.json")
        one, _ = self.build("--vg", path, "--threads", "1", out="one")
        three, _ = self.build("--vg", path, "--threads", "3", out="three")
        for f in ["graph.gnng", "categories.tsv", "predicates.tsv"]:
            self.assertEqual(open(os.path.join(one, f), "rb").read(), open(os.path.join(three, f), "rb").read(), f)

    def test_inspect(self):
        out_dir, _ = self.build()
        r = run("graph", "inspect", out_dir, "--category", "knife")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("countertop", r.stdout)
        r = run("graph", "inspect", out_dir, "--category", "knife", "--json")
        j = json.loads(r.stdout)
        self.assertEqual(j["category"]["name"], "knife")
        r = run("graph", "inspect", out_dir, "--category", "no such thing")
        self.assertNotEqual(r.returncode, 0)
        bad = os.path.join(self.tmp, "bad.gnng")
        data = bytearray(open(os.path.join(out_dir, "graph.gnng"), "rb").read())
        data[100] ^= 0xFF
        open(bad, "wb").write(bytes(data))
        r = run("graph", "inspect", bad)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("checksum", r.stderr)

    def test_export_for_pytorch_geometric(self):
        # Read back with json and struct alone: edge_index has both directions of every edge, the
        # split's positives are the edges, and its negatives are not.
        import struct
        out_dir, summary = self.build()
        path = os.path.join(self.tmp, "g.safetensors")
        r = run("graph", "export", out_dir, "--out", path, "-q")
        self.assertEqual(r.returncode, 0, r.stderr)
        data = open(path, "rb").read()
        (n,) = struct.unpack("<Q", data[:8])
        header = json.loads(data[8:8 + n])
        meta = header.pop("__metadata__")
        def tensor(v):  # int64 little-endian; [2, n] as a list of (u, v) columns, [n] as a list
            b, e = v["data_offsets"]
            flat = struct.unpack("<%dq" % ((e - b) // 8), data[8 + n + b:8 + n + e])
            if len(v["shape"]) == 1:
                return list(flat)
            cols = v["shape"][1]
            return list(zip(flat[:cols], flat[cols:]))
        self.assertTrue(all(v["dtype"] == "I64" for v in header.values()))
        t = {k: tensor(v) for k, v in header.items()}
        nodes = int(meta["num_nodes"])
        self.assertEqual(len(meta["categories"].split("\n")), nodes)
        edges = set(t["edge_index"])
        self.assertEqual(len(t["edge_index"]), 2 * len(t["edge_count"]))
        self.assertTrue(all((v, u) in edges for u, v in edges))
        self.assertTrue(all(0 <= x < nodes for e in edges for x in e))
        self.assertTrue(all(c >= 4 for c in t["edge_count"]), "an edge counts more than three relationships")
        pos = [t[k] for k in ["train_pos_edge_index", "val_pos_edge_index", "test_pos_edge_index"]]
        self.assertEqual(sum(len(p) for p in pos), len(t["edge_count"]))
        for u, v in sum(pos, []):
            self.assertLess(u, v)
            self.assertIn((u, v), edges)
        for k in ["val_neg_edge_index", "test_neg_edge_index"]:
            for u, v in t[k]:
                self.assertNotIn((u, v), edges)
        self.assertEqual(len(t["val_neg_edge_index"]), len(t["val_pos_edge_index"]))
        r = run("graph", "export", os.path.join(self.tmp, "nothing"), "--out", os.path.join(self.tmp, "x.safetensors"))
        self.assertNotEqual(r.returncode, 0)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "x.safetensors")))


def independent_counts(path):
    """Counts per unordered pair and predicate with json alone: names lower-cased and stripped,
    predicates lower-cased with whitespace collapsed; self pairs left out."""
    c = collections.Counter()
    images = rels = 0
    for img in json.load(open(path, encoding="utf-8")):
        images += 1
        for r in img["relationships"]:
            rels += 1
            def name(o):
                return " ".join((o.get("name") or o["names"][0]).lower().split())
            u, v = sorted((name(r["subject"]), name(r["object"])))
            if u != v:
                c[(u, v, " ".join(r["predicate"].lower().split()))] += 1
    return images, rels, c


class RealData(Base):
    def test_official_first5(self):
        _, s = self.build("--vg", need("vg/official_first5/relationships_first5.json"))
        self.assertEqual((s["images"], s["relationships"]), (5, 158))

    def test_vg150_test5k_counts_match_an_independent_count(self):
        path = need("vg/vg150_test5k/relationships.json")
        # No morphology and all predicates, min count 1: every counted pair is an edge, and the
        # normalisation reduces to lower-casing for these clean VG150 names.
        out_dir, s = self.build("--vg", path, "--predicates", "all", "--min-count", "1", "--no-singularize",
                                "--no-join-compounds")
        images, rels, ref = independent_counts(path)
        self.assertEqual((s["images"], s["relationships"]), (4885, 41324))
        self.assertEqual((images, rels), (4885, 41324))
        r = run("graph", "inspect", out_dir, "--edges")
        self.assertEqual(r.returncode, 0, r.stderr)
        ours = collections.Counter()
        for line in r.stdout.splitlines()[1:]:
            a, b, p, n = line.split("\t")
            ours[(a, b, p)] = int(n)
        self.assertEqual(len(ours), len(ref))
        self.assertEqual(ours, ref)
        self.assertEqual(s["counted_relationships"], sum(ref.values()))

    def test_vg150_test5k_default_graph(self):
        _, s = self.build("--vg", need("vg/vg150_test5k/relationships.json"),
                          "--object-aliases", need("vg/object_alias.txt"),
                          "--predicate-aliases", need("vg/predicate_alias.txt"))
        self.assertEqual((s["images"], s["relationships"]), (4885, 41324))
        self.assertGreater(s["edges"], 500)

    def check_parsers_agree(self, *args):
        """The On-Demand reader (the default) and the DOM reader write the same files; only the
        timings in summary.json differ."""
        fast, fs_ = self.build(*args, out="on-demand")
        dom, ds = self.build(*args, "--json-parser", "dom", out="dom")
        for f in ["graph.gnng", "categories.tsv", "predicates.tsv"]:
            self.assertEqual(open(os.path.join(fast, f), "rb").read(), open(os.path.join(dom, f), "rb").read(), f)
        for s in (fs_, ds):
            for key in ["read_seconds", "seconds", "read_mb_per_s", "peak_rss_bytes"]:
                s.pop(key)
            for source in s["sources"]:
                source.pop("seconds", None)
        self.assertEqual(fs_, ds)

    def test_parsers_agree_on_vg150_test5k(self):
        self.check_parsers_agree("--vg", need("vg/vg150_test5k/relationships.json"), "--predicates", "all")

    def test_parsers_agree_on_a_scale_file(self):
        tool = need(os.path.join(os.path.dirname(DATA), "tools", "make_vg_scale.py"), "the reference tools")
        path = os.path.join(self.tmp, "scale.json")
        subprocess.run([sys.executable, tool, path, "--images", "3000", "--seed", "3"], check=True)
        self.check_parsers_agree("--vg", path, "--predicates", "all", "--min-count", "1")

    def test_count_tables_build_graphs(self):
        _, tri = self.build("--counts", need("vg/vg150_train_triplet_counts.tsv"), "--predicates", "all", out="tri")
        self.assertEqual(tri["categories"], 150)
        self.assertEqual(tri["relationships"], 821166)
        self.assertGreater(tri["edges"], 4000)
        _, thor = self.build("--counts", need("vg/vg_thor101_pair_counts.tsv"), out="thor")
        self.assertGreater(thor["categories"], 95)
        self.assertEqual(thor["edges"], 520)
        _, both = self.build("--counts", need("vg/vg150_train_triplet_counts.tsv"),
                             "--counts", need("vg/vg_thor101_pair_counts.tsv"), "--merge", "sum", out="both")
        self.assertGreater(both["categories"], 150)
        self.assertEqual(len(both["sources"]), 2)


if __name__ == "__main__":
    unittest.main()
