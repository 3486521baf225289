"""Gesture goals without ROS: what a goal asks for (a named gesture, pointing, a bow or a nod), why a goal
is refused, and the bow/nod trajectory."""
from __future__ import annotations

import math
from typing import Any, Mapping, Optional

from dec_common.pepper import JOINTS, REST_POSE

from .trajectory import JointTrajectory, TrajectoryError, plan

TYPES = ("iconic", "symbolic", "deictic", "point", "bow", "nod")
BOW_NOD_FRACTIONS = (0.4, 0.6)    # down by 40 % of the duration, held until 60 %, back up at the end


def goal_kind(goal: Any, gestures: Mapping[str, Any]) -> tuple[str, str]:
    """(kind, gesture name) of a Gesture goal; kind is named, deictic, bow, nod or unknown. A gesture_type
    that names a gesture (welcome, goodbye) is iconic."""
    gtype = goal.gesture_type.strip().lower()
    name = goal.gesture_name.strip().lower()
    if gtype in ("iconic", "symbolic"):
        return "named", name
    if gtype in ("deictic", "point"):
        return "deictic", ""
    if gtype in ("bow", "nod"):
        return gtype, ""
    if gtype in gestures:
        return "named", gtype
    return "unknown", gtype


def goal_error(goal: Any, gestures: Mapping[str, Any]) -> Optional[str]:
    """Why the goal is refused (None: it is fine)."""
    kind, name = goal_kind(goal, gestures)
    if kind == "unknown":
        return (f"unknown gesture_type '{goal.gesture_type}' (types: {', '.join(TYPES)}, or a gesture name: "
                f"{', '.join(sorted(gestures))})")
    if kind == "named" and name not in gestures:
        return f"unknown gesture_name '{goal.gesture_name}' (known: {', '.join(sorted(gestures))})"
    if goal.gesture_duration != 0 and not 1000 <= goal.gesture_duration <= 10000:
        return f"gesture_duration {goal.gesture_duration} ms must be 0 (default) or in 1000..10000"
    if kind == "deictic":
        loc = (goal.location_x, goal.location_y, goal.location_z)
        if not all(math.isfinite(v) for v in loc):
            return f"location {loc} must be finite numbers (map frame, metres)"
        if not 0.0 <= goal.location_z <= 3.0:
            return f"location_z {goal.location_z} m must be a height between 0 and 3 m"
    if kind == "bow" and goal.bow_nod_angle != 0 and not 5 <= goal.bow_nod_angle <= 45:
        return f"bow_nod_angle {goal.bow_nod_angle} deg must be 0 (default) or in 5..45 for a bow"
    if kind == "nod" and goal.bow_nod_angle != 0 and not 5 <= goal.bow_nod_angle <= 30:
        return f"bow_nod_angle {goal.bow_nod_angle} deg must be 0 (default) or in 5..30 for a nod"
    return None


def bow_nod_plan(kind: str, angle_deg: float, current: dict[str, float], duration: float) -> JointTrajectory:
    """A bow (HipPitch) or nod (HeadPitch) of ``angle_deg`` from the current angle and back; raises
    TrajectoryError when it would leave the joint's limits. A bow lowers HipPitch (a positive HipPitch
    tilts Pepper's torso back), a nod raises HeadPitch (positive looks down)."""
    joint = "HipPitch" if kind == "bow" else "HeadPitch"
    start = current.get(joint, REST_POSE[joint])
    down = start + (-1.0 if kind == "bow" else 1.0) * math.radians(angle_deg)
    if not JOINTS[joint].within(down):
        raise TrajectoryError(f"a {kind} of {angle_deg} deg from {start:.3f} would take {joint} to {down:.3f}, "
                              f"outside its limits")
    return plan([joint], [[down, down, start]],
                [[duration * BOW_NOD_FRACTIONS[0], duration * BOW_NOD_FRACTIONS[1], duration]], current, None, 0.0)
