"""The knowledge manager: environment and culture knowledge bases (DEC YAML formats), validated, supplying
tour waypoints (theta converted to radians), gesture targets, exhibit speech and phrases (no ROS)."""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

import yaml

log = logging.getLogger(__name__)
DEFAULT_POINTING_HEIGHT = 1.0      # m, replaces an implausible gesture_target.z
LANGUAGES = {"en": "english", "sw": "swahili", "rw": "kinyarwanda", "fr": "french", "zu": "isizulu",
             "am": "amharic", "ar": "arabic"}


class KnowledgeError(ValueError):
    """A knowledge base that cannot be used; the message names the file and the location or key."""


def language_name(language: str) -> str:
    """'en' / 'en-US' / 'English' -> 'english' (the suffix the knowledge bases use)."""
    key = language.strip().lower().replace("_", "-")
    if not key:
        return "english"
    return LANGUAGES.get(key.split("-")[0], key)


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

    def message(self, language: str = "english") -> str:
        return self.messages.get(language_name(language)) or self.messages.get("english", "")


def _load_yaml(path: Path, what: str) -> dict:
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


class KnowledgeManager:
    """Both knowledge bases of a deployment."""

    def __init__(self, locations: dict[int, Location], tour: list[int], culture: dict[str, Any],
                 warnings: Optional[list[str]] = None):
        self.locations = locations
        self.tour_ids = tour
        self.culture = culture
        self.warnings = warnings or []

    @classmethod
    def load(cls, environment: str | Path, culture: str | Path) -> "KnowledgeManager":
        env_path, culture_path = Path(environment), Path(culture)
        data = _load_yaml(env_path, "environment knowledge base")
        warnings: list[str] = []
        raw_locations = data.get("locations")
        if not isinstance(raw_locations, dict) or not raw_locations:
            raise KnowledgeError(f"{env_path}: 'locations' must map location ids to their entries")
        locations = {}
        for raw_id, entry in raw_locations.items():
            where = f"{env_path}: location {raw_id}"
            try:
                loc_id = int(raw_id)
            except (TypeError, ValueError):
                raise KnowledgeError(f"{where}: the id must be an integer") from None
            if not isinstance(entry, dict):
                raise KnowledgeError(f"{where}: must be a mapping")
            for key in ("robot_location_description", "robot_location_pose", "gesture_target",
                        "gesture_message_english"):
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
            locations[loc_id] = Location(
                loc_id, str(entry["robot_location_description"]),
                _number(pose["x"], f"{where}: robot_location_pose.x"),
                _number(pose["y"], f"{where}: robot_location_pose.y"), math.radians(theta),
                (_number(target["x"], f"{where}: gesture_target.x"),
                 _number(target["y"], f"{where}: gesture_target.y"), z), messages, [str(c) for c in cultural])
        tour = data.get("tour_specification")
        if not isinstance(tour, list) or not tour:
            raise KnowledgeError(f"{env_path}: 'tour_specification' must be a non-empty list of location ids")
        for item in tour:
            if not isinstance(item, int) or item not in locations:
                raise KnowledgeError(f"{env_path}: tour_specification names location {item!r}, which is not in "
                                     f"'locations' (ids: {', '.join(str(i) for i in sorted(locations))})")
        culture_data = _load_yaml(culture_path, "culture knowledge base")
        phrases = culture_data.get("utility_phrases", {})
        if phrases is not None and not isinstance(phrases, dict):
            raise KnowledgeError(f"{culture_path}: utility_phrases must map languages to numbered phrases")
        if "english" not in (phrases or {}):
            raise KnowledgeError(f"{culture_path}: utility_phrases has no 'english' entry")
        return cls(locations, list(tour), culture_data, warnings)

    # ------------------------------------------------------------------ queries
    def tour(self) -> list[Location]:
        """The tour's locations in order."""
        return [self.locations[i] for i in self.tour_ids]

    def exhibits(self) -> list[Location]:
        """The tour without its first location (the start, where the tour begins and ends)."""
        return self.tour()[1:]

    def start(self) -> Location:
        return self.locations[self.tour_ids[0]]

    def utility_phrase(self, number: int, language: str = "english") -> str:
        phrases = self.culture.get("utility_phrases") or {}
        table = phrases.get(language_name(language)) or phrases["english"]
        text = table.get(number, table.get(str(number)))
        if text is None:
            text = phrases["english"].get(number, phrases["english"].get(str(number)))
        if text is None:
            raise KnowledgeError(f"no utility phrase {number}")
        return str(text)

    def phrase(self, name: str, language: str = "english") -> str:
        """A ``phrase_<name>_<language>`` entry (falls back to English)."""
        for lang in (language_name(language), "english"):
            value = self.culture.get(f"phrase_{name}_{lang}")
            if value:
                return str(value)
        raise KnowledgeError(f"the culture knowledge base has no phrase_{name}_english")

    def blackboard_entries(self, language: str = "english") -> dict[str, Any]:
        """The phrases as entries a mission can speak: ``phrase_greeting``, ``utility_phrase_1``, ... in
        ``language`` (English where it has none), ``language`` itself, and the tour's start pose
        (``start_x``, ``start_y``, ``start_theta`` in radians)."""
        start = self.start()
        entries: dict[str, Any] = {"start_x": start.x, "start_y": start.y, "start_theta": start.theta}
        for key in self.culture:
            if key.startswith("phrase_") and key.endswith("_english"):
                name = key[len("phrase_"):-len("_english")]
                entries[f"phrase_{name}"] = self.phrase(name, language)
        for number in (self.culture.get("utility_phrases") or {}).get("english", {}):
            entries[f"utility_phrase_{number}"] = self.utility_phrase(int(number), language)
        entries["language"] = language
        return entries

    def value(self, key: str, default: Any = None) -> Any:
        return self.culture.get(key, default)
