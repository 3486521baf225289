"""Regulated pure pursuit (Nav2's RPP, no rclpy), progress checking and the goal check.

The controller follows a path (N x 2, map frame) with a carrot at a velocity-scaled look-ahead distance.
Linear speed is regulated down on tight curves, near obstacles (from the costmap's inflation cost) and when
approaching the goal; a carrot far to the side makes the robot rotate in place first; acceleration limits
bound every change; an arc that would reach a lethal or inscribed cell within ``collision_time`` stops the
robot (``Command.blocked``). At the goal position (xy tolerance, latched) it turns to the goal heading.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np

from dec_common.geometry import wrap_angle

from .costmap import INSCRIBED, MAX_NON_OBSTACLE, NO_INFORMATION, Costmap


@dataclass
class ControllerParams:
    """Nav2 RPP defaults with DEC's limits (max_vel_x 0.5, max_vel_theta 0.5, tolerances 0.15)."""
    desired_linear_vel: float = 0.5
    max_vel_theta: float = 0.5
    max_linear_accel: float = 0.5        # m/s^2
    max_linear_decel: float = 1.0        # m/s^2
    max_angular_accel: float = 1.6       # rad/s^2 (Pepper's base; Nav2's RPP uses 3.2)
    lookahead_dist: float = 0.6
    min_lookahead_dist: float = 0.3
    max_lookahead_dist: float = 0.9
    lookahead_time: float = 1.5
    use_velocity_scaled_lookahead: bool = True
    regulated_min_radius: float = 0.9
    regulated_min_speed: float = 0.25
    cost_scaling_dist: float = 0.6
    cost_scaling_gain: float = 1.0
    approach_dist: float = 0.6
    min_approach_vel: float = 0.05
    rotate_to_heading_min_angle: float = 0.785
    rotate_to_heading_vel: float = 1.8   # clipped to max_vel_theta
    collision_time: float = 1.0
    xy_goal_tolerance: float = 0.15
    yaw_goal_tolerance: float = 0.15
    inscribed_radius: float = 0.25
    cost_scaling_factor: float = 4.0


@dataclass
class Command:
    vx: float = 0.0
    wz: float = 0.0
    done: bool = False         # goal reached (position and heading)
    blocked: bool = False      # an obstacle within the collision look-ahead: stopped
    rotating: bool = False
    distance_remaining: float = 0.0


def _step_toward(current: float, wanted: float, up: float, down: float, dt: float) -> float:
    """``wanted`` limited by acceleration ``up`` (speeding up) and ``down`` (slowing) over dt."""
    if abs(wanted) >= abs(current) and wanted * current >= 0:
        limit = up * dt
    else:
        limit = down * dt
    delta = wanted - current
    return wanted if abs(delta) <= limit else current + math.copysign(limit, delta)


