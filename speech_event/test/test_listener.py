"""The listening pipeline without ROS: rates and channel maps end to end, goals (onset wait, mid-utterance
goals, dropped utterances), muting and barge-in, transcription off the audio thread, Whisper's word error."""
import threading
import time

import numpy as np
import pytest

from dec_common.audio import resample
from dec_common.speech_recognition import word_error_rate
from speech_event.listener import Callbacks, SpeechListener
from speech_event.vad import SileroVad, VadConfig

PEPPER_MAP = [3, 5, 0, 2]


class FakeRecognizer:
    """Records what it is asked to transcribe; answers with the utterance's length."""

    def __init__(self, delay=0.0):
        self.delay = delay
        self.heard = []
        self.threads = set()

    def transcribe(self, audio, language):
        self.threads.add(threading.current_thread().name)
        time.sleep(self.delay)
        self.heard.append(len(audio) / 16000)
        return f"utterance of {len(audio) / 16000:.1f} seconds", 0.9


class Events:
    def __init__(self):
        self.activity, self.texts, self.directions, self.probs = [], [], [], 0

    def callbacks(self):
        return Callbacks(voice_activity=self.activity.append,
                         vad_prob=lambda p: setattr(self, "probs", self.probs + 1),
                         direction=self.directions.append,
                         transcript=lambda i, t, c: self.texts.append(t))


@pytest.fixture(scope="module")
def vad():
    return SileroVad()


def make(vad, recognizer=None, **kwargs):
    events = Events()
    vad.reset()
    listener = SpeechListener(vad, recognizer or FakeRecognizer(), VadConfig(), events.callbacks(), **kwargs)
    return listener, events


def buffers(mono16k, rate, channels, chunk=4096, noise=0.002, seed=0):
    """Interleaved int16 buffers of a mono 16 kHz signal at ``rate`` on ``channels`` identical channels."""
    x = resample(mono16k, 16000, rate)
    x = x + np.random.default_rng(seed).normal(0, noise, len(x)).astype(np.float32)
    block = np.repeat(x[:, None], max(1, channels), axis=1)
    pcm = (np.clip(block, -1, 1) * 32767).astype(np.int16)
    for at in range(0, len(pcm), chunk):
        yield pcm[at:at + chunk].reshape(-1)


def feed(listener, audio16k, rate=48000, cmap=PEPPER_MAP, realtime=0.0):
    for data in buffers(audio16k, rate, len(cmap)):
        listener.feed(data, rate, cmap)
        if realtime:
            time.sleep(realtime)


def silence(seconds):
    return np.zeros(int(16000 * seconds), np.float32)


