#!/usr/bin/env python3
"""How fast `gnnav prior` answers: one query (load included), and a 10,000-line --file whose
targets cycle through the 265 everyday nouns of tests/runtime/labels/household_nouns.txt (none
of them in the model's vocabulary, so each is mapped by the open-vocabulary rules once and
cached), 8 receptacles a line, a room every other line. Median of 5 runs each, after a warm-up.
Usage: python3 bench/prior_query_bench.py [--gnnav build/cli/gnnav] [--json OUT]
Targets (issue 32): the file in at most 2 s; a query at most 5 ms after load."""
import argparse
import json
import os
import sys
import tempfile

from bench_support import finish, median_wall

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RECEPTACLES = ["Bed", "Desk", "Shelf", "SideTable", "Dresser", "CounterTop", "DiningTable", "Sofa"]


def queries(path, n=10000):
    with open(os.path.join(ROOT, "tests", "runtime", "labels", "household_nouns.txt")) as f:
        nouns = [l.split("\t")[0] for l in f.read().splitlines() if l.strip() and not l.startswith("#")]
    with open(path, "w") as f:
        for i in range(n):
            q = {"target": nouns[i % len(nouns)], "receptacles": RECEPTACLES}
            if i % 2:
                q["room"] = "bedroom"
            f.write(json.dumps(q) + "\n")



def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gnnav", default=os.path.join(ROOT, "build", "cli", "gnnav"))
    ap.add_argument("--model", default=os.path.join(ROOT, "build", "link-thor101.safetensors"))
    ap.add_argument("--vectors", default=os.path.join(ROOT, "build", "wink-glove-100d.gnnv"))
    ap.add_argument("--json", help="write the results here as JSON")
    a = ap.parse_args()
    base = [a.gnnav, "prior", "--model", a.model, "--vectors", a.vectors]
    path = os.path.join(tempfile.mkdtemp(prefix="gnnav-prior-"), "q.jsonl")
    queries(path)
    one = median_wall(base + ["--target", "stapler", "--receptacles", ",".join(RECEPTACLES)], 5)
    whole = median_wall(base + ["--file", path, "-q"], 5)
    r = {"one_query_s": one, "file_10000_s": whole, "per_query_after_load_ms": 1000 * (whole - one) / 9999}
    r["targets_met"] = whole <= 2.0 and r["per_query_after_load_ms"] <= 5.0
    rows = [("gnnav prior, one query (load included)", f"{one:.2f} s", ""),
            ("gnnav prior --file, 10,000 lines", f"{whole:.2f} s", "target <= 2 s"),
            ("  per query after load", f"{r['per_query_after_load_ms']:.3f} ms", "target <= 5 ms")]
    for label, value, target in rows:
        print(f"{label:40s}{value:>10s}  {target}")
    return finish(r, a.json)


if __name__ == "__main__":
    sys.exit(main())
