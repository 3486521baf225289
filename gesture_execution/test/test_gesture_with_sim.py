"""gesture_execution against the simulated Pepper: every shipped gesture runs and the joints follow it,
unsafe goals are refused with nothing moving, cancel returns to rest, pointing turns toward the target."""
import math
import time

import pytest
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from visualization_msgs.msg import Marker

from dec_common.calls import ActionCall, CallState, DecActionClient
from dec_common.pepper import REST_POSE
from dec_common.qos import LATCHED_QOS
from dec_common.testing import NodeProcess, RosHarness, bring_up, wait_for
from dec_interfaces.action import Gesture
from dec_interfaces.msg import AttentionState
from dec_interfaces.srv import SetAttentionMode
from gesture_execution.gesture_execution_node import _package_file
from gesture_execution.gestures import load_gestures
from naoqi_bridge_msgs.msg import JointAnglesWithSpeed

pytestmark = pytest.mark.process
ARM_JOINTS = [f"{s}{j}" for s in "LR" for j in ("ShoulderPitch", "ShoulderRoll", "ElbowYaw", "ElbowRoll")]


def test_gestures_in_the_simulator(tmp_path):
    bridge_args = ["-p", "camera_fps:=0.0", "-p", "laser_rate:=0.0", "-p", f"output_dir:={tmp_path}"]
    # ground truth stands in for localization
    gesture_args = ["-p", "interface_overrides:=[localization=sim/robot_pose]"]
    with NodeProcess.module("naoqi_bridge.naoqi_bridge_node", ros_args=bridge_args) as bridge, \
            NodeProcess.module("gesture_execution.gesture_execution_node", ros_args=gesture_args) as gestures, \
            RosHarness() as harness:
        node = harness.make_node("gesture_probe")
        state = {"joints": None, "pose": None, "markers": []}
        node.create_subscription(JointState, "/joint_states", lambda m: state.__setitem__("joints", m), 10)
        node.create_subscription(Odometry, "/sim/robot_pose", lambda m: state.__setitem__("pose", m), 10)
        node.create_subscription(Marker, "/gesture_execution/visualization", lambda m: state["markers"].append(m), 10)
        bring_up(node, "/naoqi_bridge")
        bring_up(node, "/gesture_execution")
        assert wait_for(lambda: state["joints"] is not None and state["pose"] is not None, 20.0)
        client = DecActionClient(node, Gesture, "/gesture_execution")

        def angles():
            return dict(zip(state["joints"].name, state["joints"].position))

        def at_rest():
            return all(abs(angles()[j] - REST_POSE[j]) < 0.02 for j in ARM_JOINTS)

        # every shipped gesture runs to completion (shortened) and the joints follow its keyframes
        defined, _ = load_gestures(_package_file("gesture.yaml"))
        for name, g in sorted(defined.items()):
            peak = {}
            call = ActionCall(client, Gesture.Goal(gesture_type="iconic", gesture_name=name, gesture_duration=2000),
                              server_timeout=10.0)
            while not call.poll().done:
                for j in g.joints:
                    peak[j] = max(peak.get(j, 0.0), abs(angles()[j] - REST_POSE[j]))
                time.sleep(0.02)
            assert call.state is CallState.SUCCEEDED, (name, call.error)
            assert 2.9 < call.result.actual_duration_seconds < 4.0, name   # 2 s plus the return to rest
            farthest = max(max(abs(k - REST_POSE[j]) for k in keys) for j, keys in zip(g.joints, g.keyframes))
            assert max(peak.values()) > 0.5 * farthest, (name, peak)
            assert wait_for(at_rest, 3.0), name

        # named type (DEC "welcome"/"goodbye"), bow and nod
        for goal in (Gesture.Goal(gesture_type="goodbye", gesture_duration=1500),
                     Gesture.Goal(gesture_type="bow", bow_nod_angle=20, gesture_duration=1500),
                     Gesture.Goal(gesture_type="nod", bow_nod_angle=15, gesture_duration=1500)):
            assert ActionCall(client, goal, server_timeout=10.0).wait() is CallState.SUCCEEDED, goal

        # unsafe or unknown goals are refused and nothing moves
        before = angles()
        for goal, reason in ((Gesture.Goal(gesture_type="iconic", gesture_name="moonwalk"), "unknown gesture_name"),
                             (Gesture.Goal(gesture_type="dance"), "unknown gesture_type"),
                             (Gesture.Goal(gesture_type="bow", bow_nod_angle=80), "must be 0 (default) or in 5..45"),
                             (Gesture.Goal(gesture_type="iconic", gesture_name="wave", gesture_duration=200),
                              "1000..10000"),
                             (Gesture.Goal(gesture_type="point", location_x=math.nan), "finite")):
            call = ActionCall(client, goal, server_timeout=10.0)
            assert call.wait() is CallState.FAILED and reason in call.error, (goal, call.error)
        time.sleep(0.5)
        assert all(abs(angles()[j] - before[j]) < 1e-3 for j in ARM_JOINTS)

        # cancel returns to rest
        call = ActionCall(client, Gesture.Goal(gesture_type="iconic", gesture_name="wave"), server_timeout=10.0)
        assert wait_for(lambda: call.poll() is CallState.PENDING and not at_rest(), 5.0)
        call.cancel()
        assert call.wait() is CallState.CANCELED
        assert wait_for(at_rest, 4.0)

        # pointing: a target to the front left is pointed at with the left arm; the head looks there
        x, y = state["pose"].pose.pose.position.x, state["pose"].pose.pose.position.y
        state["markers"].clear()
        call = ActionCall(client, Gesture.Goal(gesture_type="deictic", location_x=x + 2.0, location_y=y + 1.0,
                                               location_z=0.8), server_timeout=10.0)
        assert wait_for(lambda: call.poll() is CallState.PENDING and angles()["LShoulderRoll"] > 0.3
                        and angles()["HeadYaw"] > 0.3, 5.0)
        assert call.wait() is CallState.SUCCEEDED and "left arm" in call.result.message
        # the target's markers are published throughout the gesture (about every 0.5 s) and removed at its end
        time.sleep(0.3)
        markers = list(state["markers"])
        assert {m.id for m in markers} == {0, 1, 2}
        added = [m for m in markers if m.action == Marker.ADD]
        assert len(added) >= 3 * 4, len(added)
        stamps = sorted({m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec for m in added})
        assert stamps[-1] - stamps[0] > 2.0
        assert [m.action for m in markers[-3:]] == [Marker.DELETE] * 3 and {m.id for m in markers[-3:]} == {0, 1, 2}

        # a target behind the robot: the base turns first, points, and turns back
        q = state["pose"].pose.pose.orientation
        heading0 = 2 * math.atan2(q.z, q.w)
        turned = []

        def heading():
            q = state["pose"].pose.pose.orientation
            return 2 * math.atan2(q.z, q.w)

        call = ActionCall(client, Gesture.Goal(gesture_type="point", location_x=x - 2.0, location_y=y - 0.5,
                                               location_z=1.0), server_timeout=10.0)
        while not call.poll().done:
            turned.append(abs(math.remainder(heading() - heading0, 2 * math.pi)))
            time.sleep(0.05)
        assert call.state is CallState.SUCCEEDED, call.error
        assert max(turned) > 1.5                                         # it turned round
        assert abs(math.remainder(heading() - heading0, 2 * math.pi)) < 0.1   # and back
        # without overt_attention it moved the head itself, and said so once
        assert gestures.output().count("gesture_execution moves the head itself") == 1, gestures.output()[-2000:]

        # with overt_attention running, pointing asks it to look at the target and restores its mode;
        # gesture_execution sends no head command of its own
        requests, head_commands = [], []

        def set_mode(request, response):
            requests.append((request.mode, request.location_x, request.location_y, request.location_z))
            response.success, response.message = True, f"mode {request.mode}"
            return response

        node.create_service(SetAttentionMode, "/overt_attention/set_mode", set_mode)
        node.create_publisher(AttentionState, "/overt_attention/state", LATCHED_QOS).publish(
            AttentionState(mode="scanning"))
        node.create_subscription(JointAnglesWithSpeed, "/joint_angles",
                                 lambda m: head_commands.append(m) if "HeadYaw" in m.joint_names else None, 10)
        time.sleep(1.0)
        x, y = state["pose"].pose.pose.position.x, state["pose"].pose.pose.position.y
        call = ActionCall(client, Gesture.Goal(gesture_type="deictic", location_x=x + 2.0, location_y=y + 1.0,
                                               location_z=0.8, gesture_duration=1500), server_timeout=10.0)
        assert call.wait() is CallState.SUCCEEDED, call.error
        assert len(requests) == 2, requests
        assert requests[0][0] == "location"
        assert requests[0][1:] == pytest.approx((x + 2.0, y + 1.0, 0.8), abs=1e-6)
        assert requests[1][0] == "scanning"
        assert head_commands == []
        assert gestures.alive() and bridge.alive()
