"""gnnav_ros against a real ROS 1 master on localhost (docs/ros.md). A rospy test node plays the
robot in a real AI2-THOR floorplan: it publishes the map (nav_msgs/OccupancyGrid), the known
furniture (CUBE markers: their boxes) and the robot's pose (tf map -> base_link), asks for a
search, then replays one episode of the evaluation's agent frame by frame and checks that the
node sends the robot where that agent went. Run with Debian's
/usr/bin/python3 (rospy, tf2_ros); scripts/setup.sh installs ROS."""
import json
import math
import os
import signal
import socket
import subprocess
import time
import unittest

import search_replay
from cli_support import IN_CI, TempDirCase, need

try:
    import rospy
    import tf2_ros
    from geometry_msgs.msg import PoseStamped, TransformStamped
    from nav_msgs.msg import OccupancyGrid
    from std_msgs.msg import String
    from std_srvs.srv import Trigger
    from visualization_msgs.msg import Marker, MarkerArray
except ImportError:
    rospy = None

NODE = os.environ.get("GNNAV_ROS_NODE", "")
FLOORPLAN = "FloorPlan1"  # a development floorplan (1-20), not a test one


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def occupancy_grid(reachable, res):
    """The reachable positions as free cells of a map, everything else occupied, 1 m margin."""
    xs, zs = [p[0] for p in reachable], [p[1] for p in reachable]
    ox, oz = min(xs) - res / 2 - 1, min(zs) - res / 2 - 1
    w, h = int(round((max(xs) - min(xs)) / res)) + 9, int(round((max(zs) - min(zs)) / res)) + 9
    data = [100] * (w * h)
    for x, z in reachable:
        data[int(round((z - oz) / res - 0.5)) * w + int(round((x - ox) / res - 0.5))] = 0
    m = OccupancyGrid()
    m.header.frame_id = "map"
    m.info.resolution, m.info.width, m.info.height = res, w, h
    m.info.origin.position.x, m.info.origin.position.y = ox, oz
    m.info.origin.orientation.w = 1.0
    m.data = data
    return m


def marker(i, ns, label, p):
    """An object at THOR position p = {x, y, z} (y up) as a marker in the map frame (z up)."""
    m = Marker()
    m.header.frame_id = "map"
    m.ns, m.id, m.text, m.action = ns, i, label, Marker.ADD
    m.pose.position.x, m.pose.position.y, m.pose.position.z = p["x"], p["z"], p["y"]
    m.pose.orientation.w = 1.0
    return m


