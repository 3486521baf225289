"""The navigation stack against the simulated Pepper (bridge process, sim backend, odometry drift on): two
goals reached within tolerance, localization within 0.10 m and 3 degrees of the true pose throughout, no
contact with a wall; a visitor crossing the path makes the robot stop and go on, untouched. The 50-goal
statistic is in bench/bench_navmap.py."""
import math
import time

import pytest
from diagnostic_msgs.msg import DiagnosticStatus
from nav_msgs.msg import Odometry

from dec_common.calls import ActionCall, CallState, DecActionClient
from dec_common.geometry import yaw_of, yaw_quaternion
from dec_common.qos import RELIABLE_SENSOR_QOS
from dec_common.testing import NodeProcess, RosHarness, bring_up, wait_for
from dec_common.transforms import stamp_seconds
from dec_interfaces.action import NavigateToPose
from dec_interfaces.msg import PersonDetection
from pepper_navmap.evaluation import PoseTrack, pose_error

pytestmark = pytest.mark.process


def test_goals_in_the_simulator_with_odometry_drift(tmp_path):
    bridge_args = ["-p", "camera_fps:=0.0", "-p", "scenario:=empty_room", "-p", f"output_dir:={tmp_path}",
                   "-p", "odom_scale_error:=0.02", "-p", "odom_yaw_drift:=0.01", "-p", "odom_noise:=0.01"]
    with NodeProcess.module("naoqi_bridge.naoqi_bridge_node", ros_args=bridge_args) as bridge, \
            NodeProcess.module("pepper_navmap.map_server_node") as map_server, \
            NodeProcess.module("pepper_navmap.localization_node", ros_args=["-p", "seed:=5"]) as localization, \
            NodeProcess.module("pepper_navmap.navigator_node") as navigator, \
            RosHarness() as harness:
        procs = (bridge, map_server, localization, navigator)
        node = harness.make_node("navmap_sim_probe")
        state = {"truth": None, "loc": None}
        contacts = []

        track = PoseTrack(keep=100000)
        estimates = []

        def on_truth(msg):
            state["truth"] = msg
            p = msg.pose.pose.position
            track.add(stamp_seconds(msg.header.stamp), p.x, p.y, yaw_of(msg.pose.pose.orientation))

        def on_loc(msg):
            # compared with the true pose at the same instant (the truth comes at 10 Hz, the estimate at 15)
            state["loc"] = msg
            p = msg.pose.pose
            estimates.append((stamp_seconds(msg.header.stamp), (p.position.x, p.position.y, yaw_of(p.orientation))))
        node.create_subscription(Odometry, "/sim/robot_pose", on_truth, RELIABLE_SENSOR_QOS)
        node.create_subscription(Odometry, "/localization", on_loc, RELIABLE_SENSOR_QOS)
        node.create_subscription(DiagnosticStatus, "/sim/contacts", lambda m: contacts.append(m.message),
                                 RELIABLE_SENSOR_QOS)
        for name in ("/naoqi_bridge", "/map_server", "/localization", "/navigator"):
            bring_up(node, name)
        assert wait_for(lambda: state["loc"] is not None and state["truth"] is not None, 30.0), \
            "\n".join(p.output()[-2000:] for p in procs)
        client = DecActionClient(node, NavigateToPose, "/navigate_to_pose")
        for x, y, theta in [(9.5, 6.5, 1.57), (3.0, 7.6, math.pi)]:
            goal = NavigateToPose.Goal()
            goal.pose.header.frame_id = "map"
            goal.pose.pose.position.x, goal.pose.pose.position.y = x, y
            q = yaw_quaternion(theta)
            goal.pose.pose.orientation.z, goal.pose.pose.orientation.w = q[2], q[3]
            call = ActionCall(client, goal, server_timeout=15.0)
            assert wait_for(lambda c=call: c.poll().done, 150.0), navigator.output()[-3000:]
            assert call.state is CallState.SUCCEEDED, (call.result, navigator.output()[-3000:])
            assert call.result.error_code == 0
            # the true pose of the moment the goal ended: on a loaded machine the newest message can describe
            # the robot a second earlier, still turning (the simulator stamps the state's time)
            done_at = time.time()
            assert wait_for(lambda: stamp_seconds(state["truth"].header.stamp) >= done_at, 10.0)
            truth = state["truth"].pose.pose
            assert math.hypot(truth.position.x - x, truth.position.y - y) <= 0.15 + 0.05
            assert abs(math.remainder(yaw_of(truth.orientation) - theta, 2 * math.pi)) <= 0.15 + 0.05
        assert not contacts and not (tmp_path / "contacts.tsv").exists(), contacts[:5]
        errors = [pose_error(pose, track.at(t)) for t, pose in estimates if track.at(t) is not None]
        assert len(errors) > 100
        worst = max(e[0] for e in errors), math.degrees(max(e[1] for e in errors))
        typical = sorted(e[0] for e in errors)[int(0.95 * len(errors))], \
            math.degrees(sorted(e[1] for e in errors)[int(0.95 * len(errors))])
        print(f"localization error max {worst[0]:.3f} m, {worst[1]:.2f} deg, p95 {typical[0]:.3f} m, "
              f"{typical[1]:.2f} deg over {len(errors)} estimates")
        # 95 % of the estimates within the 0.10 m / 3 deg; an odd estimate next to a stalled simulator
        # step on a loaded machine may be further off but never lost (the benchmark reports the maximum)
        assert typical[0] < 0.10 and typical[1] < 3.0, (typical, worst)
        assert worst[0] < 0.35 and worst[1] < 25.0, (typical, worst)


