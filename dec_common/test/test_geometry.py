"""Planar pose helpers of dec_common.geometry (no node)."""
import math
from types import SimpleNamespace

import pytest

from dec_common.geometry import wrap_angle, yaw_of, yaw_quaternion


@pytest.mark.parametrize("theta", [0.0, 0.3, -1.2, math.pi / 2, 3.0, -3.0])
def test_yaw_quaternion_round_trips_through_yaw_of(theta):
    x, y, z, w = yaw_quaternion(theta)
    assert (x, y) == (0.0, 0.0)
    assert z * z + w * w == pytest.approx(1.0)
    assert yaw_of(SimpleNamespace(x=x, y=y, z=z, w=w)) == pytest.approx(theta)


def test_wrap_angle_range():
    assert wrap_angle(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert wrap_angle(-3 * math.pi / 2) == pytest.approx(math.pi / 2)
    assert -math.pi <= wrap_angle(math.pi) < math.pi
