"""The three nodes in one process against the toy robot: map server (map, mask, load_map), localization
(set_pose, map -> odom), navigator (goal reached, feedback, plan, bad goals refused, cancel, pre-emption)."""
import math
import subprocess
import sys
import threading
import time

import numpy as np
import pytest
from geometry_msgs.msg import TransformStamped, Twist
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from sensor_msgs.msg import LaserScan

from dec_common.calls import ActionCall, CallState, DecActionClient
from dec_common.geometry import yaw_of, yaw_quaternion
from dec_common.occupancy_map import load_map
from dec_common.paths import config_dir
from dec_common.qos import LATCHED_QOS, RELIABLE_SENSOR_QOS, SENSOR_QOS
from dec_common.testing import RosHarness, bring_up, wait_for
from dec_interfaces.action import NavigateToPose
from dec_interfaces.srv import LoadMap, SetPose
from pepper_navmap.localization_node import LocalizationNode
from pepper_navmap.map_server_node import MapServerNode
from pepper_navmap.navigator_node import NavigatorNode
from pepper_navmap.toy_sim import ToyRobot, cast_rays
from tf2_msgs.msg import TFMessage

pytestmark = pytest.mark.process
ANGLES = np.linspace(-2.0944, 2.0944, 121)


class ToyBridge:
    """The toy robot on ROS: cmd_vel in; odometry and laser out (like the bridge), true pose kept."""

    def __init__(self, node, room, x, y, theta):
        self.node = node
        self.room = room
        self.robot = ToyRobot(room, x, y, theta, odom_scale_error=0.02, odom_yaw_drift=0.01, seed=1)
        self.cmd = (0.0, 0.0)
        self.odom_pub = node.create_publisher(Odometry, "/naoqi_driver/odom", RELIABLE_SENSOR_QOS)
        self.scan_pub = node.create_publisher(LaserScan, "/naoqi_driver/laser", SENSOR_QOS)
        self.tf_pub = node.create_publisher(TFMessage, "/tf", 10)
        node.create_subscription(Twist, "/cmd_vel", lambda m: setattr(self, "cmd", (m.linear.x, m.angular.z)), 10)
        self._stop = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        dt, k = 0.02, 0
        while not self._stop.is_set():
            t0 = time.monotonic()
            self.robot.step(self.cmd[0], self.cmd[1], dt)
            stamp = self.node.get_clock().now().to_msg()
            if k % 3 == 0:
                o = Odometry()
                o.header.frame_id, o.header.stamp, o.child_frame_id = "odom", stamp, "base_footprint"
                o.pose.pose.position.x, o.pose.pose.position.y = self.robot.odom[0], self.robot.odom[1]
                q = yaw_quaternion(self.robot.odom[2])
                o.pose.pose.orientation.z, o.pose.pose.orientation.w = q[2], q[3]
                self.odom_pub.publish(o)
                ts = TransformStamped(child_frame_id="base_footprint")
                ts.header = o.header
                ts.transform.translation.x, ts.transform.translation.y = o.pose.pose.position.x, o.pose.pose.position.y
                ts.transform.rotation = o.pose.pose.orientation
                self.tf_pub.publish(TFMessage(transforms=[ts]))
            if k % 5 == 0:
                r = cast_rays(self.room, self.robot.x, self.robot.y, self.robot.theta, ANGLES, 5.0)
                s = LaserScan()
                s.header.frame_id, s.header.stamp = "base_footprint", stamp
                s.angle_min, s.angle_max = float(ANGLES[0]), float(ANGLES[-1])
                s.angle_increment = float(ANGLES[1] - ANGLES[0])
                s.range_min, s.range_max = 0.1, 5.0
                s.ranges = [float(v) for v in r]
                self.scan_pub.publish(s)
            k += 1
            time.sleep(max(0.0, dt - (time.monotonic() - t0)))

    def close(self):
        self._stop.set()
        self.thread.join(2.0)


def finish(call, timeout):
    """The call's final state, waited for at most ``timeout`` s (None if still running)."""
    return call.state if wait_for(lambda: call.poll().done, timeout) else None


def goal_msg(x, y, theta, frame="map"):
    goal = NavigateToPose.Goal()
    goal.pose.header.frame_id = frame
    goal.pose.pose.position.x, goal.pose.pose.position.y = x, y
    q = yaw_quaternion(theta)
    goal.pose.pose.orientation.z, goal.pose.pose.orientation.w = q[2], q[3]
    return goal