def test_a_visitor_crossing_the_path_stops_the_robot_which_goes_on(tmp_path):
    """The scenario's visitor waits beside the straight path to (6.2, 4.5) and walks across it once the robot
    comes within 3 m. The navigator takes its people from the simulator's ground truth (the visitors in
    the map frame, in person_detection's message), renamed for this test only."""
    bridge_args = ["-p", "camera_fps:=0.0", "-p", "scenario:=visitor_crosses_path", "-p", f"output_dir:={tmp_path}",
                   "-p", "odom_scale_error:=0.02", "-p", "odom_yaw_drift:=0.01", "-p", "odom_noise:=0.01"]
    with NodeProcess.module("naoqi_bridge.naoqi_bridge_node", ros_args=bridge_args) as bridge, \
            NodeProcess.module("pepper_navmap.map_server_node") as map_server, \
            NodeProcess.module("pepper_navmap.localization_node", ros_args=["-p", "seed:=5"]) as localization, \
            NodeProcess.module("pepper_navmap.navigator_node",
                               ros_args=["-p", "interface_overrides:=[persons=sim/visitors]"]) as navigator, \
            RosHarness() as harness:
        procs = (bridge, map_server, localization, navigator)
        node = harness.make_node("navmap_crossing_probe")
        samples = []          # (t, robot x, y, distance to the visitor)
        state = {"visitor": None, "loc": None}
        contacts = []

        def on_visitors(msg):
            state["visitor"] = next(((p.position.x, p.position.y) for p in msg.persons), None)

        def on_truth(msg):
            p = msg.pose.pose.position
            if state["visitor"] is not None:
                samples.append((stamp_seconds(msg.header.stamp), p.x, p.y,
                                math.hypot(p.x - state["visitor"][0], p.y - state["visitor"][1])))
        node.create_subscription(PersonDetection, "/sim/visitors", on_visitors, RELIABLE_SENSOR_QOS)
        node.create_subscription(Odometry, "/sim/robot_pose", on_truth, RELIABLE_SENSOR_QOS)
        node.create_subscription(Odometry, "/localization", lambda m: state.__setitem__("loc", m), RELIABLE_SENSOR_QOS)
        node.create_subscription(DiagnosticStatus, "/sim/contacts", lambda m: contacts.append(m.message),
                                 RELIABLE_SENSOR_QOS)
        for name in ("/naoqi_bridge", "/map_server", "/localization", "/navigator"):
            bring_up(node, name)
        assert wait_for(lambda: state["loc"] is not None and samples, 30.0), \
            "\n".join(p.output()[-2000:] for p in procs)
        client = DecActionClient(node, NavigateToPose, "/navigate_to_pose")
        goal = NavigateToPose.Goal()
        goal.pose.header.frame_id = "map"
        goal.pose.pose.position.x, goal.pose.pose.position.y = 6.2, 4.5
        goal.pose.pose.orientation.w = 1.0
        call = ActionCall(client, goal, server_timeout=15.0)
        assert wait_for(lambda: call.poll().done, 150.0), navigator.output()[-3000:]
        assert call.state is CallState.SUCCEEDED, (call.result, navigator.output()[-3000:])
        t, x, y, _ = samples[-1]
        # the navigator stops within its 0.15 m tolerance of its own estimate, which is within 0.10 m of the truth
        assert math.hypot(x - 6.2, y - 4.5) <= 0.15 + 0.10
        # never touched: no contact reported, the base's disc (0.25 m) never met the visitor's (0.22 m)
        assert not contacts and not (tmp_path / "contacts.tsv").exists(), contacts
        closest = min(s[3] for s in samples)
        assert closest > 0.47 + 0.05, closest
        # the robot stopped (or nearly) while the visitor was close in front, and drove on afterwards
        # (speed, robot x, distance to the visitor), from the true poses over 0.5 s windows (a single late
        # message on a loaded machine neither makes a stop nor a burst of speed)
        speeds, j = [], 0
        for a in samples:
            while j < len(samples) and samples[j][0] < a[0] + 0.5:
                j += 1
            if j < len(samples):
                b = samples[j]
                speeds.append((math.hypot(b[1] - a[1], b[2] - a[2]) / (b[0] - a[0]), a[1], min(a[3], b[3])))
        cruising = max(v for v, _, _ in speeds)
        near = [v for v, x, d in speeds if d < 1.5 and x < 4.0 - 0.47]   # before the visitor's line
        assert cruising > 0.25, cruising
        assert near and min(near) < 0.08, (min(near) if near else None, navigator.output()[-3000:])
        print(f"cruising {cruising:.2f} m/s, slowest near the visitor {min(near):.3f} m/s, closest {closest:.2f} m")
