"""Sound direction from Pepper's four head microphones: SRP-PHAT (the steered sum of the PHAT-weighted
cross-spectra of all microphone pairs) over a grid of azimuths (no rclpy).

The four microphones lie in one plane, so only the azimuth is estimated (far field, elevation 0: a source
above or below the head plane shortens every pair delay by the same factor, which leaves the peak's azimuth
where it is). Azimuth in degrees in the Head frame, positive to the left; the confidence is the mean PHAT
coherence at the peak (1: one clean plane wave, about 0 for diffuse noise).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import combinations
from typing import Optional, Sequence

import numpy as np

from dec_common.mic_array import SPEED_OF_SOUND, microphone_positions


@dataclass
class Direction:
    azimuth_deg: float
    confidence: float
    frames: int          # STFT frames that went into the estimate


class DirectionEstimator:
    """Accumulates PHAT cross-spectra of multichannel blocks; ``estimate()`` gives the steered peak."""

    def __init__(self, rate: int, channel_map: Sequence[int], nfft: int = 1024, band_hz: tuple = (300.0, 3500.0),
                 resolution_deg: float = 1.0, memory_s: float = 1.0):
        self.rate = int(rate)
        self.channel_map = list(channel_map)
        self.mics = microphone_positions(self.channel_map)          # KeyError: not Pepper's head mics
        if len(self.channel_map) < 3:
            raise KeyError(f"an azimuth all round needs 3 or more head microphones "
                           f"(channel map {self.channel_map})")
        self.nfft = int(nfft)
        self.hop = self.nfft // 2
        self.window = np.hanning(self.nfft).astype(np.float32)
        freqs = np.fft.rfftfreq(self.nfft, 1.0 / self.rate)
        self.bins = np.nonzero((freqs >= band_hz[0]) & (freqs <= band_hz[1]))[0]
        self.pairs = list(combinations(range(len(self.channel_map)), 2))
        self.azimuths = np.arange(-180.0, 180.0, resolution_deg)
        az = np.radians(self.azimuths)
        directions = np.stack([np.cos(az), np.sin(az), np.zeros_like(az)], axis=1)     # (A, 3)
        # arrival time of a plane wave from each azimuth at each microphone, relative to the head origin
        tau = -(directions @ self.mics.T) / SPEED_OF_SOUND                              # (A, M)
        pair_tau = np.stack([tau[:, i] - tau[:, j] for i, j in self.pairs], axis=1)    # (A, P)
        omega = 2.0 * math.pi * freqs[self.bins]                                         # (F,)
        self._steer = np.exp(1j * pair_tau[:, :, None] * omega[None, None, :]).astype(np.complex64)
        self._decay = math.exp(-self.hop / self.rate / memory_s) if memory_s > 0 else 0.0
        self.reset()

    def reset(self) -> None:
        """Forget what was heard (a new utterance)."""
        self._cross = np.zeros((len(self.pairs), len(self.bins)), dtype=np.complex64)
        self._weight = 0.0
        self._frames = 0
        self._pending = np.zeros((0, len(self.channel_map)), dtype=np.float32)

    def add(self, block: np.ndarray) -> None:
        """Feed (frames, channels) samples in channel-map order."""
        x = np.concatenate([self._pending, np.asarray(block, dtype=np.float32)])
        count = (len(x) - self.nfft) // self.hop + 1 if len(x) >= self.nfft else 0
        if count <= 0:
            self._pending = x
            return
        idx = np.arange(count)[:, None] * self.hop + np.arange(self.nfft)[None, :]
        frames = x[idx] * self.window[None, :, None]                     # (T, N, M)
        spectra = np.fft.rfft(frames, axis=1)[:, self.bins, :]           # (T, F, M)
        i, j = zip(*self.pairs)
        cross = spectra[:, :, list(i)] * np.conj(spectra[:, :, list(j)])  # (T, F, P)
        cross /= np.maximum(np.abs(cross), 1e-12)
        for t in range(count):   # exponential forgetting, frame by frame (count is small)
            self._cross = self._cross * self._decay + cross[t].T
            self._weight = self._weight * self._decay + 1.0
        self._frames += count
        self._pending = x[count * self.hop:]

    def estimate(self) -> Optional[Direction]:
        """The azimuth of the strongest source heard recently, or None before a full frame."""
        if self._frames == 0 or self._weight <= 0:
            return None
        power = np.einsum("apf,pf->a", self._steer, self._cross).real
        best = int(np.argmax(power))
        # parabolic refinement between neighbouring grid azimuths
        left, right = power[best - 1], power[(best + 1) % len(power)]
        denom = left - 2 * power[best] + right
        shift = 0.5 * (left - right) / denom if denom < 0 else 0.0
        step = self.azimuths[1] - self.azimuths[0]
        azimuth = (self.azimuths[best] + shift * step + 180.0) % 360.0 - 180.0
        confidence = float(np.clip(power[best] / (self._weight * len(self.pairs) * len(self.bins)), 0.0, 1.0))
        return Direction(float(azimuth), confidence, self._frames)


def angle_error_deg(a: float, b: float) -> float:
    """Smallest absolute difference of two angles (deg)."""
    return abs((a - b + 180.0) % 360.0 - 180.0)
