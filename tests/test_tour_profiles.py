"""The tour's launch profiles (no ROS): they run the navigation stack, and no module of the tour is
pointed at the simulator's ground truth (sim/ topics are for tests and the report only)."""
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
