"""Pepper's speakers through the bridge, without ROS: the audio format and pacing of the two playback
methods. Streaming sends 48 kHz interleaved stereo int16 chunks (the bridge's send_audio_buffer) no more
than ``lead`` seconds ahead of the speaker; file playback loads each sentence as a WAV (load_audio_file),
plays it (play_audio, cancelled on stop) and unloads it. The callables that carry the audio to the bridge
are bridge_audio.py's."""
from __future__ import annotations

import time
from typing import Callable

import numpy as np

from dec_common.audio import resample, to_int16, wav_bytes

from .sinks import AudioSink, StopFlag

PEPPER_RATE = 48000        # the rate of Pepper's audio output (Hz)


def stream_frames(samples: np.ndarray, rate: int, volume: float) -> np.ndarray:
    """Mono float audio at ``rate`` as Pepper's stream format: (frames, 2) int16 at PEPPER_RATE, the
    amplitude scaled by ``volume`` and clipped at full scale."""
    mono = resample(samples.astype(np.float32), rate, PEPPER_RATE) * volume
    return to_int16(np.repeat(mono[:, None], 2, axis=1))


def file_wav(samples: np.ndarray, rate: int, volume: float) -> bytes:
    """One sentence as the WAV file played on the robot (amplitude scaled by ``volume``, clipped)."""
    return wav_bytes(np.clip(samples * volume, -1.0, 1.0), rate)


class PepperStreamSink(AudioSink):
    """Pepper's speakers by streaming: 48 kHz stereo int16 chunks through ``send`` (the bridge's
    send_audio_buffer), the amplitude scaled by ``volume`` with clipping."""

    name = "pepper_stream"

    def __init__(self, send: Callable[[np.ndarray], None], volume: float = 2.0, chunk_frames: int = 4800,
                 lead: float = 0.25):
        super().__init__(lead)
        self.send = send
        self.volume = volume
        self.chunk_frames = chunk_frames

    def play(self, samples: np.ndarray, rate: int, should_stop: StopFlag) -> bool:
        stereo = stream_frames(samples, rate, self.volume)

        def send(start: int, end: int) -> None:
            self.send(np.ascontiguousarray(stereo[start:end]).reshape(-1))

        return self._paced(len(stereo), PEPPER_RATE, should_stop, send, self.chunk_frames)


class PepperFileSink(AudioSink):
    """Pepper's speakers by file: each sentence as a WAV loaded on the robot (load_audio_file), played
    (play_audio, cancelled on stop) and unloaded."""

    name = "pepper_file"

    def __init__(self, load: Callable[[bytes], str], play: Callable[[str, StopFlag], float],
                 unload: Callable[[str], None], volume: float = 1.0):
        super().__init__(0.0)
        self.load, self._play, self.unload = load, play, unload
        self.volume = volume

    def play(self, samples: np.ndarray, rate: int, should_stop: StopFlag) -> bool:
        data = file_wav(samples, rate, self.volume)
        file_id = self.load(data)
        try:
            start = time.monotonic()
            played = self._play(file_id, should_stop)
            self.playhead = time.monotonic()
            self.spans.append((start, start + played))
        finally:
            self.unload(file_id)
        return not should_stop()