class RegulatedPurePursuit:
    """One goal at a time: ``set_path`` then ``compute`` at the control rate."""

    def __init__(self, params: Optional[ControllerParams] = None):
        self.params = params or ControllerParams()
        self.path = np.zeros((0, 2))
        self.goal_yaw = 0.0
        self._index = 0
        self._xy_reached = False
        self.last = (0.0, 0.0)

    def set_path(self, path: np.ndarray, goal_yaw: float, reset: bool = True) -> None:
        self.path = np.asarray(path, dtype=float)
        self.goal_yaw = goal_yaw
        self._index = 0
        if reset:
            self._xy_reached = False

    def reset(self) -> None:
        self.path = np.zeros((0, 2))
        self._index = 0
        self._xy_reached = False
        self.last = (0.0, 0.0)

    # ------------------------------------------------------------------ path geometry
    def _closest(self, x: float, y: float) -> int:
        """Index of the path segment nearest to the robot, searched forward from the last one."""
        pts = self.path
        lo = self._index
        hi = min(len(pts) - 1, lo + 400)
        if hi <= lo:
            return lo
        a, b = pts[lo:hi], pts[lo + 1:hi + 1]
        ab = b - a
        denom = np.maximum((ab ** 2).sum(axis=1), 1e-12)
        t = np.clip(((np.array([x, y]) - a) * ab).sum(axis=1) / denom, 0.0, 1.0)
        proj = a + ab * t[:, None]
        d = np.hypot(proj[:, 0] - x, proj[:, 1] - y)
        k = int(np.argmin(d))
        self._index = lo + k
        return self._index

    def remaining_length(self, x: float, y: float) -> float:
        """Path length (m) from the robot's nearest path point to the end."""
        if len(self.path) < 2:
            return math.hypot(self.path[-1, 0] - x, self.path[-1, 1] - y) if len(self.path) else 0.0
        i = self._closest(x, y)
        a, b = self.path[i], self.path[i + 1]
        ab = b - a
        t = float(np.clip(np.dot([x - a[0], y - a[1]], ab) / max(np.dot(ab, ab), 1e-12), 0, 1))
        rest = np.hypot(*np.diff(self.path[i + 1:], axis=0).T).sum() if i + 2 <= len(self.path) - 1 else 0.0
        return float(math.hypot(*(ab * (1 - t))) + rest)

    def _carrot(self, x: float, y: float, lookahead: float) -> np.ndarray:
        pts = self.path
        i = self._closest(x, y)
        for k in range(i + 1, len(pts)):
            if math.hypot(pts[k, 0] - x, pts[k, 1] - y) >= lookahead:
                a, b = pts[k - 1], pts[k]
                # the point on segment a-b at distance lookahead from the robot (circle intersection)
                d = b - a
                f = a - np.array([x, y])
                qa, qb, qc = float(d @ d), 2 * float(f @ d), float(f @ f) - lookahead ** 2
                disc = qb * qb - 4 * qa * qc
                if qa > 1e-12 and disc >= 0:
                    t = (-qb + math.sqrt(disc)) / (2 * qa)
                    if 0.0 <= t <= 1.0:
                        return a + t * d
                return b
        return pts[-1]

    # ------------------------------------------------------------------ regulation
    def _distance_from_cost(self, cost: int) -> float:
        """Distance (m) to the nearest obstacle that an inflation cost means (Nav2's inverse formula)."""
        p = self.params
        if cost >= INSCRIBED:
            return p.inscribed_radius
        if cost <= 0:
            return math.inf
        return p.inscribed_radius - math.log(cost / MAX_NON_OBSTACLE) / p.cost_scaling_factor

    def _collides(self, costmap: Optional[Costmap], x: float, y: float, th: float, v: float, w: float) -> bool:
        if costmap is None:
            return False
        p = self.params
        speed = max(abs(v), 0.1)
        horizon = p.collision_time
        steps = max(2, int(math.ceil(speed * horizon / (costmap.resolution))))
        dt = horizon / steps
        px, py, pth = x, y, th
        xs, ys = [], []
        for _ in range(steps):
            px += math.copysign(speed, v if v != 0 else 1.0) * math.cos(pth) * dt
            py += math.copysign(speed, v if v != 0 else 1.0) * math.sin(pth) * dt
            pth += w * dt if v != 0 else 0.0
            xs.append(px)
            ys.append(py)
        cost = costmap.cost_at(np.array(xs), np.array(ys), outside=NO_INFORMATION)
        here = costmap.cost_at(np.array([x]), np.array([y]), outside=NO_INFORMATION)[0]
        bad = (cost >= INSCRIBED) & (cost != NO_INFORMATION)
        if here >= INSCRIBED and here != NO_INFORMATION:
            # already inside the inflated zone (e.g. a person stepped close): only moving away is allowed
            r, c = costmap.world_to_cell(np.array(xs), np.array(ys))
            return bool(bad[-1])
        return bool(bad.any())

    def compute(self, x: float, y: float, th: float, dt: float, costmap: Optional[Costmap] = None,
                speed_limit: float = 1.0) -> Command:
        """The velocity command for the robot at (x, y, th) (map frame); dt since the last call (s)."""
        p = self.params
        last_v, last_w = self.last
        if len(self.path) == 0:
            return self._out(0.0, 0.0, dt, done=False)
        goal = self.path[-1]
        remaining = self.remaining_length(x, y)
        if math.hypot(goal[0] - x, goal[1] - y) <= p.xy_goal_tolerance:
            self._xy_reached = True
        if self._xy_reached:
            err = wrap_angle(self.goal_yaw - th)
            if abs(err) <= p.yaw_goal_tolerance:
                cmd = self._out(0.0, 0.0, dt, done=True)
                cmd.distance_remaining = 0.0
                return cmd
            w = math.copysign(min(p.max_vel_theta, max(0.15, 1.5 * abs(err))), err)
            cmd = self._out(0.0, w, dt, rotating=True)
            cmd.distance_remaining = remaining
            return cmd
        if p.use_velocity_scaled_lookahead:
            lookahead = min(max(abs(last_v) * p.lookahead_time, p.min_lookahead_dist), p.max_lookahead_dist)
        else:
            lookahead = p.lookahead_dist
        carrot = self._carrot(x, y, lookahead)
        dx, dy = carrot[0] - x, carrot[1] - y
        cx = math.cos(th) * dx + math.sin(th) * dy
        cy = -math.sin(th) * dx + math.cos(th) * dy
        angle = math.atan2(cy, cx)
        if abs(angle) > p.rotate_to_heading_min_angle:
            w = math.copysign(min(p.rotate_to_heading_vel, p.max_vel_theta), angle)
            cmd = self._out(0.0, w, dt, rotating=True)
            cmd.distance_remaining = remaining
            return cmd
        d2 = cx * cx + cy * cy
        curvature = 2.0 * cy / d2 if d2 > 1e-9 else 0.0
        v = p.desired_linear_vel
        # curvature regulation
        if abs(curvature) > 1e-9:
            radius = 1.0 / abs(curvature)
            if radius < p.regulated_min_radius:
                v *= radius / p.regulated_min_radius
        # cost regulation
        if costmap is not None:
            here = int(costmap.cost_at(np.array([x]), np.array([y]))[0])
            if here != NO_INFORMATION:
                dist = self._distance_from_cost(here)
                if dist < p.cost_scaling_dist:
                    v *= p.cost_scaling_gain * dist / p.cost_scaling_dist
        v = max(v, p.regulated_min_speed)
        # approach to the goal
        if remaining < p.approach_dist:
            v = min(v, max(p.desired_linear_vel * remaining / p.approach_dist, p.min_approach_vel))
        v = min(v, p.desired_linear_vel * max(0.0, speed_limit))
        w = v * curvature
        if abs(w) > p.max_vel_theta:
            v *= p.max_vel_theta / abs(w)
            w = math.copysign(p.max_vel_theta, w)
        v_next = _step_toward(last_v, v, p.max_linear_accel, p.max_linear_decel, dt)
        w_next = w if v <= 1e-6 else v_next * curvature
        if abs(w_next) > p.max_vel_theta:
            w_next = math.copysign(p.max_vel_theta, w_next)
        if self._collides(costmap, x, y, th, max(v_next, 0.05), w_next):
            cmd = self._out(0.0, 0.0, dt, blocked=True, hard_stop=True)
            cmd.distance_remaining = remaining
            return cmd
        cmd = self._out(v_next, w_next, dt)
        cmd.distance_remaining = remaining
        return cmd

    def _out(self, v: float, w: float, dt: float, done: bool = False, blocked: bool = False,
             rotating: bool = False, hard_stop: bool = False) -> Command:
        p = self.params
        last_v, last_w = self.last
        if not hard_stop:
            v = _step_toward(last_v, v, p.max_linear_accel, p.max_linear_decel, dt)
        w = _step_toward(last_w, w, p.max_angular_accel, p.max_angular_accel * 2, dt)
        self.last = (v, w)
        return Command(vx=v, wz=w, done=done, blocked=blocked, rotating=rotating)


