"""The sim bridge through ROS: joints, trajectories, base and walls, camera, microphones, LEDs, audio."""
import json
import math
import time
from pathlib import Path

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image, Imu, JointState
from std_msgs.msg import ColorRGBA

from dec_common.audio import wav_bytes
from dec_common.calls import ActionCall, CallState, DecActionClient, ServiceCall
from dec_common.pepper import JOINTS
from dec_common.qos import SENSOR_QOS
from dec_common.testing import LifecycleClient, NodeProcess, RosHarness, wait_for
from dec_common.time_stamps import stamp_seconds
from naoqi_bridge_msgs.action import PlayAudio, RunLed, SpeechWithFeedback
from naoqi_bridge_msgs.msg import AudioBuffer, FadeRGB, JointAnglesTrajectory, JointAnglesWithSpeed
from naoqi_bridge_msgs.srv import LoadAudioFile, SendAudioBuffer

SCENARIO = str(Path(__file__).with_name("scenario_front_visitor.yaml"))
pytestmark = pytest.mark.process


@pytest.fixture(scope="module")
def module_domain():
    import os
    return 10 + (int(os.environ.get("ROS_DOMAIN_ID", "42")) + 31) % 90


@pytest.fixture(autouse=True)
def isolated_ros_domain(monkeypatch, module_domain):
    monkeypatch.setenv("ROS_DOMAIN_ID", str(module_domain))


class Probe:
    """Subscriptions to everything the bridge publishes, keeping the latest messages."""

    def __init__(self, node):
        self.node = node
        self.joints, self.odom, self.pose, self.image, self.leds, self.audio_rms = None, None, None, None, None, []
        node.create_subscription(JointState, "/joint_states", lambda m: setattr(self, "joints", m), 10)
        node.create_subscription(Odometry, "/naoqi_driver/odom", lambda m: setattr(self, "odom", m), 10)
        node.create_subscription(Odometry, "/sim/robot_pose", lambda m: setattr(self, "pose", m), 10)
        node.create_subscription(Image, "/naoqi_driver/camera/front/image_raw", lambda m: setattr(self, "image", m),
                                 SENSOR_QOS)
        node.create_subscription(DiagnosticStatus, "/sim/leds", lambda m: setattr(self, "leds", m), 10)
        node.create_subscription(AudioBuffer, "/naoqi_driver/audio", self._audio, 50)
        self.imu = []
        node.create_subscription(Imu, "/naoqi_driver/imu/base", self.imu.append, SENSOR_QOS)
        self.joint_pub = node.create_publisher(JointAnglesWithSpeed, "/joint_angles", 10)
        self.traj_pub = node.create_publisher(JointAnglesTrajectory, "/joint_angles_trajectory", 10)
        self.cmd_pub = node.create_publisher(Twist, "/cmd_vel", 10)

    def _audio(self, msg):
        data = np.asarray(msg.data, dtype=np.float32) / 32768.0
        self.audio_rms.append((time.time(), float(np.sqrt(np.mean(data ** 2)))))   # wall: the sim's index

    def angle(self, name):
        return self.joints.position[list(self.joints.name).index(name)]


@pytest.fixture(scope="module")
def bridge(module_domain, tmp_path_factory):
    out = tmp_path_factory.mktemp("bridge_out")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("ROS_DOMAIN_ID", str(module_domain))
        args = ["-p", f"scenario:={SCENARIO}", "-p", f"output_dir:={out}", "-p", "camera_width:=320",
                "-p", "camera_height:=240", "-p", "camera_fps:=10.0", "-p", "cmd_vel_timeout:=0.5"]
        with NodeProcess.module("naoqi_bridge.naoqi_bridge_node", ros_args=args) as proc, RosHarness() as harness:
            probe_node = harness.make_node("bridge_probe")
            client = LifecycleClient(probe_node, "/naoqi_bridge")
            assert client.wait_for_services(20.0), proc.output()
            assert client.change_state("configure", timeout=30.0), proc.output()
            assert client.change_state("activate"), proc.output()
            probe = Probe(probe_node)
            assert wait_for(lambda: probe.joints is not None and probe.image is not None, 20.0), proc.output()
            yield proc, harness, probe, out


@pytest.fixture(autouse=True)
def bridge_stays_up(bridge):
    """A bridge that died (or stopped answering) fails the test with what it printed, not with a timeout."""
    proc = bridge[0]
    assert proc.alive(), proc.output()[-4000:]
    yield
    assert proc.alive(), proc.output()[-4000:]


