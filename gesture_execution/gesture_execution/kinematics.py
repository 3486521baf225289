"""Pepper's arms as a kinematic chain written from the published figures (docs/pepper_robot.md, also as a
URDF: ``pepper_arms_urdf``), forward kinematics and pointing inverse kinematics (numpy, no rclpy)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Mapping, Optional

import numpy as np

from dec_common import pepper_body
from dec_common.pepper import JOINTS

SHOULDER = (-0.057, 0.14974, 0.08682)     # torso frame, left arm (right: y negated)
ELBOW_OFFSET = (0.1812, 0.015, 0.00013)   # bicep frame, left (right: y negated)
ELBOW_TILT = -0.157079                    # rad about y (rpy of the ElbowYaw joint)
FOREARM = 0.15                            # elbow roll to wrist (m)
HAND = 0.025                              # wrist to the hand (m)
POINTER = 0.07                            # wrist to the finger tips used as the pointing end (m)
TORSO_HEIGHT = pepper_body.TORSO_HEIGHT    # torso above the floor at zero leg angles (m)
HEAD_OFFSET = (-0.038, 0.0, 0.1699)       # HeadYaw joint in the torso frame
ARM_JOINTS = ("ShoulderPitch", "ShoulderRoll", "ElbowYaw", "ElbowRoll", "WristYaw")


def _limit(name: str) -> str:
    j = JOINTS[name]
    return f'<limit lower="{j.lower}" upper="{j.upper}" effort="1" velocity="{j.max_velocity}"/>'


def _arm(side: str) -> str:
    s = 1.0 if side == "L" else -1.0
    sx, sy, sz = SHOULDER
    ex, ey, ez = ELBOW_OFFSET
    links = "".join(f'<link name="{side}{n}"/>' for n in ("Shoulder", "Bicep", "Elbow", "ForeArm", "Wrist",
                                                            "Hand", "Pointer"))
    return f"""
  {links}
  <joint name="{side}ShoulderPitch" type="revolute"><parent link="torso"/><child link="{side}Shoulder"/>
    <origin xyz="{sx} {s * sy} {sz}" rpy="0 0 0"/><axis xyz="0 1 0"/>{_limit(side + "ShoulderPitch")}</joint>
  <joint name="{side}ShoulderRoll" type="revolute"><parent link="{side}Shoulder"/><child link="{side}Bicep"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>{_limit(side + "ShoulderRoll")}</joint>
  <joint name="{side}ElbowYaw" type="revolute"><parent link="{side}Bicep"/><child link="{side}Elbow"/>
    <origin xyz="{ex} {s * ey} {ez}" rpy="0 {ELBOW_TILT} 0"/><axis xyz="1 0 0"/>{_limit(side + "ElbowYaw")}</joint>
  <joint name="{side}ElbowRoll" type="revolute"><parent link="{side}Elbow"/><child link="{side}ForeArm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>{_limit(side + "ElbowRoll")}</joint>
  <joint name="{side}WristYaw" type="revolute"><parent link="{side}ForeArm"/><child link="{side}Wrist"/>
    <origin xyz="{FOREARM} 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>{_limit(side + "WristYaw")}</joint>
  <joint name="{side}HandFixed" type="fixed"><parent link="{side}Wrist"/><child link="{side}Hand"/>
    <origin xyz="{HAND} 0 0" rpy="0 0 0"/></joint>
  <joint name="{side}PointerFixed" type="fixed"><parent link="{side}Wrist"/><child link="{side}Pointer"/>
    <origin xyz="{POINTER} 0 0" rpy="0 0 0"/></joint>"""


def pepper_arms_urdf() -> str:
    """The kinematic URDF of Pepper's torso and both arms (no inertias or meshes)."""
    return (f'<?xml version="1.0"?>\n<robot name="pepper_arms">\n  <link name="torso"/>'
            f'{_arm("L")}{_arm("R")}\n</robot>\n')


@dataclass
class PointingSolution:
    side: str                      # "L" or "R"
    joints: dict[str, float]       # arm joint angles
    error_deg: float               # angle between the arm ray and the target direction
    reachable: bool


