#!/usr/bin/env python3
"""Generate gnnav's embedded sample apartment: one kitchen-diner with a sofa corner, in the
AI2-THOR scene layout the evaluation reads (scenes/SampleKitchen.json, an object per objectId)
and its reachable positions (reachable/SampleKitchen.json, 0.25 m grid).

This is the project's OWN SYNTHETIC SCENE, laid out by hand below; it is not an AI2-THOR
floorplan. It exists so the main command can run a search and a plan end to end with no
download: its object types are AI2-THOR types whose names map onto the embedded household
sample's categories (countertop, sink, knife, mug, ...) and the VG150 classes (shelf, window,
sofa, ...). The knife sits in a closed drawer and the mug and the bread on the dining table, so a
search has to reason, not just look; the book the main command searches for is on the shelf by
the far wall, among more than a dozen pieces of furniture and fixtures the robot knows.

Run from this directory: python3 make_sample_thor.py
"""
import json
import os

ROOM_X = (-2.5, 2.5)  # metres
ROOM_Z = (-2.0, 2.0)

# (type, centre x, y, z, size x, y, z, flags, parent type or None)
OBJECTS = [
    ("CounterTop", 0.0, 0.95, 1.7, 3.0, 0.05, 0.6, {"receptacle": True}, None),
    ("Sink", 1.2, 0.90, 1.7, 0.6, 0.2, 0.5, {"receptacle": True}, None),
    ("StoveBurner", -1.0, 0.95, 1.7, 0.3, 0.05, 0.3, {"receptacle": True, "toggleable": True}, None),
    ("Drawer", -0.2, 0.80, 1.55, 0.5, 0.15, 0.5, {"receptacle": True, "openable": True}, None),
    ("Cabinet", 0.6, 0.40, 1.7, 0.6, 0.7, 0.6, {"receptacle": True, "openable": True}, None),
    ("Fridge", -2.1, 0.95, 0.9, 0.7, 1.9, 0.8, {"receptacle": True, "openable": True}, None),
    ("DiningTable", 0.2, 0.75, -0.3, 1.2, 0.05, 0.8, {"receptacle": True}, None),
    ("Chair", 0.2, 0.45, -1.0, 0.45, 0.9, 0.45, {"moveable": True}, None),
    ("Sofa", 1.9, 0.40, -1.6, 1.0, 0.8, 0.7, {"receptacle": True}, None),
    ("Shelf", -2.3, 1.0, -1.4, 0.35, 0.05, 0.9, {"receptacle": True}, None),
    ("Knife", -0.2, 0.82, 1.55, 0.25, 0.02, 0.05, {"pickupable": True}, "Drawer"),
    ("Bread", -0.1, 0.83, -0.2, 0.3, 0.12, 0.12, {"pickupable": True, "sliceable": True}, "DiningTable"),
    ("Toaster", 0.3, 1.05, 1.8, 0.25, 0.2, 0.15, {"toggleable": True}, "CounterTop"),
    ("Kettle", -1.0, 1.05, 1.7, 0.2, 0.2, 0.2, {"pickupable": True}, "StoveBurner"),
    ("Cup", 1.2, 0.95, 1.7, 0.08, 0.1, 0.08, {"pickupable": True, "receptacle": True}, "Sink"),
    ("Mug", 0.5, 0.82, -0.2, 0.1, 0.1, 0.1, {"pickupable": True, "receptacle": True}, "DiningTable"),
    ("Plate", 0.0, 0.78, -0.4, 0.25, 0.02, 0.25, {"pickupable": True, "receptacle": True}, "DiningTable"),
    ("Bowl", 0.6, 0.45, 1.7, 0.15, 0.07, 0.15, {"pickupable": True, "receptacle": True}, "Cabinet"),
    ("Apple", -2.1, 0.9, 0.9, 0.08, 0.08, 0.08, {"pickupable": True, "sliceable": True}, "Fridge"),
    ("Book", -2.3, 1.05, -1.2, 0.2, 0.04, 0.25, {"pickupable": True}, "Shelf"),
    ("Pillow", 2.2, 0.6, -1.6, 0.4, 0.15, 0.3, {"pickupable": True}, "Sofa"),
    ("Vase", -2.3, 1.15, -1.6, 0.12, 0.25, 0.12, {"pickupable": True}, "Shelf"),
    # Fixtures on the walls: more places to consider, and neighbours that explain the ranking.
    ("Window", 1.2, 1.5, 1.95, 1.0, 1.0, 0.05, {}, None),
    ("Painting", 1.9, 1.2, -1.95, 0.8, 0.6, 0.05, {}, None),
    ("LightSwitch", 2.45, 1.2, 0.5, 0.02, 0.1, 0.08, {}, None),
    ("Microwave", -0.5, 1.1, 1.8, 0.5, 0.3, 0.35, {"receptacle": True, "openable": True}, "CounterTop"),
    ("CoffeeMachine", 0.7, 1.1, 1.8, 0.25, 0.35, 0.25, {"receptacle": True, "toggleable": True}, "CounterTop"),
    ("FloorLamp", 2.3, 0.8, -1.0, 0.3, 1.6, 0.3, {"moveable": True}, None),
]

