"""The knowledge manager: the shipped knowledge bases, DEC quirks, and broken files refused by name."""
import math

import pytest
import yaml

from behavior_controller.knowledge import KnowledgeError, KnowledgeManager
from dec_common.paths import config_dir

TOUR = config_dir() / "tour"


def test_shipped_knowledge_bases():
    k = KnowledgeManager.load(TOUR / "dec_environment.yaml", TOUR / "dec_culture.yaml")
    assert [loc.id for loc in k.tour()] == [1, 2, 3, 4, 5, 6] and k.start().description == "Welcome point"
    farm = k.locations[2]
    assert farm.theta == pytest.approx(math.pi / 2)                     # degrees in the file, radians here
    assert farm.target == (3.0, 8.82, 1.35)
    assert farm.message("sw").startswith("Hapa") and farm.message("en").startswith("Over here")
    assert k.locations[4].message("sw") == k.locations[4].message("english")   # English when no translation
    assert k.utility_phrase(1) == "Please follow me." and k.utility_phrase(1, "swahili") == "Tafadhali nifuate."
    assert k.utility_phrase(5, "sw") == "Do you have a question?"      # falls back to English
    assert "welcome" in k.phrase("greeting").lower() and k.value("deictic_shape") == "PALM_UPWARDS"


def edit(tmp_path, change):
    env = yaml.safe_load((TOUR / "dec_environment.yaml").read_text())
    change(env)
    path = tmp_path / "env.yaml"
    path.write_text(yaml.safe_dump(env))
    return path


@pytest.mark.parametrize("change, message", [
    (lambda e: e.__setitem__("tour_specification", [1, 9]), r"tour_specification names location 9"),
    (lambda e: e["locations"][3]["robot_location_pose"].__setitem__("theta", 400),
     r"location 3: robot_location_pose.theta 400(\.0)? is outside \[0, 360\]"),
    (lambda e: e["locations"][2].pop("gesture_target"), r"location 2: missing 'gesture_target'"),
    (lambda e: e["locations"][4]["robot_location_pose"].__setitem__("x", "far"),
     r"location 4: robot_location_pose.x must be a finite number"),
    (lambda e: e.pop("tour_specification"), r"'tour_specification' must be a non-empty list"),
])
def test_broken_environment_files_name_the_location(tmp_path, change, message):
    with pytest.raises(KnowledgeError, match=message):
        KnowledgeManager.load(edit(tmp_path, change), TOUR / "dec_culture.yaml")


def test_an_angle_in_gesture_target_z_still_loads_with_a_warning(tmp_path):
    path = edit(tmp_path, lambda e: e["locations"][5]["gesture_target"].__setitem__("z", 270))
    k = KnowledgeManager.load(path, TOUR / "dec_culture.yaml")
    assert k.locations[5].target[2] == 1.0 and "location 5" in k.warnings[0]


def test_broken_culture_file(tmp_path):
    path = tmp_path / "culture.yaml"
    path.write_text("utility_phrases: {swahili: {1: Tafadhali}}\n")
    with pytest.raises(KnowledgeError, match="utility_phrases has no 'english' entry"):
        KnowledgeManager.load(TOUR / "dec_environment.yaml", path)
    path.write_text("[not, a, mapping]\n")
    with pytest.raises(KnowledgeError, match="must be a mapping"):
        KnowledgeManager.load(TOUR / "dec_environment.yaml", path)


def test_blackboard_entries_in_a_language_fall_back_to_english():
    k = KnowledgeManager.load(TOUR / "dec_environment.yaml", TOUR / "dec_culture.yaml")
    sw = k.blackboard_entries("sw")
    assert sw["phrase_offer_tour"] == "Ungependa nikutembeze?"
    assert sw["phrase_decline"] == k.phrase("decline")            # no Swahili entry: the English one
    assert sw["utility_phrase_1"] == "Tafadhali nifuate." and sw["language"] == "sw"
    assert k.blackboard_entries()["utility_phrase_6"] == "I am sorry, I did not catch that."
    assert (sw["start_x"], sw["start_y"], sw["start_theta"]) == (1.5, 4.5, 0.0)