class ProgressChecker:
    """Nav2's pose progress checker: the robot must move ``radius`` m or turn ``angle`` rad within
    ``time_allowance`` s, else ``check`` returns False. Turning alone counts for at most
    ``turning_allowance`` s (3 x time_allowance by default): a robot that only turns back and forth (its way
    ahead held up by a visitor or an obstacle the controller keeps turning away from) makes no progress."""

    def __init__(self, radius: float = 0.5, angle: float = 0.5, time_allowance: float = 10.0,
                 turning_allowance: Optional[float] = None):
        self.radius = radius
        self.angle = angle
        self.time_allowance = time_allowance
        self.turning_allowance = 3.0 * time_allowance if turning_allowance is None else turning_allowance
        self._ref: Optional[tuple[float, float, float, float]] = None
        self._moved: Optional[tuple[float, float, float]] = None     # (t, x, y) of the last translation

    def reset(self) -> None:
        self._ref = None
        self._moved = None

    def check(self, now: float, x: float, y: float, th: float) -> bool:
        if self._ref is None:
            self._ref = (now, x, y, th)
            self._moved = (now, x, y)
            return True
        t0, x0, y0, th0 = self._ref
        if math.hypot(x - self._moved[1], y - self._moved[2]) >= self.radius:
            self._moved = (now, x, y)
        elif now - self._moved[0] > self.turning_allowance:
            return False
        if math.hypot(x - x0, y - y0) >= self.radius or abs(wrap_angle(th - th0)) >= self.angle:
            self._ref = (now, x, y, th)
            return True
        return now - t0 <= self.time_allowance
