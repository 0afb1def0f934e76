#!/usr/bin/env python3
"""Generate gnnav's small embedded default dataset: household_relationships.json.

This script writes a Visual Genome (v1.2) style ``relationships.json`` sample of
household scenes (kitchens, bathrooms, bedrooms, living rooms and offices).
The sample is the project's OWN SYNTHETIC DATA, produced by the scene templates
in household_scene_templates.tsv; it is NOT Visual Genome data and contains no records copied from VG.
Only the file layout follows the official VG v1.2 format: one top-level JSON
array of images, each ``{"relationships": [...], "image_id": N}``, every
relationship holding ``predicate``, ``synsets``, ``relationship_id`` and
``subject``/``object`` entries with ``object_id``, ``x``, ``y``, ``w``, ``h``,
``synsets`` and either ``name`` or (about 10% of entries) the v1.2 alternative
``names`` (a one-element list).

Properties of the output:

* 40 images (ids 1..40, 8 of each room type), roughly 8-25 relationships each,
  boxes are integers inside an 800x600 image.
* Object ids are globally unique and reused when the same object takes part in
  several relationships of one image; relationship ids are unique and
  increasing in file order.
* Realistic household co-occurrence with spatial predicates dominating.  The
  counts by relationship are such that several household pairs (e.g.
  knife-countertop "on", book-bed "on", pillow-bed "on", towel-towel
  rack/sink) occur more than three times, so the co-occurrence graph (an edge
  when a single predicate count between two categories is > 3) has a
  meaningful set of edges (roughly 40-120 edges among ~60-90 categories).
* It deliberately exercises name normalisation the way real VG does:
  upper-case/capitalised predicates ("ON", "Next To"), plurals ("knives",
  "plates", "books", "pillows", "towels"), padded or punctuated names
  ("  cup ", "tv."), aliases ("tv"/"television", "couch"/"sofa",
  "counter"/"countertop", "fridge"/"refrigerator"), a few non-ASCII names
  ("café table", "crème brûlée", "jalapeño"), category-level
  self-relationships ("plate" on "plate") and varying key order.

Deterministic: a fixed seed drives random.Random, so running the script twice
produces byte-identical output.  Output is a single line of UTF-8 JSON written
with ensure_ascii=False, atomically (temporary file, then os.replace).

Usage:  python3 make_household_sample.py [--out PATH]
        (default PATH: household_relationships.json next to this script)
"""

import argparse
import json
import os
import random
import tempfile

SEED = 20240611
IMG_W, IMG_H = 800, 600
MIN_RELS, MAX_RELS = 8, 25

def read_templates(path):
    """The scene templates, {room: [(subject, predicate, object, probability), ...]}, in file order,
    from household_scene_templates.tsv beside this script ("name#k" is the k-th instance of a
    category within one image)."""
    rooms = {}
    header = None
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, start=1):
            line = line.rstrip("\n")
            if line.startswith("#"):
                continue
            if header is None:
                header = line
                if header != "room\tsubject\tpredicate\tobject\tprobability":
                    raise SystemExit(f"{path}:{number}: expected the header room, subject, predicate, object, probability")
                continue
            fields = line.split("\t")
            if len(fields) != 5:
                raise SystemExit(f"{path}:{number}: expected 5 tab-separated fields, found {len(fields)}")
            room, subject, predicate, obj, probability = fields
            rooms.setdefault(room, []).append((subject, predicate, obj, float(probability)))
    return rooms


ROOMS = read_templates(os.path.join(os.path.dirname(os.path.abspath(__file__)), "household_scene_templates.tsv"))

