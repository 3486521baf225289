"""overt_attention in closed loop with the simulated Pepper: a visitor off-centre is brought to the image
centre, seeking reports mutual gaze, disabling returns the head home; in an empty room the head scans
salient places and moves on from each."""
import math
import time
from pathlib import Path

import pytest
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool

from dec_common.calls import CallState, ServiceCall
from dec_common.geometry import yaw_of
from dec_common.testing import NodeProcess, RosHarness, bring_up, wait_for
from dec_interfaces.msg import AttentionState, FaceDetection
from dec_interfaces.srv import SetAttentionMode

pytestmark = pytest.mark.process
CX, CY = 319.5, 239.5


def bridge_args(scenario: str, out: Path) -> list[str]:
    return ["-p", "backend:=sim", "-p", f"scenario:={scenario}", "-p", "camera_fps:=10.0",
            "-p", "publish_compressed:=false", "-p", "laser_rate:=0.0", "-p", f"output_dir:={out}"]


def attention_args(mode: str, *extra: str) -> list[str]:
    args = ["-p", f"start_mode:={mode}",
            "-p", "interface_overrides:=[faces=sim/face_detection/data, localization=sim/robot_pose]"]
    for e in extra:
        args += ["-p", e]
    return args


def test_follows_visitor_seeks_gaze_and_goes_home(tmp_path):
    with NodeProcess.module("naoqi_bridge.naoqi_bridge_node",
                            ros_args=bridge_args("off_centre_visitor", tmp_path)), \
            NodeProcess.module("overt_attention.overt_attention_node", ros_args=attention_args("social")), \
            RosHarness() as harness:
        node = harness.make_node("attention_sim_probe")
        seen = {"faces": None, "joints": None, "state": None}
        node.create_subscription(FaceDetection, "/sim/face_detection/data", lambda m: seen.__setitem__("faces", m), 10)
        node.create_subscription(JointState, "/joint_states", lambda m: seen.__setitem__("joints", m), 10)
        node.create_subscription(AttentionState, "/overt_attention/state", lambda m: seen.__setitem__("state", m), 10)
        bring_up(node, "/naoqi_bridge")
        assert wait_for(lambda: seen["faces"] is not None and seen["faces"].faces, 20.0)
        face = seen["faces"].faces[0]
        assert face.label_id == "offcentre" and face.centroid.x - CX > 150, face   # well to the right

        def offset():
            faces = seen["faces"].faces
            return (abs(faces[0].centroid.x - CX), abs(faces[0].centroid.y - CY)) if faces else (math.inf,) * 2

        bring_up(node, "/overt_attention")
        started = time.monotonic()
        assert wait_for(lambda: offset()[0] < 30 and offset()[1] < 40, 15.0), offset()
        centred_after = time.monotonic() - started
        assert seen["state"].target_kind == "face" and seen["state"].target_id == "offcentre"
        head = dict(zip(seen["joints"].name, seen["joints"].position))
        assert head["HeadYaw"] < -0.2, head["HeadYaw"]    # turned right toward her
        print(f"visitor centred {centred_after:.2f} s after activation")

        mode = node.create_client(SetAttentionMode, "/overt_attention/set_mode")
        call = ServiceCall(mode, SetAttentionMode.Request(mode="seeking"), server_timeout=5.0)
        assert call.wait() is CallState.SUCCEEDED and call.response.success
        assert wait_for(lambda: seen["state"].mode == "seeking" and seen["state"].seeking_status == "succeeded", 10.0)
        assert seen["state"].gaze_established

        # location mode: a point behind the robot is beyond the head's reach, so the base turns toward it
        # until the head can look there; then the base stops
        poses = []
        node.create_subscription(Odometry, "/sim/robot_pose", poses.append, 10)
        assert wait_for(lambda: poses, 5.0)
        p0 = poses[-1].pose.pose
        heading0 = yaw_of(p0.orientation)
        behind = (p0.position.x - 2.0 * math.cos(heading0), p0.position.y - 2.0 * math.sin(heading0), 1.0)
        call = ServiceCall(mode, SetAttentionMode.Request(mode="location", location_x=behind[0], location_y=behind[1],
                                                          location_z=behind[2]), server_timeout=5.0)
        assert call.wait() is CallState.SUCCEEDED and call.response.success

        def turned():
            return abs(math.remainder(yaw_of(poses[-1].pose.pose.orientation) - heading0, 2 * math.pi))

        assert wait_for(lambda: turned() > math.pi - 1.6, 20.0), turned()
        time.sleep(1.5)
        settled = turned()
        time.sleep(1.0)
        assert abs(turned() - settled) < 0.02                       # stopped, not still turning
        head = dict(zip(seen["joints"].name, seen["joints"].position))
        assert abs(math.remainder(heading0 + math.pi - yaw_of(poses[-1].pose.pose.orientation) - head["HeadYaw"],
                                  2 * math.pi)) < 0.25               # base plus head face the point

        enable = node.create_client(SetBool, "/overt_attention/set_enabled")
        call = ServiceCall(enable, SetBool.Request(data=False), server_timeout=5.0)
        assert call.wait() is CallState.SUCCEEDED and call.response.success

        def at_home():
            h = dict(zip(seen["joints"].name, seen["joints"].position))
            return abs(h["HeadYaw"] - 0.0) < 0.03 and abs(h["HeadPitch"] - (-0.2)) < 0.03

        assert wait_for(at_home, 15.0)
        assert wait_for(lambda: seen["state"].mode == "disabled", 5.0)
        time.sleep(1.5)
        assert at_home()     # and it stays there while the visitor is still in view


