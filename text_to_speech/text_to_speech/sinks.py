"""Where synthesised audio goes on this computer (ROS-free): the sound card (aplay), or WAV files when there
is no sound card. Pepper's speakers (through the bridge) are in pepper_sinks.py, on the same AudioSink.

Every sink paces itself to real time and records when its audio starts and ends (monotonic seconds), so
the pipeline knows exactly when the last sample has played."""
from __future__ import annotations

import itertools
import shutil
import subprocess
import threading
import time
from abc import ABC, abstractmethod
from pathlib import Path
from typing import Callable, Optional

import numpy as np

from dec_common.audio import resample, to_int16, write_wav

StopFlag = Callable[[], bool]


class SinkError(RuntimeError):
    """Audio that could not be delivered (the utterance fails with this message; the node goes on)."""


class AudioSink(ABC):
    """Plays mono float32 audio. ``play`` blocks until the audio is handed over with at most ``lead``
    seconds still queued ahead of the speaker; ``finish`` blocks until the last sample has played."""

    name = "abstract"

    def __init__(self, lead: float = 0.2):
        self.lead = lead
        self.playhead = 0.0          # monotonic time at which everything handed over so far ends
        self.spans: list[tuple[float, float]] = []   # (start, end) of each play call's audio

    def open(self) -> None:
        """Acquire the device or connection."""

    def close(self) -> None:
        """Release it."""

    def begin(self, label: str) -> None:
        """An utterance starts."""
        self.spans = []

    @abstractmethod
    def play(self, samples: np.ndarray, rate: int, should_stop: StopFlag) -> bool:
        """Deliver one sentence; False when stopped before all of it was handed over."""

    def finish(self, should_stop: StopFlag) -> bool:
        """Wait until the last sample has played; False when stopped first (the rest is halted)."""
        while time.monotonic() < self.playhead:
            if should_stop():
                self.halt()
                return False
            time.sleep(min(0.01, max(0.0, self.playhead - time.monotonic())))
        self.end_utterance()
        return True

    def halt(self) -> None:
        """Silence whatever is still queued, as fast as the device allows."""
        self.end_utterance(stopped=True)

    def end_utterance(self, stopped: bool = False) -> None:
        """The utterance is over (played out or halted)."""

    # ------------------------------------------------------------------ pacing helper
    def _paced(self, frames: int, rate: int, should_stop: StopFlag, send: Callable[[int, int], None],
               chunk_frames: int) -> bool:
        """Hand ``frames`` over in chunks through ``send(start, end)``, never more than ``lead`` s ahead of
        the playhead; records the span. False when stopped."""
        now = time.monotonic()
        start_time = max(now, self.playhead)
        self.playhead = start_time
        for start in range(0, frames, chunk_frames):
            if should_stop():
                self.spans.append((start_time, self.playhead))
                return False
            end = min(frames, start + chunk_frames)
            send(start, end)
            self.playhead = max(self.playhead, time.monotonic()) + (end - start) / rate
            wait = self.playhead - time.monotonic() - self.lead
            while wait > 0:
                if should_stop():
                    self.spans.append((start_time, self.playhead))
                    return False
                time.sleep(min(wait, 0.01))
                wait = self.playhead - time.monotonic() - self.lead
        self.spans.append((start_time, self.playhead))
        return True