# Forced extras: guarantee each normalisation quirk appears at least once.
# Keyed by room type and the index of that room among its kind (0..7).
# Each entry: (subject spec, predicate surface, object spec); a spec is
# (instance key, forced surface name or None for the instance's usual name).
EXTRAS = {
    ("kitchen", 0): [
        (("plate#7", "plate"), "on", ("plate", "plate")),          # self-rel
        (("knife#7", "knives"), "ON", ("countertop", None)),
        (("cup#7", "  cup "), "on", ("table", None)),
    ],
    ("kitchen", 3): [
        (("plate#8", "plates"), "on", ("table", None)),
        (("dessert#7", "crème brûlée"), "on", ("plate", None)),
    ],
    ("kitchen", 5): [
        (("jalapeño#7", "jalapeño"), "in", ("bowl", None)),
        (("chair#7", None), "Next To", ("table", None)),
    ],
    ("bathroom", 1): [
        (("towel#7", "towels"), "on", ("towel rack", None)),
    ],
    ("bedroom", 2): [
        (("pillow#7", "pillows"), "on", ("bed", None)),
        (("book#7", "books"), "on", ("nightstand", None)),
    ],
    ("bedroom", 5): [
        (("book#8", "book"), "on top of", ("book#2", "book")),     # self-rel
    ],
    ("living room", 1): [
        (("television#7", "tv."), "on", ("tv stand", None)),
        (("cup#7", None), "on", ("café table#7", "café table")),
    ],
    ("living room", 4): [
        (("remote#7", None), "ON", ("couch#7", "couch")),
    ],
    ("office", 2): [
        (("book#7", "books"), "on", ("shelf", None)),
        (("mug#7", None), "Next To", ("laptop", None)),
    ],
}

def read_synsets(path):
    """name -> WordNet synset id, from household_synsets.tsv beside this script."""
    out = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                name, synset = line.rstrip("\n").split("\t")
                out[name] = synset
    return out


SYNSETS = read_synsets(os.path.join(os.path.dirname(os.path.abspath(__file__)), "household_synsets.tsv"))

PRED_SYNSETS = {
    "on": ["on.r.01"], "in": ["in.r.01"], "near": ["near.r.01"],
    "next to": ["next.r.01"], "beside": ["beside.r.02"],
    "under": ["under.r.01"], "above": ["above.r.01"],
    "behind": ["behind.r.01"], "in front of": [], "inside": ["inside.r.02"],
    "on top of": ["on.r.01"], "sitting on": ["sit.v.01"],
    "hanging on": ["hang.v.01"], "has": ["have.v.01"],
    "holding": ["hold.v.02"], "of": [], "wearing": ["wear.v.01"],
}

PLURALS = {
    "knife": "knives", "plate": "plates", "book": "books",
    "pillow": "pillows", "towel": "towels", "cup": "cups",
    "spoon": "spoons", "fork": "forks", "apple": "apples",
    "tomato": "tomatoes", "banana": "bananas", "bowl": "bowls",
    "mug": "mugs", "chair": "chairs", "cushion": "cushions",
    "magazine": "magazines", "paper": "papers", "pen": "pens",
    "bottle": "bottles", "cabinet": "cabinets", "drawer": "drawers",
    "tile": "tiles", "toothbrush": "toothbrushes", "candle": "candles",
}

# alias: (alternative surface, probability per instance)
ALIASES = {
    "television": ("tv", 0.35), "sofa": ("couch", 0.35),
    "countertop": ("counter", 0.3), "counter": ("countertop", 0.25),
    "refrigerator": ("fridge", 0.4), "phone": ("cell phone", 0.2),
    "monitor": ("screen", 0.15), "nightstand": ("night stand", 0.15),
    "trash can": ("garbage can", 0.25),
}

SIZE = {
    "l": ((200, 480), (120, 300)),
    "m": ((70, 220), (60, 200)),
    "s": ((15, 80), (10, 70)),
}
LARGE = {"bed", "sofa", "table", "countertop", "counter", "desk", "bathtub",
         "refrigerator", "cabinet", "window", "stove", "coffee table",
         "dresser", "shelf", "tv stand", "rug", "curtain", "shower curtain",
         "blanket", "sheet", "café table", "couch", "oven", "paper"}
SMALL = {"knife", "fork", "spoon", "cup", "mug", "apple", "tomato", "banana",
         "bread", "soap", "toothbrush", "toothpaste", "remote", "mouse",
         "pen", "phone", "book", "glasses", "bottle", "glass", "napkin",
         "handle", "faucet", "alarm clock", "magazine", "candle", "lid",
         "shampoo", "magnet", "dessert", "jalapeño", "soap dispenser",
         "slippers", "cable", "light", "tissue box", "notebook", "clock",
         "toilet paper", "calendar", "mouse pad", "tile"}


