"""The pointing plan without ROS: whether the base turns before the arm points (target behind, too far to
the side, or out of a straight arm's reach) and to which heading, the base-turn speed law, the arm's hold
keyframes, and torso -> map for the markers."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping, Optional, Sequence

from dec_common import pepper_body
from dec_common.geometry import wrap_angle

HOLD_FRACTIONS = (0.35, 0.85)   # the arm reaches the pose at 35 % of the duration and holds it until 85 %
TURN_GAIN = 1.5                 # base turn speed per heading error (rad/s per rad)
MIN_TURN_SPEED = 0.08           # rad/s: slower commands do not move the base


@dataclass
class BaseTurns:
    """When and how the base turns for pointing (angles in rad, speed in rad/s)."""
    max_arm_azimuth: float      # targets further to the side (or behind) need a turn
    turn_to_azimuth: float      # where the target ends up after the turn, off the front on its side
    max_speed: float
    tolerance: float            # heading error at which a turn ends

    def heading_for(self, start_heading: float, azimuth: float, reachable: bool) -> Optional[float]:
        """The heading to turn to before pointing at a target at ``azimuth`` (torso frame, rad); None when
        the arm can point from here. A target dead ahead that the arm cannot reach goes to the left."""
        if abs(azimuth) <= self.max_arm_azimuth and reachable:
            return None
        offset = math.copysign(self.turn_to_azimuth, azimuth or 1.0)
        return wrap_angle(start_heading + azimuth - offset)

    def arrived(self, error: float) -> bool:
        return abs(error) < self.tolerance

    def speed(self, error: float) -> float:
        """Turn speed for a heading error (rad): proportional, limited, never below MIN_TURN_SPEED."""
        speed = max(-self.max_speed, min(self.max_speed, TURN_GAIN * error))
        if abs(speed) < MIN_TURN_SPEED:
            speed = math.copysign(MIN_TURN_SPEED, error)
        return float(speed)


def azimuth_of(local: Sequence[float]) -> float:
    """Bearing of a torso-frame point (rad, positive to the left)."""
    return math.atan2(local[1], local[0])


def hold_keyframes(joints: dict[str, float], duration: float) -> tuple[list[str], list[list[float]],
                                                                     list[list[float]]]:
    """(joint names, keyframes, times) that take the arm to ``joints`` and hold it there (HOLD_FRACTIONS
    of ``duration``); the trajectory planner adds the return to rest."""
    names = list(joints)
    keys = [[joints[j], joints[j]] for j in names]
    times = [[duration * HOLD_FRACTIONS[0], duration * HOLD_FRACTIONS[1]]] * len(names)
    return names, keys, times


def arm_name(side: str) -> str:
    return "left" if side == "L" else "right"


def torso_to_world(point: Sequence[float], robot_x: float, robot_y: float, robot_theta: float,
                   legs: Optional[Mapping[str, float]] = None) -> tuple[float, float, float]:
    """A torso-frame point in the map frame (z above the floor) for a robot at (x, y, theta) whose torso
    leans with the leg angles in ``legs`` (none: upright)."""
    return tuple(float(v) for v in pepper_body.torso_to_world(point, robot_x, robot_y, robot_theta, legs or {}))
