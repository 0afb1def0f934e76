"""What the benchmark scripts share: running a child process and measuring it."""
import os
import subprocess
import sys
import tempfile
import time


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
