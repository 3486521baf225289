"""Gesture goals without ROS: kinds, refusals with their reasons, the bow/nod trajectory."""
import math
from types import SimpleNamespace

import pytest

from dec_common.pepper import JOINTS, REST_POSE
from gesture_execution.goals import BOW_NOD_FRACTIONS, bow_nod_plan, goal_error, goal_kind
from gesture_execution.trajectory import TrajectoryError

GESTURES = {"wave": object(), "welcome": object()}


def goal(**fields):
    values = dict(gesture_type="", gesture_name="", gesture_duration=0, bow_nod_angle=0, location_x=0.0,
                  location_y=0.0, location_z=1.0)
    values.update(fields)
    return SimpleNamespace(**values)


@pytest.mark.parametrize("fields, expected", [
    ({"gesture_type": "Iconic", "gesture_name": " Wave "}, ("named", "wave")),
    ({"gesture_type": "symbolic", "gesture_name": "x"}, ("named", "x")),
    ({"gesture_type": "point"}, ("deictic", "")),
    ({"gesture_type": "DEICTIC"}, ("deictic", "")),
    ({"gesture_type": "bow"}, ("bow", "")),
    ({"gesture_type": "nod"}, ("nod", "")),
    ({"gesture_type": "welcome"}, ("named", "welcome")),
    ({"gesture_type": "dance"}, ("unknown", "dance")),
])
def test_goal_kinds(fields, expected):
    assert goal_kind(goal(**fields), GESTURES) == expected


def test_good_goals_pass():
    for g in (goal(gesture_type="iconic", gesture_name="wave"), goal(gesture_type="welcome", gesture_duration=1000),
              goal(gesture_type="point", location_z=3.0), goal(gesture_type="bow", bow_nod_angle=45),
              goal(gesture_type="nod", bow_nod_angle=5)):
        assert goal_error(g, GESTURES) is None, g


@pytest.mark.parametrize("fields, reason", [
    ({"gesture_type": "dance"}, "unknown gesture_type 'dance' (types: iconic, symbolic, deictic, point, bow, nod, "
                                "or a gesture name: wave, welcome)"),
    ({"gesture_type": "iconic", "gesture_name": "moonwalk"}, "unknown gesture_name 'moonwalk' (known: wave, welcome)"),
    ({"gesture_type": "iconic", "gesture_name": "wave", "gesture_duration": 200}, "1000..10000"),
    ({"gesture_type": "point", "location_x": math.nan}, "must be finite numbers"),
    ({"gesture_type": "point", "location_z": 3.5}, "between 0 and 3 m"),
    ({"gesture_type": "bow", "bow_nod_angle": 80}, "in 5..45 for a bow"),
    ({"gesture_type": "nod", "bow_nod_angle": 40}, "in 5..30 for a nod"),
])
def test_refusals_say_why(fields, reason):
    assert reason in goal_error(goal(**fields), GESTURES)


def test_a_nod_goes_down_holds_and_comes_back():
    current = dict(REST_POSE)
    trajectory = bow_nod_plan("nod", 15, current, 2.0)
    assert trajectory.joints == ["HeadPitch"]
    angles, times = trajectory.flattened()
    start = REST_POSE["HeadPitch"]
    assert angles == pytest.approx([start + math.radians(15), start + math.radians(15), start])
    assert times == pytest.approx([2.0 * BOW_NOD_FRACTIONS[0], 2.0 * BOW_NOD_FRACTIONS[1], 2.0])


def test_a_bow_beyond_the_hip_limit_is_refused():
    current = dict(REST_POSE, HipPitch=JOINTS["HipPitch"].lower + 0.1)   # already leaning far forward
    with pytest.raises(TrajectoryError, match="would take HipPitch"):
        bow_nod_plan("bow", 20, current, 2.0)
