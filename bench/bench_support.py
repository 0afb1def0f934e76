"""What the benchmark scripts share: their common options, and running a child process and
measuring it."""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def bench_parser(*, embeddings=False, work=False):
    """The options the scripts share: the gnnav binary, ../shared and --json; the word vectors
    (--embeddings) and a folder for generated inputs (--work) where a script asks for them."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--gnnav", default=os.path.join(ROOT, "build", "cli", "gnnav"))
    ap.add_argument("--shared", default=os.path.join(ROOT, "..", "shared"))
    if embeddings:
        ap.add_argument("--embeddings", default=os.path.join(ROOT, "build", "wink-glove-100d.gnnv"))
    if work:
        ap.add_argument("--work", default="/tmp/gnnav-bench")
    ap.add_argument("--json", default=None, help="write the results here as JSON")
    return ap


def measure(cmd):
    """Runs cmd; returns (wall seconds, peak RSS in bytes of that child alone, its stdout).
    Output goes through temporary files, so wait4 can reap the child (and read its rusage)
    without a full pipe blocking it. Exits with the child's stderr when it fails."""
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        t0 = time.perf_counter()
        p = subprocess.Popen(cmd, stdout=out, stderr=err)
        _, status, ru = os.wait4(p.pid, 0)
        wall = time.perf_counter() - t0
        p.returncode = status  # reaped here, not by Popen
        out.seek(0)
        err.seek(0)
        if status != 0:
            sys.exit(f"failed: {' '.join(cmd)}\n{err.read().decode()}")
        return wall, ru.ru_maxrss * 1024, out.read().decode()


def median_wall(cmd, runs):
    """The median wall time of `runs` runs of cmd, after one that warms the page cache."""
    measure(cmd)
    return statistics.median(measure(cmd)[0] for _ in range(runs))


def finish(results, json_path):
    """Writes the results as JSON when asked; the exit status: 0 when the targets are met."""
    if json_path:
        with open(json_path, "w") as f:
            json.dump(results, f, indent=2)
    return 0 if results["targets_met"] else 1
