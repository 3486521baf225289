"""The bridge's command validation without ROS: joint commands, trajectories, audio pan."""
import math

import pytest

from dec_common.pepper import JOINTS, check_command
from naoqi_bridge.commands import CommandError, joint_trajectory, pan_gains


def test_command_checks():
    check = check_command(["RShoulderRoll", "HeadYaw"], [0.1, 0.3])
    assert check.ok and check.angles[0] == pytest.approx(JOINTS["RShoulderRoll"].upper)
    assert "RShoulderRoll 0.1000 -> -0.0087" in check.clamped[0]
    assert check_command(["Nose"], [0.1]).rejected == ["unknown joint name 'Nose'"]
    assert "not a number" in check_command(["HeadYaw"], [math.nan]).rejected[0]
    assert "wheel" in check_command(["WheelFL"], [1.0]).rejected[0]
    assert check_command(["Head"], [0.1, 0.2]).names == ["HeadYaw", "HeadPitch"]
    assert "2 joint names but 3 angles" in check_command(["Head"], [0.1, 0.2, 0.3]).rejected[0]
    rel = check_command(["HeadYaw"], [3.0], relative=True, current={"HeadYaw": 0.5})
    assert rel.angles[0] == pytest.approx(JOINTS["HeadYaw"].upper - 0.5)


def test_trajectory_command_validation():
    cmd = joint_trajectory(["HeadYaw", "HeadPitch"], [0.1, 0.2, -0.1, 2.0], [1.0, 2.0, 1.0, 2.0], False, {})
    assert cmd.keyframes == [[0.1, 0.2], [-0.1, pytest.approx(JOINTS["HeadPitch"].upper)]] and cmd.clamped
    with pytest.raises(CommandError, match="strictly increasing"):
        joint_trajectory(["HeadYaw"], [0.1, 0.2], [2.0, 1.0], False, {})
    with pytest.raises(CommandError, match="do not divide"):
        joint_trajectory(["HeadYaw", "HeadPitch"], [0.1, 0.2, 0.3], [1.0, 2.0, 3.0], False, {})
    with pytest.raises(CommandError, match="unknown joint name 'Tail'"):
        joint_trajectory(["Tail"], [0.1], [1.0], False, {})
    assert pan_gains(0.0) == (pytest.approx(1.0), pytest.approx(1.0))
    assert pan_gains(-1.0)[1] == pytest.approx(0.0, abs=1e-9)
