"""Pepper's playback sinks without ROS: stream format, chunking and pacing; file playback's load, play and
unload."""
import time

import numpy as np
import pytest

from dec_common.audio import read_wav
from text_to_speech.pepper_sinks import PEPPER_RATE, PepperFileSink, PepperStreamSink, file_wav, stream_frames
from text_to_speech.sinks import SinkError

RATE = 16000


def test_stream_frames_are_48k_interleavable_stereo_int16():
    samples = np.full(RATE // 4, 0.25, np.float32)
    frames = stream_frames(samples, RATE, 2.0)
    assert frames.dtype == np.int16 and frames.shape[1] == 2
    assert len(frames) == pytest.approx(PEPPER_RATE // 4, abs=4)
    assert np.array_equal(frames[:, 0], frames[:, 1])
    assert abs(np.median(frames[:, 0]) - 0.5 * 32767) < 200


def test_stream_frames_clip_at_full_scale_and_keep_48k_input():
    samples = np.array([0.8, -0.8, 0.1], np.float32)
    frames = stream_frames(samples, PEPPER_RATE, 3.0)
    assert frames[:, 0].tolist() == [32767, -32767, int(0.3 * 32767)]


def test_chunks_interleave_left_and_right_in_chunk_frames():
    sent = []
    sink = PepperStreamSink(sent.append, volume=1.0, chunk_frames=1000, lead=10.0)
    samples = np.linspace(-0.5, 0.5, 2500).astype(np.float32)
    assert sink.play(samples, PEPPER_RATE, lambda: False)
    assert [len(c) for c in sent] == [2000, 2000, 1000]              # frames x 2 channels
    whole = np.concatenate(sent)
    assert np.array_equal(whole[0::2], whole[1::2])
    assert np.array_equal(whole[0::2], stream_frames(samples, PEPPER_RATE, 1.0)[:, 0])
    assert all(c.dtype == np.int16 and c.flags["C_CONTIGUOUS"] for c in sent)


def test_streaming_stays_within_the_lead_of_the_speaker():
    sent = []
    sink = PepperStreamSink(sent.append, volume=1.0, chunk_frames=2400, lead=0.1)   # 50 ms chunks
    sink.begin("x")
    assert sink.play(np.zeros(PEPPER_RATE // 2, np.float32), PEPPER_RATE, lambda: False)   # 0.5 s
    assert sink.playhead - time.monotonic() <= 0.1 + 1e-3            # never more than lead queued ahead
    (start, end), = sink.spans
    assert end - start >= 0.5 - 1e-6
    assert len(sent) == 10


def test_a_stop_ends_streaming_between_chunks():
    sent = []
    sink = PepperStreamSink(sent.append, volume=1.0, chunk_frames=4800, lead=10.0)
    assert not sink.play(np.zeros(PEPPER_RATE, np.float32), PEPPER_RATE, lambda: len(sent) >= 3)
    assert len(sent) == 3 and len(sink.spans) == 1


def test_file_wav_scales_and_clips():
    samples, rate = read_wav(file_wav(np.array([0.2, 0.6, -0.9], np.float32), RATE, 2.0))
    assert rate == RATE
    assert samples[:, 0] == pytest.approx([0.4, 1.0, -1.0], abs=1e-3)


class FakeBridgeFiles:
    def __init__(self, played=1.25, fail_play=False):
        self.loaded, self.unloaded, self.played = [], [], played
        self.fail_play = fail_play

    def load(self, data):
        self.loaded.append(data)
        return f"file{len(self.loaded)}"

    def play(self, file_id, should_stop):
        if self.fail_play:
            raise SinkError("play_audio: robot busy")
        return self.played

    def unload(self, file_id):
        self.unloaded.append(file_id)


def test_file_sink_loads_plays_and_unloads_each_sentence():
    bridge = FakeBridgeFiles()
    sink = PepperFileSink(bridge.load, bridge.play, bridge.unload, volume=0.5)
    sink.begin("x")
    samples = np.full(RATE // 10, 0.8, np.float32)
    assert sink.play(samples, RATE, lambda: False)
    assert sink.play(samples, RATE, lambda: False)
    assert bridge.unloaded == ["file1", "file2"]
    wav, rate = read_wav(bridge.loaded[0])
    assert rate == RATE and wav[:, 0] == pytest.approx(np.full(len(samples), 0.4), abs=1e-3)
    assert [round(end - start, 3) for start, end in sink.spans] == [1.25, 1.25]


def test_file_sink_unloads_even_when_playing_fails_and_reports_a_stop():
    bridge = FakeBridgeFiles(fail_play=True)
    sink = PepperFileSink(bridge.load, bridge.play, bridge.unload)
    with pytest.raises(SinkError, match="robot busy"):
        sink.play(np.zeros(160, np.float32), RATE, lambda: False)
    assert bridge.unloaded == ["file1"]
    quiet = FakeBridgeFiles()
    stopped = PepperFileSink(quiet.load, quiet.play, quiet.unload)
    assert not stopped.play(np.zeros(160, np.float32), RATE, lambda: True)       # stopped meanwhile
    assert quiet.unloaded == ["file1"]
