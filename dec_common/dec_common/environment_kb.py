"""DEC's environment knowledge base (YAML), validated (no rclpy).

The format (DEC's files load unchanged)::

    tour_specification: [1, 2, 3]          # ordered location ids; the first is the start
    locations:
      <id>:                                 # integer id
        robot_location_description: "..."  # exhibit name
        robot_location_pose: {x: 4.8, y: 8.0, theta: 45.0}   # where the robot stands: map frame, theta in DEGREES
        gesture_target: {x: 6.0, y: 8.0, z: 1.2}             # what it points at (the exhibit), metres
        gesture_message_english: "..."      # what the robot says there (other languages: gesture_message_<lang>)
        cultural_knowledge: ["DeicticShape"]

The start pose of a deployment is the robot pose of the first location of ``tour_specification``; the
exhibits are the other locations of the tour. A tour id with no location and a theta outside [0, 360] are
rejected; theta becomes radians here. Some DEC files carry an angle by mistake in ``gesture_target.z``: a z
outside [0, 3] m is replaced by ``DEFAULT_POINTING_HEIGHT`` with a warning naming the location.
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

import yaml

log = logging.getLogger(__name__)
DEFAULT_POINTING_HEIGHT = 1.0      # m, replaces an implausible gesture_target.z


class KnowledgeError(ValueError):
    """A knowledge base that cannot be used; the message names the file and the location or key."""


@dataclass
class Location:
    id: int
    description: str
    x: float
    y: float
    theta: float                      # radians (the file has degrees)
    target: tuple[float, float, float]
    messages: dict[str, str] = field(default_factory=dict)     # language name -> text
    cultural_knowledge: list[str] = field(default_factory=list)


@dataclass
class EnvironmentKnowledgeBase:
    """The locations and the tour of one environment knowledge base file."""
    path: Path
    locations: dict[int, Location]
    tour_ids: list[int]
    warnings: list[str] = field(default_factory=list)

    def tour(self) -> list[Location]:
        """The tour's locations in order."""
        return [self.locations[i] for i in self.tour_ids]

    def start(self) -> Location:
        """The first location of the tour: where the robot starts (and ends)."""
        return self.locations[self.tour_ids[0]]

    def exhibits(self) -> list[Location]:
        """The tour without its first location (the start)."""
        return self.tour()[1:]


def load_yaml_mapping(path: Path, what: str) -> dict:
    """A YAML file that must hold a mapping; errors name the file and ``what`` it is."""
    try:
        data = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    except OSError as exc:
        raise KnowledgeError(f"{path}: cannot read the {what}: {exc}") from None
    except yaml.YAMLError as exc:
        raise KnowledgeError(f"{path}: the {what} is not valid YAML: {exc}") from None
    if not isinstance(data, dict):
        raise KnowledgeError(f"{path}: the {what} must be a mapping")
    return data


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise KnowledgeError(f"{where} must be a finite number, got {value!r}")
    return float(value)


def _location(raw_id: Any, entry: Any, env_path: Path, warnings: list[str]) -> Location:
    where = f"{env_path}: location {raw_id}"
    try:
        loc_id = int(raw_id)
    except (TypeError, ValueError):
        raise KnowledgeError(f"{where}: the id must be an integer") from None
    if not isinstance(entry, dict):
        raise KnowledgeError(f"{where}: must be a mapping")
    for key in ("robot_location_description", "robot_location_pose", "gesture_target", "gesture_message_english"):
        if key not in entry:
            raise KnowledgeError(f"{where}: missing '{key}'")
    pose, target = entry["robot_location_pose"], entry["gesture_target"]
    if not isinstance(pose, dict) or not isinstance(target, dict):
        raise KnowledgeError(f"{where}: robot_location_pose and gesture_target must be mappings")
    for key in ("x", "y", "theta"):
        if key not in pose:
            raise KnowledgeError(f"{where}: robot_location_pose has no '{key}'")
    for key in ("x", "y", "z"):
        if key not in target:
            raise KnowledgeError(f"{where}: gesture_target has no '{key}'")
    theta = _number(pose["theta"], f"{where}: robot_location_pose.theta")
    if not 0.0 <= theta <= 360.0:
        raise KnowledgeError(f"{where}: robot_location_pose.theta {theta} is outside [0, 360] degrees")
    z = _number(target["z"], f"{where}: gesture_target.z")
    if z > 3.0 or z < 0.0:
        warnings.append(f"{where}: gesture_target.z {z} is not a plausible height (an angle?); "
                        f"using {DEFAULT_POINTING_HEIGHT} m")
        log.warning(warnings[-1])
        z = DEFAULT_POINTING_HEIGHT
    messages = {k[len("gesture_message_"):]: str(v) for k, v in entry.items()
                if k.startswith("gesture_message_") and v is not None}
    if not messages.get("english", "").strip():
        raise KnowledgeError(f"{where}: gesture_message_english is empty")
    cultural = entry.get("cultural_knowledge") or []
    if not isinstance(cultural, list):
        raise KnowledgeError(f"{where}: cultural_knowledge must be a list")
    return Location(loc_id, str(entry["robot_location_description"]),
                    _number(pose["x"], f"{where}: robot_location_pose.x"),
                    _number(pose["y"], f"{where}: robot_location_pose.y"), math.radians(theta),
                    (_number(target["x"], f"{where}: gesture_target.x"),
                     _number(target["y"], f"{where}: gesture_target.y"), z), messages, [str(c) for c in cultural])


def load_environment_kb(path: str | Path, data: Optional[dict] = None) -> EnvironmentKnowledgeBase:
    """Load and validate an environment knowledge base (``data``: its already parsed content)."""
    env_path = Path(path)
    if data is None:
        data = load_yaml_mapping(env_path, "environment knowledge base")
    warnings: list[str] = []
    raw_locations = data.get("locations")
    if not isinstance(raw_locations, dict) or not raw_locations:
        raise KnowledgeError(f"{env_path}: 'locations' must map location ids to their entries")
    locations = {}
    for raw_id, entry in raw_locations.items():
        location = _location(raw_id, entry, env_path, warnings)
        locations[location.id] = location
    tour = data.get("tour_specification")
    if not isinstance(tour, list) or not tour:
        raise KnowledgeError(f"{env_path}: 'tour_specification' must be a non-empty list of location ids")
    for item in tour:
        if not isinstance(item, int) or item not in locations:
            raise KnowledgeError(f"{env_path}: tour_specification names location {item!r}, which is not in "
                                 f"'locations' (ids: {', '.join(str(i) for i in sorted(locations))})")
    return EnvironmentKnowledgeBase(env_path, locations, list(tour), warnings)
