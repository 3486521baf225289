"""The simulated world built from a Nav2 map and a DEC environment knowledge base (no ROS): walls where the
map is occupied, one panel per exhibit at its gesture target facing the robot's stop, the robot at the
knowledge base's start; scenarios placed relative to the start or the first exhibit, and refused, naming
the visitor, where a point falls in a wall. The second site is the L-shaped gallery of
tools/make_gallery_map.py (config/maps/gallery_l.yaml, config/tour/gallery_environment.yaml)."""
import importlib.util
import math

import numpy as np
import pytest
import yaml

from dec_common.environment_kb import load_environment_kb
from dec_common.occupancy_map import FREE, OCCUPIED, UNKNOWN, load_map
from dec_common.paths import config_dir, workspace_root
from dec_common.pepper import PEPPER_FRONT_FOV, CameraModel
from pepper_sim.camera import Renderer, camera_pose, laser_scan
from pepper_sim.scenario import ScenarioError, load_scenario, place_scenario
from pepper_sim.scene import SceneError, load_scene, scene_from_environment

MAP = config_dir() / "maps" / "gallery_l.yaml"
ENV = config_dir() / "tour" / "gallery_environment.yaml"
SIM = config_dir() / "sim"


@pytest.fixture(scope="module")
def gallery():
    return scene_from_environment(MAP, ENV)


def test_the_committed_gallery_map_is_the_tools_output():
    tool_file = workspace_root() / "tools" / "make_gallery_map.py"
    spec = importlib.util.spec_from_file_location("make_gallery_map", tool_file)
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    room = load_map(MAP)
    assert room.origin == (-1.0, -1.0, 0.0) and room.resolution == 0.05
    assert (room.grid == tool.gallery_grid()).all()


def test_walls_are_the_maps_occupied_cells(gallery):
    room = gallery.room
    assert room.source == str(MAP)
    assert (room.grid == load_map(MAP).grid).all()
    assert room.grid[room.world_to_cell(3.0, 0.05)] == OCCUPIED       # the hall's south wall
    assert room.grid[room.world_to_cell(4.5, 4.0)] == OCCUPIED        # the pedestal
    assert room.grid[room.world_to_cell(2.0, 5.0)] == UNKNOWN         # outside the L
    assert room.grid[room.world_to_cell(1.0, 1.0)] == FREE            # the start
    # the laser sees the walls: from the start facing west, the wall's face is 0.85 m away
    ranges = laser_scan(room, 1.0, 1.0, math.pi, np.array([0.0]), [])
    assert ranges[0] == pytest.approx(0.85, abs=0.06)


def test_one_panel_per_exhibit_at_its_gesture_target_facing_the_robots_stop(gallery):
    kb = load_environment_kb(ENV)
    exhibits = kb.exhibits()
    assert [q.name for q in gallery.quads] == [loc.description for loc in exhibits] == \
        ["Kente loom", "Solar lantern", "Talking drum"]
    colours = {tuple(int(c) for c in ex["color"]) for ex in gallery.exhibits}
    assert len(colours) == 3                                             # distinct
    for quad, loc, record in zip(gallery.quads, exhibits, gallery.exhibits):
        tx, ty, tz = loc.target
        # at the target, or on the face of the wall (pedestal) that holds it, on the robot's side
        assert math.hypot(quad.x - tx, quad.y - ty) < 0.35, quad.name
        assert not gallery.room.occupied(quad.x, quad.y), quad.name
        facing = (math.cos(quad.yaw), math.sin(quad.yaw))
        to_robot = (loc.x - quad.x, loc.y - quad.y)
        norm = math.hypot(*to_robot)
        assert (facing[0] * to_robot[0] + facing[1] * to_robot[1]) / norm > 0.99, quad.name
        assert quad.z_min < tz < quad.z_max and quad.z_min >= 0.0 and 0.5 <= quad.width <= 1.5, quad.name
        assert record["location"] == loc.id and record["target"] == [tx, ty, tz]
    assert gallery.robot_start == pytest.approx((1.0, 1.0, math.pi / 2))
    assert gallery.environment == str(ENV)


def test_the_robot_sees_each_panel_from_its_stop(gallery):
    renderer = Renderer(gallery, CameraModel(320, 240, *PEPPER_FRONT_FOV))
    for quad, loc, record in zip(gallery.quads, load_environment_kb(ENV).exhibits(), gallery.exhibits):
        image, _ = renderer.render(*camera_pose(loc.x, loc.y, loc.theta, 0.0, 0.0))
        colour = np.array(record["color"])      # the poster: its colour with blocks of the inverse colour
        centre = image[80:160, 110:210].reshape(-1, 3).astype(int)
        share = float(((np.abs(centre - colour).sum(axis=1) < 40) |
                       (np.abs(centre - (255 - colour)).sum(axis=1) < 40)).mean())
        assert share > 0.6, f"{quad.name}: {share:.0%} of the image centre shows the panel"


def test_explicit_scene_files_keep_working():
    scene = load_scene(SIM / "dec_exhibition_scene.yaml")
    assert len(scene.quads) == 5 and scene.robot_start is None and scene.environment == ""
    assert scene.quads[1].name == "Mobile money wall" and scene.quads[1].x == pytest.approx(0.18)