def clamp_box(x, y, w, h):
    w = max(4, min(int(round(w)), IMG_W))
    h = max(4, min(int(round(h)), IMG_H))
    x = max(0, min(int(round(x)), IMG_W - w))
    y = max(0, min(int(round(y)), IMG_H - h))
    return x, y, w, h


class Scene:
    def __init__(self, rng, ids):
        self.rng = rng
        self.ids = ids          # shared mutable counters
        self.inst = {}          # key -> object dict (without layout)

    def size_for(self, cat):
        cls = "l" if cat in LARGE else ("s" if cat in SMALL else "m")
        (w0, w1), (h0, h1) = SIZE[cls]
        return self.rng.randint(w0, w1), self.rng.randint(h0, h1)

    def place(self, cat, pred=None, ref=None):
        r = self.rng
        if cat == "wall":
            x, y = r.randint(0, 80), r.randint(0, 40)
            return clamp_box(x, y, r.randint(560, 800) - x, r.randint(240, 360))
        if cat == "floor":
            x, y = r.randint(0, 80), r.randint(380, 470)
            return clamp_box(x, y, r.randint(600, 800) - x, IMG_H - y)
        w, h = self.size_for(cat)
        if ref is None:
            x = r.randint(0, IMG_W - w)
            lo = 200 if cat in LARGE else 60
            y = r.randint(min(lo, IMG_H - h), IMG_H - h)
            return clamp_box(x, y, w, h)
        ox, oy, ow, oh = ref
        if pred in ("on", "on top of", "sitting on"):
            w, h = min(w, int(ow * 0.9) + 4), h
            x = ox + r.randint(0, max(0, ow - w))
            y = oy - int(h * r.uniform(0.3, 0.9))
        elif pred in ("in", "inside", "hanging on", "of"):
            w, h = min(w, int(ow * 0.8) + 2), min(h, int(oh * 0.8) + 2)
            x = ox + r.randint(0, max(0, ow - w))
            y = oy + r.randint(0, max(0, oh - h))
        elif pred == "under":
            x = ox + r.randint(-20, max(-19, ow - w + 20))
            y = oy + oh - int(h * r.uniform(0.2, 0.8))
        elif pred == "above":
            x = ox + r.randint(-30, max(-29, ow - w + 30))
            y = oy - h - r.randint(0, 40)
        elif pred in ("next to", "beside", "near"):
            if r.random() < 0.5:
                x = ox + ow + r.randint(-10, 40)
            else:
                x = ox - w - r.randint(-10, 40)
            y = oy + oh - h + r.randint(-40, 30)
        elif pred == "behind":
            x = ox + r.randint(-40, max(-39, ow - w + 40))
            y = oy - int(h * r.uniform(0.3, 0.7))
        elif pred == "in front of":
            x = ox + r.randint(-30, max(-29, ow - w + 30))
            y = oy + int(oh * r.uniform(0.3, 0.7))
        else:  # has / wearing / holding: subject encloses the object
            w, h = max(w, ow + r.randint(10, 80)), max(h, oh + r.randint(10, 120))
            x = ox - r.randint(0, max(0, w - ow))
            y = oy - r.randint(0, max(0, h - oh))
        return clamp_box(x, y, w, h)

    def surface(self, cat):
        r = self.rng
        if cat == "person":
            return r.choice(["man", "woman", "person", "man", "woman"])
        if cat in ALIASES and r.random() < ALIASES[cat][1]:
            return ALIASES[cat][0]
        if cat in PLURALS and r.random() < 0.08:
            return PLURALS[cat]
        x = r.random()
        if x < 0.03:
            return cat.capitalize()
        if x < 0.045:
            return r.choice([" %s", "%s ", "%s.", "  %s "]) % cat
        return cat

    def get(self, key, surface=None, pred=None, ref_key=None):
        if key in self.inst:
            return self.inst[key]
        cat = key.split("#")[0]
        name = surface if surface is not None else self.surface(cat)
        ref = self.inst[ref_key]["box"] if ref_key in self.inst else None
        self.ids["obj"] += 1 if self.rng.random() < 0.85 else 2
        base = name.strip().strip(".").lower()
        base = {v: k for k, v in PLURALS.items()}.get(base, base)
        syn = SYNSETS.get(base)
        synsets = [syn] if syn and self.rng.random() > 0.03 else []
        obj = {"oid": self.ids["obj"], "name": name, "synsets": synsets,
               "box": self.place(cat, pred, ref),
               "names": self.rng.random() < 0.12}
        self.inst[key] = obj
        return obj


