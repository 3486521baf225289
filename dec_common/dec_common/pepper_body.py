"""Pepper's leg and head chain (docs/pepper_robot.md): where the torso, the head and the head cameras are
for given joint angles, with the base on the floor (numpy, no rclpy).

The URDF's root is the torso; HipRoll (x axis) sits 0.139 m below it, HipPitch (y) 0.079 m below that,
KneePitch (y) 0.268 m further down and base_footprint 0.334 m below the knee. With the base standing on
the floor the torso pose is the inverse of that chain, so a positive HipPitch tilts the torso back and a
negative one leans it forward (a bow).
"""
from __future__ import annotations

import math
from typing import Mapping

import numpy as np

HIP_ROLL_OFFSET = 0.139      # torso -> HipRoll joint, down (m)
HIP_PITCH_OFFSET = 0.079     # Hip -> HipPitch joint, down (m)
KNEE_OFFSET = 0.268          # Pelvis -> KneePitch joint, down (m)
BASE_OFFSET = 0.334          # Tibia -> base_footprint, down (m)
TORSO_HEIGHT = HIP_ROLL_OFFSET + HIP_PITCH_OFFSET + KNEE_OFFSET + BASE_OFFSET   # 0.820 m at zero angles
NECK_OFFSET = np.array([-0.038, 0.0, 0.1699])       # HeadYaw joint in the torso frame
CAMERA_OFFSETS = {"top": np.array([0.0868, 0.0, 0.1631]), "bottom": np.array([0.0936, 0.0, 0.0616]),
                  "depth": np.array([0.05138, 0.039, 0.1194])}
CAMERA_PITCH = {"top": 0.0, "bottom": 0.698, "depth": 0.0}   # optical axis below the head's x axis (rad)


def rot_x(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _leg(angles: Mapping[str, float]) -> tuple[float, float, float]:
    return (float(angles.get("HipRoll", 0.0)), float(angles.get("HipPitch", 0.0)),
            float(angles.get("KneePitch", 0.0)))


def torso_in_base(angles: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """(position, rotation) of the torso frame in base_footprint for the leg angles in ``angles``
    (HipRoll, HipPitch, KneePitch; missing ones count as 0)."""
    hip_roll, hip_pitch, knee = _leg(angles)
    # base in the torso frame, down the chain
    rot = rot_x(hip_roll)
    pos = np.array([0.0, 0.0, -HIP_ROLL_OFFSET])
    pos = pos + rot @ [0.0, 0.0, -HIP_PITCH_OFFSET]
    rot = rot @ rot_y(hip_pitch)
    pos = pos + rot @ [0.0, 0.0, -KNEE_OFFSET]
    rot = rot @ rot_y(knee)
    pos = pos + rot @ [0.0, 0.0, -BASE_OFFSET]
    inv = rot.T
    return -inv @ pos, inv


def torso_in_world(x: float, y: float, theta: float,
                   angles: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """(position, rotation) of the torso in the map frame for a base at (x, y, theta) on the floor."""
    p, r = torso_in_base(angles)
    rb = rot_z(theta)
    return np.array([x, y, 0.0]) + rb @ p, rb @ r


def head_in_world(x: float, y: float, theta: float,
                  angles: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """(position, rotation) of the head frame (at the neck joint, after HeadYaw and HeadPitch; NAOqi
    signs: positive pitch looks down) in the map frame."""
    p, r = torso_in_world(x, y, theta, angles)
    r_head = r @ rot_z(float(angles.get("HeadYaw", 0.0))) @ rot_y(float(angles.get("HeadPitch", 0.0)))
    return p + r @ NECK_OFFSET, r_head


def camera_in_world(x: float, y: float, theta: float, angles: Mapping[str, float],
                    camera: str = "top") -> tuple[np.ndarray, np.ndarray]:
    """(position, world-from-camera-body rotation; body x along the optical axis, y left, z up) of a head
    camera for a base pose and joint angles."""
    p, r = head_in_world(x, y, theta, angles)
    return p + r @ CAMERA_OFFSETS[camera], r @ rot_y(CAMERA_PITCH[camera])


def world_to_torso(point, x: float, y: float, theta: float, angles: Mapping[str, float]) -> np.ndarray:
    """A map-frame point (z above the floor) in the torso frame."""
    p, r = torso_in_world(x, y, theta, angles)
    return r.T @ (np.asarray(point, dtype=float) - p)


def torso_to_world(point, x: float, y: float, theta: float, angles: Mapping[str, float]) -> np.ndarray:
    """A torso-frame point in the map frame."""
    p, r = torso_in_world(x, y, theta, angles)
    return p + r @ np.asarray(point, dtype=float)
