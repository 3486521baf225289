"""The base's collisions with walls and visitors (and their record), the laser against analytic geometry,
scripted walks (no ROS)."""
import math

import numpy as np
import pytest

from dec_common.occupancy_map import FREE, OCCUPIED, OccupancyMap, load_map
from dec_common.paths import config_dir
from pepper_sim.backend import CONTACTS_FILE, SimBackend
from pepper_sim.base import BaseSim
from pepper_sim.camera import cast_rays, laser_scan
from pepper_sim.scenario import ScenarioError, ScenarioRunner, load_scenario
from pepper_sim.scene import load_scene

SIM = config_dir() / "sim"
ROOM = config_dir() / "maps" / "dec_exhibition.yaml"


def walled_grid() -> OccupancyMap:
    """10 x 6 m, resolution 0.05, origin (-1, -2): a wall of cells whose west face is the plane x = 3.0."""
    grid = np.full((120, 200), FREE, dtype=np.int16)
    grid[:, 80:82] = OCCUPIED            # columns 80-81: x from 3.0 to 3.1
    return OccupancyMap(grid, 0.05, (-1.0, -2.0, 0.0))


# ---------------------------------------------------------------------- laser
def test_laser_meets_a_wall_face_exactly():
    room = walled_grid()
    x, y = 1.2345, 0.5178
    angles = np.radians(np.linspace(-50.0, 50.0, 201))
    ranges = cast_rays(room, x, y, angles, 8.0)
    expected = (3.0 - x) / np.cos(angles)
    assert np.max(np.abs(ranges - expected)) < 1e-4        # well under the centimetre asked for
    # going west and south the map ends: its border is a wall
    back = cast_rays(room, x, y, np.array([math.pi, -math.pi / 2]), 8.0)
    assert back == pytest.approx([x + 1.0, y + 2.0], abs=1e-4)
    # nothing within range: max_range
    assert cast_rays(room, x, y, np.array([0.0]), 1.0)[0] == pytest.approx(1.0)


def test_laser_matches_a_fine_march_in_the_exhibition():
    """Against a 0.5 mm march through the cells, at random poses and beams: the first blocked cell's
    boundary is found to the march's step (the former grid stepping was up to 3.75 cm long)."""
    room = load_map(ROOM)
    rng = np.random.default_rng(3)
    blocked = room.grid != FREE
    checked = 0
    while checked < 12:
        x, y = rng.uniform(0.3, room.width_m - 0.3), rng.uniform(0.3, room.height_m - 0.3)
        if not room.disc_is_free(x, y, 0.1):
            continue
        checked += 1
        angles = rng.uniform(-math.pi, math.pi, 40)
        ranges = cast_rays(room, x, y, angles, 5.0)
        ts = np.arange(0.0, 5.0, 0.0005)
        cols = np.floor((x + np.cos(angles)[:, None] * ts) / room.resolution).astype(int)
        rows = np.floor((y + np.sin(angles)[:, None] * ts) / room.resolution).astype(int)
        inside = (rows >= 0) & (rows < blocked.shape[0]) & (cols >= 0) & (cols < blocked.shape[1])
        hit = ~inside
        hit[inside] = blocked[rows[inside], cols[inside]]
        march = np.where(hit.any(axis=1), ts[np.argmax(hit, axis=1)], 5.0)
        assert np.max(np.abs(ranges - march)) <= 0.0006


def test_laser_sees_visitors_as_exact_circles():
    room = load_map(ROOM)
    cx, cy, radius = 3.0, 4.6, 0.22
    x, y, theta = 1.5, 4.5, 0.0
    angles = np.radians(np.linspace(-10.0, 10.0, 81))
    ranges = laser_scan(room, x, y, theta, angles, [(cx, cy, radius)], max_range=5.0)
    dx, dy = np.cos(angles), np.sin(angles)
    b = (x - cx) * dx + (y - cy) * dy
    disc = b * b - ((x - cx) ** 2 + (y - cy) ** 2 - radius ** 2)
    hits = disc >= 0
    assert hits.sum() > 5 and (~hits).sum() > 5
    assert ranges[hits] == pytest.approx(-b[hits] - np.sqrt(disc[hits]), abs=1e-5)
    assert np.all(ranges[~hits] > 4.0)     # past the visitor: the walls of the room


# ---------------------------------------------------------------------- collisions
def run(base, seconds, circles=(), dt=0.01):
    contacts = []
    for i in range(int(round(seconds / dt))):
        contacts += base.step(dt, circles, i * dt)
    return contacts


