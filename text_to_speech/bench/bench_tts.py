"""Benchmark: text_to_speech timing with espeak-ng (WAV sink, paced like a sound card): time to first audio
for a 20-word sentence and a 5-sentence paragraph (from sending the goal), gaps between sentences, delay
from the last sample to the action's result, and silence after barge-in; Kokoro's first audio for reference."""
import json
import os
import statistics
import sys
import tempfile
import time

from rclpy.parameter import Parameter
from std_msgs.msg import Bool

from dec_common.calls import ActionCall, CallState, DecActionClient
from dec_common.testing import RosHarness, wait_for
from dec_interfaces.action import TTS
from text_to_speech import text_to_speech_node
from text_to_speech.text_to_speech_node import TextToSpeechNode

SENTENCE_20 = ("Welcome to the Digital Experience Center, where we show how African engineers build the "
               "technology that serves people every single day.")
PARAGRAPH = ("This is the mobile money exhibit. It shows how people send money with a simple phone. "
             "The system started in Kenya in two thousand and seven. Today millions of people use it. "
             "Let us walk to the next exhibit together.")
REPEATS = 3


def measure(engine: str, out: str, **params):
    text_to_speech_node.sound_card_available = lambda: False     # time against the paced WAV sink
    with RosHarness() as harness:
        overrides = [Parameter("engine", value=engine), Parameter("output_dir", value=out),
                     Parameter("mute_microphone", value=False)] + [Parameter(k, value=v) for k, v in params.items()]
        node = harness.add_node(TextToSpeechNode(context=harness.context, parameter_overrides=overrides))
        probe = harness.make_node("tts_bench")
        voice = probe.create_publisher(Bool, "/speech_event/voice_activity", 10)
        node.trigger_configure()
        node.trigger_activate()
        client = DecActionClient(probe, TTS, "/text_to_speech")
        wait_for(lambda: client.server_is_ready() and voice.get_subscription_count() > 0, 10.0)
        results = {"first_20": [], "first_paragraph": [], "gaps": [], "completion": [], "barge_in": []}
        for _ in range(REPEATS):
            for key, text in (("first_20", SENTENCE_20), ("first_paragraph", PARAGRAPH)):
                t0 = time.monotonic()
                call = ActionCall(client, TTS.Goal(text=text), server_timeout=10.0)
                state = call.wait(period=0.001)
                done = time.monotonic()
                utt = node.last_utterance
                if state is not CallState.SUCCEEDED:
                    raise RuntimeError(f"{engine}: {call.error}")
                results[key].append(utt.first_audio - t0)
                results["completion"].append(done - utt.audio_end)
                results["gaps"] += [b[0] - a[1] for a, b in zip(utt.spans, utt.spans[1:])]
            call = ActionCall(client, TTS.Goal(text=PARAGRAPH), server_timeout=10.0)
            wait_for(lambda: call.poll() is CallState.PENDING and node.last_utterance is not None
                     and node.last_utterance.playing, 10.0, period=0.005)
            time.sleep(1.0)
            t_voice = time.monotonic()
            voice.publish(Bool(data=True))
            call.wait(period=0.001)
            results["barge_in"].append(node.last_utterance.audio_end - t_voice)
        node.trigger_deactivate()
        node.trigger_cleanup()
    return results


def main() -> None:
    with tempfile.TemporaryDirectory() as out:
        r = measure("espeak_local", out)
        k = measure("kokoro_local", out, voice="jf_alpha", kokoro_cache_dir=os.path.join(out, "kokoro"))
    worst = {key: max(v) * 1000.0 for key, v in r.items()}
    for key, v in r.items():
        print(f"espeak {key}: median {statistics.median(v) * 1000:.0f} ms, worst {max(v) * 1000:.0f} ms",
              file=sys.stderr)
    print(f"kokoro first audio (20 words): median {statistics.median(k['first_20']) * 1000:.0f} ms",
          file=sys.stderr)
    rows = [
        ("espeak: first audio, 20-word sentence (worst of 3)", worst["first_20"], "< 300"),
        ("espeak: first audio, 5-sentence paragraph (worst of 3)", worst["first_paragraph"], "< 300"),
        ("espeak: largest gap between sentences", worst["gaps"], "< 150"),
        ("espeak: action result after the last sample (worst)", worst["completion"], "< 200"),
        ("espeak: silence after barge-in (worst of 3)", worst["barge_in"], "< 300"),
    ]
    out = [{"name": n, "value": v, "unit": "ms", "target": t, "ok": bool(v < float(t.split()[1]))}
           for n, v, t in rows]
    out += [{"name": "kokoro int8: first audio, 20-word sentence (median)", "unit": "ms", "target": "-",
             "value": statistics.median(k["first_20"]) * 1000.0, "ok": True},
            {"name": "kokoro int8: largest gap between sentences", "unit": "ms", "target": "-",
             "value": max(k["gaps"]) * 1000.0, "ok": True}]
    print(json.dumps(out))


if __name__ == "__main__":
    main()
