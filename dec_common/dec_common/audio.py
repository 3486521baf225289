"""Audio helpers shared by the bridge, speech and TTS packages: WAV bytes, resampling, espeak-ng (no rclpy)."""
from __future__ import annotations

import io
import shutil
import subprocess
import wave
from math import gcd
from pathlib import Path
from typing import Optional

import numpy as np


class AudioError(RuntimeError):
    """Audio that cannot be decoded or synthesised."""


def read_wav(data: bytes) -> tuple[np.ndarray, int]:
    """(float32 samples in -1..1, shape (frames, channels); sample rate) from WAV file bytes (16-bit PCM)."""
    try:
        with wave.open(io.BytesIO(data), "rb") as wav:
            channels, width, rate = wav.getnchannels(), wav.getsampwidth(), wav.getframerate()
            frames = wav.readframes(wav.getnframes())
    except (wave.Error, EOFError) as exc:
        raise AudioError(f"not a readable WAV file: {exc}") from exc
    if width != 2:
        raise AudioError(f"only 16-bit PCM WAV is supported (this one has {8 * width}-bit samples)")
    samples = np.frombuffer(frames, dtype="<i2").astype(np.float32) / 32768.0
    return samples.reshape(-1, channels), rate


def wav_bytes(samples: np.ndarray, rate: int) -> bytes:
    """16-bit PCM WAV bytes; samples float (-1..1) or int16, shape (frames,) or (frames, channels)."""
    pcm = to_int16(samples)
    if pcm.ndim == 1:
        pcm = pcm[:, None]
    buffer = io.BytesIO()
    with wave.open(buffer, "wb") as wav:
        wav.setnchannels(pcm.shape[1])
        wav.setsampwidth(2)
        wav.setframerate(int(rate))
        wav.writeframes(pcm.astype("<i2").tobytes())
    return buffer.getvalue()


def write_wav(path: str | Path, samples: np.ndarray, rate: int) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(wav_bytes(samples, rate))
    return path


def to_int16(samples: np.ndarray) -> np.ndarray:
    """int16 samples, clipping floats outside -1..1."""
    if samples.dtype == np.int16:
        return samples
    return (np.clip(samples, -1.0, 1.0) * 32767.0).astype(np.int16)


def resample(samples: np.ndarray, rate_in: int, rate_out: int) -> np.ndarray:
    """Polyphase resampling along the first axis."""
    if rate_in == rate_out:
        return samples
    from scipy.signal import resample_poly
    g = gcd(int(rate_in), int(rate_out))
    return resample_poly(samples, rate_out // g, rate_in // g, axis=0).astype(np.float32)


def espeak_available() -> bool:
    return shutil.which("espeak-ng") is not None


def espeak(text: str, voice: str = "en", words_per_minute: int = 160, pitch: int = 50,
           timeout: float = 30.0) -> tuple[np.ndarray, int]:
    """Synthesise text with espeak-ng; (float32 mono samples, sample rate)."""
    exe = shutil.which("espeak-ng")
    if exe is None:
        raise AudioError("espeak-ng is not installed (Debian package espeak-ng; make setup installs it)")
    try:
        proc = subprocess.run([exe, "--stdout", "-v", voice, "-s", str(int(words_per_minute)),
                               "-p", str(int(pitch)), "--", text],
                              capture_output=True, timeout=timeout, check=False)
    except subprocess.TimeoutExpired as exc:
        raise AudioError(f"espeak-ng took longer than {timeout:.0f} s") from exc
    if proc.returncode != 0 or not proc.stdout:
        raise AudioError(f"espeak-ng failed (voice {voice!r}): {proc.stderr.decode(errors='replace').strip()}")
    samples, rate = read_wav(proc.stdout)
    return samples[:, 0], rate


def rms(samples: np.ndarray) -> float:
    x = samples.astype(np.float32)
    if samples.dtype == np.int16:
        x = x / 32768.0
    return float(np.sqrt(np.mean(x * x))) if x.size else 0.0
