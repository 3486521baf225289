"""The simulator's core without ROS: joints, base, map, renderer, scenario, LEDs, audio."""
import math
import tracemalloc

import numpy as np
import pytest

from dec_common.audio import espeak, read_wav, rms, wav_bytes
from dec_common.occupancy_map import FREE, OCCUPIED, UNKNOWN, MapError, OccupancyMap, load_map, save_map
from dec_common.paths import config_dir
from dec_common.pepper import (
    CHEST,
    FACE_LEFT,
    FACE_RIGHT,
    JOINTS,
    PEPPER_FRONT_FOV,
    CameraModel,
    LedError,
    led_target,
    resolve_leds,
)
from pepper_sim.base import BaseSim
from pepper_sim.camera import Billboard, Renderer, camera_pose, laser_scan
from pepper_sim.joints import JointSim
from pepper_sim.leds import LedState
from pepper_sim.scenario import ScenarioError, ScenarioRunner, load_scenario
from pepper_sim.scene import load_scene, visitor_texture

SIM = config_dir() / "sim"


def run(sim, seconds, dt=0.01):
    for _ in range(int(round(seconds / dt))):
        sim.step(dt)


# ---------------------------------------------------------------------- joints
def test_set_angles_reaches_target_at_speed_times_max_velocity():
    sim = JointSim()
    start = sim.angles["HeadYaw"]
    sim.set_angles(["HeadYaw"], [1.0], 0.1)
    expected = abs(1.0 - start) / (0.1 * JOINTS["HeadYaw"].max_velocity)
    run(sim, expected * 0.9)
    assert sim.angles["HeadYaw"] < 1.0 - 1e-3
    run(sim, expected * 0.15)
    assert sim.angles["HeadYaw"] == pytest.approx(1.0)
    assert not sim.moving


@pytest.mark.parametrize("bezier", [False, True])
def test_trajectory_passes_keyframes_at_their_times(bezier):
    sim = JointSim({"RElbowRoll": 0.1})
    keys, times = [1.2, 0.5, 1.3], [1.0, 2.0, 3.0]
    assert sim.set_trajectory(["RElbowRoll"], [keys], [times], bezier) == 3.0
    seen = []
    for _step in range(300):
        sim.step(0.01)
        seen.append(sim.angles["RElbowRoll"])
    for key, t in zip(keys, times):
        assert seen[int(round(t / 0.01)) - 1] == pytest.approx(key, abs=1e-6)
    # no overshoot beyond the keyframe bounds (Bezier included)
    assert max(seen) <= 1.3 + 1e-9 and min(seen) >= 0.1 - 1e-9


def test_bezier_is_smooth_at_a_keyframe():
    sim = JointSim({"HeadPitch": 0.0})
    sim.set_trajectory(["HeadPitch"], [[0.3, 0.6]], [[1.0, 2.0]], bezier=True)
    values = []
    for _ in range(200):
        sim.step(0.01)
        values.append(sim.angles["HeadPitch"])
    v = np.diff(values) / 0.01
    assert abs(v[100] - v[98]) < 0.05      # no velocity jump through the keyframe at 1 s
    assert abs(v[0]) < 0.05 and abs(v[-1]) < 0.05   # starts and ends at rest


# ---------------------------------------------------------------------- map and base
def test_map_loading_follows_map_server(tmp_path):
    room = load_map(config_dir() / "maps" / "dec_exhibition.yaml")
    assert room.resolution == 0.05 and room.grid.shape == (180, 240)
    assert room.occupied(0.05, 4.0) and not room.occupied(1.5, 4.5)   # outer wall / free floor
    assert room.occupied(7.05, 1.0) and not room.occupied(7.05, 4.0)  # partition and its doorway
    grid = np.array([[FREE, OCCUPIED], [UNKNOWN, FREE]], dtype=np.int16)
    path = save_map(OccupancyMap(grid, 0.5, (1.0, 2.0, 0.0)), tmp_path / "m.yaml")
    back = load_map(path)
    assert (back.grid == grid).all() and back.origin == (1.0, 2.0, 0.0)
    assert back.occupied(1.75, 2.25) and not back.occupied(1.25, 2.25)   # row 0 is the bottom
    (tmp_path / "bad.yaml").write_text("image: m.pgm\nresolution: 0.05\norigin: [0, 0]\n")
    with pytest.raises(MapError, match="exactly 3 values"):
        load_map(tmp_path / "bad.yaml")


