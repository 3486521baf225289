"""Regulated pure pursuit: convergence within tolerance, limits, regulation, collision stop; progress."""
import math

import numpy as np
import pytest

from dec_common.occupancy_map import OccupancyMap
from pepper_navmap.controller import ControllerParams, ProgressChecker, RegulatedPurePursuit
from pepper_navmap.costmap import CostmapParams, global_costmap, rolling_costmap
from pepper_navmap.planner import densify
from pepper_navmap.toy_sim import ToyRobot

EMPTY = OccupancyMap(np.zeros((120, 120), dtype=np.int16), 0.05, (0.0, 0.0, 0.0))


def drive(ctrl, robot, costmap=None, seconds=60.0, dt=0.05):
    trace = []
    for _ in range(int(seconds / dt)):
        cmd = ctrl.compute(robot.x, robot.y, robot.theta, dt, costmap)
        trace.append((cmd.vx, cmd.wz))
        if cmd.done:
            return True, trace
        robot.step(cmd.vx, cmd.wz, dt)
    return False, trace


@pytest.mark.parametrize("start, goal_yaw", [((0.5, 0.5, 0.0), 0.0), ((0.5, 0.5, math.pi), 1.5),
                                              ((3.0, 0.5, -2.0), -3.0), ((0.5, 4.0, 0.7), 2.5)])
def test_reaches_the_goal_within_tolerance_from_any_heading(start, goal_yaw):
    path = densify(np.array([[start[0], start[1]], [2.5, 2.0], [4.5, 4.5]]), 0.05)
    ctrl = RegulatedPurePursuit()
    robot = ToyRobot(EMPTY, *start)
    done, trace = drive(ctrl, robot, None)
    ctrl.set_path(path, goal_yaw)
    done, trace = drive(ctrl, robot, None)
    assert done
    assert math.hypot(robot.x - 4.5, robot.y - 4.5) <= 0.15 + 0.02
    assert abs((robot.theta - goal_yaw + math.pi) % (2 * math.pi) - math.pi) <= 0.15 + 0.02
    v = np.array(trace)
    assert (np.abs(v[:, 0]) <= 0.5 + 1e-9).all() and (np.abs(v[:, 1]) <= 0.5 + 1e-9).all()
    accel = np.abs(np.diff(v[:, 0])) / 0.05
    assert accel.max() <= max(ControllerParams().max_linear_accel, ControllerParams().max_linear_decel) + 1e-6


def test_slows_on_curves_and_near_the_goal():
    ctrl = RegulatedPurePursuit()
    ctrl.set_path(densify(np.array([[0.0, 0.0], [5.0, 0.0]]), 0.05), 0.0)
    ctrl.last = (0.5, 0.0)
    assert ctrl.compute(1.0, 0.0, 0.0, 0.05).vx == pytest.approx(0.5)
    ctrl.last = (0.5, 0.0)
    near = ctrl.compute(4.8, 0.0, 0.0, 0.05)          # 0.2 m from the end: approach scaling
    assert near.vx < 0.5 and near.distance_remaining == pytest.approx(0.2, abs=0.01)
    # a tight curve: radius under 0.9 m regulates the speed down
    arc = np.array([[math.sin(a) * 0.5, 0.5 - math.cos(a) * 0.5] for a in np.linspace(0, math.pi, 60)])
    ctrl.set_path(arc, 0.0)
    ctrl.last = (0.5, 0.0)
    assert ctrl.compute(0.0, 0.0, 0.0, 0.05).vx < 0.5
    # a carrot behind the robot: rotate in place first
    ctrl.set_path(densify(np.array([[0.0, 0.0], [-3.0, 0.0]]), 0.05), 0.0)
    ctrl.last = (0.0, 0.0)
    cmd = ctrl.compute(0.0, 0.0, 0.0, 0.05)
    assert cmd.rotating and cmd.vx == 0.0 and cmd.wz != 0.0


def test_stops_before_an_obstacle_on_the_path():
    grid = np.zeros((60, 120), dtype=np.int16)
    base = global_costmap(OccupancyMap(grid, 0.05, (0.0, 0.0, 0.0)))
    local = rolling_costmap(base, (1.0, 1.5), 3.0, points=np.array([[1.6, 1.5]]),
                            params=CostmapParams(inflation_radius=0.4))
    ctrl = RegulatedPurePursuit()
    ctrl.set_path(densify(np.array([[0.5, 1.5], [5.0, 1.5]]), 0.05), 0.0)
    ctrl.last = (0.4, 0.0)
    cmd = ctrl.compute(1.0, 1.5, 0.0, 0.05, local)
    assert cmd.blocked and cmd.vx == 0.0


def test_progress_checker():
    check = ProgressChecker(radius=0.5, angle=0.5, time_allowance=10.0)
    assert check.check(0.0, 0.0, 0.0, 0.0)
    assert check.check(9.0, 0.3, 0.0, 0.0)            # not far enough yet, but within the allowance
    assert check.check(9.5, 0.6, 0.0, 0.0)            # progress: the clock restarts
    assert check.check(19.0, 0.6, 0.0, 0.4)
    assert not check.check(20.0, 0.7, 0.0, 0.4)


def test_turning_back_and_forth_without_moving_is_no_progress():
    """Each turn of 0.6 rad counts (Nav2's pose checker), but not for longer than the turning allowance."""
    check = ProgressChecker(radius=0.5, angle=0.5, time_allowance=10.0)
    assert check.turning_allowance == 30.0
    t, heading = 0.0, 0.0
    while t < 30.0:
        assert check.check(t, 0.0, 0.0, heading), t
        t, heading = t + 5.0, 0.6 - heading             # left, right, left ... in place
    assert check.check(30.0, 0.1, 0.0, heading)         # still inside the allowance
    assert not check.check(31.0, 0.1, 0.0, 0.6 - heading)
    check.reset()                                       # a recovery or a new plan starts it again
    assert check.check(32.0, 0.0, 0.0, 0.0)
    assert check.check(40.0, 0.6, 0.0, 0.0) and check.check(65.0, 0.6, 0.0, 0.6)   # it moved at 40 s
