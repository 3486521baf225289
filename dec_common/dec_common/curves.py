"""Smooth keyframe curves shared by the simulator and the gesture planner (no rclpy).

A monotone cubic (Fritsch-Carlson) Hermite curve through keyframes: the velocity is continuous at every
keyframe, zero at the ends and at local extrema, so no segment overshoots its keyframes. This is the
"Bezier" timing of JointAnglesTrajectory in this project.
"""
from __future__ import annotations

from typing import Optional

import numpy as np


def monotone_slopes(times: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Fritsch-Carlson tangents: zero at the ends and at local extrema."""
    h = np.diff(times)
    delta = np.diff(values) / h
    m = np.zeros_like(values, dtype=float)
    for k in range(1, len(values) - 1):
        if delta[k - 1] * delta[k] > 0:
            w1, w2 = 2 * h[k] + h[k - 1], h[k] + 2 * h[k - 1]
            m[k] = (w1 + w2) / (w1 / delta[k - 1] + w2 / delta[k])
    return m


class KeyframeCurve:
    """Value at time t of a curve through (times[i], values[i]); linear or smooth (``smooth=True``)."""

    def __init__(self, times, values, smooth: bool = True):
        self.times = np.asarray(times, dtype=float)
        self.values = np.asarray(values, dtype=float)
        if self.times.ndim != 1 or self.times.shape != self.values.shape or len(self.times) < 2:
            raise ValueError("a curve needs matching 1-D times and values with at least two keyframes")
        if np.any(np.diff(self.times) <= 0):
            raise ValueError("keyframe times must be strictly increasing")
        self.slopes: Optional[np.ndarray] = monotone_slopes(self.times, self.values) if smooth else None

    @property
    def duration(self) -> float:
        return float(self.times[-1])

    def __call__(self, t):
        """Values at time(s) t (clamped to the first and last keyframe)."""
        t = np.clip(np.asarray(t, dtype=float), self.times[0], self.times[-1])
        k = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, len(self.times) - 2)
        t0, t1 = self.times[k], self.times[k + 1]
        a0, a1 = self.values[k], self.values[k + 1]
        s = (t - t0) / (t1 - t0)
        if self.slopes is None:
            return a0 + (a1 - a0) * s
        h = t1 - t0
        m0, m1 = self.slopes[k] * h, self.slopes[k + 1] * h
        s2, s3 = s * s, s * s * s
        return (2 * s3 - 3 * s2 + 1) * a0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * a1 + (s3 - s2) * m1
