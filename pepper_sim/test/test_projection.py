"""pepper_sim.projection: where a visitor appears in the top camera."""
import math

import pytest

from pepper_sim.projection import CAMERA_FORWARD_M, visitors_in_view

FX, CX, WIDTH = 580.0, 319.5, 640


def test_ahead_right_behind_and_at_the_edge():
    robot = (1.0, 2.0, 0.0)
    got = visitors_in_view(robot, 0.0, 0.0, [("ahead", 4.0, 2.0), ("right", 4.0, 1.5), ("behind", 0.0, 2.0),
                                             ("edge", 2.0, 1.0)], FX, CX, WIDTH)
    assert set(got) == {"ahead", "right"}                  # behind the camera / past the image's edge
    u, depth = got["ahead"]
    assert u == pytest.approx(CX) and depth == pytest.approx(3.0 - CAMERA_FORWARD_M)
    u, _ = got["right"]
    assert u == pytest.approx(CX + FX * 0.5 / (3.0 - CAMERA_FORWARD_M))


def test_head_yaw_and_pitch():
    """Turning the head left by the visitor's bearing centres it; pitch shortens the optical depth."""
    bearing = math.atan2(1.0, 3.0)
    got = visitors_in_view((0.0, 0.0, 0.0), bearing, -0.2, [("v", 3.0 + CAMERA_FORWARD_M, 1.0)], FX, CX, WIDTH)
    u, depth = got["v"]
    assert u == pytest.approx(CX, abs=1e-6)
    assert depth == pytest.approx(math.hypot(3.0, 1.0) * math.cos(-0.2))
