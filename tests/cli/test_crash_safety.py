"""Every writer killed mid-write: no command leaves a half-written artefact.

Each command is run three ways in copies of one working directory:
  * the "old" state: the command run once with other options, so every artefact already exists
    (or, for new-directory outputs, does not exist yet);
  * uninterrupted with the new options, with GNNAV_TEST_WRITE_LOG, which lists every file the
    command published: the test learns the command's artefacts from the command itself;
  * with GNNAV_TEST_KILL_IN_WRITE=k for several k: the process SIGKILLs itself halfway through
    writing its k-th file, as a power cut or the OOM killer would.
After each kill every file must be byte-identical to the old one, byte-identical to the
uninterrupted run's, or (for the few artefacts that hold timings) complete by its own format;
never a prefix. A rerun must then succeed and clear the killed writer's temporary files.
"""
import json
import os
import shutil
import struct
import subprocess
import unittest

from cli_support import BIN, SANITIZED, SRC, TempDirCase, need

EMB = os.environ.get("GNNAV_EMBEDDINGS", "")


def snapshot(root):
    files = {}
    for d, _, names in os.walk(root):
        for n in names:
            p = os.path.join(d, n)
            with open(p, "rb") as f:
                files[os.path.relpath(p, root)] = f.read()
    return files


def complete(name, data):
    """Whether `data` is a whole file of its kind (for artefacts that differ run to run)."""
    if name.endswith(".json"):
        try:
            json.loads(data)
            return True
        except ValueError:
            return False
    if name.endswith(".png"):
        return data.startswith(b"\x89PNG\r\n\x1a\n") and data.endswith(b"IEND\xaeB`\x82")
    if name.endswith(".safetensors"):
        if len(data) < 8:
            return False
        n = struct.unpack("<Q", data[:8])[0]
        try:
            header = json.loads(data[8:8 + n])
        except ValueError:
            return False
        end = max((t["data_offsets"][1] for k, t in header.items() if k != "__metadata__"), default=0)
        return len(data) == 8 + n + end
    return False


def is_temporary(rel):
    return ".tmp-" in rel


