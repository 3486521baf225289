"""One navigation goal from start to finish (no rclpy): plan, follow, slow for people, recover.

``Navigation.update`` is called at the control rate with the robot's pose (map frame), the laser's
obstacle points and the people around; it returns the velocity to send and the goal's status. Each call
builds the rolling local costmap (static lethal cells + laser points + people as discs of the social
distance, inflated with the local radius), the controller follows the global plan on it, and the plan is
made again every ``replan_period`` on the global costmap with the local obstacles laid over it. A robot
stopped by an obstacle in its way replans after ``blocked_replan_after`` s; one that stays blocked or
makes no progress runs the recovery sequence (wait, spin, wait, back up), up to ``max_recoveries``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Optional, Sequence

import numpy as np
from scipy import ndimage

from dec_common.geometry import wrap_angle
from dec_common.occupancy_map import OccupancyMap

from .controller import Command, ControllerParams, ProgressChecker, RegulatedPurePursuit
from .costmap import LETHAL, Costmap, CostmapParams, combine, global_costmap, rolling_costmap
from .planner import GlobalPlanner, Plan, PlannerParams, PlanningError
from .recoveries import RUNNING, Recovery, RecoverySequence

RUNNING_STATUS, SUCCEEDED_STATUS, FAILED_STATUS = "running", "succeeded", "failed"


@dataclass
class NavigatorParams:
    robot_radius: float = 0.25
    global_inflation_radius: float = 0.30
    local_inflation_radius: float = 0.40
    cost_scaling_factor: float = 4.0
    local_size: float = 3.0
    replan_period: float = 1.0
    social_distance: float = 0.5       # people are discs of this radius in the local costmap (m)
    person_slow_distance: float = 1.5  # people closer than this ahead slow the robot down (m)
    blocked_replan_after: float = 2.0
    blocked_timeout: float = 8.0
    max_recoveries: int = 6
    progress_radius: float = 0.5
    progress_time: float = 10.0
    wait_duration: float = 5.0
    spin_angle: float = math.pi / 2
    backup_distance: float = 0.3
    backup_speed: float = 0.1
    allow_unknown: bool = False


@dataclass
class NavStep:
    vx: float
    wz: float
    status: str
    message: str = ""
    distance_remaining: float = 0.0
    recoveries: int = 0
    eta: float = 0.0
    new_plan: Optional[Plan] = None
    blocked: bool = False
    speed_limit: float = 1.0


@dataclass
class Person:
    x: float
    y: float


class Navigation:
    """Costmaps, planner, controller, progress checker and recoveries for one robot."""

    def __init__(self, occupancy: OccupancyMap, keepout: Optional[OccupancyMap] = None,
                 params: Optional[NavigatorParams] = None, controller: Optional[ControllerParams] = None,
                 planner: Optional[PlannerParams] = None):
        self.params = params or NavigatorParams()
        p = self.params
        self.controller_params = controller or ControllerParams()
        self.controller_params = replace(self.controller_params, inscribed_radius=p.robot_radius,
                                         cost_scaling_factor=p.cost_scaling_factor)
        self.planner_params = planner or PlannerParams(allow_unknown=p.allow_unknown)
        self.local_params = CostmapParams(robot_radius=p.robot_radius, inflation_radius=p.local_inflation_radius,
                                          cost_scaling_factor=p.cost_scaling_factor)
        self.controller = RegulatedPurePursuit(self.controller_params)
        self.progress = ProgressChecker(p.progress_radius, 0.5, p.progress_time)
        self.recoveries = RecoverySequence(p.max_recoveries, p.wait_duration, p.spin_angle, p.backup_distance,
                                           p.backup_speed, min(0.5, self.controller_params.max_vel_theta))
        self.goal: Optional[tuple[float, float, float]] = None
        self.plan: Optional[Plan] = None
        self.local: Optional[Costmap] = None
        self.set_map(occupancy, keepout)
        self._reset_goal_state()

    def set_map(self, occupancy: OccupancyMap, keepout: Optional[OccupancyMap] = None) -> None:
        p = self.params
        self.map = occupancy
        self.keepout = keepout
        gparams = CostmapParams(robot_radius=p.robot_radius, inflation_radius=p.global_inflation_radius,
                                cost_scaling_factor=p.cost_scaling_factor)
        self.global_costmap = global_costmap(occupancy, gparams, keepout)
        self.planner = GlobalPlanner(self.global_costmap, self.planner_params)
        self._local_planner = GlobalPlanner(self.global_costmap, self.planner_params)

    def _reset_goal_state(self) -> None:
        self._last_plan_time = -math.inf
        self._blocked_since: Optional[float] = None
        self._blocked_replanned = False
        self._recovery: Optional[Recovery] = None
        self._last_update: Optional[float] = None
        self.recoveries.reset()
        self.progress.reset()
        self.controller.reset()

    # ------------------------------------------------------------------ goals
    def start(self, goal: tuple[float, float, float], pose: tuple[float, float, float], now: float,
              obstacles: Optional[np.ndarray] = None, people: Sequence[Person] = ()) -> Plan:
        """A new goal (map frame): plans at once (PlanningError when there is no path)."""
        self._reset_goal_state()
        self.goal = (float(goal[0]), float(goal[1]), wrap_angle(float(goal[2])))
        self.local = self._local(pose, obstacles, people)
        plan = self._plan(pose)
        self.plan = plan
        self._last_plan_time = now
        self.controller.set_path(plan.points, self.goal[2])
        return plan

    def cancel(self) -> None:
        self.goal = None
        self.plan = None
        self._reset_goal_state()

    def _local(self, pose, obstacles, people) -> Costmap:
        circles = [(pp.x, pp.y, self.params.social_distance) for pp in people]
        return rolling_costmap(self.global_costmap, (pose[0], pose[1]), self.params.local_size, obstacles,
                               circles, self.local_params)

    def _plan(self, pose) -> Plan:
        """A plan on the global costmap with the local obstacles laid over it. Local obstacles only add
        obstacles, so the obstacle distances are the global ones lowered by those to the local window's
        obstacles (computed in the window: the planner's clearance is far smaller than the window)."""
        start, goal = (pose[0], pose[1]), (self.goal[0], self.goal[1])
        if self.local is None:
            return self.planner.plan(start, goal)
        combined = combine(self.global_costmap, self.local)
        distance = self.planner.distance.copy()
        local = self.local
        lethal = local.cost == LETHAL
        if lethal.any():
            near = ndimage.distance_transform_edt(~lethal) * local.resolution
            rows, cols = np.indices(local.cost.shape)
            x, y = local.cell_to_world(rows, cols)
            r, c = combined.world_to_cell(x, y)
            inside = combined.inside(r, c)
            distance[r[inside], c[inside]] = np.minimum(distance[r[inside], c[inside]], near[inside])
        self._local_planner.set_costmap(combined, distance)
        return self._local_planner.plan(start, goal)

    def _speed_limit(self, pose, people: Sequence[Person]) -> float:
        p = self.params
        stop = p.social_distance + p.robot_radius
        limit = 1.0
        for person in people:
            dx, dy = person.x - pose[0], person.y - pose[1]
            d = math.hypot(dx, dy)
            bearing = wrap_angle(math.atan2(dy, dx) - pose[2])
            if d < p.person_slow_distance and abs(bearing) < math.radians(100):
                limit = min(limit, max(0.0, (d - stop) / max(1e-3, p.person_slow_distance - stop)))
        return max(limit, 0.0)

    # ------------------------------------------------------------------ the control step
    def update(self, now: float, pose: tuple[float, float, float], obstacles: Optional[np.ndarray] = None,
               people: Sequence[Person] = ()) -> NavStep:
        if self.goal is None or self.plan is None:
            return NavStep(0.0, 0.0, FAILED_STATUS, "no goal")
        dt = 0.05 if self._last_update is None else min(0.5, max(1e-3, now - self._last_update))
        self._last_update = now
        self.local = self._local(pose, obstacles, people)
        new_plan = None

        if self._recovery is not None:
            step = self._recovery.step(now, pose, self.local)
            if step.state == RUNNING:
                return self._step(step.vx, step.wz, RUNNING_STATUS, pose, f"recovery: {self._recovery.name}")
            self._recovery = None
            try:
                new_plan = self._replan(pose, now)
            except PlanningError as exc:
                return self._recover_or_fail(now, pose, f"no path after recovery: {exc}")
            self.progress.reset()
            self._blocked_since = None

        if now - self._last_plan_time >= self.params.replan_period:
            try:
                new_plan = self._replan(pose, now)
            except PlanningError:
                self._last_plan_time = now   # keep the old path; the controller stops if it is blocked

        speed_limit = self._speed_limit(pose, people)
        cmd: Command = self.controller.compute(pose[0], pose[1], pose[2], dt, self.local, speed_limit)
        if cmd.done:
            return self._step(0.0, 0.0, SUCCEEDED_STATUS, pose, "goal reached", new_plan, cmd=cmd)
        if cmd.blocked or (speed_limit <= 0.0 and not cmd.rotating):
            if self._blocked_since is None:
                self._blocked_since = now
                self._blocked_replanned = False
            waited = now - self._blocked_since
            if waited >= self.params.blocked_replan_after and not self._blocked_replanned:
                self._blocked_replanned = True
                try:
                    new_plan = self._replan(pose, now)
                except PlanningError:
                    pass
            if waited >= self.params.blocked_timeout:
                return self._recover_or_fail(now, pose, "blocked by an obstacle in the way")
            self.progress.reset()
            return self._step(0.0, 0.0, RUNNING_STATUS, pose, "stopped: obstacle ahead", new_plan, cmd=cmd,
                              blocked=True, speed_limit=speed_limit)
        self._blocked_since = None
        if not self.progress.check(now, *pose):
            return self._recover_or_fail(now, pose, "no progress")
        return self._step(cmd.vx, cmd.wz, RUNNING_STATUS, pose, "following the path", new_plan, cmd=cmd,
                          speed_limit=speed_limit)

    def _replan(self, pose, now) -> Plan:
        plan = self._plan(pose)
        self.plan = plan
        self._last_plan_time = now
        self.controller.set_path(plan.points, self.goal[2], reset=False)
        return plan

    def _recover_or_fail(self, now, pose, reason: str) -> NavStep:
        self._blocked_since = None
        if self.recoveries.exhausted:
            return self._step(0.0, 0.0, FAILED_STATUS, pose,
                              f"{reason}; gave up after {self.recoveries.count} recoveries")
        self._recovery = self.recoveries.next()
        self._recovery.start(now, pose)
        self.controller.last = (0.0, 0.0)
        self.progress.reset()
        return self._step(0.0, 0.0, RUNNING_STATUS, pose, f"{reason}: recovery {self._recovery.name}")

    def _step(self, vx, wz, status, pose, message, new_plan=None, cmd: Optional[Command] = None,
              blocked: bool = False, speed_limit: float = 1.0) -> NavStep:
        remaining = cmd.distance_remaining if cmd is not None else (
            self.controller.remaining_length(pose[0], pose[1]) if self.plan is not None else 0.0)
        speed = max(abs(self.controller.last[0]), 0.5 * self.controller_params.desired_linear_vel)
        return NavStep(vx, wz, status, message, distance_remaining=remaining, recoveries=self.recoveries.count,
                       eta=remaining / speed, new_plan=new_plan, blocked=blocked, speed_limit=speed_limit)


def scan_points(pose: tuple[float, float, float], ranges: np.ndarray, angles: np.ndarray, range_min: float,
                range_max: float, sensor_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> np.ndarray:
    """Laser hits (N x 2, map frame) of a scan taken at ``pose``; beams at or beyond range_max dropped."""
    r = np.asarray(ranges, dtype=float)
    a = np.asarray(angles, dtype=float)
    ok = np.isfinite(r) & (r > range_min) & (r < range_max - 1e-3)
    x, y, th = pose
    sx, sy, sth = sensor_offset
    lx = x + math.cos(th) * sx - math.sin(th) * sy
    ly = y + math.sin(th) * sx + math.cos(th) * sy
    world = th + sth + a[ok]
    return np.column_stack([lx + r[ok] * np.cos(world), ly + r[ok] * np.sin(world)])


__all__ = ["Navigation", "NavigatorParams", "NavStep", "Person", "scan_points", "field"]
