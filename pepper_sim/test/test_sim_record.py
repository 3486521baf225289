"""What the simulator keeps for the tour report (run_record.SimRecord) and scenario obstacles (no ROS)."""
import json
import math

import numpy as np
import pytest

from dec_common.audio import read_wav
from dec_common.paths import config_dir
from pepper_sim.backend import SimBackend
from pepper_sim.base import BaseSim
from pepper_sim.run_record import SimRecord
from pepper_sim.scenario import ScenarioError, ScenarioRunner, load_scenario, with_obstacles
from pepper_sim.scene import load_scene

SIM = config_dir() / "sim"


def test_sim_record_keeps_the_world_poses_at_its_rate_and_visitor_audio(tmp_path):
    scenario = load_scenario(SIM / "visitor_walks_away.yaml")
    runner = ScenarioRunner(scenario)
    record = SimRecord(tmp_path, rate=2.0)
    record.world("visitor_walks_away", "scene.yaml", "maps/x.yaml", [{"name": "Kiosk", "x": 1.0, "y": 2.0}],
                 (1.5, 4.5, 0.0), speakers_t0_wall=123.0)
    for i in range(300):                          # 3 s at 100 Hz
        t = i * 0.01
        runner.step(t, (1.5, 4.5), 0.01)
        record.pose(t, (1.5 + t, 4.5, 0.1), runner.present())
    tone = (0.2 * np.sin(np.arange(48000) / 48000 * 2 * math.pi * 300)).astype(np.float32)
    record.visitor_said(2.9, "leaver", "Sure", tone, 48000)
    record.close()
    lines = [json.loads(x) for x in (tmp_path / "sim_truth.jsonl").read_text().splitlines()]
    world, poses = lines[0], lines[1:]
    assert world["kind"] == "world" and world["exhibits"] == [{"name": "Kiosk", "x": 1.0, "y": 2.0}]
    assert world["speakers_t0_wall"] == 123.0 and world["robot_start"] == [1.5, 4.5, 0.0]
    assert [p["t"] for p in poses] == pytest.approx([0.0, 0.5, 1.0, 1.5, 2.0, 2.5], abs=0.011)
    assert poses[0]["visitors"] == [] and poses[-1]["visitors"][0]["id"] == "leaver"   # arrives at 2 s
    assert poses[-1]["robot"][0] == pytest.approx(4.0, abs=0.02) and all(p["wall"] > 1e9 for p in poses)
    [said] = [json.loads(x) for x in (tmp_path / "visitor_audio" / "index.jsonl").read_text().splitlines()]
    assert (said["visitor"], said["text"], said["duration"]) == ("leaver", "Sure", 1.0)
    samples, rate = read_wav((tmp_path / "visitor_audio" / said["file"]).read_bytes())
    assert rate == 16000 and samples.shape == (16000, 1)


def test_scenario_obstacles_close_the_door_for_the_base_only_in_the_simulated_room(tmp_path):
    scenario = load_scenario(SIM / "exhibit_blocked.yaml")
    assert scenario.obstacles == [(6.8, 3.0, 7.4, 5.2)]
    scene = load_scene(SIM / scenario.scene)
    blocked = with_obstacles(scene, scenario.obstacles)
    assert scene.room.disc_is_free(7.1, 4.1, 0.25) and not blocked.room.disc_is_free(7.1, 4.1, 0.25)
    assert with_obstacles(scene, []) is scene
    base = BaseSim(room=blocked.room)
    base.place(6.0, 4.1, 0.0)
    base.command(0.5, 0.0, 0.0)
    for _ in range(400):
        base.step(0.01)
    assert base.true.x < 6.6 and base.blocked          # stopped at the barrier
    backend = SimBackend(scene, scenario, tmp_path, width=64, height=48)
    assert not backend.scene.room.disc_is_free(7.1, 4.1, 0.25) and scene.room.disc_is_free(7.1, 4.1, 0.25)
    bad = tmp_path / "bad.yaml"
    bad.write_text("obstacles:\n  - {x_min: 2, y_min: 1, x_max: 1, y_max: 3}\n")
    with pytest.raises(ScenarioError, match=r"obstacles\[0\]: x_max and y_max must exceed"):
        load_scenario(bad)


def test_a_visitor_leaves_after_the_robot_says_a_keyword(tmp_path):
    runner = ScenarioRunner(load_scenario(SIM / "visitor_leaves_mid_tour.yaml"))
    runner.step(2.5, (1.5, 4.5), 0.01)
    [leaver] = runner.present()
    runner.robot_said("Would you like a tour of the hall?", ended_at=3.0)
    assert [text for _, text in runner.step(4.0, (1.5, 4.5), 0.01)] == ["Oh sure, yes please"]
    runner.step(30.0, (1.5, 4.5), 0.01)
    assert not leaver.leaving                                    # stays as long as the robot has not said it
    runner.robot_said("Over here is the smart farming kiosk.", ended_at=30.0)
    runner.step(30.5, (1.5, 4.5), 0.01)
    assert not leaver.leaving
    runner.step(31.1, (1.5, 4.5), 0.01)
    assert leaver.leaving and leaver.view == "back"
    bad = tmp_path / "bad.yaml"
    bad.write_text("visitors:\n  - {id: a, position: {x: 1, y: 2}, leave_after: {delay: 1}}\n")
    with pytest.raises(ScenarioError, match="leave_after needs 'when'"):
        load_scenario(bad)


def test_a_visitor_answers_once_the_robot_has_paused_not_in_a_gap_between_its_buffers(tmp_path):
    import time
    scenario = load_scenario(SIM / "visitor_says_stop.yaml")
    backend = SimBackend(load_scene(SIM / scenario.scene), scenario, tmp_path, width=64, height=48)
    backend.runner.step(2.5, (1.5, 4.5), 0.01)                    # the visitor has arrived
    burst = np.zeros((4800, 2), np.int16)                          # 0.1 s of streamed robot audio
    backend.robot_said("Over here is the smart farming kiosk. Soil sensors send readings to a phone.")
    backend.speakers.stream(burst)
    time.sleep(0.15)
    backend._hear_robot(time.monotonic())                          # a gap of 50 ms: the robot goes on
    backend.speakers.stream(burst)
    time.sleep(0.15)
    backend._hear_robot(time.monotonic() + 0.5)
    assert backend.runner._pending == []
    now = time.monotonic() + 0.9
    backend._hear_robot(now)                                       # a pause: the robot has finished
    assert [text for _, _, text in backend.runner._pending] == ["Stop please, I have to go"]
    ended = backend.sim_time - (now - backend.speakers.busy_until)   # the audio's end, in sim time
    assert backend.runner._pending[0][0] == pytest.approx(ended + 0.4)   # the answer's delay counts from there
    backend.speakers.close()
