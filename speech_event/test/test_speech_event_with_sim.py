"""speech_event listening to the simulated Pepper (naoqi_bridge, backend sim, as processes): a visitor
answers the robot and speech_recognition returns what they said; while recognition is off the robot's own
voice (heard through the simulated speaker echo) is not transcribed but voice activity is still published
(barge-in); unsupported languages are refused by name."""
import threading
import time

import pytest
from std_msgs.msg import Bool, String
from std_srvs.srv import SetBool

from dec_common.calls import ActionCall, CallState, DecActionClient, ServiceCall
from dec_common.speech_recognition import word_error_rate
from dec_common.testing import NodeProcess, RosHarness, bring_up, wait_for
from dec_interfaces.action import SpeechRecognition
from dec_interfaces.msg import TourEvent
from dec_interfaces.srv import SetLanguage

pytestmark = pytest.mark.process

ANSWER = "How does mobile money work?"
SCENARIO = f"""
description: speech_event test - one visitor in front of the robot answers when it offers a tour
scene: dec_exhibition_scene.yaml
robot_start: {{x: 1.5, y: 4.5, theta: 0.0}}
seed: 3
room_noise: 0.003
visitors:
  - id: ada
    photo: astronaut
    height: 1.65
    voice: en-gb+f2
    arrive_at: 0.0
    position: {{x: 2.8, y: 4.3}}
    view: front
    answers:
      - {{when: "tour", text: "{ANSWER}", delay: 0.5}}
    leave_at: never
"""


def call(node, srv_type, name, request):
    c = ServiceCall(node.create_client(srv_type, name), request, server_timeout=20.0, response_timeout=20.0)
    assert c.wait() is CallState.SUCCEEDED, c.error
    return c.response


def test_a_visitor_answers_the_robot_muting_and_barge_in(tmp_path):
    scenario = tmp_path / "speech_answer.yaml"
    scenario.write_text(SCENARIO)
    bridge_args = ["-p", "camera_fps:=0.0", "-p", "laser_rate:=0.0", "-p", f"output_dir:={tmp_path}",
                   "-p", f"scenario:={scenario}", "-p", "speaker_echo_gain:=0.3"]
    with NodeProcess.module("naoqi_bridge.naoqi_bridge_node", ros_args=bridge_args), \
            NodeProcess.module("speech_event.speech_event_node", ros_args=["-p", "verbose_mode:=true"]) as se, \
            RosHarness() as harness:
        node = harness.make_node("speech_event_probe")
        lock = threading.Lock()
        activity, texts = [], []
        node.create_subscription(Bool, "/speech_event/voice_activity",
                                 lambda m: (lock.acquire(), activity.append((time.monotonic(), m.data)),
                                            lock.release()), 10)
        node.create_subscription(String, "/speech_event/text", lambda m: texts.append(m.data), 10)
        events = node.create_publisher(TourEvent, "/behavior_controller/events", 10)
        robot_voice = node.create_publisher(String, "/speech", 10)
        bring_up(node, "/naoqi_bridge")
        bring_up(node, "/speech_event", timeout=90.0)

        refused = call(node, SetLanguage, "/speech_event/set_language", SetLanguage.Request(language="Kinyarwanda"))
        assert not refused.success and "Kinyarwanda is not supported" in refused.message
        assert call(node, SetLanguage, "/speech_event/set_language", SetLanguage.Request(language="English")).success

        # muted: the robot speaks, the microphones hear it (echo), voice activity goes on, nothing transcribed
        assert call(node, SetBool, "/speech_event/set_enabled", SetBool.Request(data=False)).success
        t_muted = time.monotonic()
        robot_voice.publish(String(data="Welcome to the Digital Experience Center. Please look around."))
        assert wait_for(lambda: any(t > t_muted and on for t, on in activity), 40.0), se.output()
        assert wait_for(lambda: any(t > t_muted and not on for t, on in activity[1:]) and not activity[-1][1],
                        40.0), se.output()
        time.sleep(1.0)
        assert texts == [], texts
        assert call(node, SetBool, "/speech_event/set_enabled", SetBool.Request(data=True)).success

        # the goal waits for the visitor, who answers the robot's offer of a tour
        statuses = []
        client = DecActionClient(node, SpeechRecognition, "/speech_recognition")
        goal = ActionCall(client, SpeechRecognition.Goal(wait=15.0), server_timeout=20.0, result_timeout=60.0,
                          on_feedback=lambda f: statuses.append(f.status))
        assert wait_for(lambda: goal.poll() is not CallState.WAITING_FOR_SERVER and "waiting" in statuses, 20.0)
        events.publish(TourEvent(level="info", source="test", event="robot_speech",
                                 message="Would you like a tour?"))
        assert goal.wait() is CallState.SUCCEEDED, goal.error + se.output()
        heard = goal.result.transcription
        assert word_error_rate(ANSWER, heard) < 0.1, heard
        assert goal.result.language == "en" and 0.0 < goal.result.confidence <= 1.0
        assert statuses[-2:] == ["speech", "transcribing"], statuses
        assert wait_for(lambda: texts, 10.0) and texts == [heard]