def test_a_visitor_stops_the_base_and_is_one_contact():
    base = BaseSim(room=load_map(ROOM))
    base.place(1.5, 4.5, 0.0)
    visitor = [("visitor v1", 3.0, 4.5, 0.22)]
    base.command(0.3, 0.0, 0.0)
    contacts = run(base, 8.0, visitor)
    assert base.blocked and base.true.vx == 0.0
    gap = math.hypot(base.true.x - 3.0, base.true.y - 4.5)
    assert 0.47 <= gap <= 0.47 + 0.01                       # against the visitor, never through
    assert [c.what for c in contacts] == ["visitor v1"]     # pressed for seconds, reported once
    assert contacts[0].speed > 0.0 and base.contacts == contacts
    base.command(-0.3, 0.0, 0.0)                            # backing away is allowed
    assert run(base, 1.0, visitor) == [] and base.true.x < 3.0 - 0.6
    base.command(0.3, 0.0, 0.0)                             # a second push is a second contact
    assert [c.what for c in run(base, 5.0, visitor)] == ["visitor v1"]


def test_a_visitor_walking_into_the_base_is_a_contact_and_the_base_may_leave():
    base = BaseSim(room=load_map(ROOM))
    base.place(1.5, 4.5, 0.0)
    contacts = []
    for i in range(100):                                    # the visitor walks through the robot's place
        contacts += base.step(0.01, [("visitor v2", 2.0 - i * 0.01, 4.5, 0.22)], i * 0.01)
    assert [c.what for c in contacts] == ["visitor v2"]
    base.command(0.0, 0.3, 0.0)                            # sideways out of the overlap
    run(base, 1.0, [("visitor v2", 1.5, 4.5, 0.22)])
    assert base.true.y > 4.5 + 0.15


def test_a_wall_is_one_contact_while_pressed():
    base = BaseSim(room=load_map(ROOM))
    base.place(1.0, 4.5, math.pi)                          # the west wall's face is at x = 0.15
    base.command(0.3, 0.0, 0.0)
    contacts = run(base, 6.0)
    assert [c.what for c in contacts] == ["wall"]
    assert 0.15 + 0.25 - 0.01 <= base.true.x <= 0.15 + 0.25 + 0.06
    base.command(0.0, 0.0, 0.5)                            # turning in place touches nothing new
    assert run(base, 1.0) == []


def test_the_backend_writes_each_contact_to_the_run_folder(tmp_path):
    scenario = load_scenario(SIM / "empty_room.yaml")
    backend = SimBackend(load_scene(SIM / scenario.scene), scenario, tmp_path, width=64, height=48)
    backend.base.place(1.0, 4.5, math.pi)
    backend.move(0.3, 0.0, 0.0)
    for i in range(600):
        backend.write_contacts(backend.step_base(0.01, i * 0.01))
    assert backend.ground_truth().contacts == backend.base.contacts and len(backend.base.contacts) == 1
    lines = (tmp_path / CONTACTS_FILE).read_text().splitlines()
    assert lines[0].split("\t") == ["sim_time_s", "object", "x_m", "y_m", "speed_m_s"]
    assert len(lines) == 2 and lines[1].split("\t")[1] == "wall"
    assert float(lines[1].split("\t")[2]) == pytest.approx(backend.base.true.x, abs=1e-3)


# ---------------------------------------------------------------------- scripted walks
def test_a_visitor_walks_when_the_robot_comes_near(tmp_path):
    scenario = load_scenario(SIM / "visitor_crosses_path.yaml")
    runner = ScenarioRunner(scenario)
    v = scenario.visitors[0]
    start = (v.x, v.y)
    far = (v.x - 10.0, v.y)
    for i in range(100):
        runner.step(i * 0.05, far, 0.05)
    assert (v.x, v.y) == start and v.walk_target is None   # waits for the robot
    move = next(m for m in v.moves if "robot_within" in m)
    near = (v.x - move["robot_within"] + 0.1, v.y)
    t = 5.0
    while v.walk_target is None or t < 5.1:
        runner.step(t, near, 0.05)
        t += 0.05
    target = v.walk_target
    steps = 0
    while v.walk_target is not None and steps < 1000:
        runner.step(t, near, 0.05)
        t, steps = t + 0.05, steps + 1
    assert (v.x, v.y) == pytest.approx(target)
    # at the visitor's walking speed
    assert steps * 0.05 == pytest.approx(math.dist(start, target) / v.walk_speed, abs=0.2)
    bad = tmp_path / "bad.yaml"
    bad.write_text("visitors:\n- id: a\n  position: {x: 1, y: 1}\n  moves:\n  - {walk_to: {x: 2, y: 2}}\n")
    with pytest.raises(ScenarioError, match="'at' or 'robot_within'"):
        load_scenario(bad)
    bad.write_text("visitors:\n- id: a\n  position: {x: 1, y: 1}\n  moves:\n  - {at: 1, walk_to: {x: 2}}\n")
    with pytest.raises(ScenarioError, match="walk_to"):
        load_scenario(bad)
