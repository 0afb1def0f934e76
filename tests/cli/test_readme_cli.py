"""Every `gnnav` command in README.md's code blocks, run as written: the commands are read from
the README itself, the placeholders it documents are substituted (M is a model, the count tables
and alias lists are ../shared/data/vg's, relationships.json is the official first five images),
optional [brackets] are kept, and each command runs in one working directory, in the README's
order, so later commands read what earlier ones wrote. Each must exit 0 and write the files it
names (--out, --report, --png, --png-dir); a `# {...}` comment after a command lists fields its
JSON output must have. A README command that breaks fails this test."""
import json
import os
import re
import shlex
import subprocess
import unittest

from cli_support import BIN, DATA, SANITIZED, SRC, TempDirCase, need

README = os.path.join(SRC, "README.md")


def readme_commands():
    """The `build/cli/gnnav ...` commands of the README's code blocks, continuation lines joined,
    each with its trailing comment."""
    text = open(README, encoding="utf-8").read()
    out = []
    for block in re.findall(r"```[a-z]*\n(.*?)```", text, flags=re.S):
        lines = block.splitlines()
        i = 0
        while i < len(lines):
            line = lines[i]
            while line.rstrip().endswith("\\") and i + 1 < len(lines):
                line = line.rstrip()[:-1] + " " + lines[i + 1].strip()
                i += 1
            i += 1
            if line.startswith("build/cli/gnnav "):
                command, _, comment = line.partition("#")
                out.append((command.strip(), comment.strip()))
    return out


def substitute(command, model):
    vg = os.path.join(DATA, "vg")
    words = shlex.split(command.replace("[", "").replace("]", ""))
    subs = {
        "build/cli/gnnav": BIN,
        "M": model,
        "relationships.json": os.path.join(vg, "official_first5", "relationships_first5.json"),
        "relationships.json.zip": os.path.join(vg, "official_first5", "relationships_first5.json"),
        "vg150_train_triplet_counts.tsv": os.path.join(vg, "vg150_train_triplet_counts.tsv"),
        "vg_thor101_pair_counts.tsv": os.path.join(vg, "vg_thor101_pair_counts.tsv"),
        "object_alias.txt": os.path.join(vg, "object_alias.txt"),
        "object_synsets.json": os.path.join(vg, "object_synsets.json"),
        "predicate_alias.txt": os.path.join(vg, "predicate_alias.txt"),
    }
    words = [subs.get(w, w) for w in words]
    words = [w.replace("../shared/data", DATA) if w.startswith("../shared/data") else w for w in words]
    # The project's own data files (train/data/...), relative to the checkout.
    words = [os.path.join(os.environ["GNNAV_SOURCE_DIR"], w) if w.startswith("train/data/") else w for w in words]
    if SANITIZED:  # some 30 times slower there: one floorplan per room type, a tenth of the epochs
        words = [("cos21-21" if w == "cos21-30" else "21-21" if w == "21-30" else w) for w in words]
        if words[1:2] == ["train"] and "--epochs" not in words:
            words += ["--epochs", "20"]
    return words


def named_outputs(words):
    out = []
    for flag in ("--out", "--report", "--png", "--png-dir"):
        if flag in words:
            out.append(words[words.index(flag) + 1])
    return out


def expected_fields(comment):
    """`{"action":"cut","goal":"cut bread knife",...}` -> {"action": "cut", "goal": "cut bread knife"}."""
    return dict(re.findall(r'"([a-z_]+)":"([^"]*)"', comment)) if comment.startswith("{") else {}


class Readme(TempDirCase):
    def test_every_command_runs_as_written(self):
        need("vg/vg_thor101_pair_counts.tsv")
        need("thor/scenes/FloorPlan1.json")
        commands = readme_commands()
        self.assertGreaterEqual(len(commands), 12, "the README's commands were not found")
        # M: a model trained the README's way, on the VG counts between AI2-THOR classes.
        model = os.path.join(self.tmp, "m.safetensors")
        for args in (["graph", "-q", "--counts", os.path.join(DATA, "vg", "vg_thor101_pair_counts.tsv"), "--out", "g101"],
                     ["train", "-q", "--graph", "g101", "--out", model, "--epochs", "100" if not SANITIZED else "10"]):
            p = subprocess.run([BIN, *args], cwd=self.tmp, capture_output=True, text=True, timeout=900)
            self.assertEqual(p.returncode, 0, p.stderr)
        for command, comment in commands:
            with self.subTest(command=command):
                words = substitute(command, model)
                p = subprocess.run(words, cwd=self.tmp, capture_output=True, text=True, timeout=1500)
                self.assertEqual(p.returncode, 0, f"{command}\n{p.stderr[-2000:]}")
                for path in named_outputs(words):
                    self.assertTrue(os.path.exists(os.path.join(self.tmp, path)), f"{command}: wrote no {path}")
                fields = expected_fields(comment)
                if fields:
                    got = json.loads(p.stdout)
                    for k, v in fields.items():
                        self.assertEqual(got.get(k), v, command)


if __name__ == "__main__":
    unittest.main()
