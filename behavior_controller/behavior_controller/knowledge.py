"""The knowledge manager: environment and culture knowledge bases (DEC YAML formats), validated, supplying
tour waypoints (theta converted to radians), gesture targets, exhibit speech and phrases (no ROS)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional

from dec_common.environment_kb import KnowledgeError, load_environment_kb, load_yaml_mapping
from dec_common.environment_kb import Location as _Location

LANGUAGES = {"en": "english", "sw": "swahili", "rw": "kinyarwanda", "fr": "french", "zu": "isizulu",
             "am": "amharic", "ar": "arabic"}


def language_name(language: str) -> str:
    """'en' / 'en-US' / 'English' -> 'english' (the suffix the knowledge bases use)."""
    key = language.strip().lower().replace("_", "-")
    if not key:
        return "english"
    return LANGUAGES.get(key.split("-")[0], key)


@dataclass
class Location(_Location):
    """A location of the environment knowledge base (dec_common.environment_kb), with its speech."""

    def message(self, language: str = "english") -> str:
        return self.messages.get(language_name(language)) or self.messages.get("english", "")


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
        culture_path = Path(culture)
        kb = load_environment_kb(environment)
        locations = {i: Location(**vars(loc)) for i, loc in kb.locations.items()}
        tour, warnings = kb.tour_ids, kb.warnings
        culture_data = load_yaml_mapping(culture_path, "culture knowledge base")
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