FLAGS = ["receptacle", "pickupable", "moveable", "openable", "isOpen", "toggleable", "isToggled",
         "sliceable", "cookable", "dirtyable", "isDirty"]


def object_id(t, x, y, z):
    return f"{t}|{x:+06.2f}|{y:+06.2f}|{z:+06.2f}"


def main():
    ids = {}  # type -> the id of its first object (parents are named by type)
    scene = {}
    for t, x, y, z, sx, sy, sz, flags, parent in OBJECTS:
        ids.setdefault(t, object_id(t, x, y, z))
    for t, x, y, z, sx, sy, sz, flags, parent in OBJECTS:
        oid = object_id(t, x, y, z)
        o = {"name": t + "_sample", "objectType": t, "objectId": oid,
             "position": {"x": x, "y": y, "z": z},
             "axisAlignedBoundingBox": {"center": {"x": x, "y": y, "z": z}, "size": {"x": sx, "y": sy, "z": sz}},
             "parentReceptacles": [ids[parent]] if parent else None}
        for f in FLAGS:
            o[f] = bool(flags.get(f, False))
        scene[oid] = o
    # Reachable: every 0.25 m grid point 0.25 m inside the walls that no floor-standing piece
    # of furniture covers (with 0.2 m clearance, the robot's half width).
    floor = [o for o in OBJECTS if o[8] is None and o[0] not in ("Drawer", "StoveBurner", "Sink", "Shelf", "Window", "Painting", "LightSwitch")]
    reach = []
    steps_x = int(round((ROOM_X[1] - ROOM_X[0]) / 0.25))
    steps_z = int(round((ROOM_Z[1] - ROOM_Z[0]) / 0.25))
    for i in range(1, steps_x):
        for k in range(1, steps_z):
            px, pz = ROOM_X[0] + 0.25 * i, ROOM_Z[0] + 0.25 * k
            blocked = any(abs(px - o[1]) < o[4] / 2 + 0.2 and abs(pz - o[3]) < o[6] / 2 + 0.2 for o in floor)
            if not blocked:
                reach.append([round(px, 2), round(pz, 2)])
    os.makedirs("scenes", exist_ok=True)
    os.makedirs("reachable", exist_ok=True)
    with open("scenes/SampleKitchen.json", "w") as f:
        json.dump(scene, f, indent=1, sort_keys=True)
        f.write("\n")
    with open("reachable/SampleKitchen.json", "w") as f:
        json.dump({"scene": "SampleKitchen", "grid_size": 0.25, "ai2thor_version": "gnnav sample",
                   "reachable_xz": reach}, f)
        f.write("\n")
    print(f"{len(scene)} objects, {len(reach)} reachable positions")


if __name__ == "__main__":
    main()
