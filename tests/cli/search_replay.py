"""One search episode of the evaluation's agent (`gnnav search --trace`), and what each robot
front end must answer frame by frame to drive the same searcher: the replay tests of Python
(test_search_replay), serve (the same) and the ROS node (test_ros_node)."""
import json
import os
import subprocess

from cli_support import BIN, child_env, need

# A development floorplan (1-20 and their 200/300/400 kin), never a test one: a living room
# where the Book takes three areas and a verified sighting with COS-POMDP's noisy detector.
FLOORPLAN, TARGET, SEED = "FloorPlan201", "Book", 1
# And a development home (1-20): the walls block sight and the rooms are weighed by the word
# vectors, so the front ends must take both to drive the same searcher; the KeyChain takes four areas
# (the SoapBar, once, took the first one only).
HOME, HOME_TARGET = 1, "KeyChain"


def record(model, tmp):
    """Runs the evaluation's agent on the episode and returns its trace (docs/runtime.md)."""
    trace = os.path.join(tmp, "trace.json")
    r = subprocess.run([BIN, "search", "--model", model, "--scene", need(f"thor/scenes/{FLOORPLAN}.json"),
                        "--target", TARGET, "--seed", str(SEED), "--trace", trace,
                        "--detector-profile", need("thor/cos_pomdp/detector_params.csv")],
                       capture_output=True, text=True, timeout=120, env=child_env())
    assert r.returncode == 0, r.stderr
    with open(trace) as f:
        return json.load(f)


def record_home(model, tmp, vectors):
    """The same in a whole home, the word vectors mapping labels and weighing the rooms."""
    trace = os.path.join(tmp, "home-trace.json")
    r = subprocess.run([BIN, "search", "--model", model, "--home", str(HOME), "--data", need("thor"),
                        "--target", HOME_TARGET, "--seed", str(SEED), "--trace", trace, "--vectors", vectors,
                        "--room-vectors", vectors, "--detector-profile", need("thor/cos_pomdp/detector_params.csv")],
                       capture_output=True, text=True, timeout=300, env=child_env())
    assert r.returncode == 0, r.stderr
    with open(trace) as f:
        return json.load(f)


def known_objects(trace):
    """The known furniture as the front ends take it: label, position, box, key, parent (and in a
    home, its room)."""
    out = []
    for k in trace["known"]:
        o = {"label": k["label"], "position": k["position"], "box_min": k["box_min"], "box_max": k["box_max"],
             "key": k["key"], "parent": k["parent"]}
        if "room" in k:
            o["room"] = k["room"]
        out.append(o)
    return out


def after(pose, action, resolution):
    """The pose one action leads to (runtime/maps/grid_planner.h: heading k points along 45k degrees)."""
    x, z, h = pose
    if action == "RotateLeft":
        return [x, z, (h + 1) % 8]
    if action == "RotateRight":
        return [x, z, (h + 7) % 8]
    steps = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)]
    return [x + steps[h][0] * resolution, z + steps[h][1] * resolution, h]


def leg_goal(frame, resolution):
    """What the ROS node sends the robot to: the leg's end, or while looking there the turned pose."""
    if frame["action"] and frame["goal"] == frame["pose"]:
        return after(frame["pose"], frame["action"], resolution)
    return frame["goal"]


def summary(trace):
    return {"frames": len(trace["frames"]), "phases": sorted({f["phase"] for f in trace["frames"]})}
