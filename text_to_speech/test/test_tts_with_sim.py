"""text_to_speech speaking through the simulated Pepper: the file method (load_audio_file + play_audio) and
the stream method (send_audio_buffer) both reach the bridge's speakers; `dec action send_goal` returns when
the speech is done; what the robot played is intelligible."""
import subprocess
import sys
import time

import pytest

from dec_common.audio import read_wav
from dec_common.calls import ActionCall, CallState, DecActionClient
from dec_common.speech_recognition import transcribe, word_error_rate
from dec_common.testing import NodeProcess, RosHarness, bring_up, ros_env
from dec_interfaces.action import TTS

pytestmark = pytest.mark.process
WELCOME = "Welcome to the Digital Experience Center."


def heard(path):
    samples, rate = read_wav(path.read_bytes())
    return transcribe(samples[:, 0], rate), len(samples) / rate


def test_both_pepper_playback_methods_reach_the_simulated_robot(tmp_path):
    bridge_args = ["-p", "camera_fps:=0.0", "-p", "laser_rate:=0.0", "-p", f"output_dir:={tmp_path}"]
    robot_audio = tmp_path / "robot_audio"
    with NodeProcess.module("naoqi_bridge.naoqi_bridge_node", ros_args=bridge_args) as bridge, \
            RosHarness() as harness:
        node = harness.make_node("tts_sim_probe")
        bring_up(node, "/naoqi_bridge")

        # file: each sentence loaded on the robot and played
        with NodeProcess.module("text_to_speech.text_to_speech_node",
                                ros_args=["-p", "engine:=espeak_pepper", "-p", "playback_method:=file"]):
            bring_up(node, "/text_to_speech")
            client = DecActionClient(node, TTS, "/text_to_speech")
            t0 = time.monotonic()
            call = ActionCall(client, TTS.Goal(text=WELCOME + " Please follow me."), server_timeout=10.0)
            assert call.wait() is CallState.SUCCEEDED and call.result.success, call.error
            elapsed = time.monotonic() - t0
        played = sorted(robot_audio.glob("*_audio_*.wav"))
        assert len(played) == 2, sorted(robot_audio.iterdir())
        text, first = heard(played[0])
        assert word_error_rate(WELCOME, text) <= 0.2, text
        assert elapsed > first + heard(played[1])[1]          # the goal lasted as long as the robot played

        # stream, through the CLI: returns when the last streamed sample has played
        with NodeProcess.module("text_to_speech.text_to_speech_node",
                                ros_args=["-p", "engine:=espeak_pepper", "-p", "playback_method:=stream"]):
            bring_up(node, "/text_to_speech")
            t0 = time.monotonic()
            cli = subprocess.run([sys.executable, "-m", "dec_launch.cli", "action", "send_goal", "/text_to_speech",
                                  "dec_interfaces/action/TTS", f"{{text: '{WELCOME}'}}"],
                                 capture_output=True, text=True, timeout=60, env=ros_env())
            elapsed = time.monotonic() - t0
            assert cli.returncode == 0, cli.stdout + cli.stderr
            assert "success: true" in cli.stdout and "interrupted: false" in cli.stdout, cli.stdout
        bridge.stop()       # the bridge writes the streamed burst when it stops
    streamed = sorted(robot_audio.glob("*_stream.wav"))
    assert len(streamed) == 1, sorted(robot_audio.iterdir())
    text, duration = heard(streamed[0])
    assert word_error_rate(WELCOME, text) <= 0.2, text
    assert duration > 2.0 and elapsed > duration
