"""The bridge's simulator built from its parameters map_yaml and environment_knowledge_base (no ROS): the
gallery's room and exhibits, the robot at the knowledge base's start, the scenario placed relative to it,
and the refusals of a half-given pair or a visitor in a wall."""
import math

import pytest

from dec_common.paths import config_dir
from naoqi_bridge.parameters import PARAMETERS
from pepper_sim.backend import SimBackend
from pepper_sim.scenario import ScenarioError

DEFAULTS = {spec.name: spec.default for spec in PARAMETERS}


def test_the_simulator_builds_its_world_from_a_map_and_a_knowledge_base(tmp_path):
    params = dict(DEFAULTS, scenario="any_map_visitor", map_yaml="maps/gallery_l.yaml",
                  environment_knowledge_base="gallery_environment", output_dir=str(tmp_path),
                  camera_width=160, camera_height=120)
    backend = SimBackend.from_params(params, lambda level, text: None)
    try:
        assert backend.scene.room.source == str(config_dir() / "maps" / "gallery_l.yaml")
        assert [q.name for q in backend.scene.quads] == ["Kente loom", "Solar lantern", "Talking drum"]
        truth = backend.base.true
        assert (truth.x, truth.y, truth.theta) == pytest.approx((1.0, 1.0, math.pi / 2))
        [amina] = backend.scenario.visitors
        assert (amina.x, amina.y) == pytest.approx((1.0, 2.6))
    finally:
        backend.stop()


def test_half_a_pair_and_a_visitor_in_a_wall_are_refused(tmp_path):
    base = dict(DEFAULTS, output_dir=str(tmp_path), camera_width=160, camera_height=120)
    with pytest.raises(ValueError, match="needs both map_yaml and environment_knowledge_base"):
        SimBackend.from_params(dict(base, map_yaml="maps/gallery_l.yaml"), lambda level, text: None)
    with pytest.raises(ScenarioError, match="visitor 'amina': position \\(3.10, 4.40\\)"):
        SimBackend.from_params(dict(base, scenario="tour_default", map_yaml="maps/gallery_l.yaml",
                                    environment_knowledge_base="gallery_environment"), lambda level, text: None)