def test_a_scene_file_may_take_its_exhibits_from_a_knowledge_base(tmp_path):
    path = tmp_path / "scene.yaml"
    path.write_text(f"map: {MAP}\nenvironment: {ENV}\nwall_height: 3.0\n")
    scene = load_scene(path)
    assert [q.name for q in scene.quads] == ["Kente loom", "Solar lantern", "Talking drum"]
    assert scene.wall_height == 3.0 and scene.robot_start == pytest.approx((1.0, 1.0, math.pi / 2))
    path.write_text(f"map: {MAP}\nenvironment: {tmp_path / 'none.yaml'}\n")
    with pytest.raises(SceneError, match="none.yaml: cannot read the environment knowledge base"):
        load_scene(path)


def test_every_project_scenario_fits_its_scene():
    for path in sorted(SIM.glob("*.yaml")):
        if path.name.endswith("_scene.yaml"):
            continue
        scenario = load_scenario(path)
        place_scenario(scenario, load_scene(SIM / scenario.scene))     # no point in a wall


def test_a_scenario_relative_to_the_start_fits_any_map(gallery):
    scenario = place_scenario(load_scenario(SIM / "any_map_visitor.yaml"), gallery)
    assert scenario.robot_start == pytest.approx((1.0, 1.0, math.pi / 2))   # the knowledge base's start
    [amina] = scenario.visitors
    assert (amina.x, amina.y) == pytest.approx((1.0, 2.6))            # 1.6 m ahead of a robot facing +y
    assert amina.exit == pytest.approx((1.4, 0.5))                    # 0.5 m behind, 0.4 m to its right


def test_a_start_turned_by_the_knowledge_base_turns_the_scenario(tmp_path):
    env = yaml.safe_load(ENV.read_text())
    env["locations"][1]["robot_location_pose"] = {"x": 5.5, "y": 3.0, "theta": 90.0}   # facing into the wing
    path = tmp_path / "turned.yaml"
    path.write_text(yaml.safe_dump(env))
    scene = scene_from_environment(MAP, path)
    assert scene.robot_start == pytest.approx((5.5, 3.0, math.pi / 2))
    [amina] = place_scenario(load_scenario(SIM / "any_map_visitor.yaml"), scene).visitors
    assert (amina.x, amina.y) == pytest.approx((5.5, 4.6))            # ahead is +y, 1.6 m


def test_relative_frames_rotate_and_first_exhibit(gallery, tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("relative_to: first_exhibit\nvisitors:\n"
                    "  - {id: kofi, position: {x: 1.0, y: 0.0}, exit: {x: 1.0, y: 0.5},\n"
                    "     moves: [{at: 5, walk_to: {x: 1.5, y: 0.0}}]}\n"
                    "obstacles: [{x_min: 0.5, y_min: -0.2, x_max: 0.7, y_max: 0.2}]\n")
    scenario = place_scenario(load_scenario(path), gallery)
    loom = gallery.quads[0]                                            # on the east wall, facing west
    assert loom.yaw == pytest.approx(math.pi)
    [kofi] = scenario.visitors
    assert (kofi.x, kofi.y) == pytest.approx((loom.x - 1.0, loom.y), abs=1e-6)
    assert kofi.exit == pytest.approx((loom.x - 1.0, loom.y - 0.5), abs=1e-6)   # its left is the map's -y
    assert kofi.moves[0]["walk_to"]["x"] == pytest.approx(loom.x - 1.5)
    [box] = scenario.obstacles
    assert box == pytest.approx((loom.x - 0.7, loom.y - 0.2, loom.x - 0.5, loom.y + 0.2), abs=1e-6)


def test_a_visitor_in_a_wall_is_refused_by_name(gallery, tmp_path):
    with pytest.raises(ScenarioError, match="visitor 'amina': position \\(3.10, 4.40\\) .* lies on an unknown cell "
                                            "of .*gallery_l.yaml"):
        place_scenario(load_scenario(SIM / "tour_default.yaml"), gallery)     # the other hall's coordinates
    path = tmp_path / "s.yaml"
    path.write_text("relative_to: start\nvisitors:\n  - {id: esi, position: {x: -0.9, y: 0.0}}\n")
    with pytest.raises(ScenarioError, match="visitor 'esi': position \\(1.00, 0.10\\) in the map "
                                            "\\(relative_to: start\\) lies inside a wall"):
        place_scenario(load_scenario(path), gallery)
    path.write_text("visitors:\n  - {id: ama, position: {x: 2.0, y: 1.0}, moves: [{at: 1, walk_to: {x: 30, y: 1}}]}\n")
    with pytest.raises(ScenarioError, match="visitor 'ama': moves\\[0\\] walk_to \\(30.00, 1.00\\) .* outside the map"):
        place_scenario(load_scenario(path), gallery)
    path.write_text("relative_to: nowhere\n")
    with pytest.raises(ScenarioError, match="relative_to must be one of map, start, first_exhibit"):
        load_scenario(path)
