"""Location mode without ROS: the head yaw/pitch that look at a point of the map from the robot's pose."""
from __future__ import annotations

import math
from typing import Optional

CAMERA_HEIGHT = 1.15     # Pepper's head camera above the floor (m)


def location_angles(target: tuple[float, float, float], x: float, y: float, theta: float,
                    camera_height: float = CAMERA_HEIGHT) -> tuple[float, float]:
    """Head (yaw, pitch) toward map point ``target`` (x, y, z in m) for a robot at (x, y) heading theta:
    yaw relative to the heading in [-pi, pi], pitch in NAOqi's sign (positive looks down)."""
    dx, dy = target[0] - x, target[1] - y
    yaw = math.remainder(math.atan2(dy, dx) - theta, 2 * math.pi)
    pitch = -math.atan2(target[2] - camera_height, math.hypot(dx, dy))
    return yaw, pitch


def location_error(location: tuple[float, float, float]) -> Optional[str]:
    """Why a location request is refused (None: it is fine)."""
    if not all(math.isfinite(v) for v in location):
        return f"location {location} must be finite numbers"
    return None