def visitor_lines(out: Path) -> list[dict]:
    """What the scripted visitors said so far (the simulator's index of their audio: wall time, duration)."""
    index = out / "visitor_audio" / "index.jsonl"
    return [json.loads(line) for line in index.read_text().splitlines()] if index.is_file() else []


def test_01_visitor_speech_arrives_as_audio(bridge):
    """The room's quiet level once the scenario's opening line is over, then the visitor's answer to the
    robot's question: well above it on the microphones. (The opening line, 1.5 s after configure, can be
    over before this test's subscription matched on a loaded machine: the answer comes when asked for.)"""
    proc, _, probe, out = bridge
    assert wait_for(lambda: visitor_lines(out), 60.0), proc.output()[-3000:]
    opening = visitor_lines(out)[0]
    assert opening["text"] == "Hello robot, good morning"
    quiet_from = opening["wall"] + opening["duration"] + 2.0

    def quiet():
        return [r for t, r in probe.audio_rms if t > quiet_from]
    assert wait_for(lambda: len(quiet()) >= 12, 60.0), (len(probe.audio_rms), proc.output()[-3000:])
    floor = float(np.percentile(quiet(), 25))    # the room's noise (a chunk delivered late cannot raise it)
    asked = time.time()
    question = ActionCall(DecActionClient(probe.node, SpeechWithFeedback, "/naoqi_driver/speech_with_feedback"),
                          SpeechWithFeedback.Goal(say="Shall we start the tour?"), server_timeout=30.0,
                          result_timeout=60.0)
    assert question.wait() is CallState.SUCCEEDED and question.result.success, question.error
    assert wait_for(lambda: any(t > asked and r > 5 * floor for t, r in probe.audio_rms), 60.0), \
        (floor, probe.audio_rms[-10:], visitor_lines(out))
    assert [line["text"] for line in visitor_lines(out)] == ["Hello robot, good morning", "Yes please"]


def test_02_joint_command_reaches_target_in_expected_time(bridge):
    _, _, probe, _ = bridge
    start = probe.angle("HeadYaw")
    speed = 0.1
    expected = abs(0.5 - start) / (speed * JOINTS["HeadYaw"].max_velocity)
    t0 = time.monotonic()
    probe.joint_pub.publish(JointAnglesWithSpeed(joint_names=["HeadYaw"], joint_angles=[0.5], speed=speed))
    assert wait_for(lambda: abs(probe.angle("HeadYaw") - 0.5) < 1e-3, expected + 3.0)
    took = time.monotonic() - t0
    assert expected * 0.8 < took < expected + 1.0, (expected, took)
    probe.joint_pub.publish(JointAnglesWithSpeed(joint_names=["HeadYaw"], joint_angles=[0.0], speed=1.0))
    assert wait_for(lambda: abs(probe.angle("HeadYaw")) < 1e-3, 3.0)


def test_03_unsafe_commands_are_clamped_or_rejected(bridge):
    proc, _, probe, _ = bridge
    probe.joint_pub.publish(JointAnglesWithSpeed(joint_names=["HeadYaw", "Tail"], joint_angles=[0.2, 0.1], speed=1.0))
    probe.joint_pub.publish(JointAnglesWithSpeed(joint_names=["HeadPitch"], joint_angles=[math.nan], speed=1.0))
    probe.joint_pub.publish(JointAnglesWithSpeed(joint_names=["HeadPitch"], joint_angles=[5.0], speed=1.0))
    assert wait_for(lambda: "unknown joint name 'Tail'" in proc.output(), 5.0)
    assert wait_for(lambda: "joint 'HeadPitch': angle nan is not a number" in proc.output(), 5.0)
    assert wait_for(lambda: abs(probe.angle("HeadPitch") - JOINTS["HeadPitch"].upper) < 1e-3, 5.0)
    assert "clamped to the joint limits: HeadPitch 5.0000 -> 0.6370" in proc.output()
    assert abs(probe.angle("HeadYaw")) < 1e-3   # the command with the unknown joint moved nothing
    probe.joint_pub.publish(JointAnglesWithSpeed(joint_names=["HeadPitch"], joint_angles=[0.0], speed=1.0))
    assert proc.alive()


