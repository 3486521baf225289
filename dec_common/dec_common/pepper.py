"""Pepper's joints (NAOqi names, limits, maximum velocities, groups, the rest pose), LEDs, cameras and
laser (no rclpy).

Figures from the Pepper URDF (ros-naoqi pepper_description) and the DEC modules; see
docs/pepper_robot.md. Angles in radians; hands are an open fraction 0..1.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Sequence


@dataclass(frozen=True)
class Joint:
    """One actuated joint."""
    name: str
    lower: float
    upper: float
    max_velocity: float  # rad/s (hands: fraction/s)
    continuous: bool = False

    def clamp(self, angle: float) -> float:
        return angle if self.continuous else min(self.upper, max(self.lower, angle))

    def within(self, angle: float, tolerance: float = 1e-6) -> bool:
        return self.continuous or self.lower - tolerance <= angle <= self.upper + tolerance


_ARM = 2.08567
_ROLL = (0.00872665, 1.56207)
JOINTS: dict[str, Joint] = {j.name: j for j in (
    Joint("HeadYaw", -_ARM, _ARM, 7.34),
    Joint("HeadPitch", -0.706858, 0.637045, 9.23),
    Joint("HipRoll", -0.514872, 0.514872, 2.27),
    Joint("HipPitch", -1.03847, 1.03847, 2.93),
    Joint("KneePitch", -0.514872, 0.514872, 2.93),
    Joint("LShoulderPitch", -_ARM, _ARM, 7.34),
    Joint("LShoulderRoll", _ROLL[0], _ROLL[1], 9.23),
    Joint("LElbowYaw", -_ARM, _ARM, 7.34),
    Joint("LElbowRoll", -_ROLL[1], -_ROLL[0], 9.23),
    Joint("LWristYaw", -1.82387, 1.82387, 17.38),
    Joint("LHand", 0.02, 0.98, 12.56),
    Joint("RShoulderPitch", -_ARM, _ARM, 7.34),
    Joint("RShoulderRoll", -_ROLL[1], -_ROLL[0], 9.23),
    Joint("RElbowYaw", -_ARM, _ARM, 7.34),
    Joint("RElbowRoll", _ROLL[0], _ROLL[1], 9.23),
    Joint("RWristYaw", -1.82387, 1.82387, 17.38),
    Joint("RHand", 0.02, 0.98, 12.56),
    Joint("WheelFL", -math.inf, math.inf, 20.0, continuous=True),
    Joint("WheelFR", -math.inf, math.inf, 20.0, continuous=True),
    Joint("WheelB", -math.inf, math.inf, 20.0, continuous=True),
)}

#: joints a command may move (the wheels follow the base)
COMMANDABLE = tuple(n for n, j in JOINTS.items() if not j.continuous)
WHEELS = ("WheelFL", "WheelFR", "WheelB")

GROUPS: dict[str, tuple[str, ...]] = {
    "Head": ("HeadYaw", "HeadPitch"),
    "LArm": ("LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw", "LHand"),
    "RArm": ("RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw", "RHand"),
    "Leg": ("HipRoll", "HipPitch", "KneePitch"),
}
GROUPS["Arms"] = GROUPS["LArm"] + GROUPS["RArm"]
GROUPS["Body"] = COMMANDABLE
GROUPS["JointActuators"] = COMMANDABLE

#: the rest ("home") pose the DEC animate behaviour returns to
REST_POSE: dict[str, float] = {
    "HeadYaw": 0.0, "HeadPitch": -0.2,
    "HipRoll": -0.00766, "HipPitch": 0.0107, "KneePitch": 0.03221,
    "LShoulderPitch": 1.7625, "LShoulderRoll": 0.09970, "LElbowYaw": -1.7150, "LElbowRoll": -0.1334,
    "LWristYaw": 0.06592, "LHand": 0.67,
    "RShoulderPitch": 1.7410, "RShoulderRoll": -0.09664, "RElbowYaw": 1.6981, "RElbowRoll": 0.09664,
    "RWristYaw": -0.05679, "RHand": 0.67,
    "WheelFL": 0.0, "WheelFR": 0.0, "WheelB": 0.0,
}

#: base limits NAOqi applies (m/s, rad/s)
BASE_MAX_LINEAR = 0.35
BASE_MAX_ANGULAR = 1.0


def expand_names(names: Sequence[str]) -> list[str]:
    """Joint names with group keywords ('Head', 'RArm', 'Body', ...) expanded, order kept."""
    out: list[str] = []
    for name in names:
        out.extend(GROUPS.get(name, (name,)))
    return out


@dataclass
class CommandCheck:
    """The outcome of checking a joint command: what may be sent, what was changed, what was refused."""
    names: list[str]
    angles: list[float]
    clamped: list[str]   # "RShoulderRoll 0.10 -> -0.0087" style notes
    rejected: list[str]  # reasons for entries that were dropped

    @property
    def ok(self) -> bool:
        return not self.rejected


def check_command(names: Sequence[str], angles: Iterable[float], relative: bool = False,
                  current: dict[str, float] | None = None) -> CommandCheck:
    """Validate a joint command: unknown names, wheels, NaN and length mismatches are rejected; angles
    outside the limits are clamped (relative commands are checked against current + delta)."""
    names = list(names)
    angles = [float(a) for a in angles]
    expanded = expand_names(names)
    if len(angles) == 1 and len(expanded) > 1:
        angles = angles * len(expanded)
    if len(expanded) != len(angles):
        return CommandCheck([], [], [], [f"{len(expanded)} joint names but {len(angles)} angles"])
    out_names, out_angles, clamped, rejected = [], [], [], []
    for name, angle in zip(expanded, angles):
        joint = JOINTS.get(name)
        if joint is None:
            rejected.append(f"unknown joint name '{name}'")
            continue
        if joint.continuous:
            rejected.append(f"joint '{name}' is a wheel; move the base with cmd_vel")
            continue
        if math.isnan(angle) or math.isinf(angle):
            rejected.append(f"joint '{name}': angle {angle} is not a number")
            continue
        target = angle + (current or {}).get(name, 0.0) if relative else angle
        limited = joint.clamp(target)
        if abs(limited - target) > 1e-9:
            clamped.append(f"{name} {target:.4f} -> {limited:.4f} (limits {joint.lower:.4f}..{joint.upper:.4f})")
        out_names.append(name)
        out_angles.append(limited - (current or {}).get(name, 0.0) if relative else limited)
    return CommandCheck(out_names, out_angles, clamped, rejected)


# ---------------------------------------------------------------------- LEDs
FACE_RIGHT = tuple(f"FaceLedRight{i}" for i in range(8))
FACE_LEFT = tuple(f"FaceLedLeft{i}" for i in range(8))
EARS = tuple(f"RightEarLed{i}" for i in range(1, 11)) + tuple(f"LeftEarLed{i}" for i in range(1, 11))
CHEST = ("ChestLedRed", "ChestLedGreen", "ChestLedBlue")
LED_GROUPS = {
    "FaceLeds": FACE_RIGHT + FACE_LEFT, "FaceLedsRight": FACE_RIGHT, "FaceLedsLeft": FACE_LEFT,
    "RightFaceLeds": FACE_RIGHT, "LeftFaceLeds": FACE_LEFT,
    "EarLeds": EARS, "ChestLeds": CHEST, "AllLeds": FACE_RIGHT + FACE_LEFT + EARS + CHEST,
}
ALL_LEDS = LED_GROUPS["AllLeds"]
#: the groups under their ALLeds names (FaceLedsRight and FaceLedsLeft are older spellings)
ALLEDS_GROUPS = ("FaceLeds", "RightFaceLeds", "LeftFaceLeds", "EarLeds", "ChestLeds", "AllLeds")


class LedError(ValueError):
    """An LED or group name NAOqi does not know."""


LED_LIST_SEPARATOR = ","


def resolve_leds(target: str) -> tuple[str, ...]:
    """LED names of a group, a single LED name, or several of them separated by commas (the LEDs of each, in
    order, each once); LedError for an unknown name."""
    if target in LED_GROUPS:
        return LED_GROUPS[target]
    if target in ALL_LEDS:
        return (target,)
    parts = [part.strip() for part in target.split(LED_LIST_SEPARATOR)]
    if len(parts) > 1 and all(parts):
        return tuple(dict.fromkeys(led for part in parts for led in resolve_leds(part)))
    raise LedError(f"unknown LED or group '{target}' (groups: {', '.join(LED_GROUPS)}; or a single LED "
                   f"such as FaceLedRight1; or several separated by commas)")


def led_target(leds: Sequence[str]) -> str:
    """The one RunLed target for a set of LEDs: the group name when they are exactly a group, else the names
    joined by commas (one goal for all of them instead of one per LED)."""
    wanted = set(leds)
    for group in ALLEDS_GROUPS:
        if set(LED_GROUPS[group]) == wanted and len(LED_GROUPS[group]) == len(leds):
            return group
    return LED_LIST_SEPARATOR.join(leds)


# ---------------------------------------------------------------------- cameras and laser
PEPPER_FRONT_FOV = (55.20, 44.30)         # top camera, degrees, horizontal x vertical
REALSENSE_FOV = (69.50, 42.50)            # the RealSense colour camera some DEC robots carry


@dataclass
class CameraModel:
    """A pinhole camera from its field of view (no distortion)."""
    width: int
    height: int
    hfov_deg: float
    vfov_deg: float

    @property
    def fx(self) -> float:
        return (self.width / 2.0) / math.tan(math.radians(self.hfov_deg) / 2.0)

    @property
    def fy(self) -> float:
        return (self.height / 2.0) / math.tan(math.radians(self.vfov_deg) / 2.0)

    @property
    def cx(self) -> float:
        return (self.width - 1) / 2.0

    @property
    def cy(self) -> float:
        return (self.height - 1) / 2.0

    def K(self) -> list[float]:  # noqa: N802 (the camera matrix's usual name)
        return [self.fx, 0.0, self.cx, 0.0, self.fy, self.cy, 0.0, 0.0, 1.0]


def colour_camera(camera_type: str, width: int, height: int) -> CameraModel:
    """The colour camera of ``camera_type`` (pepper: the top camera; realsense) at an image size."""
    return CameraModel(width, height, *(PEPPER_FRONT_FOV if camera_type == "pepper" else REALSENSE_FOV))


@dataclass(frozen=True)
class LaserGeometry:
    """A planar scan at the base: ``beams`` angles evenly from ``angle_min`` to ``angle_max`` (rad)."""
    angle_min: float
    angle_max: float
    beams: int
    range_min: float
    range_max: float

    @property
    def increment(self) -> float:
        return (self.angle_max - self.angle_min) / (self.beams - 1)

    def angles(self):
        import numpy as np
        return np.linspace(self.angle_min, self.angle_max, self.beams)


#: the base lasers as one scan: +-120 degrees, 121 beams, 0.1..5 m
PEPPER_LASER = LaserGeometry(-2.0944, 2.0944, 121, 0.1, 5.0)
