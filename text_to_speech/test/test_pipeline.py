"""The sentence pipeline and the sinks without ROS: synthesis overlaps playback, the utterance lasts as
long as its audio, stops drop the rest, engine failures fail only the utterance, queue order, stream volume."""
import threading
import time

import numpy as np
import pytest

from dec_common.audio import read_wav
from text_to_speech.engine import EngineError, SpeechEngine
from text_to_speech.pepper_sinks import PEPPER_RATE, PepperStreamSink
from text_to_speech.pipeline import Hooks, RobotSpeech, SpeechQueue, SynthesisWorker, Utterance, speak
from text_to_speech.sinks import WavSink

RATE = 16000


class ToneEngine(SpeechEngine):
    """0.1 s of tone per word, taking ``delay`` s to 'synthesise'; fails on the word 'explode'."""
    name = "tone"
    sample_rate = RATE

    def __init__(self, delay=0.05):
        self.delay = delay
        self.calls = []

    def synthesize(self, text, language=""):
        self.calls.append((time.monotonic(), text, language))
        time.sleep(self.delay)
        if "explode" in text:
            raise EngineError("the engine exploded")
        n = int(0.1 * RATE) * len(text.split())
        return (0.3 * np.sin(np.arange(n) * 2 * np.pi * 440 / RATE)).astype(np.float32)


def run(text, engine=None, sink=None, stop_after=None, reason="cancelled"):
    engine = engine or ToneEngine()
    sink = sink or WavSink(None)
    events = []
    hooks = Hooks(playback_started=lambda u: events.append(("start", time.monotonic())),
                  playback_ended=lambda u: events.append(("end", time.monotonic())),
                  sentence_started=lambda u: events.append(("sentence", u.sentence_index)))
    utt = Utterance(text)
    if stop_after is not None:
        threading.Timer(stop_after, lambda: utt.stop(reason)).start()
    speak(utt, engine, sink, hooks)
    return utt, events, engine


def test_an_utterance_lasts_as_long_as_its_audio_and_synthesis_overlaps_playback(tmp_path):
    sink = WavSink(tmp_path)
    text = "One two three four five. Six seven eight nine ten. Eleven twelve thirteen fourteen fifteen."
    utt, events, engine = run(text, sink=sink)
    assert utt.success and not utt.interrupted and utt.sentence_count == 3
    assert utt.audio_end - utt.first_audio == pytest.approx(1.5, abs=0.08)        # 15 words x 0.1 s
    # sentence 2 was synthesised while sentence 1 played
    assert engine.calls[1][0] < utt.spans[0][1]
    gaps = [b[0] - a[1] for a, b in zip(utt.spans, utt.spans[1:])]
    assert max(gaps) < 0.03
    assert [e for e in events if e[0] != "sentence"][0][0] == "start" and events[-1][0] == "end"
    samples, rate = read_wav(sink.last_file.read_bytes())
    assert rate == RATE and len(samples) / rate == pytest.approx(1.5, abs=0.05)


def test_a_stop_drops_the_remaining_sentences_and_reports_interrupted():
    utt, events, engine = run("One two three four five. Six seven. Eight nine.", stop_after=0.25)
    assert utt.interrupted and not utt.success and "cancelled" in utt.message
    assert utt.audio_end - utt.first_audio < 0.4
    assert len(utt.spans) == 1 and utt.sentence_index == 0        # the later sentences never played
    utt, _, _ = run("One two three four five. Six seven.", stop_after=0.25, reason="barge-in")
    assert utt.interrupted and utt.success       # barge-in is a normal end of the speech


def test_an_engine_failure_fails_the_utterance_with_its_message():
    utt, events, _ = run("Hello there. Now explode. Never said.")
    assert not utt.success and utt.message == "sentence 2: the engine exploded"
    assert ("end", ) == tuple(e[0] for e in events[-1:])          # playback still properly ended


def test_utterances_share_one_synthesis_thread_and_a_stuck_engine_delays_no_other():
    worker = SynthesisWorker()
    for text in ("One two. Three.", "Four five.", "Six. Seven eight."):
        utt = Utterance(text)
        speak(utt, ToneEngine(delay=0.01), WavSink(None), Hooks(), worker=worker)
        assert utt.success, utt.message
    assert worker.threads_started == 1          # a thread per utterance fragmented the node's memory

    release = threading.Event()
    stuck = worker.submit(lambda: release.wait(5.0))        # an engine call that does not return
    t0 = time.monotonic()
    utt = Utterance("Nine ten.")
    speak(utt, ToneEngine(delay=0.01), WavSink(None), Hooks(), worker=worker)
    assert utt.success and time.monotonic() - t0 < 2.0 and worker.threads_started == 2
    release.set()
    assert stuck.wait(2.0)
    worker.close()


def test_nothing_to_say_succeeds_at_once():
    utt, events, engine = run("  ...  ")
    assert utt.success and events == [] and engine.calls == []


def test_robot_speech_waits_the_estimated_duration():
    said = []
    t0 = time.monotonic()
    utt, events, _ = run("Hello. Goodbye now.", engine=RobotSpeech(said.append, chars_per_second=20, padding=0.1))
    assert said == ["Hello.", "Goodbye now."]
    assert time.monotonic() - t0 == pytest.approx(18 / 20 + 0.2, abs=0.1)
    assert utt.success


def test_the_queue_speaks_in_order_and_drops_queued_topic_text():
    spoken = []
    gate = threading.Event()

    def fake_run(u):
        gate.wait(2.0)
        spoken.append(u.text)
        u.success = True
        u.done.set()

    q = SpeechQueue(fake_run)
    items = [Utterance("a"), Utterance("b", source="topic"), Utterance("c", source="action"),
             Utterance("d", source="topic")]
    for u in items:
        q.submit(u)
    time.sleep(0.1)
    assert q.drop_queued("topic", "pre-empted") == 2          # b and d; a is already speaking
    gate.set()
    assert items[2].done.wait(2.0)
    assert spoken == ["a", "c"] and items[1].interrupted and "pre-empted" in items[3].message
    late = Utterance("e")
    q.close()
    q.submit(late)
    assert late.done.is_set() and not late.success


def test_stream_sink_resamples_scales_clips_and_chunks():
    sent = []
    sink = PepperStreamSink(sent.append, volume=2.0, chunk_frames=4800, lead=10.0)
    samples = np.full(RATE // 2, 0.3, np.float32)
    samples[:100] = 0.9                                      # x2 clips at full scale
    assert sink.play(samples, RATE, lambda: False)
    frames = np.concatenate(sent).reshape(-1, 2)
    assert all(len(c) <= 2 * 4800 for c in sent)
    assert len(frames) == pytest.approx(PEPPER_RATE // 2, abs=4)
    assert frames[:, 0].max() == 32767 and np.array_equal(frames[:, 0], frames[:, 1])
    assert abs(np.median(frames[1000:, 0]) - 0.6 * 32767) < 200
