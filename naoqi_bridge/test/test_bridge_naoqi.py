"""The naoqi backend against a fake Pepper over the real qi protocol: ROS commands become the right NAOqi
calls, NAOqi state comes back as ROS messages, and a robot that disappears and returns is survived."""
import time

import numpy as np
import pytest
from diagnostic_msgs.msg import KeyValue
from geometry_msgs.msg import Twist, Vector3
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image, Imu, JointState, LaserScan, Range
from std_msgs.msg import ColorRGBA, String

from dec_common.calls import ActionCall, CallState, DecActionClient, ServiceCall
from dec_common.qos import SENSOR_QOS
from dec_common.testing import wait_for
from naoqi_bridge_msgs.action import RunLed
from naoqi_bridge_msgs.msg import AudioBuffer, JointAnglesTrajectory, JointAnglesWithSpeed
from naoqi_bridge_msgs.srv import SendAudioBuffer
from pepper_sim.fake_naoqi import FakeClient

pytestmark = pytest.mark.process


@pytest.fixture(scope="module")
def module_domain():
    import os
    return 10 + (int(os.environ.get("ROS_DOMAIN_ID", "42")) + 61) % 90


@pytest.fixture(autouse=True)
def isolated_ros_domain(monkeypatch, module_domain):
    monkeypatch.setenv("ROS_DOMAIN_ID", str(module_domain))


