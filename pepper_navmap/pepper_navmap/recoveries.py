"""Recovery behaviours (no rclpy): wait, spin, back up; the navigator replans after each.

Each behaviour is stepped at the control rate with the robot's pose and returns a velocity and whether it
is running, succeeded or failed. Back-up checks the costmap behind the robot and fails instead of
driving into something. ``RecoverySequence`` hands them out in Nav2's round-robin order.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np

from dec_common.geometry import wrap_angle

from .costmap import INSCRIBED, NO_INFORMATION, Costmap

RUNNING, SUCCEEDED, FAILED = "running", "succeeded", "failed"


@dataclass
class RecoveryStep:
    vx: float
    wz: float
    state: str


class Recovery:
    name = "recovery"

    def start(self, now: float, pose: tuple[float, float, float]) -> None:
        self.started = now
        self.start_pose = pose

    def step(self, now: float, pose: tuple[float, float, float], costmap: Optional[Costmap]) -> RecoveryStep:
        raise NotImplementedError


class Wait(Recovery):
    """Stand still for ``duration`` s (people walking away, a door opening)."""
    name = "wait"

    def __init__(self, duration: float = 5.0):
        self.duration = duration

    def step(self, now, pose, costmap) -> RecoveryStep:
        return RecoveryStep(0.0, 0.0, SUCCEEDED if now - self.started >= self.duration else RUNNING)


class Spin(Recovery):
    """Turn in place by ``angle`` rad (fresh laser view all round) at up to ``speed`` rad/s."""
    name = "spin"

    def __init__(self, angle: float = math.pi / 2, speed: float = 0.5, timeout: float = 15.0):
        self.angle, self.speed, self.timeout = angle, speed, timeout

    def start(self, now, pose) -> None:
        super().start(now, pose)
        self._turned = 0.0
        self._last_yaw = pose[2]

    def step(self, now, pose, costmap) -> RecoveryStep:
        self._turned += abs(wrap_angle(pose[2] - self._last_yaw))
        self._last_yaw = pose[2]
        if self._turned >= abs(self.angle) - 0.05:
            return RecoveryStep(0.0, 0.0, SUCCEEDED)
        if now - self.started > self.timeout:
            return RecoveryStep(0.0, 0.0, FAILED)
        remaining = abs(self.angle) - self._turned
        return RecoveryStep(0.0, math.copysign(min(self.speed, max(0.15, remaining)), self.angle), RUNNING)


class BackUp(Recovery):
    """Drive ``distance`` m straight backwards at ``speed`` m/s, unless something is behind."""
    name = "backup"

    def __init__(self, distance: float = 0.3, speed: float = 0.1, timeout: float = 10.0):
        self.distance, self.speed, self.timeout = distance, speed, timeout

    def step(self, now, pose, costmap) -> RecoveryStep:
        x0, y0, _ = self.start_pose
        moved = math.hypot(pose[0] - x0, pose[1] - y0)
        if moved >= self.distance:
            return RecoveryStep(0.0, 0.0, SUCCEEDED)
        if now - self.started > self.timeout:
            return RecoveryStep(0.0, 0.0, FAILED)
        if costmap is not None:
            ahead = np.linspace(0.05, 0.25, 5)
            xs = pose[0] - ahead * math.cos(pose[2])
            ys = pose[1] - ahead * math.sin(pose[2])
            cost = costmap.cost_at(xs, ys)
            here = costmap.cost_at(np.array([pose[0]]), np.array([pose[1]]))[0]
            bad = (cost >= INSCRIBED) & (cost != NO_INFORMATION) & (cost > min(here, INSCRIBED - 1))
            if bad.any():
                return RecoveryStep(0.0, 0.0, FAILED)
        return RecoveryStep(-self.speed, 0.0, RUNNING)


class RecoverySequence:
    """Nav2's default round robin: wait, spin, wait, back up ... at most ``max_recoveries`` per goal."""

    def __init__(self, max_recoveries: int = 6, wait_duration: float = 5.0, spin_angle: float = math.pi / 2,
                 backup_distance: float = 0.3, backup_speed: float = 0.1, spin_speed: float = 0.5):
        self.max_recoveries = max_recoveries
        self._make = [lambda: Wait(wait_duration), lambda: Spin(spin_angle, spin_speed),
                      lambda: Wait(wait_duration), lambda: BackUp(backup_distance, backup_speed)]
        self.count = 0

    def reset(self) -> None:
        self.count = 0

    @property
    def exhausted(self) -> bool:
        return self.count >= self.max_recoveries

    def next(self) -> Recovery:
        behaviour = self._make[self.count % len(self._make)]()
        self.count += 1
        return behaviour