def test_04_trajectory_takes_its_keyframe_times(bridge):
    _, harness, probe, _ = bridge
    history = []
    sub = probe.node.create_subscription(
        JointState, "/joint_states",
        lambda m: history.append((stamp_seconds(m.header.stamp),
                                  m.position[list(m.name).index("RElbowRoll")])), 100)
    time.sleep(0.3)
    msg = JointAnglesTrajectory(joint_names=["RElbowRoll"], joint_angles=[1.2, 0.3], times=[1.0, 2.0],
                                use_bezier=True)
    t0 = time.time()
    probe.traj_pub.publish(msg)
    assert wait_for(lambda: history and history[-1][0] > t0 + 2.6, 6.0)
    probe.node.destroy_subscription(sub)
    samples = [(t - t0, a) for t, a in history if t >= t0]
    peak_t, peak = max(samples, key=lambda s: s[1])
    # a host that stalls the simulator's threads for a while near the keyframe leaves no sample at the top
    near = [t for t, _ in samples if 0.8 < t < 1.4]
    stalled = len(near) < 2 or max(b - a for a, b in zip(near, near[1:])) > 0.06
    assert peak == pytest.approx(1.2, abs=0.1 if stalled else 0.03) and 0.85 < peak_t < 1.3, (peak_t, peak, near)
    assert peak < 1.23, peak
    # the last keyframe: not there before 1.85 s, there in every sample from 2.3 s on (samples may be missing
    # while a loaded host stalls the simulator, so no single sample has to exist)
    assert not [t for t, a in samples if peak_t < t < 1.85 and abs(a - 0.3) < 1e-3], samples
    late = [(round(t, 3), round(a, 4)) for t, a in samples if t >= 2.3]
    assert late and all(abs(a - 0.3) < 1e-3 for _, a in late), late


def test_05_visitor_in_camera_moves_when_head_turns(bridge):
    _, _, probe, _ = bridge

    def orange_centroid():
        img = np.frombuffer(bytes(probe.image.data), np.uint8).reshape(probe.image.height, probe.image.width, 3)
        r, g, b = (img[..., i].astype(int) for i in range(3))
        mask = (r > 150) & (g > 60) & (g < 150) & (b < 100) & (r - g > 50)   # the astronaut's orange suit
        return mask.sum(), np.nonzero(mask)[1].mean() if mask.any() else None

    count, centre = orange_centroid()
    assert count > 200 and abs(centre - 160) < 40, (count, centre)
    probe.joint_pub.publish(JointAnglesWithSpeed(joint_names=["HeadYaw"], joint_angles=[0.35], speed=1.0))
    assert wait_for(lambda: abs(probe.angle("HeadYaw") - 0.35) < 1e-3, 3.0), bridge[0].output()[-3000:]
    time.sleep(0.4)  # a frame rendered after the head stopped
    count2, centre2 = orange_centroid()
    assert centre2 is not None and centre2 > centre + 60, (centre, centre2)
    probe.joint_pub.publish(JointAnglesWithSpeed(joint_names=["HeadYaw"], joint_angles=[0.0], speed=1.0))


def test_06_cmd_vel_moves_odometry_and_a_wall_stops_it(bridge):
    _, _, probe, _ = bridge
    x0 = probe.odom.pose.pose.position.x
    end = time.monotonic() + 6.0
    while time.monotonic() < end:   # reverse toward the west wall, 1.35 m behind
        probe.cmd_pub.publish(Twist(linear=type(Twist().linear)(x=-0.3)))
        time.sleep(0.1)
    moved = x0 - probe.odom.pose.pose.position.x
    assert 0.85 < moved < 1.2, moved            # stopped by the wall, not at 6 s x 0.3 m/s
    assert len(probe.imu) > 20 and min(m.linear_acceleration.x for m in probe.imu) < -0.3   # the base IMU felt it
    assert 0.35 < probe.pose.pose.pose.position.x < 0.5
    time.sleep(1.0)                             # the cmd_vel watchdog stops the base
    still = probe.odom.pose.pose.position.x
    time.sleep(0.5)
    assert abs(probe.odom.pose.pose.position.x - still) < 1e-3


