"""The three interpolations (bezier, linear, minimum_jerk): their curves, and the limit check on each."""
import numpy as np
import pytest

from dec_common.pepper import JOINTS, REST_POSE
from gesture_execution.trajectory import (
    INTERPOLATIONS,
    JointTrajectory,
    TrajectoryError,
    minimum_jerk,
    sample,
    shaped,
    validate,
)

START = dict(REST_POSE, RElbowRoll=0.2)
ONE = JointTrajectory(["RElbowRoll"], [[1.0, 0.4]], [[1.0, 2.0]])


def test_linear_runs_straight_between_keyframes():
    trajectory, bezier = shaped(ONE, START, "linear")
    assert not bezier and trajectory is ONE
    s = sample(trajectory, START, rate=100.0, bezier=bezier)
    ts, v = s["__time__"], s["RElbowRoll"]
    assert v[np.argmin(abs(ts - 0.5))] == pytest.approx(0.6, abs=1e-6)
    assert v[np.argmin(abs(ts - 1.25))] == pytest.approx(0.85, abs=1e-6)


def test_bezier_is_smooth_and_not_straight():
    trajectory, bezier = shaped(ONE, START, "bezier")
    assert bezier
    s = sample(trajectory, START, rate=100.0, bezier=True)
    ts, v = s["__time__"], s["RElbowRoll"]
    assert v[np.argmin(abs(ts - 0.25))] != pytest.approx(0.4, abs=1e-3)


def test_minimum_jerk_starts_and_stops_at_rest_at_every_keyframe():
    trajectory, bezier = shaped(ONE, START, "minimum_jerk")
    assert not bezier and len(trajectory.keyframes[0]) == 40     # 20 per second, sent as linear segments
    s = sample(trajectory, START, rate=200.0, bezier=False)
    ts, v = s["__time__"], s["RElbowRoll"]
    at = lambda t: v[np.argmin(abs(ts - t))]                      # noqa: E731
    assert at(0.5) == pytest.approx(0.6, abs=1e-3)                # half way at half time
    assert at(0.25) == pytest.approx(0.2 + 0.8 * 0.103515625, abs=5e-3)   # 10/64 - 15/256 + 6/1024
    assert at(1.0) == pytest.approx(1.0) and at(2.0) == pytest.approx(0.4)
    velocity = np.gradient(v, ts)
    assert abs(velocity[np.argmin(abs(ts - 1.0))]) < 0.1 and max(abs(velocity)) > 1.2
    assert v.max() <= 1.0 + 1e-9 and v.min() >= 0.2 - 1e-9      # never beyond the keyframes


@pytest.mark.parametrize("interpolation", INTERPOLATIONS)
def test_every_interpolation_is_checked_against_the_limits(interpolation):
    beyond = JOINTS["RElbowRoll"].upper + 0.3
    bad = JointTrajectory(["RElbowRoll"], [[beyond, 0.4]], [[1.0, 2.0]])
    trajectory, bezier = shaped(bad, START, interpolation)
    with pytest.raises(TrajectoryError, match="RElbowRoll would reach"):
        validate(sample(trajectory, START, bezier=bezier))
    good, bezier = shaped(ONE, START, interpolation)
    validate(sample(good, START, bezier=bezier))


def test_an_unknown_interpolation_is_refused():
    with pytest.raises(ValueError, match="not one of bezier, linear, minimum_jerk"):
        shaped(ONE, START, "cubic")
    assert minimum_jerk(ONE, START).duration == pytest.approx(2.0)
