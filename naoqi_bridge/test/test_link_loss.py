"""The robot link is cut while the bridge runs (naoqi backend, pepper_sim's fake NAOqi in its own process,
paused with SIGSTOP as a network cut leaves it: the socket open, nothing answering): the bridge notices,
refuses every command with the reason while the link is down (a joint command, an LED goal, a speech goal,
/speech, cmd_vel) instead of queueing it, reconnects when the link returns, its streams resume, nothing sent
during the cut is executed afterwards, and new commands work again."""
import signal
import time

import pytest
from geometry_msgs.msg import Twist, Vector3
from sensor_msgs.msg import Image, JointState
from std_msgs.msg import ColorRGBA, String

from dec_common.calls import ActionCall, CallState, DecActionClient, ServiceCall
from dec_common.qos import SENSOR_QOS
from dec_common.testing import wait_for
from naoqi_bridge_msgs.action import RunLed, SpeechWithFeedback
from naoqi_bridge_msgs.msg import AudioBuffer, JointAnglesWithSpeed
from naoqi_bridge_msgs.srv import SendAudioBuffer
from pepper_sim.fake_naoqi import FakeClient

pytestmark = pytest.mark.process


@pytest.fixture(autouse=True)
def isolated_ros_domain(monkeypatch):
    import os
    monkeypatch.setenv("ROS_DOMAIN_ID", str(10 + (int(os.environ.get("ROS_DOMAIN_ID", "42")) + 67) % 90))


def test_commands_fail_fast_while_the_link_is_cut_and_streams_resume_after(bridge_on_fake_naoqi):
    fake, bridge, harness = bridge_on_fake_naoqi.fake, bridge_on_fake_naoqi.bridge, bridge_on_fake_naoqi.harness
    node = harness.make_node("link_probe")
    got = {"joints": 0, "audio": 0, "image": 0}

    def count(key):
        return lambda _msg: got.__setitem__(key, got[key] + 1)
    node.create_subscription(JointState, "/joint_states", count("joints"), 10)
    node.create_subscription(AudioBuffer, "/naoqi_driver/audio", count("audio"), 10)
    node.create_subscription(Image, "/naoqi_driver/camera/front/image_raw", count("image"), SENSOR_QOS)
    joints = node.create_publisher(JointAnglesWithSpeed, "/joint_angles", 10)
    speech = node.create_publisher(String, "/speech", 10)
    cmd = node.create_publisher(Twist, "/cmd_vel", 10)
    leds = DecActionClient(node, RunLed, "/naoqi_driver/run_led")
    talk = DecActionClient(node, SpeechWithFeedback, "/naoqi_driver/speech_with_feedback")
    speakers = node.create_client(SendAudioBuffer, "/naoqi_driver/send_audio_buffer")
    lifecycle = bridge_on_fake_naoqi.activate(node)
    assert wait_for(lambda: all(got[k] > 2 for k in got), 20.0), (got, bridge.output()[-2000:])

    fake.process.signal(signal.SIGSTOP)   # the link is cut
    assert wait_for(lambda: "link is silent" in bridge.output(), 15.0), bridge.output()[-2000:]

    # every kind of command is refused with its reason while the link is down
    joints.publish(JointAnglesWithSpeed(joint_names=["HeadYaw"], joint_angles=[0.66], speed=0.3))
    assert wait_for(lambda: "joint command refused" in bridge.output(), 10.0), bridge.output()[-2000:]
    speech.publish(String(data="spoken into a cut link"))
    assert wait_for(lambda: "speech refused" in bridge.output(), 10.0), bridge.output()[-2000:]
    cmd.publish(Twist(linear=Vector3(x=0.15)))
    assert wait_for(lambda: "base velocity refused" in bridge.output(), 10.0), bridge.output()[-2000:]
    led = ActionCall(leds, RunLed.Goal(target="FaceLeds", mode=RunLed.Goal.MODE_RGB,
                                       color=ColorRGBA(r=1.0, g=0.0, b=0.0)),
                     server_timeout=10.0, result_timeout=10.0)
    said = ActionCall(talk, SpeechWithFeedback.Goal(say="Hello through a cut link"),
                      server_timeout=10.0, result_timeout=10.0)
    # both end while the link is still cut (a queued goal would wait for the link and time out)
    assert led.wait() is CallState.FAILED and "refused" in led.error, (led.state, led.error)
    assert said.wait() is CallState.FAILED, (said.state, said.error)
    # text_to_speech's audio path: the buffer is refused with the reason (its goal then fails)
    send = ServiceCall(speakers, SendAudioBuffer.Request(audio_data=[0] * 2000), server_timeout=10.0,
                       response_timeout=10.0)
    assert send.wait() is CallState.SUCCEEDED and not send.response.success
    assert "audio refused" in send.response.message, send.response.message

    fake.process.signal(signal.SIGCONT)   # the link returns
    assert wait_for(lambda: bridge.output().count("connected to NAOqi at") >= 2, 30.0), \
        bridge.output()[-3000:]
    got.update(joints=0, audio=0, image=0)
    assert wait_for(lambda: all(got[k] > 2 for k in got), 20.0), (got, bridge.output()[-2000:])

    calls = FakeClient(fake.port)
    try:
        time.sleep(1.0)   # anything stale would have arrived by now
        assert not [c for c in calls.calls("setAngles") if c[3][1] == [pytest.approx(0.66)]]
        assert not [c for c in calls.calls("say") if "cut link" in c[3][0]]
        assert not [c for c in calls.calls("move") if c[3][0] > 0.0]
        assert not calls.calls("fadeRGB") and not calls.calls("sendRemoteBufferToOutput")
        # the tour goes on: new commands reach the robot
        command = JointAnglesWithSpeed(joint_names=["HeadYaw"], joint_angles=[-0.3], speed=0.3)
        assert wait_for(lambda: (joints.publish(command), calls.calls("setAngles"))[1], 15.0, period=0.5)
        led = ActionCall(leds, RunLed.Goal(target="FaceLeds", mode=RunLed.Goal.MODE_RGB,
                                           color=ColorRGBA(r=0.0, g=1.0, b=0.0)),
                         server_timeout=10.0, result_timeout=10.0)
        assert led.wait() is CallState.SUCCEEDED, led.error
        assert calls.calls("fadeRGB")[-1][3][:4] == ["FaceLeds", 0.0, 1.0, 0.0]
    finally:
        calls.close()
    assert lifecycle.change_state("deactivate") and lifecycle.change_state("cleanup")
    assert bridge.alive()