def test_07_led_action(bridge):
    _, harness, probe, _ = bridge
    client = DecActionClient(probe.node, RunLed, "/naoqi_driver/run_led")
    goal = RunLed.Goal(target="FaceLeds", mode=RunLed.Goal.MODE_RGB_FADE, color=ColorRGBA(r=1.0, g=0.0, b=0.0),
                       duration=0.3)
    call = ActionCall(client, goal, server_timeout=10.0, result_timeout=20.0)
    assert call.wait() is CallState.SUCCEEDED
    assert wait_for(lambda: any(kv.key == "FaceLedRight1" and kv.value == "1.000 0.000 0.000"
                                for kv in probe.leds.values), 3.0)
    bad = ActionCall(client, RunLed.Goal(target="Nose", mode=RunLed.Goal.MODE_ON), server_timeout=10.0,
                     result_timeout=20.0)
    assert bad.wait() is CallState.FAILED and "unknown LED or group 'Nose'" in bad.error
    # a list of LEDs as one fire-and-forget fade message (the eye cascade's steps)
    fades = probe.node.create_publisher(FadeRGB, "/naoqi_driver/fade_rgb", 10)
    fade = FadeRGB(led_name="FaceLedRight0,FaceLedLeft0", color=ColorRGBA(r=0.0, g=1.0, b=0.0))
    fade.fade_duration.nanosec = 100_000_000

    def green() -> set:
        return {kv.key for kv in probe.leds.values if kv.value == "0.000 1.000 0.000"}

    assert wait_for(lambda: fades.get_subscription_count() > 0, 10.0)
    fades.publish(fade)
    assert wait_for(lambda: green() == {"FaceLedRight0", "FaceLedLeft0"}, 10.0), green()


def test_08_audio_file_stream_and_speech(bridge):
    _, _, probe, out = bridge
    tone = (np.sin(np.arange(8000) * 2 * np.pi * 440 / 16000) * 0.3).astype(np.float32)   # 0.5 s at 16 kHz
    load = ServiceCall(probe.node.create_client(LoadAudioFile, "/naoqi_driver/load_audio_file"),
                       LoadAudioFile.Request(audio_data=list(wav_bytes(tone, 16000))), server_timeout=10.0,
                       response_timeout=20.0)
    assert load.wait() is CallState.SUCCEEDED and load.response.success, load.response
    play_client = DecActionClient(probe.node, PlayAudio, "/naoqi_driver/play_audio")
    t0 = time.monotonic()
    play = ActionCall(play_client, PlayAudio.Goal(file_id=load.response.file_id, volume=1.0), server_timeout=10.0,
                      result_timeout=20.0)
    assert play.wait() is CallState.SUCCEEDED
    assert play.result.status == "completed" and abs(play.result.played_secs - 0.5) < 0.05
    assert time.monotonic() - t0 >= 0.45
    missing = ActionCall(play_client, PlayAudio.Goal(file_id="nope", volume=1.0), server_timeout=10.0,
                         result_timeout=20.0)
    assert missing.wait() is CallState.FAILED and missing.result.status == "failed"
    pcm = (np.sin(np.arange(9600) * 2 * np.pi / 48) * 5000).astype(np.int16)   # 4800 stereo frames
    send = ServiceCall(probe.node.create_client(SendAudioBuffer, "/naoqi_driver/send_audio_buffer"),
                       SendAudioBuffer.Request(audio_data=pcm.tolist()), server_timeout=10.0, response_timeout=20.0)
    assert send.wait() is CallState.SUCCEEDED and send.response.success, send.response
    odd = ServiceCall(probe.node.create_client(SendAudioBuffer, "/naoqi_driver/send_audio_buffer"),
                      SendAudioBuffer.Request(audio_data=[1, 2, 3]), server_timeout=10.0, response_timeout=20.0)
    assert odd.wait() is CallState.SUCCEEDED and not odd.response.success and "stereo" in odd.response.message
    words = []
    speech = ActionCall(DecActionClient(probe.node, SpeechWithFeedback, "/naoqi_driver/speech_with_feedback"),
                        SpeechWithFeedback.Goal(say="Would you like \\mrk=1\\ a tour?"), server_timeout=10.0,
                        result_timeout=20.0, on_feedback=lambda fb: words.append((fb.current_word, fb.bookmark))
                        if fb.current_word else None)
    assert speech.wait() is CallState.SUCCEEDED and speech.result.success
    # word progress: every word in order, the bookmark from the word after it
    assert words == [("Would", ""), ("you", ""), ("like", ""), ("a", "1"), ("tour?", "1")], words
    files = sorted((out / "robot_audio").glob("*.wav"))
    assert any("audio_1" in f.name for f in files) and any("speech" in f.name for f in files), files
