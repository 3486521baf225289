"""Turning ROS joint commands into validated backend calls (no rclpy)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

from dec_common.pepper import JOINTS, check_command, expand_names


class CommandError(ValueError):
    """A command that is refused; the message names the joint or field."""


@dataclass
class TrajectoryCommand:
    names: list[str]
    keyframes: list[list[float]]
    times: list[list[float]]
    clamped: list[str]


def joint_trajectory(names: Sequence[str], angles: Sequence[float], times: Sequence[float], relative: bool,
                     current: dict[str, float]) -> TrajectoryCommand:
    """Unflatten a JointAnglesTrajectory (joint-major keyframes) and check it against the limits.

    Unknown joints, NaN, mismatched lengths or non-increasing times raise CommandError; angles outside the
    limits are clamped and listed in ``clamped``.
    """
    names = expand_names(list(names))
    if not names:
        raise CommandError("joint_names is empty")
    if len(angles) != len(times):
        raise CommandError(f"joint_angles has {len(angles)} values but times has {len(times)}")
    if len(angles) % len(names) != 0 or not angles:
        raise CommandError(f"{len(angles)} joint_angles do not divide into {len(names)} joints")
    per_joint = len(angles) // len(names)
    keyframes, out_times, clamped = [], [], []
    for j, name in enumerate(names):
        rows = [float(a) for a in angles[j * per_joint:(j + 1) * per_joint]]
        ts = [float(t) for t in times[j * per_joint:(j + 1) * per_joint]]
        if any(math.isnan(t) or math.isinf(t) for t in ts) or ts[0] <= 0 or \
                any(b <= a for a, b in zip(ts, ts[1:])):
            raise CommandError(f"joint '{name}': times must be positive and strictly increasing, got {ts}")
        check = check_command([name] * per_joint, rows, relative, current)
        if not check.ok:
            raise CommandError("; ".join(sorted(set(check.rejected))))
        keyframes.append([a + current.get(name, 0.0) if relative else a for a in check.angles])
        out_times.append(ts)
        clamped.extend(check.clamped)
    return TrajectoryCommand(names, keyframes, out_times, clamped)


def pan_gains(pan: float) -> tuple[float, float]:
    """Left/right gains for a pan in -1..1 (constant power)."""
    angle = (max(-1.0, min(1.0, pan)) + 1.0) * math.pi / 4.0
    return min(1.0, math.sqrt(2) * math.cos(angle)), min(1.0, math.sqrt(2) * math.sin(angle))
