"""The message strategies build valid messages of every type the system uses, with hostile values."""
import math

import pytest
from hypothesis import given, settings

from dec_common.fuzzing import field_strategy, message_strategy
from dec_common.interfaces import InterfaceRegistry
from dec_common.messages import get_interface


def request_types():
    """Every message, goal and request type of the registry that this workspace has."""
    out = {}
    for entry in InterfaceRegistry.load().interfaces.values():
        try:
            cls = get_interface(entry.type)
        except Exception:
            continue          # a package that is not built here (tf2_msgs)
        cls = {"topic": cls, "service": getattr(cls, "Request", None), "action": getattr(cls, "Goal", None)}[entry.kind]
        out[f"{cls.__module__}.{cls.__name__}"] = cls
    return out


TYPES = request_types()


@pytest.mark.parametrize("name", sorted(TYPES))
def test_every_registry_type_builds(name):
    cls = TYPES[name]

    @settings(max_examples=15, deadline=None, database=None)
    @given(message_strategy(cls))
    def build(msg):
        assert isinstance(msg, cls)

    build()


@settings(max_examples=300, deadline=None, database=None)
@given(field_strategy("double"), field_strategy("float"), field_strategy("sequence<string>"),
       field_strategy("double[9]"), field_strategy("uint8"))
def test_field_values_stay_in_the_type(d, f, names, matrix, small):
    assert isinstance(d, float) and isinstance(f, float)
    assert math.isnan(f) or math.isinf(f) or abs(f) <= 3.5e38
    assert isinstance(names, list) and all(isinstance(n, str) for n in names)
    assert len(matrix) == 9 and 0 <= small <= 255


def test_hostile_values_are_drawn():
    """Across draws the strategies reach NaN, infinity, empty and non-ASCII strings and unequal arrays."""
    seen = set()
    from sensor_msgs.msg import JointState

    from dec_interfaces.action import Gesture

    @settings(max_examples=400, deadline=None, database=None)
    @given(message_strategy(Gesture.Goal), message_strategy(JointState))
    def look(goal, joints):
        if math.isnan(goal.location_x):
            seen.add("nan")
        if math.isinf(goal.location_y):
            seen.add("inf")
        if goal.gesture_type == "":
            seen.add("empty")
        if any(ord(c) > 127 for c in goal.gesture_name):
            seen.add("non-ascii")
        if len(joints.name) != len(joints.position):
            seen.add("mismatched arrays")

    look()
    assert seen == {"nan", "inf", "empty", "non-ascii", "mismatched arrays"}