class KillMidWrite(TempDirCase):
    def check_writer(self, name, args_old, args_new, max_kills=6, env=None, may_finish=False):
        base = dict(os.environ, **(env or {}))
        base.pop("GNNAV_TEST_KILL_IN_WRITE", None)
        old = os.path.join(self.tmp, "old")
        os.makedirs(old)
        if args_old is not None:
            p = subprocess.run([BIN, *args_old], cwd=old, env=base, capture_output=True, text=True, timeout=600)
            self.assertEqual(p.returncode, 0, f"{name}: the old run failed: {p.stderr}")
        old_files = snapshot(old)

        ref = os.path.join(self.tmp, "ref")
        shutil.copytree(old, ref)
        log = os.path.join(self.tmp, "writes.log")
        p = subprocess.run([BIN, *args_new], cwd=ref, env=dict(base, GNNAV_TEST_WRITE_LOG=log), capture_output=True, text=True, timeout=600)
        self.assertEqual(p.returncode, 0, f"{name}: the uninterrupted run failed: {p.stderr}")
        with open(log) as f:
            written = [l.strip() for l in f if l.strip()]
        self.assertGreater(len(written), 0, f"{name}: wrote nothing through the atomic writer")
        ref_files = snapshot(ref)
        n = len(written)
        ks = sorted({1, 2, n // 2, n - 1, n} - {0}) if n > max_kills else list(range(1, n + 1))
        if SANITIZED:  # the first, a middle and the last write: the same code, a third of the runs
            ks = sorted({1, (n + 1) // 2, n})
        for k in ks:
            with self.subTest(command=name, kill_at=k, of=n):
                run_dir = os.path.join(self.tmp, f"kill{k}")
                shutil.copytree(old, run_dir)
                p = subprocess.run([BIN, *args_new], cwd=run_dir, env=dict(base, GNNAV_TEST_KILL_IN_WRITE=str(k)),
                                   capture_output=True, text=True, timeout=600)
                killed = p.returncode == -9 or "killed by signal 9" in p.stderr
                # A job of several processes counts writes per process: a late k may pass them all.
                self.assertTrue(killed or (may_finish and p.returncode == 0), f"{name}: expected the kill at write {k} of {n}, got rc {p.returncode}: {p.stderr[-500:]}")
                for rel, data in snapshot(run_dir).items():
                    if is_temporary(rel):
                        continue
                    ok = data == old_files.get(rel) or data == ref_files.get(rel) or (rel in ref_files and complete(rel, data))
                    self.assertTrue(ok, f"{name}, killed at write {k} of {n}: {rel} is neither the old file nor a whole new one "
                                        f"({len(data)} bytes; old {len(old_files.get(rel, b''))}, new {len(ref_files.get(rel, b''))})")
                # The rerun finishes and removes what the killed writer left behind.
                p = subprocess.run([BIN, *args_new], cwd=run_dir, env=base, capture_output=True, text=True, timeout=600)
                self.assertEqual(p.returncode, 0, f"{name}: the rerun after the kill failed: {p.stderr}")
                leftovers = [r for r in snapshot(run_dir) if is_temporary(r)]
                self.assertEqual(leftovers, [], f"{name}: temporary files left after the rerun")
                shutil.rmtree(run_dir)
        shutil.rmtree(old)
        shutil.rmtree(ref)
        os.remove(log)

    def test_graph_new_directory(self):
        self.check_writer("graph", None, ["graph", "-q", "--sample", "--out", "g"])

    def test_graph_replacing_a_directory(self):
        self.check_writer("graph", ["graph", "-q", "--sample", "--seed", "1", "--out", "g"],
                          ["graph", "-q", "--sample", "--seed", "2", "--out", "g"])

    def test_train_with_checkpoints(self):
        g = os.path.join(self.tmp, "graph")
        subprocess.run([BIN, "graph", "-q", "--sample", "--out", g], check=True)
        common = ["train", "-q", "--graph", g, "--features", "learned", "--epochs", "12", "--heuristics", "none",
                  "--out", "m.safetensors", "--report", "r.json", "--checkpoint-dir", "ck", "--checkpoint-every", "4"]
        self.check_writer("train", common + ["--seed", "1"], common + ["--seed", "2"])

    def test_embeddings_import(self):
        src = os.path.join(self.tmp, "tiny.glove.txt")
        with open(src, "w") as f:
            for w in ["bed", "knife", "countertop", "pillow"]:
                f.write(w + " " + " ".join(f"{(hash(w + str(i)) % 100) / 100:.2f}" for i in range(10)) + "\n")
        src2 = os.path.join(self.tmp, "tiny2.glove.txt")
        with open(src2, "w") as f:
            f.write("mug " + " ".join("0.5" for _ in range(10)) + "\n")
        self.check_writer("embeddings import", ["embeddings", "import", "--from", src2, "--out", "v.gnnv"],
                          ["embeddings", "import", "--from", src, "--out", "v.gnnv"])

    def test_goal_parser_training(self):
        if not EMB or not os.path.exists(EMB):
            raise unittest.SkipTest("no word-vector cache (GNNAV_EMBEDDINGS)")
        common = ["goal", "train", "-q", "--embeddings", EMB, "--out", "goal.safetensors", "--report", "goal.json", "--steps", "30"]
        self.check_writer("goal train", common + ["--seed", "1"], common + ["--seed", "2"])

    def test_search_picture(self):
        scene = need("thor/scenes/FloorPlan1.json")
        reach = need("thor/reachable/FloorPlan1.json")
        model = os.path.join(SRC, "tests", "fixtures", "models", "tiny.safetensors")
        common = ["search", "--model", model, "--scene", scene, "--reachable", reach, "--target", "Mug", "--png", "s.png"]
        self.check_writer("search --png", common + ["--seed", "1"], common + ["--seed", "2"])

    def test_eval_reports(self):
        thor = need("thor")
        model = os.path.join(SRC, "tests", "fixtures", "models", "tiny.safetensors")
        common = ["eval", "search", "-q", "--model", model, "--data", thor, "--set", "cos21-22", "--starts", "1", "--methods", "gnn,random",
                  "--max-steps", "30", "--report", "search.json", "--png-dir", "png"]
        self.check_writer("eval search", common + ["--seed", "1"], common + ["--seed", "2"])

    def test_pipeline(self):
        if not EMB or not os.path.exists(EMB):
            raise unittest.SkipTest("no word-vector cache (GNNAV_EMBEDDINGS)")
        cfg = os.path.join(self.tmp, "job.yaml")
        with open(cfg, "w") as f:
            f.write("name: job\ngraph: {source: sample}\ntrain: {epochs: 10, heuristics: none, features: learned}\n"
                    f"embeddings: {EMB}\n")
        self.check_writer("pipeline", ["pipeline", "-q", "--config", cfg, "--out", "job", "--force"],
                          ["pipeline", "-q", "--config", cfg, "--out", "job", "--force"], max_kills=5, may_finish=True)


if __name__ == "__main__":
    unittest.main()