def _rot(axis: str, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    if axis == "x":
        return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    if axis == "y":
        return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


_TILT = _rot("y", ELBOW_TILT)


class PepperArms:
    """Forward kinematics and pointing IK of both arms (torso frame: x forward, y left, z up): the chain of
    ``pepper_arms_urdf`` composed in numpy (a few 3x3 products per call; a rigid-body library would cost
    the node some 40 MB of resident memory for the same five joints per arm)."""

    def __init__(self):
        self._q = {f"{side}{joint}": 0.0 for side in "LR" for joint in ARM_JOINTS}
        self._positions: dict[str, np.ndarray] = {}
        self._update()

    def _update(self) -> None:
        for side, sign in (("L", 1.0), ("R", -1.0)):
            q = {joint: self._q[side + joint] for joint in ARM_JOINTS}
            p = np.array([SHOULDER[0], sign * SHOULDER[1], SHOULDER[2]])
            self._positions[side + "Shoulder"] = p
            rot = _rot("y", q["ShoulderPitch"]) @ _rot("z", q["ShoulderRoll"])
            p = p + rot @ np.array([ELBOW_OFFSET[0], sign * ELBOW_OFFSET[1], ELBOW_OFFSET[2]])
            self._positions[side + "Elbow"] = p
            rot = rot @ _TILT @ _rot("x", q["ElbowYaw"]) @ _rot("z", q["ElbowRoll"])
            p = p + rot[:, 0] * FOREARM
            self._positions[side + "Wrist"] = p
            rot = rot @ _rot("x", q["WristYaw"])
            self._positions[side + "Hand"] = p + rot[:, 0] * HAND
            self._positions[side + "Pointer"] = p + rot[:, 0] * POINTER

    def _set(self, angles: dict[str, float]) -> None:
        changed = False
        for name, value in angles.items():
            if name in self._q and self._q[name] != value:
                self._q[name] = float(value)
                changed = True
        if changed:
            self._update()

    def position(self, frame: str, angles: Optional[dict[str, float]] = None) -> np.ndarray:
        """Position of a frame (e.g. 'RElbow', 'LPointer') in the torso frame."""
        self._set(angles or {})
        return self._positions[frame].copy()

    def shoulder(self, side: str) -> np.ndarray:
        return self.position(f"{side}Shoulder")

    def ray(self, side: str, angles: dict[str, float]) -> np.ndarray:
        """Unit vector from the shoulder to the pointer tip."""
        self._set(angles)
        v = self._positions[f"{side}Pointer"] - self._positions[f"{side}Shoulder"]
        return v / np.linalg.norm(v)

    @staticmethod
    def pointing_pose(side: str) -> dict[str, float]:
        """The fixed joints of a pointing arm: elbow straight, forearm turned palm up."""
        if side == "R":
            return {"RElbowYaw": 1.5, "RElbowRoll": JOINTS["RElbowRoll"].lower, "RWristYaw": 0.0}
        return {"LElbowYaw": -1.5, "LElbowRoll": JOINTS["LElbowRoll"].upper, "LWristYaw": 0.0}

    def solve_pointing(self, target: np.ndarray, side: Optional[str] = None, iterations: int = 40) -> PointingSolution:
        """Shoulder pitch and roll that point the straight arm at ``target`` (torso frame, metres)."""
        target = np.asarray(target, dtype=float)
        if side is None:   # the arm on the target's side; the other one only if that fails
            first = "L" if target[1] >= 0 else "R"
            solution = self.solve_pointing(target, first, iterations)
            if solution.reachable:
                return solution
            other = self.solve_pointing(target, "R" if first == "L" else "L", iterations)
            return min((solution, other), key=lambda sol: sol.error_deg)
        pitch_name, roll_name = f"{side}ShoulderPitch", f"{side}ShoulderRoll"
        fixed = self.pointing_pose(side)
        shoulder = self.shoulder(side)
        d = target - shoulder
        d = d / np.linalg.norm(d)
        # analytic start: the arm points along x at zero, pitch about y, roll about z
        roll = math.asin(max(-1.0, min(1.0, d[1])))
        pitch = math.atan2(-d[2], d[0])
        q = np.array([pitch, roll])
        lo = np.array([JOINTS[pitch_name].lower, JOINTS[roll_name].lower])
        hi = np.array([JOINTS[pitch_name].upper, JOINTS[roll_name].upper])
        q = np.clip(q, lo, hi)

        def residual(qv):
            angles = dict(fixed)
            angles[pitch_name], angles[roll_name] = float(qv[0]), float(qv[1])
            return self.ray(side, angles) - d

        for _ in range(iterations):
            r = residual(q)
            if np.linalg.norm(r) < 1e-6:
                break
            eps = 1e-5
            jac = np.stack([(residual(q + np.array([eps, 0])) - r) / eps,
                            (residual(q + np.array([0, eps])) - r) / eps], axis=1)
            step = np.linalg.lstsq(jac.T @ jac + 1e-6 * np.eye(2), -jac.T @ r, rcond=None)[0]
            q = np.clip(q + step, lo, hi)
        angles = dict(fixed)
        angles[pitch_name], angles[roll_name] = float(q[0]), float(q[1])
        ray = self.ray(side, angles)
        error = math.degrees(math.acos(max(-1.0, min(1.0, float(ray @ d)))))
        return PointingSolution(side, angles, error, error < 2.0)


def world_to_torso(target_xyz, robot_x: float, robot_y: float, robot_theta: float,
                   legs: Optional[Mapping[str, float]] = None) -> np.ndarray:
    """A map-frame point (z above the floor) in the torso frame of a robot at (x, y, theta) whose torso
    leans with the leg angles in ``legs`` (HipRoll, HipPitch, KneePitch; none: upright)."""
    return pepper_body.world_to_torso(target_xyz, robot_x, robot_y, robot_theta, legs or {})


def head_angles(target_torso: np.ndarray) -> tuple[float, float]:
    """HeadYaw and HeadPitch (NAOqi signs: pitch positive looks down) to look at a torso-frame point."""
    v = np.asarray(target_torso) - np.array(HEAD_OFFSET) - np.array([0.0, 0.0, 0.1])
    yaw = math.atan2(v[1], v[0])
    pitch = -math.atan2(v[2], math.hypot(v[0], v[1]))
    return (max(JOINTS["HeadYaw"].lower, min(JOINTS["HeadYaw"].upper, yaw)),
            max(JOINTS["HeadPitch"].lower, min(JOINTS["HeadPitch"].upper, pitch)))


@lru_cache(maxsize=1)
def arms() -> PepperArms:
    return PepperArms()
