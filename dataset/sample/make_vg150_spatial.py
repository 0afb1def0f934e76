#!/usr/bin/env python3
"""Derive gnnav's embedded Visual Genome facts: vg150_spatial_counts.tsv.

From ../shared/data/vg/vg150_train_triplet_counts.tsv (Visual Genome, CC BY 4.0; the VG150 train
split of Xu et al.), keep the relationships with a spatial predicate (the graph stage's default
list: on, in, next to, near, under, ...) whose (subject, predicate, object) was counted more than
three times: exactly the triplets that can make an edge of the co-occurrence graph on their own.
The result is a table of counts, facts about Visual Genome, in the `gnnav graph --counts` layout.
It is embedded in the program so that the main command's default job has real data to learn from
without a download (scripts/main.sh; docs/pipeline.md).

Run from the repository root: python3 dataset/sample/make_vg150_spatial.py
"""
import os
import sys

SPATIAL = {"above", "along", "around", "at", "attach to", "be in", "be on", "behind", "below", "beside", "between", "by",
           "hang from", "hang on", "in", "in a", "in front of", "inside", "inside of", "lay on", "near", "next to", "on",
           "on a", "on front of", "on side of", "on top of", "over", "sit in", "sit on", "stand in", "stand on", "under"}


def main():
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    src = os.path.join(os.environ.get("GNNAV_SHARED_DATA", os.path.join(root, "..", "shared", "data")), "vg",
                       "vg150_train_triplet_counts.tsv")
    out = os.path.join(root, "dataset", "sample", "vg150_spatial_counts.tsv")
    rows = []
    with open(src, encoding="utf-8") as f:
        header = f.readline().rstrip("\n").split("\t")
        if header != ["subject", "predicate", "object", "count"]:
            sys.exit(f"{src}: unexpected header {header}")
        for line in f:
            s, p, o, n = line.rstrip("\n").split("\t")
            if p in SPATIAL and int(n) > 3:
                rows.append((s, p, o, int(n)))
    rows.sort(key=lambda r: (-r[3], r[0], r[1], r[2]))
    with open(out + ".tmp", "w", encoding="utf-8") as f:
        f.write("subject\tpredicate\tobject\tcount\n")
        for s, p, o, n in rows:
            f.write(f"{s}\t{p}\t{o}\t{n}\n")
    os.replace(out + ".tmp", out)
    print(f"{out}: {len(rows)} triplets, {sum(r[3] for r in rows)} relationships")


if __name__ == "__main__":
    main()