def test_scans_salient_places_in_an_empty_room(tmp_path):
    with NodeProcess.module("naoqi_bridge.naoqi_bridge_node",
                            ros_args=bridge_args("empty_room", tmp_path)), \
            NodeProcess.module("overt_attention.saliency_node",
                               ros_args=["-p", "process_hz:=4.0", "-p", "publish_map:=false"]), \
            NodeProcess.module("overt_attention.overt_attention_node",
                               ros_args=attention_args("scanning", "saliency_max_dwell:=1.5",
                                                       "saliency_min_cooldown:=0.5", "seeking_timeout:=8.0",
                                                       "seeking_scan_dwell:=0.5", "seeking_yaw_range:=0.8")), \
            RosHarness() as harness:
        node = harness.make_node("attention_scan_probe")
        states, yaws = [], []
        node.create_subscription(AttentionState, "/overt_attention/state", states.append, 50)
        node.create_subscription(JointState, "/joint_states",
                                 lambda m: yaws.append(dict(zip(m.name, m.position))["HeadYaw"]), 10)
        bring_up(node, "/naoqi_bridge")
        bring_up(node, "/overt_attention")
        attended: list[tuple[float, float, float]] = []     # (first seen, yaw, pitch) of each inhibited place

        def collect() -> int:
            for s in list(states):
                for p in s.inhibited:
                    if not any(abs(p.x - a[1]) < 1e-6 and abs(p.y - a[2]) < 1e-6 for a in attended):
                        attended.append((time.monotonic(), p.x, p.y))
            states.clear()
            return len(attended)

        assert wait_for(lambda: collect() >= 4, 40.0), attended
        print("attended", [(round(t - attended[0][0], 2), round(math.degrees(y)), round(math.degrees(p)))
                           for t, y, p in attended])
        assert max(yaws) - min(yaws) > math.radians(10), (min(yaws), max(yaws))   # the head really moved
        # each place the head moves on from is inhibited, and the next place is a different one
        for a, b in zip(attended, attended[1:]):
            assert math.hypot(a[1] - b[1], a[2] - b[2]) > math.radians(5.0), attended

        # seeking in the empty room: the head sweeps the seeking range looking for someone, then fails
        mode = node.create_client(SetAttentionMode, "/overt_attention/set_mode")
        call = ServiceCall(mode, SetAttentionMode.Request(mode="seeking"), server_timeout=5.0)
        assert call.wait() is CallState.SUCCEEDED and call.response.success
        yaws.clear()
        assert wait_for(lambda: states and states[-1].mode == "seeking" and states[-1].seeking_status == "failed",
                        15.0)
        assert min(yaws) < -0.5 and max(yaws) > 0.5, (min(yaws), max(yaws))     # it looked both ways
