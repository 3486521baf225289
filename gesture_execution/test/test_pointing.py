"""The pointing plan without ROS: base-turn decision and heading, turn speed law, hold keyframes, frames."""
import math

import numpy as np
import pytest

from gesture_execution.kinematics import TORSO_HEIGHT, world_to_torso
from gesture_execution.pointing import (
    HOLD_FRACTIONS,
    MIN_TURN_SPEED,
    BaseTurns,
    arm_name,
    azimuth_of,
    hold_keyframes,
    torso_to_world,
)

TURNS = BaseTurns(max_arm_azimuth=math.radians(75.0), turn_to_azimuth=math.radians(30.0), max_speed=0.4,
                  tolerance=math.radians(2.0))


def test_no_turn_for_a_reachable_target_within_the_arm_azimuth():
    assert TURNS.heading_for(0.3, math.radians(60.0), True) is None
    assert TURNS.heading_for(0.3, math.radians(-75.0), True) is None


def test_a_target_behind_turns_it_to_thirty_degrees_on_its_side():
    start = 1.0
    left_behind = math.radians(150.0)
    heading = TURNS.heading_for(start, left_behind, True)
    assert heading == pytest.approx(start + left_behind - math.radians(30.0))
    right_behind = math.radians(-150.0)
    heading = TURNS.heading_for(start, right_behind, True)
    assert heading == pytest.approx(start + right_behind + math.radians(30.0))


def test_a_target_aside_beyond_the_limit_turns():
    assert TURNS.heading_for(0.0, math.radians(80.0), True) == pytest.approx(math.radians(50.0))


def test_an_unreachable_target_dead_ahead_turns_so_it_lies_to_the_left():
    heading = TURNS.heading_for(0.5, 0.0, False)
    assert heading == pytest.approx(0.5 - math.radians(30.0))   # the robot turns right: target 30 deg left


def test_the_turn_heading_is_wrapped():
    heading = TURNS.heading_for(3.0, math.radians(170.0), True)
    assert -math.pi <= heading < math.pi
    assert math.cos(heading) == pytest.approx(math.cos(3.0 + math.radians(140.0)))


def test_turn_speed_is_proportional_limited_and_never_stalls():
    assert TURNS.speed(0.1) == pytest.approx(0.15)
    assert TURNS.speed(-0.2) == pytest.approx(-0.3)
    assert TURNS.speed(2.0) == pytest.approx(0.4) and TURNS.speed(-2.0) == pytest.approx(-0.4)
    assert TURNS.speed(0.01) == pytest.approx(MIN_TURN_SPEED)
    assert TURNS.speed(-0.01) == pytest.approx(-MIN_TURN_SPEED)
    assert TURNS.arrived(math.radians(1.9)) and not TURNS.arrived(math.radians(-2.1))


def test_hold_keyframes_reach_and_hold_the_pose():
    joints = {"RShoulderPitch": 0.2, "RShoulderRoll": -0.4, "RElbowYaw": 1.5}
    names, keys, times = hold_keyframes(joints, 4.0)
    assert names == list(joints)
    assert keys == [[0.2, 0.2], [-0.4, -0.4], [1.5, 1.5]]
    assert times == [[4.0 * HOLD_FRACTIONS[0], 4.0 * HOLD_FRACTIONS[1]]] * 3
    assert HOLD_FRACTIONS == (0.35, 0.85)


def test_azimuth_and_arm_names():
    assert azimuth_of((1.0, 1.0, 0.0)) == pytest.approx(math.pi / 4)
    assert azimuth_of((-1.0, 0.0, 0.0)) == pytest.approx(math.pi)
    assert (arm_name("L"), arm_name("R")) == ("left", "right")


@pytest.mark.parametrize("pose", [(0.0, 0.0, 0.0), (2.0, -1.0, 1.1), (-3.0, 4.0, -2.5)])
def test_torso_to_world_inverts_world_to_torso(pose):
    target = (1.5, 0.7, 1.2)
    local = world_to_torso(target, *pose)
    assert np.allclose(torso_to_world(local, *pose), target)
    assert torso_to_world((0.0, 0.0, 0.0), *pose)[2] == pytest.approx(TORSO_HEIGHT)
