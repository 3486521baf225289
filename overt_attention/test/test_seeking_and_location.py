"""Seeking mode's outcome and location mode's geometry, without ROS."""
import math

import numpy as np
import pytest

from dec_common import pepper_body
from dec_common.pepper import REST_POSE
from overt_attention.attention import Candidate
from overt_attention.location import LocationTurn, location_angles, location_error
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


def camera_axis_error_deg(target, pose, joints, yaw, pitch):
    """Angle between the top camera's optical axis (the chain in dec_common.pepper_body, itself checked
    against an FK written from the URDF figures in tests/test_body_lean.py) and the direction to target."""
    q = dict(joints, HeadYaw=yaw, HeadPitch=pitch)
    position, rotation = pepper_body.camera_in_world(*pose, q, "top")
    d = np.asarray(target, dtype=float) - position
    return math.degrees(math.acos(min(1.0, float(rotation[:, 0] @ d / np.linalg.norm(d)))))


UPRIGHT = {"HipRoll": 0.0, "HipPitch": 0.0, "KneePitch": 0.0}


@pytest.mark.parametrize("joints", [UPRIGHT, dict(REST_POSE), {"HipRoll": 0.1, "HipPitch": -0.4, "KneePitch": 0.2}])
def test_location_puts_the_point_on_the_camera_axis(joints):
    pose = (1.0, -2.0, 0.4)
    for target in ((3.0, -1.0, 0.0), (2.0, -2.5, 1.7), (1.0, 0.0, 1.2), (0.0, -3.0, 0.5)):
        yaw, pitch = location_angles(target, *pose, joints)
        assert camera_axis_error_deg(target, pose, joints, yaw, pitch) < 0.3, target


def test_the_camera_height_comes_from_the_chain_not_a_constant():
    # straight ahead at the upright camera's height: level; the same point with the torso bowed forward
    # needs the head raised (negative pitch) to keep it on the axis
    height = pepper_body.camera_in_world(0.0, 0.0, 0.0, dict(UPRIGHT, HeadYaw=0.0, HeadPitch=0.0))[0][2]
    assert 1.1 < height < 1.2
    yaw, pitch = location_angles((3.0, 0.0, height), 0.0, 0.0, 0.0, UPRIGHT)
    assert (yaw, pitch) == pytest.approx((0.0, 0.0), abs=1e-6)
    _, bowed = location_angles((3.0, 0.0, height), 0.0, 0.0, 0.0, dict(UPRIGHT, HipPitch=-0.3))
    assert bowed < -0.2


def test_location_yaw_is_relative_to_the_heading_and_wrapped():
    # robot at (1, 1) facing +y; a point at (0, 1) is to its left (+90 deg)
    yaw, _ = location_angles((0.0, 1.0, 1.15), 1.0, 1.0, math.pi / 2)
    assert yaw == pytest.approx(math.pi / 2, abs=0.05)
    yaw, _ = location_angles((-1.0, -0.1, 1.15), 0.0, 0.0, 3.0)
    assert -math.pi <= yaw <= math.pi


def test_location_pitch_is_positive_down():
    _, down = location_angles((2.0, 0.0, 0.0), 0.0, 0.0, 0.0)
    _, up = location_angles((2.0, 0.0, 2.0), 0.0, 0.0, 0.0)
    assert down > 0.4 and up < -0.3


def test_the_base_turns_while_the_head_cannot_reach_and_stops_once():
    turn = LocationTurn(max_head_yaw=1.5, speed=0.4)
    assert turn.update(1.0) is None                       # within reach: nothing for the base
    assert turn.update(2.5) == pytest.approx(0.4)         # beyond: turn toward it (left)
    assert turn.update(1.4) == pytest.approx(0.4)         # until inside the reach by the hysteresis
    assert turn.update(1.2) == 0.0                        # one stop
    assert turn.update(1.2) is None
    assert turn.update(-2.0) == pytest.approx(-0.4)       # to the right
    assert turn.stop() == 0.0 and turn.stop() is None


def test_location_error_refuses_non_finite_points():
    assert location_error((1.0, 2.0, 0.5)) is None
    assert "finite" in location_error((math.nan, 0.0, 0.0))
    assert "finite" in location_error((0.0, math.inf, 0.0))


def test_seeking_without_a_face_scans_the_range_then_fails():
    s = Seeking(timeout=12.0, gaze_duration=0.5, yaw_range=1.0, dwell=1.0)
    s.restart(0.0)
    points = []
    t = 0.0
    while s.status == SEARCHING:
        s.update(None, t)
        point = s.scan_point(t)
        if point is not None:
            points.append(point)
        t += 0.1
    assert s.status == FAILED and 12.0 <= t <= 12.3
    yaws = {round(y, 3) for y, _ in points}
    assert min(yaws) == pytest.approx(-1.0) and max(yaws) == pytest.approx(1.0)   # the whole range
    assert len(yaws) >= 6 and len({p for _, p in points}) == 2                     # points and rows
    assert abs(points[0][0]) < 0.2                                                 # starts near ahead
    steps = [abs(a[0] - b[0]) for a, b in zip(points, points[1:]) if a != b]
    assert max(steps) < 0.4                                                        # a sweep, not jumps
    assert s.scan_point(t) is None                                                 # decided: no more scan
