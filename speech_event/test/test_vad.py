"""The utterance state machine (synthetic probabilities) and silero VAD on synthetic audio: speech, pauses,
noise, clipping, the RMS gate."""
import numpy as np
import pytest

from speech_event.vad import FRAME, End, Onset, Segmenter, SileroVad, VadConfig

SILENT = np.zeros(FRAME, np.float32)


def run(segmenter, probs, enabled=None, muted=None):
    events = []
    for i, p in enumerate(probs):
        frame = np.full(FRAME, i, np.float32)      # frame i holds the value i: the audio says which frames
        events += segmenter.push(frame, p, True if enabled is None else enabled[i],
                                 False if muted is None else muted[i])
    return events


def frames_in(end: End) -> list[int]:
    return sorted(set(int(v) for v in end.audio[::FRAME]))


def test_onset_takes_the_pre_speech_frames_and_silence_ends_the_utterance():
    seg = Segmenter(VadConfig())          # pre-speech 200 ms = 6 frames, 800 ms silence = 25 frames
    probs = [0.1] * 20 + [0.9] * 20 + [0.1] * 30
    events = run(seg, probs)
    assert isinstance(events[0], Onset) and events[0].utterance == 1
    end = events[1]
    assert isinstance(end, End) and end.reason == "silence" and end.transcribe
    kept = frames_in(end)
    assert kept[0] == 14                  # 6 frames before the onset at frame 20
    assert kept[-1] == 39 + 6             # last voiced frame + 200 ms tail
    assert end.duration_s == pytest.approx(20 * 0.032)
    assert not seg.in_speech


def test_probabilities_between_the_thresholds_neither_count_as_silence_nor_reset_it():
    seg = Segmenter(VadConfig())
    # 20 silent frames, then 10 in between (0.5), then 5 silent: 25 silent frames in all end it
    probs = [0.9] * 10 + [0.1] * 20 + [0.5] * 10 + [0.1] * 4
    assert [type(e) for e in run(seg, probs)] == [Onset]
    assert isinstance(seg.push(SILENT, 0.1)[0], End)
    # a frame above speech_threshold resets the count
    seg = Segmenter(VadConfig())
    events = run(seg, [0.9] * 10 + [0.1] * 20 + [0.8] + [0.1] * 24)
    assert [type(e) for e in events] == [Onset]


def test_pauses_shorter_than_min_silence_keep_one_utterance():
    seg = Segmenter(VadConfig())
    probs = ([0.9] * 15 + [0.1] * 15) * 3 + [0.1] * 30
    events = run(seg, probs)
    assert [type(e) for e in events] == [Onset, End]


def test_too_short_utterances_are_dropped_and_long_ones_ended_at_max_duration():
    seg = Segmenter(VadConfig())
    events = run(seg, [0.9] * 5 + [0.1] * 30)          # 160 ms < 300 ms
    assert events[1].reason == "too_short" and not events[1].transcribe
    seg = Segmenter(VadConfig(max_speech_s=2.0))
    events = run(seg, [0.9] * 100)
    ends = [e for e in events if isinstance(e, End)]
    assert ends[0].reason == "max_duration" and ends[0].transcribe
    assert ends[0].duration_s == pytest.approx(62 * 0.032, abs=0.04)
    assert seg.in_speech                                # speech goes on: the next utterance began


def test_only_speech_heard_while_enabled_is_transcribed():
    cfg = VadConfig()
    # disabled throughout: voice activity (onset/end) still happens, nothing to transcribe
    seg = Segmenter(cfg)
    events = run(seg, [0.9] * 20 + [0.1] * 30, enabled=[False] * 50)
    assert [type(e) for e in events] == [Onset, End]
    assert events[1].reason == "disabled" and not events[1].transcribe
    # switched on mid-utterance (set_enabled): only what followed, when it holds enough speech
    seg = Segmenter(cfg)
    events = run(seg, [0.9] * 40 + [0.1] * 30, enabled=[False] * 15 + [True] * 55)
    assert events[1].transcribe and frames_in(events[1])[0] == 15
    seg = Segmenter(cfg)
    events = run(seg, [0.9] * 40 + [0.1] * 30, enabled=[False] * 38 + [True] * 32)
    assert not events[1].transcribe                     # only robot speech before the switch
    # switched off before the end: dropped
    seg = Segmenter(cfg)
    events = run(seg, [0.9] * 20 + [0.1] * 30, enabled=[True] * 10 + [False] * 40)
    assert not events[1].transcribe


