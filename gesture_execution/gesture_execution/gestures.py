"""Gesture definitions: load data/gesture.yaml, check every keyframe against Pepper's limits (no rclpy)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import yaml

from dec_common.pepper import JOINTS

LIMB_JOINTS = {
    "RArm": ("RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw"),
    "LArm": ("LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw"),
    "Leg": ("HipPitch", "HipRoll", "KneePitch"),
}


class GestureError(ValueError):
    """A gesture file that cannot be read at all."""


@dataclass(frozen=True)
class GestureDefinition:
    name: str
    joints: tuple[str, ...]              # joint names, in the order of keyframes below
    keyframes: tuple[tuple[float, ...], ...]   # per joint
    times: tuple[tuple[float, ...], ...]       # per joint, seconds, strictly increasing

    @property
    def duration(self) -> float:
        return max(t[-1] for t in self.times)


def _check(name: str, spec: dict) -> GestureDefinition:
    limbs = spec.get("joints")
    angles, times = spec.get("joint_angles") or {}, spec.get("times") or {}
    if not isinstance(limbs, list) or not limbs:
        raise ValueError("'joints' must list the limbs (RArm, LArm, Leg)")
    joint_names, keyframes, joint_times = [], [], []
    for limb in limbs:
        if limb not in LIMB_JOINTS:
            raise ValueError(f"unknown limb '{limb}' (limbs: {', '.join(LIMB_JOINTS)})")
        rows, ts = angles.get(limb), times.get(limb)
        if not rows or not ts:
            raise ValueError(f"limb {limb} needs joint_angles and times")
        if len(rows) != len(ts):
            raise ValueError(f"limb {limb}: {len(rows)} keyframes but {len(ts)} times")
        ts = [float(t) for t in ts]
        if ts[0] <= 0 or any(b <= a for a, b in zip(ts, ts[1:])) or any(math.isnan(t) for t in ts):
            raise ValueError(f"limb {limb}: times must be positive and strictly increasing, got {ts}")
        names = LIMB_JOINTS[limb]
        for k, row in enumerate(rows):
            if len(row) != len(names):
                raise ValueError(f"limb {limb} keyframe {k}: {len(row)} angles for {len(names)} joints")
            for joint, value in zip(names, row):
                j = JOINTS[joint]
                if not isinstance(value, (int, float)) or math.isnan(value) or not j.within(float(value)):
                    raise ValueError(f"limb {limb} keyframe {k}: {joint} = {value} is outside its limits "
                                     f"[{j.lower:.4f}, {j.upper:.4f}]")
        for i, joint in enumerate(names):
            joint_names.append(joint)
            keyframes.append(tuple(float(row[i]) for row in rows))
            joint_times.append(tuple(ts))
    return GestureDefinition(name, tuple(joint_names), tuple(keyframes), tuple(joint_times))


def load_gestures(path: str | Path) -> tuple[dict[str, GestureDefinition], list[str]]:
    """(valid gestures by name, problems): a bad gesture is reported with its name and skipped."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except (OSError, yaml.YAMLError) as exc:
        raise GestureError(f"{path}: cannot read gestures: {exc}") from exc
    gestures, problems = {}, []
    for name, spec in (data.get("gestures") or {}).items():
        try:
            gestures[str(name).lower()] = _check(str(name), spec or {})
        except (ValueError, TypeError) as exc:
            problems.append(f"gesture '{name}' skipped: {exc}")
    return gestures, problems
