"""A minimal kinematic robot with a ray-cast laser and drifting odometry (no rclpy), for the package's
unit tests and navmap_tool's dry runs; the full simulator is the bridge's sim backend."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from dec_common.geometry import wrap_angle
from dec_common.occupancy_map import OCCUPIED, OccupancyMap


def cast_rays(occupancy: OccupancyMap, x: float, y: float, theta: float, angles: np.ndarray,
              max_range: float, circles: Sequence[tuple[float, float, float]] = ()) -> np.ndarray:
    """Ranges (m) to the first occupied cell (or disc) along each beam; max_range when nothing is hit."""
    steps = np.arange(0.0, max_range, occupancy.resolution / 2)
    world = theta + np.asarray(angles)
    px = x + np.outer(np.cos(world), steps)
    py = y + np.outer(np.sin(world), steps)
    row, col = occupancy.world_to_cell(px, py)
    h, w = occupancy.grid.shape
    inside = (row >= 0) & (row < h) & (col >= 0) & (col < w)
    hit = ~inside
    hit[inside] = occupancy.grid[row[inside], col[inside]] >= OCCUPIED
    for cx, cy, r in circles:
        hit |= (px - cx) ** 2 + (py - cy) ** 2 <= r * r
    first = np.where(hit.any(axis=1), hit.argmax(axis=1), len(steps))
    return np.where(first < len(steps), steps[np.minimum(first, len(steps) - 1)], max_range)


@dataclass
class ToyRobot:
    """True pose, accelerating toward commands, stopped by walls; odometry with scale error and yaw drift."""
    occupancy: OccupancyMap
    x: float = 0.0
    y: float = 0.0
    theta: float = 0.0
    radius: float = 0.25
    linear_accel: float = 0.6
    angular_accel: float = 2.0
    odom_scale_error: float = 0.0
    odom_yaw_drift: float = 0.0
    odom_noise: float = 0.0
    seed: int = 0
    v: float = 0.0
    w: float = 0.0
    collisions: int = 0
    odom: list = field(default_factory=lambda: [0.0, 0.0, 0.0])

    def __post_init__(self):
        self.rng = np.random.default_rng(self.seed)

    def step(self, vx: float, wz: float, dt: float, circles: Sequence[tuple[float, float, float]] = ()) -> None:
        def approach(cur, want, acc):
            d = want - cur
            return want if abs(d) <= acc * dt else cur + math.copysign(acc * dt, d)
        self.v = approach(self.v, vx, self.linear_accel)
        self.w = approach(self.w, wz, self.angular_accel)
        nx = self.x + self.v * math.cos(self.theta) * dt
        ny = self.y + self.v * math.sin(self.theta) * dt
        touching = any(math.hypot(nx - cx, ny - cy) < r + self.radius for cx, cy, r in circles)
        if self.v and (touching or not self.occupancy.disc_is_free(nx, ny, self.radius)):
            self.collisions += 1
            self.v = 0.0
            nx, ny = self.x, self.y
        moved = math.hypot(nx - self.x, ny - self.y)
        self.x, self.y, self.theta = nx, ny, wrap_angle(self.theta + self.w * dt)
        noise = self.rng.normal(0.0, self.odom_noise, 2) if self.odom_noise else (0.0, 0.0)
        mv = self.v * (1 + self.odom_scale_error) + noise[0]
        mw = self.w + noise[1] + self.odom_yaw_drift * moved / dt
        o = self.odom
        o[0] += mv * math.cos(o[2]) * dt
        o[1] += mv * math.sin(o[2]) * dt
        o[2] = wrap_angle(o[2] + mw * dt)

    @property
    def pose(self) -> tuple[float, float, float]:
        return self.x, self.y, self.theta
