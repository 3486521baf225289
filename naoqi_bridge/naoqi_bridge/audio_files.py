"""Audio the bridge plays: WAV files loaded by id, played with volume, pan and loop, and streamed PCM
buffers checked before they reach the robot (no rclpy)."""
from __future__ import annotations

import itertools
from typing import Callable, Optional, Sequence

import numpy as np

from dec_common.audio import AudioError, read_wav
from dec_common.robot_backend import BackendError, RobotBackend

from .commands import pan_gains

MAX_STREAM_FRAMES = 16384


class AudioFiles:
    """The files of load_audio_file, by id, until unloaded."""

    def __init__(self, max_bytes: int):
        self.max_bytes = max_bytes
        self._files: dict[str, tuple[np.ndarray, int]] = {}
        self._ids = itertools.count(1)

    def __contains__(self, file_id: object) -> bool:
        return file_id in self._files

    def load(self, data: bytes) -> tuple[bool, str, str]:
        """(success, file id, message) for the bytes of a WAV file."""
        if len(data) > self.max_bytes:
            return False, "", f"audio_data is {len(data)} bytes; the limit is {self.max_bytes}"
        try:
            samples, rate = read_wav(data)
        except AudioError as exc:
            return False, "", f"audio_data: {exc}"
        file_id = f"audio_{next(self._ids)}"
        self._files[file_id] = (samples, rate)
        return True, file_id, f"{len(samples) / rate:.2f} s at {rate} Hz, {samples.shape[1]} channel(s)"

    def unload(self, file_id: str) -> tuple[bool, str]:
        if self._files.pop(file_id, None) is None:
            return False, f"no loaded file with id '{file_id}'"
        return True, f"unloaded {file_id}"

    def clear(self) -> None:
        self._files.clear()

    def play(self, backend: RobotBackend, file_id: str, volume: float, pan: float, loop: bool,
             stop_requested: Callable[[], bool], position: Callable[[float], None]) -> tuple[bool, str, dict]:
        """Play a loaded file (again and again with ``loop``) until done or stopped:
        (success, status, PlayAudio result fields)."""
        samples, rate = self._files[file_id]
        left, right = pan_gains(pan)
        mono = samples.mean(axis=1) if samples.shape[1] > 1 else samples[:, 0]
        stereo = np.stack([mono * left, mono * right], axis=1) * volume
        total = 0.0
        while True:
            try:
                status, played = backend.play(stereo, rate, file_id, stop_requested,
                                              lambda pos: position(float(total + pos)))
            except BackendError as exc:
                return False, str(exc), {"status": "failed", "played_secs": total}
            total += played
            if status != "completed" or not loop or stop_requested():
                break
        status = "completed" if not stop_requested() else "cancelled"
        return status == "completed", status, {"status": status, "played_secs": float(total)}


def stream_frames(audio_data: Sequence[int]) -> tuple[Optional[np.ndarray], str]:
    """A send_audio_buffer request as int16 frames x 2, or None and why it is refused."""
    pcm = np.asarray(audio_data, dtype=np.int16)
    if pcm.size == 0 or pcm.size % 2:
        return None, f"audio_data must be stereo interleaved (an even, non-zero number of samples), got {pcm.size}"
    if pcm.size // 2 > MAX_STREAM_FRAMES:
        return None, f"{pcm.size // 2} frames; at most {MAX_STREAM_FRAMES} per call"
    return pcm.reshape(-1, 2), f"{pcm.size // 2} frames queued"
