"""Noise reduction before the recogniser: spectral subtraction with the noise heard just before the
utterance (no rclpy). Measured on the benchmark's set it lowers Whisper tiny.en's word error in steady room
noise (see the README); it runs on the transcription thread, never on the audio thread."""
from __future__ import annotations

import numpy as np

NOISE_REDUCTION = ("off", "spectral_subtraction")
SEGMENT = 512


def spectral_subtraction(audio: np.ndarray, noise: np.ndarray, rate: int = 16000, floor: float = 0.3,
                         over_subtraction: float = 1.0) -> np.ndarray:
    """``audio`` with the mean power spectrum of ``noise`` subtracted (gain per STFT bin at least
    ``floor``, to keep the musical noise down); unchanged when there is too little noise to estimate."""
    from scipy.signal import istft, stft
    audio = np.asarray(audio, dtype=np.float32)
    noise = np.asarray(noise, dtype=np.float32)
    if len(noise) < 2 * SEGMENT or len(audio) < SEGMENT:
        return audio
    _, _, n_spec = stft(noise, rate, nperseg=SEGMENT)
    noise_power = np.mean(np.abs(n_spec) ** 2, axis=1, keepdims=True)
    _, _, spec = stft(audio, rate, nperseg=SEGMENT)
    power = np.maximum(np.abs(spec) ** 2, 1e-12)
    gain = np.sqrt(np.maximum(1.0 - over_subtraction * noise_power / power, floor * floor))
    _, out = istft(spec * gain, rate, nperseg=SEGMENT)
    return out[:len(audio)].astype(np.float32)
