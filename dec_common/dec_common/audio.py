"""Audio helpers shared by the bridge, speech and TTS packages: WAV bytes, resampling, espeak-ng (no rclpy)."""
from __future__ import annotations

import io
import shutil
import subprocess
import wave
from math import gcd
from pathlib import Path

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
    """Polyphase resampling along the first axis: the same filter and alignment as
    ``scipy.signal.resample_poly`` (Kaiser window, beta 5, 10 zero crossings per side), in numpy (scipy.signal
    costs about 50 MB of resident memory in every process that imports it)."""
    if rate_in == rate_out:
        return samples
    g = gcd(int(rate_in), int(rate_out))
    return resample_poly(np.asarray(samples), int(rate_out) // g, int(rate_in) // g).astype(np.float32)


_FILTERS: dict[tuple[int, int], tuple[np.ndarray, int]] = {}


def _poly_filter(up: int, down: int) -> tuple[np.ndarray, int]:
    """resample_poly's low-pass FIR (scaled by ``up``, padded in front) as a table of its polyphase branches
    (row p: the taps h[p + j * up]), and the outputs to drop in front."""
    key = (up, down)
    if key not in _FILTERS:
        max_rate = max(up, down)
        half_len = 10 * max_rate
        taps = 2 * half_len + 1
        m = np.arange(taps) - half_len
        h = np.sinc(m / max_rate) / max_rate * np.kaiser(taps, 5.0)
        h *= up / h.sum()
        pre_pad = down - half_len % down
        h = np.concatenate((np.zeros(pre_pad), h))
        branches = -(-len(h) // up)
        table = np.zeros(branches * up)
        table[:len(h)] = h
        _FILTERS[key] = (table.reshape(branches, up).T.copy(), (half_len + pre_pad) // down)
    return _FILTERS[key]


def resample_poly(x: np.ndarray, up: int, down: int) -> np.ndarray:
    """Upsample by ``up``, low-pass, downsample by ``down`` along axis 0 (float64 out)."""
    table, pre_remove = _poly_filter(up, down)
    branches = table.shape[1]
    n_out = -(-x.shape[0] * up // down)
    pad = np.zeros((branches,) + x.shape[1:])
    xp = np.concatenate((pad, x.astype(np.float64), pad))   # inputs outside the signal read as zeros
    t = (np.arange(n_out) + pre_remove) * down               # each output's index in the upsampled signal
    k0, phase = t // up + branches, t % up
    out = np.zeros((n_out,) + x.shape[1:])
    for j in range(branches):                                 # one tap of every output's polyphase branch
        coeff = table[phase, j]
        out += (coeff if x.ndim == 1 else coeff.reshape((-1,) + (1,) * (x.ndim - 1))) * xp[k0 - j]
    return out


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
