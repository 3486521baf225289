"""Where the simulator's visitors appear in Pepper's top camera (no rclpy): the ground truth that replayed
bags are checked against (image column and optical depth of each visitor in view)."""
from __future__ import annotations

import math
from typing import Iterable

# Pepper's top camera sits this far ahead of the base centre at HeadPitch -0.2 (neck -0.038 m plus the
# camera's 0.0868 m tilted with the head): small against visitors 1.5-4 m away, kept for honesty
CAMERA_FORWARD_M = 0.015
EDGE_MARGIN_PX = 40.0


def visitors_in_view(robot: tuple[float, float, float], head_yaw: float, head_pitch: float,
                     visitors: Iterable[tuple[str, float, float]], fx: float, cx: float, width: int,
                     margin: float = EDGE_MARGIN_PX) -> dict[str, tuple[float, float]]:
    """{visitor id: (image column u in pixels, optical depth in metres)} of the visitors (id, x, y in the
    map) in view of the camera of a robot at (x, y, theta) with the given head angles; visitors within
    ``margin`` pixels of the image's side edges are left out (partly visible)."""
    x, y, theta = robot
    psi = theta + head_yaw
    cam_x = x + CAMERA_FORWARD_M * math.cos(theta)
    cam_y = y + CAMERA_FORWARD_M * math.sin(theta)
    out = {}
    for vid, vx, vy in visitors:
        dx, dy = vx - cam_x, vy - cam_y
        ahead = dx * math.cos(psi) + dy * math.sin(psi)
        right = dx * math.sin(psi) - dy * math.cos(psi)
        if ahead <= 0.3:
            continue
        # the optical depth of the billboard at camera height (the box core's centre is within ~0.1 m of
        # it: under 1 % of the depth)
        depth = ahead * math.cos(head_pitch)
        u = cx + fx * right / depth
        if margin <= u <= width - margin:
            out[vid] = (u, depth)
    return out
