"""Seeking mode's outcome and location mode's geometry, without ROS."""
import math

import pytest

from overt_attention.attention import Candidate
from overt_attention.location import CAMERA_HEIGHT, location_angles, location_error
from overt_attention.seeking import FAILED, SEARCHING, SUCCEEDED, Seeking


def face(gaze: bool, label: str = "f1") -> Candidate:
    return Candidate("face", label, 0.1, 0.0, 0.9, mutual_gaze=gaze)


def test_mutual_gaze_held_long_enough_succeeds_and_stays():
    s = Seeking(timeout=10.0, gaze_duration=0.5)
    s.restart(100.0)
    assert s.update(face(True), 100.1) is None and s.status == SEARCHING
    assert s.update(face(True), 100.4) is None
    line = s.update(face(True), 100.6)
    assert s.status == SUCCEEDED and s.gaze_established
    assert line == "seeking: mutual gaze with face f1 after 0.6 s"
    assert s.update(None, 200.0) is None and s.status == SUCCEEDED    # kept until the mode is set again


def test_gaze_must_be_continuous():
    s = Seeking(timeout=10.0, gaze_duration=0.5)
    s.restart(0.0)
    s.update(face(True), 1.0)
    s.update(face(False), 1.3)          # gaze broken: the count starts over
    assert s.gaze_since is None
    s.update(face(True), 1.4)
    assert s.update(face(True), 1.8) is None and s.status == SEARCHING
    assert s.update(face(True), 1.95) is not None and s.status == SUCCEEDED


def test_saliency_or_nothing_does_not_count_as_gaze():
    s = Seeking(timeout=10.0, gaze_duration=0.0)
    s.restart(0.0)
    assert s.update(Candidate("saliency", "0", 0.0, 0.0, 1.0, mutual_gaze=True), 1.0) is None
    assert s.update(None, 2.0) is None and s.status == SEARCHING


def test_no_gaze_by_the_timeout_fails():
    s = Seeking(timeout=3.0, gaze_duration=0.5)
    s.restart(10.0)
    assert s.update(face(False), 12.9) is None
    assert s.update(None, 13.1) == "seeking: no mutual gaze within 3.0 s"
    assert s.status == FAILED and not s.gaze_established
    assert s.update(face(True), 13.2) is None and s.status == FAILED


def test_restart_forgets_the_outcome_and_resume_only_restarts_the_timer():
    s = Seeking(timeout=1.0, gaze_duration=0.0)
    s.restart(0.0)
    s.update(face(True), 0.1)
    assert s.status == SUCCEEDED and s.gaze_established
    s.resume(5.0)
    assert (s.status, s.started, s.gaze_established) == (SEARCHING, 5.0, True)
    s.restart(6.0)
    assert (s.status, s.started, s.gaze_established, s.gaze_since) == (SEARCHING, 6.0, False, None)


def test_location_straight_ahead_at_camera_height():
    assert location_angles((3.0, 0.0, CAMERA_HEIGHT), 0.0, 0.0, 0.0) == pytest.approx((0.0, 0.0))


def test_location_yaw_is_relative_to_the_heading_and_wrapped():
    # robot at (1, 1) facing +y; a point at (0, 1) is to its left (+90 deg)
    yaw, _ = location_angles((0.0, 1.0, CAMERA_HEIGHT), 1.0, 1.0, math.pi / 2)
    assert yaw == pytest.approx(math.pi / 2)
    # a point behind-right: the yaw is wrapped into [-pi, pi]
    yaw, _ = location_angles((-1.0, -0.1, CAMERA_HEIGHT), 0.0, 0.0, 3.0)
    assert -math.pi <= yaw <= math.pi
    assert yaw == pytest.approx(math.remainder(math.atan2(-0.1, -1.0) - 3.0, 2 * math.pi))


def test_location_pitch_is_positive_down():
    _, down = location_angles((2.0, 0.0, 0.0), 0.0, 0.0, 0.0)
    _, up = location_angles((2.0, 0.0, 2.0), 0.0, 0.0, 0.0)
    assert down == pytest.approx(math.atan2(CAMERA_HEIGHT, 2.0))
    assert up == pytest.approx(-math.atan2(2.0 - CAMERA_HEIGHT, 2.0))
    assert location_angles((2.0, 0.0, 0.0), 0.0, 0.0, 0.0, camera_height=0.0)[1] == pytest.approx(0.0)


def test_location_error_refuses_non_finite_points():
    assert location_error((1.0, 2.0, 0.5)) is None
    assert "finite" in location_error((math.nan, 0.0, 0.0))
    assert "finite" in location_error((0.0, math.inf, 0.0))