def test_map_server_localization_and_navigator(tmp_path):
    room = load_map(config_dir() / "maps" / "dec_exhibition.yaml")
    mask = str(config_dir() / "maps" / "dec_exhibition_keepout.yaml")
    params = tmp_path / "params.yaml"
    params.write_text(f"map_server:\n  ros__parameters:\n    keepout_mask_yaml: '{mask}'\n"
                      "localization:\n  ros__parameters:\n    seed: 3\n")
    args = ["--ros-args", "--params-file", str(params)]
    with RosHarness(args=args, threads=8) as harness:
        for cls in (MapServerNode, LocalizationNode, NavigatorNode):
            harness.add_node(cls(context=harness.context))
        probe = harness.make_node("nav_probe")
        got = {"map": None, "mask": None, "loc": None, "tf": None, "plan": None}
        probe.create_subscription(OccupancyGrid, "/map", lambda m: got.__setitem__("map", m), LATCHED_QOS)
        probe.create_subscription(OccupancyGrid, "/keepout_filter_mask", lambda m: got.__setitem__("mask", m),
                                  LATCHED_QOS)
        probe.create_subscription(Odometry, "/localization", lambda m: got.__setitem__("loc", m), 10)
        # localization's map -> odom (the toy bridge publishes odom -> base_footprint on /tf too)
        probe.create_subscription(TFMessage, "/tf", lambda m: got.__setitem__("tf", m) if m.transforms and
                                  m.transforms[0].header.frame_id == "map" else None, 10)
        probe.create_subscription(Path, "/plan", lambda m: got.__setitem__("plan", m), 10)
        bridge = ToyBridge(probe, room, 1.5, 4.5, 0.0)
        try:
            for name in ("/map_server", "/localization", "/navigator"):
                bring_up(probe, name)
            # map server: the map and the mask, latched
            assert wait_for(lambda: got["map"] is not None and got["mask"] is not None, 30.0)
            assert (got["map"].info.width, got["map"].info.height) == (240, 180)
            assert max(got["mask"].data) == 100
            # localization: the configured start pose, with covariance, and map -> odom on tf
            assert wait_for(lambda: got["loc"] is not None and got["tf"] is not None, 30.0)
            assert got["loc"].pose.pose.position.x == pytest.approx(1.5, abs=0.05)
            assert got["loc"].pose.covariance[0] > 0
            assert got["tf"].transforms[0].header.frame_id == "map"
            assert got["tf"].transforms[0].child_frame_id == "odom"

            # navigator: a goal through the doorway, feedback and the plan
            client = DecActionClient(probe, NavigateToPose, "/navigate_to_pose")
            call = ActionCall(client, goal_msg(9.0, 4.0, -1.57), server_timeout=10.0)
            assert wait_for(lambda: call.feedback is not None or call.poll() is not CallState.PENDING, 30.0)
            assert call.feedback is not None, (call.poll(), call.result)
            assert call.feedback.distance_remaining > 5.0 and call.feedback.current_pose.header.frame_id == "map"
            assert wait_for(lambda: got["plan"] is not None, 15.0) and len(got["plan"].poses) >= 2
            assert finish(call, 150.0) is CallState.SUCCEEDED, call.result
            assert call.result.error_code == 0
            r = bridge.robot
            assert math.hypot(r.x - 9.0, r.y - 4.0) < 0.15 + 0.1
            assert abs(math.remainder(r.theta + 1.57, 2 * math.pi)) < 0.15 + 0.05
            assert r.collisions == 0
            est = got["loc"].pose.pose
            assert math.hypot(est.position.x - r.x, est.position.y - r.y) < 0.1
            assert abs(math.remainder(yaw_of(est.orientation) - r.theta, 2 * math.pi)) < math.radians(3)

            # bad goals are refused with the reason and GOAL_REJECTED; the node keeps running
            bad = goal_msg(1.0, 1.0, 0.0, frame="camera")
            call = ActionCall(client, bad, server_timeout=5.0)
            assert finish(call, 20.0) is CallState.FAILED
            assert call.result.error_code == NavigateToPose.Result.GOAL_REJECTED and "camera" in call.result.error_msg
            outside = goal_msg(20.0, 4.0, 0.0)
            call = ActionCall(client, outside, server_timeout=5.0)
            assert finish(call, 20.0) is CallState.FAILED and "outside the map" in call.result.error_msg
            assert call.result.error_code == NavigateToPose.Result.UNKNOWN

            # pre-emption by a newer goal, then cancel
            first = ActionCall(client, goal_msg(3.0, 2.0, 0.0), server_timeout=5.0)
            assert wait_for(lambda: first.poll() and first.feedback is not None, 20.0)
            second = ActionCall(client, goal_msg(9.5, 6.0, 0.0), server_timeout=5.0)
            assert wait_for(lambda: (second.poll(), first.poll().done)[1], 20.0)   # both polled: goals go out
            assert first.state is CallState.FAILED and "pre-empted" in first.result.error_msg
            assert wait_for(lambda: second.poll() and second.feedback is not None, 20.0)
            second.cancel()
            assert finish(second, 20.0) is CallState.CANCELED
            assert wait_for(lambda: bridge.cmd == (0.0, 0.0), 5.0)   # cancel stops the base

            # set_pose moves the estimate; load_map publishes a map again
            srv = probe.create_client(SetPose, "/localization/set_pose")
            assert srv.wait_for_service(5.0)
            future = srv.call_async(SetPose.Request(x=r.x, y=r.y, theta=r.theta, frame_id="map"))
            assert wait_for(future.done, 15.0) and future.result().success
            future = srv.call_async(SetPose.Request(x=1.0, y=1.0, theta=0.0, frame_id="odom"))
            assert wait_for(future.done, 15.0) and not future.result().success
            load = probe.create_client(LoadMap, "/map_server/load_map")
            assert load.wait_for_service(5.0)
            got["map"] = None
            future = load.call_async(LoadMap.Request(map_url="dec_exhibition"))
            assert wait_for(future.done, 20.0) and future.result().result == LoadMap.Response.RESULT_SUCCESS
            assert wait_for(lambda: got["map"] is not None, 15.0)
            future = load.call_async(LoadMap.Request(map_url=str(tmp_path / "nothing.yaml")))
            assert wait_for(future.done, 20.0)
            assert future.result().result == LoadMap.Response.RESULT_MAP_DOES_NOT_EXIST

            # dec tf echo chains map -> odom (localization) and odom -> base_footprint (the robot)
            echo = subprocess.run([sys.executable, "-m", "dec_launch.cli", "tf", "echo", "map", "base_footprint",
                                   "--times", "1", "--timeout", "30"], capture_output=True, text=True, timeout=120)
            assert echo.returncode == 0, echo.stderr
            x, y, _ = (float(v) for v in echo.stdout.split("Translation: [")[1].split("]")[0].split(","))
            assert math.hypot(x - r.x, y - r.y) < 0.1
        finally:
            bridge.close()
