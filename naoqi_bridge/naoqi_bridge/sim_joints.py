"""Kinematic joint simulation: setAngles-style targets and keyframed trajectories (no rclpy).

setAngles: a joint moves toward its target at ``speed`` x its maximum velocity (the last command wins).
Trajectories: each joint passes through its keyframes at their times, starting from where it is, with
linear or Bezier-like timing; Bezier uses monotone cubic (Fritsch-Carlson) segments, so the joint is smooth
at the keyframes and never overshoots them.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Sequence

import numpy as np

from dec_common.pepper import JOINTS, REST_POSE


@dataclass
class _Track:
    times: np.ndarray    # seconds from the trajectory start, including t=0
    angles: np.ndarray
    slopes: Optional[np.ndarray]  # None: linear

    def value(self, t: float) -> float:
        if t >= self.times[-1]:
            return float(self.angles[-1])
        k = int(np.searchsorted(self.times, t, side="right") - 1)
        t0, t1 = self.times[k], self.times[k + 1]
        a0, a1 = self.angles[k], self.angles[k + 1]
        s = (t - t0) / (t1 - t0)
        if self.slopes is None:
            return float(a0 + (a1 - a0) * s)
        h = t1 - t0
        m0, m1 = self.slopes[k] * h, self.slopes[k + 1] * h
        s2, s3 = s * s, s * s * s
        return float((2 * s3 - 3 * s2 + 1) * a0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * a1
                     + (s3 - s2) * m1)


def monotone_slopes(times: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """Fritsch-Carlson tangents: zero at the ends and at local extrema, so segments do not overshoot."""
    h = np.diff(times)
    delta = np.diff(angles) / h
    m = np.zeros_like(angles)
    for k in range(1, len(angles) - 1):
        if delta[k - 1] * delta[k] > 0:
            w1, w2 = 2 * h[k] + h[k - 1], h[k] + 2 * h[k - 1]
            m[k] = (w1 + w2) / (w1 / delta[k - 1] + w2 / delta[k])
    return m


class JointSim:
    """Angles of every Pepper joint, advanced by ``step(dt)``."""

    def __init__(self, initial: Optional[dict[str, float]] = None):
        self.angles = dict(REST_POSE)
        if initial:
            self.angles.update(initial)
        self.velocities = {name: 0.0 for name in self.angles}
        self._targets: dict[str, tuple[float, float]] = {}   # name -> (target, velocity rad/s)
        self._tracks: dict[str, _Track] = {}
        self._track_time = 0.0

    def set_angles(self, names: Sequence[str], angles: Sequence[float], speed: float) -> None:
        """Move joints toward angles at speed (fraction of max velocity, clamped to 0.01..1)."""
        speed = min(1.0, max(0.01, float(speed)))
        for name, angle in zip(names, angles):
            self._tracks.pop(name, None)
            self._targets[name] = (JOINTS[name].clamp(float(angle)), speed * JOINTS[name].max_velocity)

    def set_trajectory(self, names: Sequence[str], keyframes: Sequence[Sequence[float]],
                       times: Sequence[Sequence[float]], bezier: bool = True) -> float:
        """Start a trajectory; returns its duration. keyframes[i] and times[i] belong to names[i]."""
        duration = 0.0
        for name, angles, ts in zip(names, keyframes, times):
            self._targets.pop(name, None)
            t = np.concatenate([[0.0], np.asarray(ts, dtype=float)])
            a = np.concatenate([[self.angles[name]], np.clip(np.asarray(angles, dtype=float),
                                                             JOINTS[name].lower, JOINTS[name].upper)])
            self._tracks[name] = _Track(t, a, monotone_slopes(t, a) if bezier else None)
            duration = max(duration, float(t[-1]))
        self._track_time = 0.0
        return duration

    @property
    def moving(self) -> bool:
        """True while any joint has a target it has not reached or a trajectory running."""
        return bool(self._targets) or bool(self._tracks)

    def step(self, dt: float) -> None:
        """Advance the simulation by dt seconds."""
        for name in self.velocities:
            if name not in self._targets and name not in self._tracks:
                self.velocities[name] = 0.0
        self._track_time += dt
        for name, track in list(self._tracks.items()):
            new = track.value(self._track_time)
            self.velocities[name] = (new - self.angles[name]) / dt if dt > 0 else 0.0
            self.angles[name] = new
            if self._track_time >= track.times[-1]:
                del self._tracks[name]
        for name, (target, velocity) in list(self._targets.items()):
            current = self.angles[name]
            delta = target - current
            max_step = velocity * dt
            if abs(delta) <= max_step:
                self.angles[name] = target
                self.velocities[name] = delta / dt if dt > 0 else 0.0
                del self._targets[name]
            else:
                self.angles[name] = current + np.sign(delta) * max_step
                self.velocities[name] = np.sign(delta) * velocity