def test_base_moves_with_limits_and_stops_at_a_wall():
    room = load_map(config_dir() / "maps" / "dec_exhibition.yaml")
    base = BaseSim(room=room)
    base.place(1.5, 4.5, math.pi)          # facing the west wall (x = 0.15), 1.35 m away
    base.command(2.0, 0.0, 0.0)            # clamped to 0.35 m/s
    run(base, 1.0)
    assert base.true.vx == pytest.approx(0.35)
    run(base, 10.0)
    assert base.blocked and base.true.vx == 0.0
    assert 0.15 + 0.25 - 0.02 <= base.true.x <= 0.15 + 0.25 + 0.06
    odom = BaseSim(room=room, odom_scale_error=0.1)
    odom.place(1.5, 4.5, 0.0)
    odom.command(0.3, 0.0, 0.0)
    run(odom, 5.0)
    travelled = odom.true.x - 1.5
    assert odom.odom.x == pytest.approx(travelled * 1.1, rel=0.02)


# ---------------------------------------------------------------------- rendering
@pytest.fixture(scope="module")
def renderer():
    scene = load_scene(SIM / "dec_exhibition_scene.yaml")
    return Renderer(scene, CameraModel(320, 240, *PEPPER_FRONT_FOV))


def visitor(x, y, view="front"):
    tex = visitor_texture("astronaut", view)
    return Billboard(x, y, 1.7, tex, tex.shape[1] / tex.shape[0] * 1.7)


def test_a_visitor_in_front_appears_and_moves_when_the_head_turns(renderer):
    pos, rot = camera_pose(1.5, 4.5, 0.0, 0.0, 0.0)
    empty, _ = renderer.render(pos, rot)
    with_visitor, depth = renderer.render(pos, rot, [visitor(3.5, 4.5)])
    changed = np.abs(with_visitor.astype(int) - empty.astype(int)).sum(axis=2) > 30
    cols = np.nonzero(changed.any(axis=0))[0]
    assert changed.sum() > 500 and abs(cols.mean() - 160) < 20          # centred in the image
    assert np.median(depth[changed]) == pytest.approx(2.0, abs=0.25)    # about 2 m away
    pos, rot = camera_pose(1.5, 4.5, 0.0, 0.3, 0.0)                    # head turns left
    turned_empty, _ = renderer.render(pos, rot)
    turned, _ = renderer.render(pos, rot, [visitor(3.5, 4.5)])
    moved = np.nonzero((np.abs(turned.astype(int) - turned_empty.astype(int)).sum(axis=2) > 30).any(axis=0))[0]
    assert moved.mean() > cols.mean() + 60                               # the visitor moves right


def test_depth_and_laser_see_the_walls(renderer):
    pos, rot = camera_pose(1.5, 4.5, math.pi, 0.0, 0.0)   # facing the west wall
    _, depth = renderer.render(pos, rot)
    centre = depth[120, 160]
    assert centre == pytest.approx(pos[0] - 0.15, abs=0.1)
    room = renderer.scene.room
    ranges = laser_scan(room, 1.5, 4.5, math.pi, np.array([0.0]), [(1.0, 4.5, 0.2)])
    assert ranges[0] == pytest.approx(0.3, abs=0.02)     # the visitor in front of the wall


def test_laser_scans_keep_no_memory(renderer):
    """Scan after scan (10 a second in the bridge) the simulator holds no more memory: the padded map is not
    cached per scan."""
    room = renderer.scene.room
    angles = np.linspace(-2.0, 2.0, 61)
    laser_scan(room, 1.5, 4.5, 0.0, angles)
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        for i in range(200):
            laser_scan(room, 1.5 + 0.001 * i, 4.5, 0.0, angles)
        growth = tracemalloc.get_traced_memory()[0] - before
    finally:
        tracemalloc.stop()
    assert growth < 100_000, f"{growth / 1e6:.1f} MB more after 200 scans"


# ---------------------------------------------------------------------- scenario, LEDs, audio
def test_scenario_runner_arrivals_speech_answers_and_leaving():
    runner = ScenarioRunner(load_scenario(SIM / "visitor_walks_away.yaml"))
    assert runner.step(1.0, (1.5, 4.5), 0.01) == [] and not runner.present()
    runner.step(2.5, (1.5, 4.5), 0.01)
    [leaver] = runner.present()
    runner.robot_said("Would you like a tour?", ended_at=3.0)
    assert runner.step(3.5, (1.5, 4.5), 0.01) == []
    assert [text for _, text in runner.step(3.9, (1.5, 4.5), 0.01)] == ["Sure"]
    runner.step(46.0, (1.5, 4.5), 0.01)
    assert leader_view(runner) == "side"
    t = 50.0
    while runner.present() and t < 80:
        runner.step(t, (1.5, 4.5), 0.05)
        t += 0.05
    assert not runner.present() and leaver.gone


