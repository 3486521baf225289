"""The text_to_speech node in-process with espeak_local (WAV files, no sound card): the action blocks for
the audio, mute/unmute bracket playback and the speaking flag, barge-in and cancel interrupt, bad input is
refused, topic text queues in order, naoqi_ros hands text to /speech; a missing model fails configure."""
import time

from rclpy.lifecycle import TransitionCallbackReturn
from rclpy.parameter import Parameter
from std_msgs.msg import Bool, String
from std_srvs.srv import SetBool

from dec_common.audio import read_wav
from dec_common.calls import ActionCall, CallState, DecActionClient
from dec_common.qos import LATCHED_QOS
from dec_common.testing import RosHarness, wait_for
from dec_interfaces.action import TTS
from text_to_speech.text_to_speech_node import TextToSpeechNode

SENTENCE = "Welcome to the Digital Experience Center."


def make(harness, tmp_path, **params):
    overrides = [Parameter("engine", value="espeak_local"), Parameter("output_dir", value=str(tmp_path)),
                 Parameter("output_device", value=-1)] + [Parameter(k, value=v) for k, v in params.items()]
    node = harness.add_node(TextToSpeechNode(context=harness.context, parameter_overrides=overrides))
    return node


def test_action_blocks_for_the_audio_with_muting_and_speaking_flag(tmp_path, monkeypatch):
    monkeypatch.setattr("text_to_speech.text_to_speech_node.sound_card_available", lambda: False)
    with RosHarness() as harness:
        node = make(harness, tmp_path)
        probe = harness.make_node("tts_probe")
        log = []      # (time, what)
        probe.create_subscription(Bool, "/text_to_speech/speaking",
                                  lambda m: log.append((time.monotonic(), f"speaking {m.data}")), LATCHED_QOS)

        def set_enabled(request, response):
            log.append((time.monotonic(), f"mic {'on' if request.data else 'off'}"))
            response.success = True
            return response

        probe.create_service(SetBool, "/speech_event/set_enabled", set_enabled)
        voice = probe.create_publisher(Bool, "/speech_event/voice_activity", 10)
        text_pub = probe.create_publisher(String, "/text_to_speech/input", 10)
        assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS
        assert node.trigger_activate() == TransitionCallbackReturn.SUCCESS
        client = DecActionClient(probe, TTS, "/text_to_speech")
        assert wait_for(lambda: node.bridge_clients["mute"].service_is_ready(), 10.0)
        assert wait_for(lambda: voice.get_subscription_count() > 0 and text_pub.get_subscription_count() > 0, 10.0)

        # one goal: blocks for the audio, mute and unmute bracket it, a WAV of that length appears
        t0 = time.monotonic()
        call = ActionCall(client, TTS.Goal(text=SENTENCE + " It shows how technology serves people."),
                          server_timeout=10.0)
        assert call.wait() is CallState.SUCCEEDED and call.result.success and not call.result.interrupted
        elapsed = time.monotonic() - t0
        wavs = sorted(tmp_path.glob("tts_*.wav"))
        samples, rate = read_wav(wavs[-1].read_bytes())
        duration = len(samples) / rate
        assert duration > 2.5 and duration < elapsed < duration + 2.0
        assert call.feedback.sentence_count == 2 and call.feedback.status == "done"
        assert wait_for(lambda: [w for _, w in log][-1:] == ["mic on"], 3.0)
        order = [w for _, w in log if w != "speaking False" or log.index((_, w)) > 0]
        assert order[-4:] == ["mic off", "speaking True", "speaking False", "mic on"], log

        # empty text succeeds at once; too long is refused with a message
        assert ActionCall(client, TTS.Goal(text="   "), server_timeout=5.0).wait() is CallState.SUCCEEDED
        long_call = ActionCall(client, TTS.Goal(text="a" * 2001), server_timeout=5.0)
        assert long_call.wait() is CallState.FAILED and "max_text_length is 2000" in long_call.error

        # barge-in: the visitor speaks, the rest is dropped, success with interrupted
        call = ActionCall(client, TTS.Goal(text="One two three four five six. Seven eight nine ten. Eleven."),
                          server_timeout=10.0)
        assert wait_for(lambda: call.poll() is CallState.PENDING and call.feedback is not None
                        and call.feedback.status == "speaking", 10.0)
        time.sleep(0.5)
        voice.publish(Bool(data=True))
        t_barge = time.monotonic()
        assert call.wait() is CallState.SUCCEEDED and call.result.interrupted
        assert time.monotonic() - t_barge < 1.0 and "barge-in" in call.result.message

        # cancel stops playback and reports interrupted
        call = ActionCall(client, TTS.Goal(text="This sentence is long enough to be cancelled in the middle."),
                          server_timeout=10.0)
        assert wait_for(lambda: call.poll() is CallState.PENDING and call.feedback is not None
                        and call.feedback.status == "speaking", 10.0)
        call.cancel()
        assert call.wait() is CallState.CANCELED and call.result.interrupted

        # topic text queues in order; a goal waits behind it
        before = len(list(tmp_path.glob("tts_*.wav")))
        for word in ("First.", "Second.", "Third."):
            text_pub.publish(String(data=word))
        assert wait_for(lambda: len(list(tmp_path.glob("tts_*.wav"))) >= before + 3, 15.0)
        names = sorted(p.name for p in tmp_path.glob("tts_*.wav"))[-3:]
        assert [n.split("_", 2)[2] for n in names] == ["First_.wav", "Second_.wav", "Third_.wav"]
        node.trigger_deactivate()
        node.trigger_cleanup()


def test_naoqi_ros_engine_and_configure_errors(tmp_path):
    with RosHarness() as harness:
        node = harness.add_node(TextToSpeechNode(context=harness.context, parameter_overrides=[
            Parameter("engine", value="naoqi_ros"), Parameter("chars_per_second", value=40.0),
            Parameter("speech_padding_s", value=0.1)]))
        probe = harness.make_node("naoqi_probe")
        said = []
        probe.create_subscription(String, "/speech", lambda m: said.append(m.data), 10)
        assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS
        assert node.trigger_activate() == TransitionCallbackReturn.SUCCESS
        client = DecActionClient(probe, TTS, "/text_to_speech")
        t0 = time.monotonic()
        call = ActionCall(client, TTS.Goal(text="Hello visitor. Follow me please."), server_timeout=10.0)
        assert call.wait() is CallState.SUCCEEDED
        assert time.monotonic() - t0 >= (14 + 17) / 40 + 2 * 0.1     # the estimated durations of both sentences
        assert wait_for(lambda: said == ["Hello visitor.", "Follow me please."], 3.0), said
        node.trigger_deactivate()
        node.trigger_cleanup()

        bad = harness.add_node(TextToSpeechNode(context=harness.context, parameter_overrides=[
            Parameter("engine", value="kokoro_local"), Parameter("kokoro_model_path", value="/nonexistent.onnx")]))
        assert bad.trigger_configure() == TransitionCallbackReturn.FAILURE
        bad_key = harness.add_node(TextToSpeechNode(context=harness.context, parameter_overrides=[
            Parameter("engine", value="elevenlabs_pepper"), Parameter("elevenlabs_api_key_env", value="UNSET_X")]))
        assert bad_key.trigger_configure() == TransitionCallbackReturn.FAILURE