def test_naoqi_backend_against_fake_naoqi(bridge_on_fake_naoqi):
    fake, bridge, harness = bridge_on_fake_naoqi.fake, bridge_on_fake_naoqi.bridge, bridge_on_fake_naoqi.harness
    port = fake.port
    node = harness.make_node("naoqi_probe")
    got = {"joints": None, "odom": None, "audio": 0, "image": None}
    node.create_subscription(JointState, "/joint_states", lambda m: got.__setitem__("joints", m), 10)
    node.create_subscription(Odometry, "/naoqi_driver/odom", lambda m: got.__setitem__("odom", m), 10)
    node.create_subscription(AudioBuffer, "/naoqi_driver/audio",
                             lambda m: got.__setitem__("audio", got["audio"] + 1), 10)
    node.create_subscription(Image, "/naoqi_driver/camera/front/image_raw",
                             lambda m: got.__setitem__("image", m), SENSOR_QOS)
    for kind, topic, key in ((LaserScan, "/naoqi_driver/laser", "laser"),
                             (Imu, "/naoqi_driver/imu/torso", "imu"),
                             (Range, "/naoqi_driver/sonar/front", "sonar")):
        node.create_subscription(kind, topic, lambda m, k=key: got.__setitem__(k, m), SENSOR_QOS)
    contacts = []
    node.create_subscription(KeyValue, "/naoqi_driver/contacts", contacts.append, 10)
    joints = node.create_publisher(JointAnglesWithSpeed, "/joint_angles", 10)
    traj = node.create_publisher(JointAnglesTrajectory, "/joint_angles_trajectory", 10)
    cmd = node.create_publisher(Twist, "/cmd_vel", 10)
    speech = node.create_publisher(String, "/speech", 10)
    lifecycle = bridge_on_fake_naoqi.activate(node)
    assert wait_for(lambda: "connected to NAOqi" in bridge.output(), 15.0), bridge.output()
    calls = FakeClient(port)

    # NAOqi state comes back as ROS messages
    assert wait_for(lambda: got["joints"] is not None and got["odom"] is not None, 10.0), bridge.output()
    assert "HeadYaw" in got["joints"].name and len(got["joints"].name) == 20   # with the wheels
    # motor currents as effort: the joints draw current once activation has made them stiff
    assert wait_for(lambda: len(got["joints"].effort) == 20
                    and got["joints"].effort[list(got["joints"].name).index("HeadYaw")] > 0.0, 5.0)
    assert wait_for(lambda: got["audio"] >= 3, 10.0)
    assert wait_for(lambda: got["image"] is not None, 10.0) and got["image"].width == 640
    assert calls.calls("subscribe")[0][3] == ["PepperTourAudioClient"]
    # the robot's own sensors from ALMemory: one laser scan with blind sectors, IMU, sonar, contacts
    assert wait_for(lambda: all(got.get(k) is not None for k in ("laser", "imu", "sonar")), 10.0), \
        bridge.output()[-2000:]
    assert len(got["laser"].ranges) == 61 and got["laser"].header.frame_id == "base_footprint"
    assert got["imu"].linear_acceleration.z == pytest.approx(-9.81) and got["sonar"].range > 2.0
    bumper = "Device/SubDeviceList/Platform/Back/Bumper/Sensor/Value"
    calls.session.service("ALMemory").insertData(bumper, 1.0)
    assert wait_for(lambda: [(c.key, c.value) for c in contacts] == [("bumper_back", "pressed")], 5.0)
    calls.session.service("ALMemory").insertData(bumper, 0.0)
    assert wait_for(lambda: len(contacts) == 2 and contacts[1].value == "released", 5.0)

    # ROS commands arrive as the right NAOqi calls
    joints.publish(JointAnglesWithSpeed(joint_names=["HeadYaw"], joint_angles=[0.4], speed=0.2))
    assert wait_for(lambda: calls.calls("setAngles"), 5.0)
    name_list, angles, speed = calls.calls("setAngles")[-1][3]
    assert name_list == ["HeadYaw"] and angles[0] == pytest.approx(0.4) and speed == pytest.approx(0.2)
    joints.publish(JointAnglesWithSpeed(joint_names=["HeadYaw"], joint_angles=[0.1], speed=0.2, relative=1))
    assert wait_for(lambda: calls.calls("changeAngles"), 5.0)
    assert wait_for(lambda: abs(got["joints"].position[list(got["joints"].name).index("HeadYaw")] - 0.5)
                    < 1e-3, 5.0)
    traj.publish(JointAnglesTrajectory(joint_names=["RElbowRoll"], joint_angles=[1.0, 0.5],
                                       times=[1.0, 2.0], use_bezier=True))
    assert wait_for(lambda: calls.calls("angleInterpolationBezier"), 5.0)
    names, times, keys = calls.calls("angleInterpolationBezier")[-1][3]
    assert names == ["RElbowRoll"] and times == [[1.0, 2.0]] and [k[0] for k in keys[0]] == [1.0, 0.5]
    assert wait_for(lambda: abs(got["joints"].position[list(got["joints"].name).index("RElbowRoll")] - 0.5)
                    < 1e-3, 5.0)
    cmd.publish(Twist(linear=Vector3(x=0.2), angular=Vector3(z=0.1)))
    assert wait_for(lambda: calls.calls("move"), 5.0)
    assert calls.calls("move")[-1][3] == pytest.approx([0.2, 0.0, 0.1])
    assert wait_for(lambda: got["odom"].pose.pose.position.x > 0.02, 5.0)
    cmd.publish(Twist())
    speech.publish(String(data="Hello from ROS"))
    assert wait_for(lambda: calls.calls("say"), 5.0) and calls.calls("say")[-1][3] == ["Hello from ROS"]
    led = ActionCall(DecActionClient(node, RunLed, "/naoqi_driver/run_led"),
                     RunLed.Goal(target="FaceLeds", mode=RunLed.Goal.MODE_RGB_FADE,
                                 color=ColorRGBA(r=0.0, g=0.0, b=1.0), duration=0.2), server_timeout=10.0,
                     result_timeout=15.0)
    assert led.wait() is CallState.SUCCEEDED, (led.error, bridge.output()[-2000:])
    assert calls.calls("fadeRGB")[-1][3] == ["FaceLeds", 0.0, 0.0, 1.0, pytest.approx(0.2)]
    pcm = np.zeros(2 * 1000, dtype=np.int16)
    send = ServiceCall(node.create_client(SendAudioBuffer, "/naoqi_driver/send_audio_buffer"),
                       SendAudioBuffer.Request(audio_data=pcm.tolist()), server_timeout=10.0)
    assert send.wait() is CallState.SUCCEEDED and send.response.success
    assert calls.calls("sendRemoteBufferToOutput")[-1][3] == [1000, 4000, "string"]
    calls.close()

    # the robot goes away: the node stays up, reports, and reconnects when it is back
    fake.stop()
    assert wait_for(lambda: "lost the NAOqi connection" in bridge.output()
                    or "cannot connect to NAOqi" in bridge.output(), 15.0), bridge.output()
    joints.publish(JointAnglesWithSpeed(joint_names=["HeadYaw"], joint_angles=[0.2], speed=0.2))
    time.sleep(1.0)
    assert bridge.alive()
    fake.start()
    assert wait_for(lambda: bridge.output().count("connected to NAOqi at") >= 2, 20.0), bridge.output()
    calls = FakeClient(port)
    command = JointAnglesWithSpeed(joint_names=["HeadYaw"], joint_angles=[-0.3], speed=0.2)
    # republished until it arrives: the first one may come while the new session is being set up
    assert wait_for(lambda: (joints.publish(command), calls.calls("setAngles"))[1], 15.0, period=0.5), \
        bridge.output()[-2500:]
    assert calls.calls("setAngles")[-1][3][1][0] == pytest.approx(-0.3)
    assert wait_for(lambda: got["audio"] > 0 and calls.calls("subscribe"), 5.0)   # microphones again
    calls.close()
    assert lifecycle.change_state("deactivate") and lifecycle.change_state("cleanup")
    assert bridge.alive()
