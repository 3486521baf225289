"""The tour's launch profiles (no ROS): they run the navigation stack, and no module of the tour is
pointed at the simulator's ground truth (sim/ topics are for tests and the report only)."""
import math

import pytest

from dec_common.interfaces import InterfaceRegistry
from dec_launch.profile import load_profile


@pytest.mark.parametrize("name", ["tour_sim", "tour_robot"])
def test_tour_profiles_navigate_without_ground_truth(name):
    profile = load_profile(name)
    nodes = {spec.name: spec for spec in profile.nodes}
    assert {"map_server", "localization", "navigator", "behavior_controller"} <= set(nodes)
    # the map and the pose come up before the modules that use them
    order = [spec.name for spec in profile.nodes]
    assert order.index("naoqi_bridge") < order.index("map_server") < order.index("localization") \
        < order.index("navigator") < order.index("behavior_controller")
    registry = InterfaceRegistry.load()
    assert any(name.startswith("sim/") for entry in registry.interfaces.values() for name in entry.names.values())
    for spec in profile.nodes:
        overrides = spec.parameters.get("interface_overrides", []) or []
        to_sim = [o for o in overrides if o.partition("=")[2].strip().lstrip("/").startswith("sim/")]
        assert not to_sim, f"{name}: {spec.name} reads the simulator's ground truth: {to_sim}"
        assert not any(str(r).lstrip("/").startswith("sim/") for r in spec.remappings.values()), spec.name


# ---------------------------------------------------------------------- one switch for every node's files
MAP = "config/maps/gallery_l.yaml"
ENV = "config/tour/gallery_environment.yaml"


def _parameter_table(node: str) -> dict:
    """The node's ParamSpecs, as tests/test_parameter_files.py finds them (through its executable)."""
    import importlib.util
    from pathlib import Path
    path = Path(__file__).with_name("test_parameter_files.py")
    spec = importlib.util.spec_from_file_location("_parameter_files", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.parameter_table(node)


@pytest.mark.parametrize("name", ["tour_sim", "tour_robot"])
def test_the_site_arguments_reach_every_node(name, monkeypatch):
    from dec_common.environment_kb import load_environment_kb
    from dec_common.occupancy_map import resolve_map_yaml
    from dec_common.paths import workspace_root
    from dec_launch.profile import parse_set
    from pepper_sim.scene import scene_from_environment

    monkeypatch.chdir(workspace_root())          # the paths are given relative to the current folder
    profile = load_profile(name, parse_set([f"map={MAP}", f"environment={ENV}", "mission=dec_tour",
                                            "culture=dec_culture", "scenario=any_map_visitor",
                                            "naoqi_bridge.seed=4"]))
    nodes = {spec.name: spec.parameters for spec in profile.nodes}
    env, the_map = str(workspace_root() / ENV), str(workspace_root() / MAP)
    expected = {
        "map_server": {"yaml_filename": the_map},
        "localization": {"start_pose_knowledge_base": env},
        "naoqi_bridge": {"map_yaml": the_map, "environment_knowledge_base": env, "scenario": "any_map_visitor",
                         "seed": 4},
        "behavior_controller": {"environment_knowledge_base": env, "culture_knowledge_base": "dec_culture",
                                "scenario_specification": "dec_tour"},
        "conversation_manager": {"knowledge_files": ["knowledge/dec_exhibition.json", env]},
    }
    for node, params in expected.items():
        for key, value in params.items():
            assert nodes[node].get(key) == value, f"{name}: {node}.{key} = {nodes[node].get(key)!r}"
    # every target is a declared parameter of its node
    for argument in profile.arguments.values():
        for key in argument.sets:
            node, _, param = key.partition(".")
            executable = next(s.executable for s in profile.nodes if s.name == node)
            assert param in _parameter_table(executable), f"{argument.name}: {key} is not a parameter"
    # the simulated robot and localization start at the same pose: the knowledge base's start
    start = load_environment_kb(nodes["localization"]["start_pose_knowledge_base"]).start()
    scene = scene_from_environment(resolve_map_yaml(nodes["naoqi_bridge"]["map_yaml"]),
                                   nodes["naoqi_bridge"]["environment_knowledge_base"])
    assert scene.robot_start == pytest.approx((start.x, start.y, start.theta))
    assert (start.x, start.y, start.theta) == pytest.approx((1.0, 1.0, math.pi / 2))


def test_without_arguments_the_nodes_keep_their_defaults():
    profile = load_profile("tour_sim")
    assert set(profile.arguments) == {"map", "environment", "culture", "mission", "scenario"}
    targets = {key for argument in profile.arguments.values() for key in argument.sets}
    for spec in profile.nodes:
        touched = {key.partition(".")[2] for key in targets if key.partition(".")[0] == spec.name}
        assert not touched & (set(spec.parameters) - {"scenario_specification", "scenario"}), spec.name
