"""Kinematic joint simulation: setAngles-style targets and keyframed trajectories (no rclpy).

setAngles: a joint moves toward its target at ``speed`` x its maximum velocity (the last command wins).
Trajectories: each joint passes through its keyframes at their times, starting from where it is, with
linear or Bezier timing (dec_common.curves: smooth at the keyframes, never overshooting them).
"""
from __future__ import annotations

from typing import Optional, Sequence

import numpy as np

from dec_common.curves import KeyframeCurve
from dec_common.pepper import JOINTS, REST_POSE


class JointSim:
    """Angles of every Pepper joint, advanced by ``step(dt)``."""

    def __init__(self, initial: Optional[dict[str, float]] = None):
        self.angles = dict(REST_POSE)
        if initial:
            self.angles.update(initial)
        self.velocities = {name: 0.0 for name in self.angles}
        self._targets: dict[str, tuple[float, float]] = {}   # name -> (target, velocity rad/s)
        self._tracks: dict[str, KeyframeCurve] = {}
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
            self._tracks[name] = KeyframeCurve(t, a, smooth=bezier)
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
            new = float(track(self._track_time))
            self.velocities[name] = (new - self.angles[name]) / dt if dt > 0 else 0.0
            self.angles[name] = new
            if self._track_time >= track.duration:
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
