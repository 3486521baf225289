"""Simulated microphones and speakers (no rclpy).

Microphones: 4 channels at 48 kHz, room noise plus the visitors' scripted speech (espeak-ng), louder the
closer the visitor. Speakers: what the robot plays is timed as it would sound and written to WAV files in
the run folder (one file per utterance or streamed burst, plus the whole session on one track). The files are
written as the sound plays, so a long session keeps none of its audio in memory.
"""
from __future__ import annotations

import struct
import threading
import time
from pathlib import Path
from typing import BinaryIO, Callable, Optional

import numpy as np

from dec_common.audio import espeak, resample, to_int16, write_wav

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


class WavWriter:
    """A 16-bit PCM WAV file written piece by piece: ``mix`` adds samples at any frame (a gap stays silent,
    an overlap is summed with what is there), so only the piece being added is in memory."""

    HEADER = 44

    def __init__(self, path: Path, rate: int, channels: int = 1):
        self.path, self.rate, self.channels = Path(path), int(rate), int(channels)
        self.frames = 0
        self._file: Optional[BinaryIO] = None

    def _open(self) -> BinaryIO:
        if self._file is None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._file = open(self.path, "r+b" if self.frames else "w+b")   # reopened after close: kept
            self._header()
        return self._file

    def _header(self) -> None:
        data = self.frames * self.channels * 2
        f = self._file
        f.seek(0)
        f.write(b"RIFF" + struct.pack("<I", 36 + data) + b"WAVEfmt " +
                struct.pack("<IHHIIHH", 16, 1, self.channels, self.rate, self.rate * self.channels * 2,
                            self.channels * 2, 16) + b"data" + struct.pack("<I", data))

    def mix(self, frame: int, samples: np.ndarray) -> None:
        """Add float (-1..1) or int16 samples, (frames,) or (frames, channels), starting at ``frame``."""
        pcm = to_int16(samples).reshape(len(samples), self.channels)
        if not len(pcm):
            return
        f = self._open()
        frame = max(0, int(frame))
        end = frame + len(pcm)
        width = self.channels * 2
        overlap = max(0, min(end, self.frames) - frame)
        if end > self.frames:
            f.truncate(self.HEADER + end * width)     # the new tail reads as silence
            self.frames = end
            self._header()
        if overlap:
            f.seek(self.HEADER + frame * width)
            there = np.frombuffer(f.read(overlap * width), dtype="<i2").reshape(overlap, self.channels)
            pcm = pcm.astype(np.int32)
            pcm[:overlap] += there
            pcm = np.clip(pcm, -32768, 32767)
        f.seek(self.HEADER + frame * width)
        f.write(pcm.astype("<i2").tobytes())

    def append(self, samples: np.ndarray) -> None:
        self.mix(self.frames, samples)

    def close(self) -> Optional[Path]:
        """Close the file; its path, or None when nothing was written."""
        if self._file is None:
            return None
        self._file.close()
        self._file = None
        return self.path


class SpeakerSim:
    """Plays robot audio in simulated time and writes it to the run folder (nothing kept in memory)."""

    TRACK_NAME = "robot_speakers_session.wav"

    def __init__(self, out_dir: Optional[Path], on_sound: Optional[Callable[[np.ndarray], None]] = None):
        self.out_dir = Path(out_dir) if out_dir else None
        self.on_sound = on_sound
        self._lock = threading.Lock()
        self._count = 0
        self._t0 = time.monotonic()
        self._track = WavWriter(self.out_dir / self.TRACK_NAME, TRACK_RATE) if self.out_dir else None
        self._stream: Optional[WavWriter] = None
        self._stream_end = 0.0
        self.busy_until = 0.0            # monotonic s: the end of the sound playing or queued
        self.sound_started = 0.0         # monotonic s: when the latest sound began after silence
        self.files_written = 0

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
        if self._track is None:
            return
        mono = samples.mean(axis=1) if samples.ndim == 2 else samples
        self._track.mix(round((start - self._t0) * TRACK_RATE), resample(mono.astype(np.float32), rate, TRACK_RATE))

    def play(self, samples: np.ndarray, rate: int, label: str, should_stop: Callable[[], bool] = lambda: False,
             on_progress: Optional[Callable[[float], None]] = None) -> tuple[str, float]:
        """Play (blocking for the sound's duration); returns (status, seconds played)."""
        duration = len(samples) / float(rate)
        start = time.monotonic()
        with self._lock:
            path = self._file(label)
            if start > self.busy_until:
                self.sound_started = start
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
                self.files_written += 1
            if len(kept):
                self._to_track(kept, rate, start)
        if self.on_sound is not None and len(kept):
            self.on_sound(kept)
        return status, played

    def stream(self, pcm_stereo: np.ndarray, rate: int = SPEAKER_RATE, max_queue: float = 0.25) -> None:
        """Queue a streamed buffer (int16 frames x 2); blocks while more than max_queue s is queued. A burst
        (buffers with no gap over 0.5 s) goes to one file, written as it arrives."""
        duration = len(pcm_stereo) / float(rate)
        now = time.monotonic()
        with self._lock:
            if now > self._stream_end + 0.5:
                self._end_stream()
            begin = max(now, self._stream_end)
            if begin > self.busy_until:
                self.sound_started = begin
            self._stream_end = begin + duration
            self.busy_until = max(self.busy_until, self._stream_end)
            if self._stream is None and self.out_dir is not None:
                self._stream = WavWriter(self._file("stream"), rate, channels=2)
                self.files_written += 1
            if self._stream is not None:
                self._stream.append(pcm_stereo)
            self._to_track(pcm_stereo.astype(np.float32) / 32768.0, rate, begin)
        wait = self._stream_end - time.monotonic() - max_queue
        if wait > 0:
            time.sleep(wait)

    def _end_stream(self) -> None:
        if self._stream is not None:
            self._stream.close()
            self._stream = None

    def close(self) -> Optional[Path]:
        """Finish the streamed burst's file and the session track; returns the track's path (None when the
        robot played nothing). Later sounds go on the same track."""
        with self._lock:
            self._end_stream()
            return self._track.close() if self._track is not None else None