class WavSink(AudioSink):
    """No sound card (CI, a headless laptop): each utterance is written as a WAV file in ``out_dir`` with its
    real timing (gaps between sentences included), paced as if it played."""

    name = "wav"

    def __init__(self, out_dir: Optional[Path], lead: float = 0.05):
        super().__init__(lead)
        self.out_dir = Path(out_dir) if out_dir else None
        self._count = itertools.count(1)
        self._pieces: list[tuple[float, np.ndarray]] = []
        self._rate = 0
        self._label = "speech"
        self.last_file: Optional[Path] = None

    def begin(self, label: str) -> None:
        super().begin(label)
        self._pieces, self._label = [], label

    def play(self, samples: np.ndarray, rate: int, should_stop: StopFlag) -> bool:
        if self._rate and rate != self._rate and self._pieces:
            samples = resample(samples, rate, self._rate)
            rate = self._rate
        self._rate = rate
        begin = max(time.monotonic(), self.playhead)
        sent: list[int] = [0]

        def send(_start: int, end: int) -> None:
            sent[0] = end

        ok = self._paced(len(samples), rate, should_stop, send, max(1, rate // 50))
        self._pieces.append((begin, samples[:sent[0]]))
        return ok

    def end_utterance(self, stopped: bool = False) -> None:
        if not self._pieces or self.out_dir is None:
            self._pieces = []
            return
        t0 = self._pieces[0][0]
        now = time.monotonic()
        total = int(round((max(b + len(s) / self._rate for b, s in self._pieces) - t0) * self._rate))
        if stopped:      # cut at the moment of the halt
            total = min(total, int(round((now - t0) * self._rate)))
        track = np.zeros(max(total, 1), np.float32)
        for begin, s in self._pieces:
            i = int(round((begin - t0) * self._rate))
            n = max(0, min(len(s), len(track) - i))
            track[i:i + n] = s[:n]
        self.out_dir.mkdir(parents=True, exist_ok=True)
        safe = "".join(c if c.isalnum() else "_" for c in self._label)[:40]
        self.last_file = write_wav(self.out_dir / f"tts_{next(self._count):03d}_{safe}.wav", track, self._rate)
        self._pieces = []


def sound_card_available() -> bool:
    """True when aplay exists and lists at least one sound card."""
    exe = shutil.which("aplay")
    if exe is None:
        return False
    try:
        out = subprocess.run([exe, "-l"], capture_output=True, text=True, timeout=5.0)
    except (OSError, subprocess.TimeoutExpired):
        return False
    return out.returncode == 0 and "card " in out.stdout


class AplaySink(AudioSink):
    """The computer's sound card through ALSA's aplay (raw 16-bit mono on stdin). ``device`` -1 is the
    system default, N is card N (plughw:N)."""

    name = "aplay"

    def __init__(self, device: int = -1, lead: float = 0.15):
        super().__init__(lead)
        self.device = device
        self._proc: Optional[subprocess.Popen] = None
        self._rate = 0
        self._lock = threading.Lock()

    def open(self) -> None:
        if shutil.which("aplay") is None:
            raise SinkError("aplay is not installed (Debian package alsa-utils)")

    def _start(self, rate: int) -> None:
        cmd = ["aplay", "-q", "-t", "raw", "-f", "S16_LE", "-c", "1", "-r", str(rate)]
        if self.device >= 0:
            cmd += ["-D", f"plughw:{self.device}"]
        self._proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE)
        self._rate = rate

    def play(self, samples: np.ndarray, rate: int, should_stop: StopFlag) -> bool:
        with self._lock:
            if self._proc is None or self._proc.poll() is not None or rate != self._rate:
                self._stop_process()
                self._start(rate)
        pcm = to_int16(samples)

        def send(start: int, end: int) -> None:
            try:
                self._proc.stdin.write(pcm[start:end].tobytes())
                self._proc.stdin.flush()
            except (BrokenPipeError, OSError) as exc:
                err = self._proc.stderr.read().decode(errors="replace").strip() if self._proc.stderr else ""
                raise SinkError(f"aplay stopped: {err or exc}") from exc

        return self._paced(len(pcm), rate, should_stop, send, max(1, rate // 50))

    def _stop_process(self, kill: bool = False) -> None:
        proc, self._proc = self._proc, None
        if proc is None:
            return
        try:
            if kill:
                proc.kill()
            else:
                proc.stdin.close()
            proc.wait(timeout=2.0)
        except (OSError, subprocess.TimeoutExpired):
            proc.kill()

    def end_utterance(self, stopped: bool = False) -> None:
        with self._lock:
            self._stop_process(kill=stopped)

    def close(self) -> None:
        self.end_utterance(stopped=True)
