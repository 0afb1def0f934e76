"""gnnav_ros against a real ROS 1 master on localhost (docs/ros.md). A rospy test node plays the
robot in a real AI2-THOR floorplan: it publishes the map (the scene's reachable positions as a
nav_msgs/OccupancyGrid), the known furniture and the robot's pose (tf map -> base_link), asks
for a search, then drives the simulated pose along every goal the node publishes and reports
what a detector would see there, until the node says the target is found. Run with Debian's
/usr/bin/python3 (rospy, tf2_ros); scripts/setup.sh installs ROS."""
import json
import math
import os
import signal
import socket
import subprocess
import threading
import time
import unittest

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
TARGET = "Potato"  # on the counter by the sink, not the first area the prior sends the robot to
VIEW_M = 1.5  # the simulated detector sees objects this close, unless they are shut in
HIDING = ("Drawer", "Cabinet", "Fridge", "Microwave", "Safe", "Box")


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


def hidden(obj, scene):
    """Inside a closed drawer, cabinet, fridge, ...: the detector cannot see it."""
    return any(r.split("|")[0] in HIDING and not scene.get(r, {}).get("isOpen") for r in obj.get("parentReceptacles") or [])


class SimulatedRobot:
    """The robot's pose, broadcast as tf map -> base_link at 20 Hz."""

    def __init__(self, x, y, yaw):
        self.pose = (x, y, yaw)
        self.tf = tf2_ros.TransformBroadcaster()
        self.running = True
        self.thread = threading.Thread(target=self.loop, daemon=True)
        self.thread.start()

    def loop(self):
        while self.running:
            t = TransformStamped()
            t.header.stamp, t.header.frame_id, t.child_frame_id = rospy.Time.now(), "map", "base_link"
            x, y, yaw = self.pose
            t.transform.translation.x, t.transform.translation.y = x, y
            t.transform.rotation.z, t.transform.rotation.w = math.sin(yaw / 2), math.cos(yaw / 2)
            self.tf.sendTransform(t)
            time.sleep(0.05)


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

    def visible(self, x, y):
        out = []
        for o in self.scene.values():
            p = o["position"]
            if o.get("pickupable") and math.hypot(p["x"] - x, p["z"] - y) <= VIEW_M and not hidden(o, self.scene):
                out.append(o)
        return out

    def test_1_an_unknown_target_is_refused(self):
        self.publish_world()
        r = self.start(target="Zyzzyva", max_steps=0)
        self.assertFalse(r.ok)
        self.assertIn("does not map", r.message)

    def test_2_the_robot_follows_the_goals_and_finds_the_target(self):
        self.publish_world()
        sx, sy = self.reachable["reachable_xz"][0]  # a corner of the kitchen
        robot = SimulatedRobot(sx, sy, 0.0)
        time.sleep(0.5)
        try:
            r = self.start(target=TARGET, max_steps=0)
            self.assertTrue(r.ok, r.message)
            legs, state = 0, "searching"
            while state == "searching":
                deadline = time.time() + 10
                while len(self.goals) <= legs and time.time() < deadline:
                    time.sleep(0.02)
                self.assertGreater(len(self.goals), legs, "no goal for the next leg")
                self.assertEqual(self.goals[legs].header.frame_id, "map")
                g = self.goals[legs].pose
                robot.pose = (g.position.x, g.position.y, 2 * math.atan2(g.orientation.z, g.orientation.w))
                time.sleep(0.25)  # a few tf broadcasts: the node plans the next leg from this pose
                legs += 1
                seen = self.visible(g.position.x, g.position.y)
                n = self.statuses[-1]["detection_messages"]
                self.detections_pub.publish(MarkerArray([marker(i, "detected", o["objectType"], o["position"]) for i, o in enumerate(seen)]))
                if self.wait_status(lambda s: s["detection_messages"] > n)["state"] == "found":
                    break
                a = self.arrived()  # the node answers with the next area, or how the search ended
                self.assertTrue(a.success, a.message)
                state = "searching" if a.message.startswith("next: ") else a.message
                self.assertLess(legs, 40)
        finally:
            robot.running = False
        last = self.wait_status(lambda s: s["state"] != "searching")
        print(f"{TARGET} in {FLOORPLAN}: {last['state']} after {legs} legs, {last['steps']} steps")
        self.assertEqual(last["state"], "found", last)
        self.assertLessEqual(last["steps"], 100 + 40)  # the budget, and at most the last leg beyond it
        texts = [m.text for a in self.areas for m in a.markers if m.type == Marker.TEXT_VIEW_FACING]
        self.assertTrue(texts and texts[0].startswith("1. "), texts[:1])
        self.assertGreaterEqual(legs, 2, "the search should have needed more than one area")
        self.assertTrue(os.path.exists(self.memory), "the home's memory is written when the search ends")


if __name__ == "__main__":
    unittest.main()