def obj_record(rng, o):
    x, y, w, h = o["box"]
    if o["names"]:
        fields = [("synsets", o["synsets"]), ("h", h),
                  ("object_id", o["oid"]), ("names", [o["name"]]),
                  ("w", w), ("y", y), ("x", x)]
    else:
        fields = [("name", o["name"]), ("h", h), ("object_id", o["oid"]),
                  ("synsets", o["synsets"]), ("w", w), ("y", y), ("x", x)]
    if rng.random() < 0.2:
        rng.shuffle(fields)
    return dict(fields)


def pred_surface(rng, pred):
    x = rng.random()
    if x < 0.10:
        return pred.upper()
    if x < 0.15:
        return pred.title()
    return pred


def build(seed=SEED):
    rng = random.Random(seed)
    rooms = [room for room in ROOMS for _ in range(8)]
    rng.shuffle(rooms)
    ids = {"obj": 1000, "rel": 3000}
    seen = {}
    images = []
    for image_id, room in enumerate(rooms, start=1):
        nth = seen.get(room, 0)
        seen[room] = nth + 1
        templates = ROOMS[room]
        chosen = [t for t in templates if rng.random() < t[3]]
        if len(chosen) < MIN_RELS:
            rest = sorted((t for t in templates if t not in chosen),
                          key=lambda t: -t[3])
            chosen += rest[:MIN_RELS - len(chosen)]
        extras = EXTRAS.get((room, nth), [])
        while len(chosen) + len(extras) > MAX_RELS:
            chosen.pop(rng.randrange(len(chosen)))

        scene = Scene(rng, ids)
        rels = []
        for subj, pred, obj, _ in chosen:
            o = scene.get(obj)
            s = scene.get(subj, pred=pred, ref_key=obj)
            rels.append((s, pred_surface(rng, pred), pred, o))
        for (sk, ssurf), psurf, (ok, osurf) in extras:
            o = scene.get(ok, surface=osurf)
            pred = psurf.strip().lower()
            s = scene.get(sk, surface=ssurf, pred=pred, ref_key=ok)
            rels.append((s, psurf, pred, o))
        rng.shuffle(rels)

        out_rels = []
        for s, psurf, pred, o in rels:
            ids["rel"] += rng.choice((1, 1, 1, 2, 3))
            psyn = PRED_SYNSETS.get(pred, [])
            if rng.random() < 0.08:
                psyn = []
            fields = [("predicate", psurf), ("object", obj_record(rng, o)),
                      ("relationship_id", ids["rel"]), ("synsets", list(psyn)),
                      ("subject", obj_record(rng, s))]
            if rng.random() < 0.2:
                rng.shuffle(fields)
            out_rels.append(dict(fields))
        if rng.random() < 0.25:
            images.append({"image_id": image_id, "relationships": out_rels})
        else:
            images.append({"relationships": out_rels, "image_id": image_id})
    return images


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(
        here, "household_relationships.json"))
    args = ap.parse_args()
    data = json.dumps(build(), ensure_ascii=False)
    out = os.path.abspath(args.out)
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(out), prefix=".tmp_",
                               suffix=".json")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
            f.write(data)
            f.write("\n")
        os.chmod(tmp, 0o644)
        os.replace(tmp, out)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    print("wrote %s (%d bytes)" % (out, os.path.getsize(out)))


if __name__ == "__main__":
    main()
