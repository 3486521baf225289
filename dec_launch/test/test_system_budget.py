"""The system budget benchmark's pieces that need no running system: the idle profile (the tour without its
mission) and the tables that put each node beside its empty twin (no ROS)."""
import importlib.util
import math
import sys
from pathlib import Path

from dec_launch.profile import load_profile

SCRIPT = Path(__file__).resolve().parents[1] / "bench" / "bench_system_budget.py"


def budget_module():
    spec = importlib.util.spec_from_file_location("bench_system_budget", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module        # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def test_the_idle_profile_is_the_tour_without_the_nodes_that_end_it(tmp_path):
    budget = budget_module()
    tour = load_profile("tour_sim")
    idle = load_profile(str(budget.idle_profile("tour_sim", tmp_path)))
    assert [n.name for n in idle.nodes] == [n.name for n in tour.nodes if not n.ends_launch]
    assert "behavior_controller" not in [n.name for n in idle.nodes]
    for node in idle.nodes:
        original = tour.node(node.name)
        assert (node.parameters, node.params_files, node.managed, node.respawn, node.env) == \
            (original.parameters, original.params_files, original.managed, original.respawn, original.env)


def phase(nodes: dict, floors: dict, window: float = 60.0) -> dict:
    return {"window_s": window,
            "nodes": {n: {"cores": c, "cpu_s": c * window, "peak_rss_mb": r, "peak_pss_mb": r / 2}
                      for n, (c, r) in nodes.items()},
            "floors": {n: {"cores": c, "peak_rss_mb": r, "peak_pss_mb": r / 2, "subscriptions": []}
                       for n, (c, r) in floors.items()}}


def test_results_put_idle_figures_and_rss_above_the_twin_beside_the_targets():
    budget = budget_module()
    tour = phase({"gesture_execution": (0.05, 120.0), "naoqi_bridge": (0.25, 300.0), "speech_event": (0.1, 400.0)},
                 {"gesture_execution": (0.04, 80.0), "naoqi_bridge": (0.01, 78.0), "speech_event": (0.02, 79.0)})
    idle = phase({"gesture_execution": (0.02, 110.0), "naoqi_bridge": (0.2, 280.0)},
                 {"gesture_execution": (0.01, 80.0), "naoqi_bridge": (0.01, 78.0)})
    rows = {r["name"]: r for r in budget.results(tour, idle)}
    idle_gesture = rows["system budget: gesture_execution CPU idle (up, no goal)"]
    assert math.isclose(idle_gesture["value"], 0.02) and idle_gesture["target"] == "< 0.03" and idle_gesture["ok"]
    # the idle target is not applied to a node busy with the tour's goals
    assert rows["system budget: gesture_execution CPU (tour)"]["target"] == "-"
    assert rows["system budget: naoqi_bridge CPU (tour)"]["target"] == "< 0.3"
    own = rows["system budget: gesture_execution peak RSS above its empty twin (80 MB)"]
    assert math.isclose(own["value"], 40.0)
    floor = rows["system budget: the actuator system's floor RSS (its nodes' empty twins: rclpy and the DDS per "
                 "process)"]
    assert math.isclose(floor["value"], 158.0)      # speech_event is not an actuator node
    above = rows["system budget: the actuator system's RSS above its floor (sum of node minus twin)"]
    assert math.isclose(above["value"], 420.0 - 158.0)
    assert "system budget: speech_event CPU idle (up, no goal)" not in rows    # not in the idle run: no row
    text = budget.table(tour, idle)
    line = next(row for row in text.splitlines() if row.startswith("gesture_execution"))
    assert line.split()[1:7] == ["0.050", "0.040", "-", "0.020", "0.010", "<"]
    assert line.split()[8:11] == ["120", "80", "40"]


def test_twins_publish_on_mirrors_at_the_measured_rate_and_their_readers_read_the_mirrors(tmp_path):
    budget = budget_module()
    image = ["/camera/image_raw", "sensor_msgs/msg/Image", False, False, 2]
    tf = ["/tf", "tf2_msgs/msg/TFMessage", True, False, 100]
    latched = ["/tf_static", "tf2_msgs/msg/TFMessage", True, True, 1]
    event = ["/contacts", "diagnostic_msgs/msg/KeyValue", True, False, 10]
    pubs = {"naoqi_bridge": [image, tf, latched, event], "localization": [tf], "saliency_node": []}
    rates = {"/camera/image_raw": 15.2, "/tf": 80.0, "/tf_static": 0.0, "/contacts": 0.0}
    samples = {"/camera/image_raw": b"image", "/tf": b"tf", "/tf_static": b"static"}
    twin = budget.twin_publications(pubs, rates, {"/tf": 2}, samples, tmp_path)
    bridge = {p[0]: p for p in twin["naoqi_bridge"]}
    # an event that did not happen while sampling has no twin publisher; a latched topic is sent once
    assert sorted(bridge) == ["/floor_mirror/camera/image_raw", "/floor_mirror/tf", "/floor_mirror/tf_static"]
    assert bridge["/floor_mirror/camera/image_raw"][5] == 15.2
    assert bridge["/floor_mirror/tf"][5] == 40.0 == twin["localization"][0][5]     # split between publishers
    assert Path(bridge["/floor_mirror/camera/image_raw"][6]).read_bytes() == b"image"
    assert twin["saliency_node"] == []
    subs = budget.twin_subscriptions({"saliency_node": [image, event]}, {"/camera/image_raw"})
    assert subs["saliency_node"] == [["/floor_mirror/camera/image_raw", *image[1:]], event]
