"""Simulated microphones and speakers (no rclpy).

Microphones: 4 channels at 48 kHz, room noise plus the visitors' scripted speech (espeak-ng), louder the
closer the visitor. Speakers: what the robot plays is timed as it would sound and written to WAV files in
the run folder (one file per utterance or streamed burst, plus the whole session on one track).
"""
from __future__ import annotations

import math
import threading
import time
from pathlib import Path
from typing import Callable, Optional

import numpy as np

from dec_common.audio import espeak, resample, write_wav

MIC_RATE = 48000
MIC_CHANNELS = 4
CHANNEL_MAP = [3, 5, 0, 2]   # rear left, rear right, front left, front right (recent Pepper heads)
SPEAKER_RATE = 48000
TRACK_RATE = 16000


class MicrophoneSim:
    """Produces interleaved int16 blocks: noise plus whatever speech is playing in the room."""

    def __init__(self, noise_rms: float = 0.003, seed: int = 0, chunk_frames: int = 4096):
        self.noise_rms = noise_rms
        self.chunk_frames = chunk_frames
        self._rng = np.random.default_rng(seed)
        self._active: list[list] = []   # [samples at 48 kHz, position, gain]
        self._lock = threading.Lock()
        self._cache: dict[tuple[str, str], np.ndarray] = {}

    def synthesize(self, text: str, voice: str) -> np.ndarray:
        key = (text, voice)
        if key not in self._cache:
            samples, rate = espeak(text, voice=voice)
            self._cache[key] = resample(samples, rate, MIC_RATE)
        return self._cache[key]

    def speak(self, samples: np.ndarray, gain: float) -> float:
        """Start a sound in the room at 48 kHz: mono (every microphone hears the same) or one column per
        microphone (frames x 4, as dec_common.mic_array renders a source); returns its duration in s."""
        with self._lock:
            self._active.append([samples, 0, gain])
        return len(samples) / MIC_RATE

    @property
    def speech_active(self) -> bool:
        with self._lock:
            return bool(self._active)

    def next_chunk(self) -> np.ndarray:
        """The next chunk_frames x 4 block, int16 interleaved (frame-major)."""
        n = self.chunk_frames
        block = self._rng.normal(0.0, self.noise_rms, (n, MIC_CHANNELS)).astype(np.float32)
        with self._lock:
            keep = []
            for item in self._active:
                samples, pos, gain = item
                part = samples[pos:pos + n]
                block[:len(part)] += (part[:, None] if part.ndim == 1 else part) * gain
                item[1] = pos + n
                if item[1] < len(samples):
                    keep.append(item)
            self._active = keep
        return (np.clip(block, -1, 1) * 32767).astype(np.int16).reshape(-1)


class SpeakerSim:
    """Plays robot audio in simulated time and writes it to the run folder."""

    def __init__(self, out_dir: Optional[Path], on_sound: Optional[Callable[[np.ndarray], None]] = None):
        self.out_dir = Path(out_dir) if out_dir else None
        self.on_sound = on_sound
        self._lock = threading.Lock()
        self._count = 0
        self._t0 = time.monotonic()
        self._track: list[tuple[float, np.ndarray]] = []
        self._stream: list[np.ndarray] = []
        self._stream_end = 0.0
        self.busy_until = 0.0
        self.files: list[Path] = []

    @property
    def playing(self) -> bool:
        return time.monotonic() < self.busy_until

    def _file(self, label: str) -> Optional[Path]:
        if self.out_dir is None:
            return None
        self._count += 1
        safe = "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in label)[:40]
        return self.out_dir / f"{self._count:04d}_{safe}.wav"

    def _to_track(self, samples: np.ndarray, rate: int, start: float) -> None:
        mono = samples.mean(axis=1) if samples.ndim == 2 else samples
        self._track.append((start - self._t0, resample(mono.astype(np.float32), rate, TRACK_RATE)))

    def play(self, samples: np.ndarray, rate: int, label: str, should_stop: Callable[[], bool] = lambda: False,
             on_progress: Optional[Callable[[float], None]] = None) -> tuple[str, float]:
        """Play (blocking for the sound's duration); returns (status, seconds played)."""
        duration = len(samples) / float(rate)
        start = time.monotonic()
        with self._lock:
            path = self._file(label)
            self.busy_until = max(self.busy_until, start + duration)
        status = "completed"
        while True:
            elapsed = time.monotonic() - start
            if elapsed >= duration:
                break
            if should_stop():
                status = "cancelled"
                break
            if on_progress is not None:
                on_progress(elapsed)
            time.sleep(min(0.02, duration - elapsed))
        played = min(duration, time.monotonic() - start)
        kept = samples[: int(played * rate)]
        with self._lock:
            if status == "cancelled":
                self.busy_until = time.monotonic()
            if path is not None and len(kept):
                write_wav(path, kept, rate)
                self.files.append(path)
            if len(kept):
                self._to_track(kept, rate, start)
        if self.on_sound is not None and len(kept):
            self.on_sound(kept)
        return status, played

    def stream(self, pcm_stereo: np.ndarray, rate: int = SPEAKER_RATE, max_queue: float = 0.25) -> None:
        """Queue a streamed buffer (int16 frames x 2); blocks while more than max_queue s is queued."""
        duration = len(pcm_stereo) / float(rate)
        now = time.monotonic()
        with self._lock:
            if now > self._stream_end + 0.5 and self._stream:
                self._flush_stream()
            begin = max(now, self._stream_end)
            self._stream_end = begin + duration
            self.busy_until = max(self.busy_until, self._stream_end)
            self._stream.append(pcm_stereo.copy())
            self._to_track(pcm_stereo.astype(np.float32) / 32768.0, rate, begin)
        wait = self._stream_end - time.monotonic() - max_queue
        if wait > 0:
            time.sleep(wait)

    def _flush_stream(self) -> None:
        path = self._file("stream")
        if path is not None and self._stream:
            write_wav(path, np.concatenate(self._stream), SPEAKER_RATE)
            self.files.append(path)
        self._stream = []

    def close(self) -> Optional[Path]:
        """Write pending streamed audio and the session track; returns the track's path."""
        with self._lock:
            self._flush_stream()
            if self.out_dir is None or not self._track:
                return None
            end = max(start + len(s) / TRACK_RATE for start, s in self._track)
            track = np.zeros(int(math.ceil(end * TRACK_RATE)) + 1, dtype=np.float32)
            for start, s in self._track:
                i = max(0, int(start * TRACK_RATE))
                track[i:i + len(s)] += s[: len(track) - i]
            path = write_wav(self.out_dir / "robot_speakers_session.wav", track, TRACK_RATE)
            self._track = []
            return path