@unittest.skipIf((rospy is None or not NODE) and not IN_CI, "ROS 1 or gnnav_ros is not there (scripts/setup.sh installs ROS)")
class RosNode(TempDirCase):
    @classmethod
    def setUpClass(cls):
        assert rospy is not None, "CI=true but rospy is missing (scripts/setup.sh installs ROS)"
        assert NODE and os.path.exists(NODE), "CI=true but gnnav_ros was not built"
        build = os.path.dirname(os.path.dirname(os.environ["GNNAV_BIN"]))
        cls.model = need(os.path.join(build, "link-thor101.safetensors"), "the build's default link model (scripts/build.sh)")
        with open(need(f"thor/scenes/{FLOORPLAN}.json")) as f:
            cls.scene = json.load(f)
        with open(need(f"thor/reachable/{FLOORPLAN}.json")) as f:
            cls.reachable = json.load(f)
        port = free_port()
        cls.home = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"gnnav_ros_{port}")
        os.makedirs(cls.home, exist_ok=True)
        os.environ.update(ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_IP="127.0.0.1", ROS_HOME=cls.home, ROS_LOG_DIR=cls.home)
        cls.procs = [subprocess.Popen(["rosmaster", "--core", "-p", str(port)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
        import rosgraph
        deadline = time.time() + 30
        while not rosgraph.Master("/gnnav_test").is_online():
            assert time.time() < deadline, "rosmaster did not come up"
            time.sleep(0.1)
        cls.memory = os.path.join(cls.home, "home.gnnavmem")
        cls.node_log = open(os.path.join(cls.home, "gnnav_ros.log"), "w")  # a file: an unread pipe could fill and stall the node
        cls.procs.append(subprocess.Popen([NODE, "__name:=gnnav_search", f"_model:={cls.model}", f"_memory:={cls.memory}",
                                           "_inflate_m:=0"], stdout=cls.node_log, stderr=subprocess.STDOUT))
        rospy.init_node("gnnav_ros_test", disable_signals=True)
        cls.statuses, cls.goals, cls.areas = [], [], []
        rospy.Subscriber("/gnnav_search/status", String, lambda m: cls.statuses.append(json.loads(m.data)))
        rospy.Subscriber("/gnnav_search/goal", PoseStamped, cls.goals.append)
        rospy.Subscriber("/gnnav_search/areas", MarkerArray, cls.areas.append)
        cls.map_pub = rospy.Publisher("/map", OccupancyGrid, queue_size=1, latch=True)
        cls.known_pub = rospy.Publisher("/gnnav_search/known_objects", MarkerArray, queue_size=1, latch=True)
        cls.detections_pub = rospy.Publisher("/gnnav_search/detections", MarkerArray, queue_size=10)
        rospy.wait_for_service("/gnnav_search/start_search", timeout=60)
        from gnnav_ros.srv import StartSearch  # generated by ros/CMakeLists.txt (genpy)
        cls.start = rospy.ServiceProxy("/gnnav_search/start_search", StartSearch)
        cls.arrived = rospy.ServiceProxy("/gnnav_search/arrived", Trigger)

    @classmethod
    def tearDownClass(cls):
        for p in reversed(getattr(cls, "procs", [])):
            p.send_signal(signal.SIGINT)  # roscpp shuts down cleanly on SIGINT
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
        if getattr(cls, "node_log", None):
            cls.node_log.close()
            with open(cls.node_log.name) as f:
                print("gnnav_ros said:\n" + f.read()[-3000:])
        if rospy:
            rospy.signal_shutdown("done")

    def publish_world(self):
        self.map_pub.publish(occupancy_grid(self.reachable["reachable_xz"], self.reachable["grid_size"]))
        known = [o for o in self.scene.values() if o.get("receptacle") and not o.get("pickupable")]
        self.known_pub.publish(MarkerArray([marker(i, "stationary", o["objectType"], o["position"]) for i, o in enumerate(known)]))
        time.sleep(1.0)  # latched: the node has both before it is asked

    def wait_status(self, pred, timeout=10):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if self.statuses and pred(self.statuses[-1]):
                return self.statuses[-1]
            time.sleep(0.02)
        self.fail(f"no such status within {timeout} s; last: {self.statuses[-1:] }")

    def test_1_an_unknown_target_is_refused(self):
        self.publish_world()
        r = self.start(target="Zyzzyva", max_steps=0)
        self.assertFalse(r.ok)
        self.assertIn("does not map", r.message)

    def test_2_the_node_drives_the_evaluations_searcher(self):
        """One episode of the evaluation's agent (gnnav search --trace), replayed frame by frame:
        the pose as tf at the frame's stamp, the detections as markers with that stamp. The node
        must send the robot where the evaluation's searcher went, on every frame."""
        t = search_replay.record(self.model, self.tmp)
        g = t["grid"]
        m = OccupancyGrid()
        m.header.frame_id = "map"
        m.info.resolution, m.info.width, m.info.height = g["resolution"], g["width"], g["height"]
        m.info.origin.position.x, m.info.origin.position.y = g["origin_x"], g["origin_z"]
        m.info.origin.orientation.w = 1.0
        m.data = [{0: 0, 1: 100}.get(c, -1) for c in g["cells"]]
        self.map_pub.publish(m)
        known = []
        for i, k in enumerate(search_replay.known_objects(t)):
            c = marker(i, "stationary", k["label"], dict(zip("xyz", k["position"])))
            c.type = Marker.CUBE  # its scale is the box, in the map frame (z up)
            lo, hi = k["box_min"], k["box_max"]
            c.scale.x, c.scale.y, c.scale.z = hi[0] - lo[0], hi[2] - lo[2], hi[1] - lo[1]
            known.append(c)
        self.known_pub.publish(MarkerArray(known))
        time.sleep(1.0)
        tf = tf2_ros.TransformBroadcaster()
        res = g["resolution"]

        def frame(pose, detections):
            """The robot at `pose` (x, z, heading), seeing `detections`, stamped alike."""
            stamp = rospy.Time.now()
            x, y, yaw = pose[0], pose[1], pose[2] * math.pi / 4
            tr = TransformStamped()
            tr.header.stamp, tr.header.frame_id, tr.child_frame_id = stamp, "map", "base_link"
            tr.transform.translation.x, tr.transform.translation.y = x, y
            tr.transform.rotation.z, tr.transform.rotation.w = math.sin(yaw / 2), math.cos(yaw / 2)
            tf.sendTransform(tr)
            ms = [marker(i, "detected", d["label"], dict(zip("xyz", d["position"]))) for i, d in enumerate(detections)]
            if not ms:  # an empty frame still carries its stamp: a DELETEALL marker
                ms = [Marker(action=Marker.DELETEALL)]
            for mk in ms:
                mk.header.stamp = stamp
            return MarkerArray(ms)

        first = t["frames"][0]
        for _ in range(10):  # tf before the start (the broadcaster's first messages may find no one yet)
            frame(first["pose"], [])
            time.sleep(0.05)
        r = self.start(target=t["target"], max_steps=t["options"]["max_steps"])
        self.assertTrue(r.ok, r.message)
        n = self.wait_status(lambda s: s["state"] == "searching")["detection_messages"]
        for i, f in enumerate(t["frames"]):
            self.detections_pub.publish(frame(f["pose"], f["detections"]))
            s = self.wait_status(lambda s: s["detection_messages"] > n)
            n = s["detection_messages"]
            if f["phase"] == "found":
                self.assertEqual(s["state"], "found", f"frame {i}")
                break
            self.assertEqual((s["phase"], s["action"]), (f["phase"], f["action"]), f"frame {i}")
            want, (x, y, yaw) = search_replay.leg_goal(f, res), s["goal"]
            self.assertAlmostEqual(x, want[0], places=4, msg=f"frame {i}")
            self.assertAlmostEqual(y, want[1], places=4, msg=f"frame {i}")
            self.assertEqual(round(yaw / (math.pi / 4)) % 8, want[2], f"frame {i}")
        last = self.wait_status(lambda s: s["state"] != "searching")
        self.assertEqual(last["state"], "found", last)
        g = self.goals[-1]  # and the goals went out as poses in the map frame
        self.assertEqual(g.header.frame_id, "map")
        yaw = 2 * math.atan2(g.pose.orientation.z, g.pose.orientation.w)
        self.assertAlmostEqual(math.cos(yaw - last["goal"][2]), 1.0, places=6)
        texts = [m.text for a in self.areas for m in a.markers if m.type == Marker.TEXT_VIEW_FACING]
        self.assertTrue(texts and texts[0].startswith("1. "), texts[:1])
        self.assertTrue(os.path.exists(self.memory), "the home's memory is written when the search ends")


if __name__ == "__main__":
    unittest.main()
