"""What the command-line tests share: where the binary and the data are, running gnnav, and the
rule for real data (skip with a message outside CI, fail in CI when it is missing)."""
import os
import shutil
import subprocess
import tempfile
import unittest

BIN = os.environ["GNNAV_BIN"]
SRC = os.environ["GNNAV_SOURCE_DIR"]
DATA = os.environ.get("GNNAV_SHARED_DATA", os.path.join(SRC, "..", "shared", "data"))
IN_CI = os.environ.get("CI") == "true"
# The sanitizer step (scripts/sanitize.sh) runs this same suite on ASan+UBSan binaries, which
# are 10-30x slower at training. There the heavy trainings run a tenth of their epochs or steps:
# the same code paths, so the same memory and UB checks, on less arithmetic. Assertions on what
# only full training reaches (accuracy thresholds) are checked in the plain run.
SANITIZED = os.environ.get("GNNAV_SANITIZED") == "1"


def scaled(n):
    """`n` epochs or steps, or a tenth of them (at least 5) under the sanitizers."""
    return str(max(5, int(n) // 10) if SANITIZED else int(n))


def child_env():
    """The environment for gnnav itself: without the sanitizer runtime that the suite preloads
    for a Python interpreter that imports the module (an instrumented gnnav carries its own, and
    two clash: "linked against incompatible ASan runtimes")."""
    env = dict(os.environ)
    env.pop("LD_PRELOAD", None)
    return env


def run(*args, timeout=600):
    return subprocess.run([BIN, *args], capture_output=True, text=True, timeout=timeout, env=child_env())


def need(path, what="real data"):
    """`path` (absolute, or relative to ../shared/data) if it exists; else skip, or fail in CI."""
    full = path if os.path.isabs(path) else os.path.join(DATA, path)
    if not os.path.exists(full):
        if IN_CI:
            raise AssertionError(f"CI=true but {what} is missing: {full}")
        raise unittest.SkipTest(f"{what} not found: {full}")
    return full


class TempDirCase(unittest.TestCase):
    """A test case with a fresh temporary directory in self.tmp."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="gnnav_cli_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)
