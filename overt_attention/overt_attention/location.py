"""Location mode without ROS: the head yaw/pitch that point the head camera at a point of the map from the
robot's pose and joint angles (the camera's height and lean come from the kinematic chain, so a leaning
torso or a raised head is accounted for), and the base turn when the head cannot reach the point."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping, Optional

import numpy as np

from dec_common import pepper_body


def location_angles(target: tuple[float, float, float], x: float, y: float, theta: float,
                    joints: Optional[Mapping[str, float]] = None, iterations: int = 4) -> tuple[float, float]:
    """Head (yaw, pitch) that put map point ``target`` (x, y, z in m) on the top camera's optical axis for a
    robot at (x, y) heading theta with the leg angles in ``joints`` (missing: upright): yaw relative to the
    torso in [-pi, pi] (it may lie beyond the head's reach), pitch in NAOqi's sign (positive looks down)."""
    legs = dict(joints or {})
    p_torso, r_torso = pepper_body.torso_in_world(x, y, theta, legs)
    local = r_torso.T @ (np.asarray(target, dtype=float) - p_torso)      # target in the torso frame
    yaw = pitch = 0.0
    for _ in range(iterations):      # the camera sits ahead of and above the neck: refine from where it is
        r_head = pepper_body.rot_z(yaw) @ pepper_body.rot_y(pitch)
        camera = pepper_body.NECK_OFFSET + r_head @ pepper_body.CAMERA_OFFSETS["top"]
        d = local - camera
        yaw = math.atan2(d[1], d[0])
        pitch = -math.atan2(d[2], math.hypot(d[0], d[1]))
    return math.remainder(yaw, 2 * math.pi), pitch


@dataclass
class LocationTurn:
    """Turn the base toward a location the head cannot reach: beyond ``max_head_yaw`` the base turns at
    ``speed`` (rad/s) until the target is ``hysteresis`` inside the reach again."""
    max_head_yaw: float
    speed: float
    hysteresis: float = 0.2
    turning: bool = False

    def update(self, yaw: float) -> Optional[float]:
        """The base velocity to send for a target at head ``yaw`` (rad): a turn, one 0.0 when it ends, or
        None (nothing to send)."""
        if abs(yaw) > self.max_head_yaw or (self.turning and abs(yaw) > self.max_head_yaw - self.hysteresis):
            self.turning = True
            return math.copysign(self.speed, yaw)
        if self.turning:
            self.turning = False
            return 0.0
        return None

    def stop(self) -> Optional[float]:
        """0.0 when a turn was running (the mode changed), else None."""
        was, self.turning = self.turning, False
        return 0.0 if was else None


def location_error(location: tuple[float, float, float]) -> Optional[str]:
    """Why a location request is refused (None: it is fine)."""
    if not all(math.isfinite(v) for v in location):
        return f"location {location} must be finite numbers"
    return None