def wait_until(cond, timeout=20.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if cond():
            return True
        time.sleep(0.02)
    return False


@pytest.mark.parametrize("rate,cmap", [(48000, PEPPER_MAP), (44100, [0, 2]), (16000, []), (32000, [1])])
def test_any_rate_and_channel_map_gives_one_utterance(vad, say, rate, cmap):
    speech = say("Good afternoon, I would like to see the robots")
    rec = FakeRecognizer()
    listener, events = make(vad, rec)
    feed(listener, np.concatenate([silence(0.6), speech, silence(1.5)]), rate, cmap)
    assert wait_until(lambda: rec.heard)
    listener.close()
    assert events.activity == [True, False]
    # the pre-speech buffer, the words and a 200 ms tail
    assert len(speech) / 16000 - 0.1 < rec.heard[0] < len(speech) / 16000 + 0.8
    assert events.probs == pytest.approx((0.6 + len(speech) / 16000 + 1.5) / 0.032, abs=3)
    assert rec.threads == {"speech_event-transcribe"}     # never on the audio thread
    assert bool(events.directions) == (cmap == PEPPER_MAP)


def test_audio_keeps_flowing_while_transcribing(vad, say):
    release = threading.Event()
    rec = FakeRecognizer()
    real = rec.transcribe
    rec.transcribe = lambda audio, language: (release.wait(30), real(audio, language))[1]   # a stuck recogniser
    listener, events = make(vad, rec)
    words = [say("One two three"), say("Four five six"), say("Seven eight nine")]
    feed(listener, np.concatenate([np.concatenate([w, silence(1.2)]) for w in words]))
    # all three utterances were heard to their end while the recogniser had not finished the first
    assert events.activity == [True, False] * 3 and rec.heard == []
    assert listener.transcribing == 3
    release.set()
    assert wait_until(lambda: len(events.texts) == 3)
    listener.close()
    assert rec.heard[0] < rec.heard[1] + 0.5         # in order, none lost


def test_a_goal_waits_for_onset_then_for_the_transcript(vad, say):
    listener, events = make(vad)
    statuses = []
    result = {}
    goal = threading.Thread(target=lambda: result.update(o=listener.recognize(5.0, feedback=statuses.append)))
    goal.start()
    time.sleep(0.2)
    feed(listener, np.concatenate([silence(0.5), say("Yes please, I would love a tour"), silence(1.5)]),
         realtime=0.02)
    goal.join(20)
    listener.close()
    assert result["o"].status == "ok" and result["o"].text.startswith("utterance of")
    assert statuses == ["waiting", "speech", "transcribing"]


def test_a_goal_arriving_mid_utterance_takes_it_from_its_start(vad, say):
    rec = FakeRecognizer()
    listener, events = make(vad, rec)
    speech = say("I have a question about the history of this building and its architects")
    head, tail = np.concatenate([silence(0.5), speech[:len(speech) // 2]]), speech[len(speech) // 2:]
    # an earlier utterance, already over: never the goal's answer
    feed(listener, np.concatenate([say("Hello there"), silence(1.5)]))
    assert wait_until(lambda: len(rec.heard) == 1)
    feed(listener, head)
    assert listener.voice_active
    result = {}
    goal = threading.Thread(target=lambda: result.update(o=listener.recognize(0.1)))
    goal.start()
    time.sleep(0.3)                                        # longer than the goal's wait: it has its utterance
    feed(listener, np.concatenate([tail, silence(1.5)]))
    goal.join(20)
    listener.close()
    assert result["o"].status == "ok" and result["o"].utterance == 2
    assert rec.heard[1] > len(speech) / 16000 - 0.1        # the whole utterance, from its start


def test_nobody_speaks_and_short_sounds_do_not_end_the_goal(vad, say):
    listener, events = make(vad)
    t0 = time.monotonic()
    assert listener.recognize(0.5).status == "timeout"
    assert 0.5 <= time.monotonic() - t0 < 2.0
    result = {}
    goal = threading.Thread(target=lambda: result.update(o=listener.recognize(8.0)))
    goal.start()
    (0.5 * np.sin(2 * np.pi * 300 * np.arange(2400) / 16000)).astype(np.float32)   # 150 ms "ah"
    feed(listener, np.concatenate([silence(0.3), say("ah")[:3000], silence(1.2)]), realtime=0.01)
    time.sleep(0.3)
    assert goal.is_alive()                                 # a dropped sound does not answer the goal
    feed(listener, np.concatenate([say("Where is the cafeteria?"), silence(1.5)]), realtime=0.01)
    goal.join(20)
    listener.close()
    assert result["o"].status == "ok"
    stop = threading.Event()
    stop.set()
    assert listener.recognize(5.0, should_stop=stop.is_set).status == "stopped"


def test_disabled_recognition_still_reports_voice_activity(vad, say):
    rec = FakeRecognizer()
    listener, events = make(vad, rec)
    listener.set_enabled(False)
    feed(listener, np.concatenate([silence(0.5), say("The robot is talking now"), silence(1.5)]))
    assert events.activity == [True, False]                # barge-in needs this
    time.sleep(0.3)
    assert rec.heard == [] and events.texts == []
    # the robot's speaking flag mutes too (mute_while_speaking), set_enabled(True) alone is not enough
    listener.set_enabled(True)
    listener.set_robot_speaking(True)
    feed(listener, np.concatenate([say("Still the robot"), silence(1.5)]))
    listener.set_robot_speaking(False)
    feed(listener, np.concatenate([say("Now the visitor speaks"), silence(1.5)]))
    assert wait_until(lambda: len(rec.heard) == 1)
    listener.close()
    assert len(events.texts) == 1 and events.activity == [True, False] * 3


def test_an_utterance_that_interrupted_the_robot_is_whole_and_answers_the_next_goal(vad, say):
    """Barge-in: the visitor starts while the robot speaks (muted), the robot stops; the utterance is
    transcribed from its start, and a goal that begins after it ended (within barge_in_window) takes it;
    a second goal does not take it again."""
    rec = FakeRecognizer()
    listener, events = make(vad, rec)
    listener.set_enabled(False)                        # text_to_speech mutes recognition while it plays
    listener.set_robot_speaking(True)
    speech = say("Stop please, I have to leave now")
    feed(listener, np.concatenate([silence(0.5), speech[:4000]]))
    assert listener.voice_active
    listener.set_robot_speaking(False)                 # text_to_speech's barge-in: it stops, and unmutes
    listener.set_enabled(True)
    feed(listener, np.concatenate([speech[4000:], silence(1.5)]))
    assert wait_until(lambda: len(rec.heard) == 1)
    assert rec.heard[0] > len(speech) / 16000 - 0.1     # the whole utterance, not only what followed the stop
    outcome = listener.recognize(0.3)
    assert outcome.status == "ok" and outcome.utterance == 1
    assert listener.recognize(0.3).status == "timeout"   # taken once
    # the robot spoke again after it (a new question): not that question's answer
    listener.set_robot_speaking(True)
    feed(listener, np.concatenate([silence(0.3), speech[:4000]]))
    listener.set_robot_speaking(False)
    feed(listener, np.concatenate([speech[4000:], silence(1.5)]))
    assert wait_until(lambda: len(rec.heard) == 2)
    listener.set_robot_speaking(True)
    listener.set_robot_speaking(False)
    assert listener.recognize(0.3).status == "timeout"
    # outside the window, or an ordinary utterance that is over: not a later goal's answer
    listener.barge_in_window = 0.0
    listener.set_robot_speaking(True)
    feed(listener, np.concatenate([silence(0.3), speech[:4000]]))
    listener.set_robot_speaking(False)
    feed(listener, np.concatenate([speech[4000:], silence(1.5)]))
    assert wait_until(lambda: len(rec.heard) == 3)
    assert listener.recognize(0.3).status == "timeout"
    listener.close()


def test_whisper_transcribes_the_utterance(vad, say):
    from speech_event.recognizer import Recognizer
    listener, events = make(vad, Recognizer())
    sentence = "Where is the exhibition about mobile money?"
    feed(listener, np.concatenate([silence(0.5), say(sentence, "en-gb+f2"), silence(1.5)]))
    assert wait_until(lambda: events.texts, timeout=60)
    listener.close()
    assert word_error_rate(sentence, events.texts[0]) < 0.1, events.texts


def test_languages_are_refused_by_name():
    from speech_event.recognizer import Recognizer, language_code
    rec = Recognizer()
    assert rec.check_language("English") is None and rec.check_language("en-US") is None
    reason = rec.check_language("Kinyarwanda")
    assert "Kinyarwanda is not supported by the recognition model tiny.en" in reason
    assert "english" in reason
    assert language_code("isiZulu") == "zu"


def test_noise_reduction_uses_the_noise_before_the_utterance(vad, say):
    from speech_event.noise import spectral_subtraction
    rng = np.random.default_rng(5)
    noise = rng.normal(0, 0.03, 32000).astype(np.float32)
    speech = say("Where is the exhibition about mobile money?")
    noisy = speech + rng.normal(0, 0.03, len(speech)).astype(np.float32)
    cleaned = spectral_subtraction(noisy, noise)
    assert cleaned.shape == noisy.shape
    residual = lambda x: np.sqrt(np.mean((x - speech) ** 2))
    assert residual(cleaned) < 0.8 * residual(noisy)
    assert spectral_subtraction(noisy, noise[:100]) is not None          # too little noise: unchanged
    assert np.array_equal(spectral_subtraction(noisy, noise[:100]), noisy)
    # in the pipeline: the recogniser gets the reduced audio
    rec = FakeRecognizer()
    got = []
    rec.transcribe = lambda audio, language: (got.append(audio), ("x", 1.0))[1]
    listener, events = make(vad, rec, noise_reduction="spectral_subtraction")
    feed(listener, np.concatenate([rng.normal(0, 0.02, 16000).astype(np.float32), speech + rng.normal(
        0, 0.02, len(speech)).astype(np.float32), rng.normal(0, 0.02, 24000).astype(np.float32)]))
    assert wait_until(lambda: got)
    listener.close()
    quiet_part = got[0][:1600]                                            # the pre-speech buffer: noise only
    assert np.sqrt(np.mean(quiet_part ** 2)) < 0.7 * 0.02                 # a third of the noise gone
    with pytest.raises(ValueError, match="not one of"):
        SpeechListener(vad, rec, noise_reduction="wiener")
