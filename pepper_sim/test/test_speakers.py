"""The simulated speakers: utterance, stream and session files as played, and memory that stays flat over a
long session (the audio goes to disk, not into a list)."""
import tracemalloc

import numpy as np
import pytest

from dec_common.audio import read_wav
from pepper_sim import audio
from pepper_sim.audio import SPEAKER_RATE, TRACK_RATE, SpeakerSim, WavWriter


class FakeClock:
    """time.monotonic / time.sleep for the speakers: sleeping advances the clock at once."""

    def __init__(self):
        self.now = 1000.0

    def monotonic(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        self.now += max(0.0, seconds)


@pytest.fixture
def clock(monkeypatch):
    fake = FakeClock()
    monkeypatch.setattr(audio, "time", fake)
    return fake


def tone(seconds: float, rate: int, level: float = 0.25, freq: float = 440.0) -> np.ndarray:
    t = np.arange(int(seconds * rate)) / rate
    return (level * np.sin(2 * np.pi * freq * t)).astype(np.float32)


def test_wav_writer_mixes_at_any_frame_and_leaves_gaps_silent(tmp_path):
    w = WavWriter(tmp_path / "x.wav", 1000)
    w.mix(100, np.full(50, 0.25, np.float32))
    w.mix(0, np.full(20, 0.5, np.float32))
    w.mix(120, np.full(50, 0.25, np.float32))      # overlaps the first piece by 30 frames
    w.close()
    w.append(np.full(10, -0.5, np.float32))         # reopened after close: the file is kept
    w.close()
    samples, rate = read_wav((tmp_path / "x.wav").read_bytes())
    s = samples[:, 0]
    assert rate == 1000 and len(s) == 180
    assert np.allclose(s[:20], 0.5, atol=1e-3) and np.all(s[20:100] == 0)
    assert np.allclose(s[100:120], 0.25, atol=1e-3) and np.allclose(s[120:150], 0.5, atol=1e-3)
    assert np.allclose(s[150:170], 0.25, atol=1e-3) and np.allclose(s[170:], -0.5, atol=1e-3)


def test_played_and_streamed_audio_land_in_their_files_and_on_the_session_track(tmp_path, clock):
    speakers = SpeakerSim(tmp_path)
    speech = tone(0.5, 22050)
    assert speakers.play(speech, 22050, "speech") == ("completed", pytest.approx(0.5, abs=0.03))
    clock.sleep(1.0)
    stereo = (np.stack([tone(0.1, SPEAKER_RATE)] * 2, axis=1) * 32767).astype(np.int16)
    for _ in range(5):                              # one burst of 0.5 s in five buffers
        speakers.stream(stereo)
    clock.sleep(2.0)
    track = speakers.close()
    files = sorted(p.name for p in tmp_path.glob("*.wav"))
    assert files == ["0001_speech.wav", "0002_stream.wav", SpeakerSim.TRACK_NAME]
    burst, rate = read_wav((tmp_path / "0002_stream.wav").read_bytes())
    assert rate == SPEAKER_RATE and burst.shape == (5 * len(stereo), 2)
    samples, rate = read_wav(track.read_bytes())
    s = samples[:, 0]
    assert rate == TRACK_RATE
    loud = np.flatnonzero(np.abs(s) > 0.05) / TRACK_RATE
    # the speech from 0 s, the burst 1.5 s after the speech began (it played for 0.5 s, then 1 s of silence)
    assert loud[0] == pytest.approx(0.0, abs=0.01)
    assert not np.any((loud > 0.52) & (loud < 1.48))
    assert loud[-1] == pytest.approx(2.0, abs=0.02)
    assert speakers.files_written == 2


@pytest.mark.parametrize("to_disk", [True, False])
def test_memory_stays_flat_over_a_long_session(tmp_path, clock, to_disk):
    """200 utterances of 2 s (almost 7 minutes of robot audio): memory after them is what it was after
    the first 20 (the old in-memory track grew by 64 kB per second of speech, about 23 MB here)."""
    speakers = SpeakerSim(tmp_path if to_disk else None)
    speech = tone(2.0, 22050)
    stereo = (np.stack([tone(0.05, SPEAKER_RATE)] * 2, axis=1) * 32767).astype(np.int16)

    def utterance():
        speakers.play(speech, 22050, "speech")
        for _ in range(4):
            speakers.stream(stereo)
        clock.sleep(1.0)

    tracemalloc.start()
    try:
        for _ in range(20):
            utterance()
        before = tracemalloc.get_traced_memory()[0]
        for _ in range(180):
            utterance()
        growth = tracemalloc.get_traced_memory()[0] - before
    finally:
        tracemalloc.stop()
        speakers.close()
    assert growth < 1_000_000, f"{growth / 1e6:.1f} MB more after 180 more utterances"
    if to_disk:
        samples, _ = read_wav((tmp_path / SpeakerSim.TRACK_NAME).read_bytes())
        # every 3 s a 2 s utterance then a 0.2 s burst (queued, so it does not hold up the next utterance)
        assert len(samples) / TRACK_RATE == pytest.approx(199 * 3.0 + 2.2, abs=0.1)
