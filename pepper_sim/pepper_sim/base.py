"""The omnidirectional base: /cmd_vel integrated with Pepper's limits, walls and visitors stop it (each
contact is recorded), odometry drifts."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Optional, Sequence

import numpy as np

from dec_common.geometry import wrap_angle
from dec_common.occupancy_map import OccupancyMap
from dec_common.pepper import BASE_MAX_ANGULAR, BASE_MAX_LINEAR
from dec_common.robot_backend import Contact

#: an obstacle that moves: (name, x, y, radius), e.g. a visitor as a circle
Circle = tuple[str, float, float, float]
#: a contact ends once the base is this far from the object again (m): pressing on is one contact
CONTACT_RELEASE = 0.02


@dataclass
class BaseState:
    x: float = 0.0
    y: float = 0.0
    theta: float = 0.0
    vx: float = 0.0      # body frame m/s
    vy: float = 0.0
    wz: float = 0.0      # rad/s


@dataclass
class BaseSim:
    """True pose in the map frame and drifting odometry in the odom frame.

    The base cannot pass through the room's walls nor through circles (visitors): a step that would enter
    one is not taken and the base stops. Each contact (a blocked step, or a visitor overlapping the base)
    is recorded once in ``contacts`` until the base is free of that object again.

    ``odom_scale_error`` scales measured linear motion (e.g. 0.01 = 1 % too far), ``odom_yaw_drift`` adds
    rad per metre travelled; ``odom_noise`` is the standard deviation of per-step velocity noise (m/s).
    """
    room: Optional[OccupancyMap] = None
    radius: float = 0.25
    max_linear: float = BASE_MAX_LINEAR
    max_angular: float = BASE_MAX_ANGULAR
    linear_accel: float = 0.6
    angular_accel: float = 2.0
    odom_scale_error: float = 0.0
    odom_yaw_drift: float = 0.0
    odom_noise: float = 0.0
    seed: int = 0
    true: BaseState = field(default_factory=BaseState)
    odom: BaseState = field(default_factory=BaseState)
    blocked: bool = False
    contacts: list[Contact] = field(default_factory=list)

    def __post_init__(self):
        self._cmd = (0.0, 0.0, 0.0)
        self._touching: set[str] = set()
        self._rng = np.random.default_rng(self.seed)

    def place(self, x: float, y: float, theta: float) -> None:
        self.true = BaseState(x, y, wrap_angle(theta))

    def reset_odometry(self) -> None:
        self.odom = BaseState()

    def command(self, vx: float, vy: float, wz: float) -> None:
        """A velocity command (body frame), clamped to the base limits."""
        speed = math.hypot(vx, vy)
        if speed > self.max_linear:
            vx, vy = vx * self.max_linear / speed, vy * self.max_linear / speed
        self._cmd = (vx, vy, max(-self.max_angular, min(self.max_angular, wz)))

    def step(self, dt: float, circles: Sequence[Circle] = (), t_now: float = 0.0) -> list[Contact]:
        """Accelerate toward the command, move unless a wall or a circle is in the way, integrate odometry.
        Returns the contacts that began in this step (stamped ``t_now``)."""
        t = self.true
        def approach(current, wanted, accel):
            delta = wanted - current
            limit = accel * dt
            return wanted if abs(delta) <= limit else current + math.copysign(limit, delta)
        t.vx = approach(t.vx, self._cmd[0], self.linear_accel)
        t.vy = approach(t.vy, self._cmd[1], self.linear_accel)
        t.wz = approach(t.wz, self._cmd[2], self.angular_accel)
        c, s = math.cos(t.theta), math.sin(t.theta)
        nx = t.x + (c * t.vx - s * t.vy) * dt
        ny = t.y + (s * t.vx + c * t.vy) * dt
        speed = math.hypot(t.vx, t.vy)
        self.blocked = False
        touching: set[str] = set()
        if t.vx or t.vy:
            if self.room is not None and not self.room.disc_is_free(nx, ny, self.radius):
                touching.add("wall")   # NAOqi's safety stops the move as well
            for name, ox, oy, radius in circles:
                reach = self.radius + radius
                # entering a circle is refused; moving away from one it already overlaps is not
                if math.hypot(nx - ox, ny - oy) < reach and \
                        math.hypot(nx - ox, ny - oy) < math.hypot(t.x - ox, t.y - oy):
                    touching.add(name)
            if touching:
                self.blocked = True
                t.vx = t.vy = 0.0
                nx, ny = t.x, t.y
        for name, ox, oy, radius in circles:
            gap = math.hypot(nx - ox, ny - oy) - self.radius - radius
            if gap < 0 or (name in self._touching and gap < CONTACT_RELEASE):
                touching.add(name)   # a visitor walked into the base, or it is still against them
        if "wall" in self._touching and self.room is not None and \
                not self.room.disc_is_free(nx, ny, self.radius + CONTACT_RELEASE):
            touching.add("wall")
        new = [Contact(t_now, name, nx, ny, speed) for name in sorted(touching - self._touching)]
        self._touching = touching
        self.contacts.extend(new)
        moved = math.hypot(nx - t.x, ny - t.y)
        t.x, t.y, t.theta = nx, ny, wrap_angle(t.theta + t.wz * dt)
        # odometry: what the wheels measure
        noise = self._rng.normal(0.0, self.odom_noise, 3) if self.odom_noise > 0 else np.zeros(3)
        o = self.odom
        mvx = t.vx * (1 + self.odom_scale_error) + noise[0]
        mvy = t.vy * (1 + self.odom_scale_error) + noise[1]
        mwz = t.wz + noise[2] + (self.odom_yaw_drift * moved / dt if dt > 0 else 0.0)
        oc, os_ = math.cos(o.theta), math.sin(o.theta)
        o.x += (oc * mvx - os_ * mvy) * dt
        o.y += (os_ * mvx + oc * mvy) * dt
        o.theta = wrap_angle(o.theta + mwz * dt)
        o.vx, o.vy, o.wz = mvx, mvy, mwz
        return new