def test_a_barge_in_is_transcribed_whole():
    """Begun while recognition was muted for the robot's speech, still going on when the robot stopped."""
    cfg = VadConfig()
    pre = cfg.frames(cfg.pre_speech_ms)
    probs = [0.1] * 10 + [0.9] * 20 + [0.1] * 30
    robot_stops = 14                               # 4 frames after the onset (frame 10)
    seg = Segmenter(cfg)
    events = run(seg, probs, enabled=[False] * robot_stops + [True] * 46, muted=[True] * robot_stops + [False] * 46)
    end = events[-1]
    assert end.transcribe and end.barge_in
    assert frames_in(end)[0] == 10 - min(pre, 10)   # from the pre-speech frames, not from the robot's stop
    # the word was over before the robot stopped, only the silence came after: still the whole of it
    seg = Segmenter(cfg)
    events = run(seg, probs, enabled=[False] * 32 + [True] * 28, muted=[True] * 32 + [False] * 28)
    assert events[-1].transcribe and events[-1].barge_in
    # the robot spoke on to the end: nothing (its own voice, or nobody listening)
    seg = Segmenter(cfg)
    events = run(seg, probs, enabled=[False] * 60, muted=[True] * 60)
    assert not events[-1].transcribe and not events[-1].barge_in and events[-1].reason == "disabled"
    # recognition switched off by set_enabled (not muted): no barge-in, the tail rule holds
    seg = Segmenter(cfg)
    events = run(seg, probs, enabled=[False] * 32 + [True] * 28)
    assert not events[-1].transcribe and not events[-1].barge_in


def test_flush_ends_without_transcribing():
    seg = Segmenter(VadConfig())
    run(seg, [0.9] * 20)
    (end,) = seg.flush()
    assert not end.transcribe and end.reason == "reset" and not seg.in_speech


# ---------------------------------------------------------------------- the real model on synthetic audio
@pytest.fixture(scope="module")
def vad():
    return SileroVad()


def segments(vad, audio, config=None):
    """(onset s, end s, transcribe) of each utterance in 16 kHz audio."""
    config = config or VadConfig()
    vad.reset()
    seg = Segmenter(config)
    out, start = [], None
    for i in range(len(audio) // FRAME):
        frame = audio[i * FRAME:(i + 1) * FRAME]
        p = 0.0 if seg.gated(frame) else vad(frame)
        for e in seg.push(frame, p):
            if isinstance(e, Onset):
                start = i * FRAME / 16000
            else:
                out.append((start, i * FRAME / 16000, e.transcribe))
    return out


def pad(*parts):
    return np.concatenate([np.asarray(p, np.float32) for p in parts])


def quiet(seconds, rms=0.0, seed=0):
    return np.random.default_rng(seed).normal(0, rms, int(16000 * seconds)).astype(np.float32) if rms else \
        np.zeros(int(16000 * seconds), np.float32)


def test_speech_is_found_where_it_is(vad, say):
    speech = say("Good morning, where is the exhibition about mobile money?")
    audio = pad(quiet(1.0, 0.002), speech, quiet(1.5, 0.002))
    (found,) = segments(vad, audio)
    length = len(speech) / 16000
    assert 0.8 <= found[0] <= 1.3
    assert 1.0 + length + 0.5 <= found[1] <= 1.0 + length + 1.3      # 800 ms of silence after the words
    assert found[2]


def test_a_long_pause_splits_and_a_short_one_does_not(vad, say):
    a, b = say("Yes please"), say("I would love a tour")
    assert len(segments(vad, pad(quiet(0.5), a, quiet(1.5), b, quiet(1.5)))) == 2
    assert len(segments(vad, pad(quiet(0.5), a, quiet(0.3), b, quiet(1.5)))) == 1


def test_noise_alone_is_not_speech(vad):
    rng = np.random.default_rng(3)
    white = rng.normal(0, 0.1, 16000 * 4).astype(np.float32)
    pink = np.cumsum(rng.normal(0, 0.02, 16000 * 4)).astype(np.float32)
    pink = (pink - np.convolve(pink, np.ones(400) / 400, "same")).astype(np.float32)
    hum = (0.2 * np.sin(2 * np.pi * 50 * np.arange(16000 * 4) / 16000)).astype(np.float32)
    for noise in (white, pink, hum):
        assert segments(vad, noise) == []


def test_speech_in_noise_and_clipped_speech_are_found(vad, say):
    speech = say("Please tell me more about this painting")
    noisy = pad(quiet(1.0, 0.02, 1), speech + np.random.default_rng(2).normal(0, 0.02, len(speech)),
                quiet(1.5, 0.02, 4))
    assert len(segments(vad, noisy)) == 1
    clipped = np.clip(speech * 20.0, -1.0, 1.0)          # hard clipping, like a visitor shouting into the head
    assert len(segments(vad, pad(quiet(1.0), clipped, quiet(1.5)))) == 1


def test_the_rms_gate_skips_the_model_on_silence():
    seg = Segmenter(VadConfig(intensity_threshold=0.001))
    assert seg.gated(np.full(FRAME, 0.0005, np.float32))
    assert not seg.gated(np.full(FRAME, 0.01, np.float32))
