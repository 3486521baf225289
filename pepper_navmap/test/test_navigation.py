"""A goal from start to finish on the toy robot: reaching it, people in the way, recoveries, cancel."""
import math

import numpy as np
import pytest

from dec_common.occupancy_map import load_map
from dec_common.paths import config_dir
from pepper_navmap.navigation import FAILED_STATUS, SUCCEEDED_STATUS, Navigation, NavigatorParams, Person, scan_points
from pepper_navmap.recoveries import BackUp, RecoverySequence, Spin, Wait
from pepper_navmap.toy_sim import ToyRobot, cast_rays

ANGLES = np.linspace(-2.0944, 2.0944, 121)


@pytest.fixture(scope="module")
def room():
    return load_map(config_dir() / "maps" / "dec_exhibition.yaml")


def run(nav, robot, room, seconds, people=lambda t: [], dt=0.05, t0=0.0, on_step=None):
    t = t0
    step = None
    for _ in range(int(seconds / dt)):
        t += dt
        circles = [(p.x, p.y, 0.22) for p in people(t)]
        ranges = cast_rays(room, robot.x, robot.y, robot.theta, ANGLES, 5.0, circles)
        pts = scan_points(robot.pose, ranges, ANGLES, 0.1, 5.0)
        step = nav.update(t, robot.pose, pts, people(t))
        if on_step:
            on_step(t, step, robot)
        if step.status != "running":
            return step, t
        robot.step(step.vx, step.wz, dt, circles)
    return step, t


def test_reaches_goals_through_the_doorway(room):
    nav = Navigation(room)
    robot = ToyRobot(room, 1.0, 1.0, 0.0)
    for goal in [(10.5, 7.5, 1.57), (3.0, 8.0, math.pi), (1.0, 1.0, 0.0)]:
        plan = nav.start(goal, robot.pose, 0.0)
        assert plan.length > 2.0
        step, t = run(nav, robot, room, 90.0)
        assert step.status == SUCCEEDED_STATUS, step.message
        assert math.hypot(robot.x - goal[0], robot.y - goal[1]) <= 0.17
        assert abs(math.remainder(robot.theta - goal[2], 2 * math.pi)) <= 0.17
    assert robot.collisions == 0


def test_a_person_stepping_into_the_path_stops_the_robot_then_it_goes_on(room):
    nav = Navigation(room)
    robot = ToyRobot(room, 1.0, 4.5, 0.0)
    nav.start((5.5, 4.5, 0.0), robot.pose, 0.0)
    # a visitor stands in the corridor from t = 3 s to t = 9 s, 1.5 m ahead of where the robot will be
    people = lambda t: [Person(3.2, 4.5)] if 3.0 <= t <= 9.0 else []
    closest = []
    stopped = []

    def watch(t, step, r):
        for p in people(t):
            closest.append(math.hypot(r.x - p.x, r.y - p.y))
        if 3.0 <= t <= 9.0 and step.vx == 0.0:
            stopped.append(t)
    step, _ = run(nav, robot, room, 90.0, people, on_step=watch)
    assert step.status == SUCCEEDED_STATUS, step.message
    assert robot.collisions == 0
    assert min(closest) > 0.22 + 0.25 + 0.1      # never touched: body clearance above 0.1 m
    assert stopped                                # it stopped (or steered round) while the visitor stood


def test_blocked_corridor_runs_recoveries_then_fails(room):
    params = NavigatorParams(blocked_timeout=2.0, wait_duration=1.0, max_recoveries=3, blocked_replan_after=0.5)
    nav = Navigation(room, params=params)
    robot = ToyRobot(room, 5.5, 4.1, 0.0)
    nav.start((9.0, 4.1, 0.0), robot.pose, 0.0)
    # people fill the doorway (x = 7.05, y 3.2 .. 5.0): no way round
    wall = [Person(7.05, y) for y in np.arange(3.3, 5.0, 0.3)]
    recoveries = set()
    step, _ = run(nav, robot, room, 120.0, lambda t: wall,
                  on_step=lambda t, s, r: recoveries.add(s.message.split("recovery")[-1].strip(": ")))
    assert step.status == FAILED_STATUS
    assert step.recoveries == 3 and "gave up after 3 recoveries" in step.message
    assert {"wait", "spin"} <= recoveries
    assert robot.collisions == 0


def test_cancel_stops_the_goal(room):
    nav = Navigation(room)
    robot = ToyRobot(room, 1.0, 1.0, 0.0)
    nav.start((10.0, 7.0, 0.0), robot.pose, 0.0)
    step, _ = run(nav, robot, room, 2.0)
    assert step.status == "running"
    nav.cancel()
    assert nav.update(2.1, robot.pose).status == FAILED_STATUS


def test_recovery_behaviours():
    spin = Spin(angle=1.0, speed=0.5)
    spin.start(0.0, (0.0, 0.0, 0.0))
    th, t = 0.0, 0.0
    while True:
        s = spin.step(t, (0.0, 0.0, th), None)
        if s.state != "running":
            break
        th += s.wz * 0.05
        t += 0.05
    assert s.state == "succeeded" and th == pytest.approx(1.0, abs=0.06)
    wait = Wait(2.0)
    wait.start(0.0, (0, 0, 0))
    assert wait.step(1.0, (0, 0, 0), None).state == "running" and wait.step(2.0, (0, 0, 0), None).state == "succeeded"
    room = load_map(config_dir() / "maps" / "dec_exhibition.yaml")
    nav = Navigation(room)
    back = BackUp(0.3, 0.1)
    back.start(0.0, (0.45, 4.5, 0.0))        # the west wall right behind
    assert back.step(0.1, (0.45, 4.5, 0.0), nav.global_costmap).state == "failed"
    back.start(0.0, (3.0, 4.5, 0.0))
    assert back.step(0.1, (3.0, 4.5, 0.0), nav.global_costmap).vx == -0.1
    seq = RecoverySequence(max_recoveries=5)
    assert [seq.next().name for _ in range(5)] == ["wait", "spin", "wait", "backup", "wait"] and seq.exhausted