def test_an_answer_over_the_robot_comes_while_it_speaks():
    """over_robot: the delay counts from the robot's start, and the end of its speech does not queue it."""
    runner = ScenarioRunner(load_scenario(SIM / "visitor_interrupts.yaml"))
    runner.step(2.5, (1.5, 4.5), 0.01)
    runner.robot_began("Would you like a tour?", started_at=2.6)     # an ordinary answer: not yet
    runner.robot_said("Would you like a tour?", ended_at=4.0)
    assert [text for _, text in runner.step(5.1, (1.5, 4.5), 0.01)] == ["Oh, yes please"]
    runner.robot_began("Over here is the smart farming kiosk. Soil sensors send readings.", started_at=20.0)
    assert runner.step(22.9, (1.5, 4.5), 0.01) == []
    assert [text for _, text in runner.step(23.1, (1.5, 4.5), 0.01)] == ["Stop please, I have to go"]
    runner.robot_said("Over here is the smart farming kiosk. Soil sensors send readings.", ended_at=24.0)
    assert runner.step(30.0, (1.5, 4.5), 0.01) == []                  # said once


def leader_view(runner):
    return runner.present()[0].view


def test_scenario_errors(tmp_path):
    bad = tmp_path / "s.yaml"
    bad.write_text("visitors:\n  - {id: a, position: {x: 1}}\n")
    with pytest.raises(ScenarioError, match="visitors\\[0\\] \\(a\\) position: missing key 'y'"):
        load_scenario(bad)
    bad.write_text("visitors:\n  - {id: a, position: {x: 1, y: 2}, view: sideways}\n")
    with pytest.raises(ScenarioError, match="view must be one of front, side, back"):
        load_scenario(bad)
    bad.write_text("visitors:\n  - {id: a, position: {x: 1, y: 2}, answers: [{text: hi}]}\n")
    with pytest.raises(ScenarioError, match="needs 'when'"):
        load_scenario(bad)


def test_leds():
    leds = LedState()
    assert len(resolve_leds("FaceLeds")) == 16
    with pytest.raises(LedError, match="unknown LED or group 'Nose'"):
        resolve_leds("Nose")
    leds.fade("FaceLedRight1", (1.0, 0.5, 0.0), 0.0)
    assert leds.snapshot()["FaceLedRight1"] == (1.0, 0.5, 0.0)


def test_a_list_of_leds_is_one_command():
    assert resolve_leds("FaceLedRight1,FaceLedLeft1") == ("FaceLedRight1", "FaceLedLeft1")
    assert resolve_leds("LeftFaceLeds, FaceLedLeft2,ChestLeds") == FACE_LEFT + CHEST   # each LED once
    for bad in ("FaceLedRight1,Nose", "FaceLedRight1,,FaceLedLeft1", "FaceLedRight1,"):
        with pytest.raises(LedError):
            resolve_leds(bad)
    assert led_target(FACE_LEFT + FACE_RIGHT) == "FaceLeds"          # a whole group goes by its ALLeds name
    assert led_target(FACE_RIGHT) == "RightFaceLeds"
    assert led_target(("FaceLedRight1", "FaceLedLeft1")) == "FaceLedRight1,FaceLedLeft1"
    leds = LedState()
    leds.fade(led_target(("FaceLedRight0", "FaceLedLeft7")), (1.0, 1.0, 1.0), 0.0)
    lit = {name for name, rgb in leds.snapshot().items() if any(rgb)}
    assert lit == {"FaceLedRight0", "FaceLedLeft7"}


def test_wav_round_trip_and_espeak():
    tone = np.sin(np.linspace(0, 2 * np.pi * 440, 8000)).astype(np.float32) * 0.5
    samples, rate = read_wav(wav_bytes(tone, 8000))
    assert rate == 8000 and samples.shape == (8000, 1) and np.allclose(samples[:, 0], tone, atol=1e-3)
    speech, rate = espeak("Welcome to the museum")
    assert len(speech) / rate > 0.8 and rms(speech) > 0.02


def test_visitor_photos_are_the_packages_own_pictures_read_without_importing_them():
    """The simulator reads the two shipped photos from their files: the same pixels as scikit-image's
    data.astronaut() and matplotlib's sample Grace Hopper."""
    from pathlib import Path

    import cv2
    import matplotlib
    from skimage import data

    from pepper_sim.scene import _photo

    assert np.array_equal(_photo("astronaut")[0], data.astronaut())
    hopper = cv2.imread(str(Path(matplotlib.get_data_path()) / "sample_data" / "grace_hopper.jpg"))
    assert np.array_equal(_photo("grace_hopper")[0], cv2.cvtColor(hopper, cv2.COLOR_BGR2RGB))
