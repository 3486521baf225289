"""The tour report on a synthetic run folder (what behavior_controller, the simulator and the launcher write),
and the scenario outcome checker (no ROS)."""
import json
import re
import struct
import xml.etree.ElementTree as ET
import zlib

import numpy as np
import pytest

from dec_common.audio import write_wav
from dec_launch.run_folder import load_run, wall_offset
from dec_launch.tour_report import attention_modes, find_browser, navigation_goals, screenshot, timeline, write_report
from dec_launch.tour_scenarios import check_outcome, load_scenario_test, scenario_tests

WALL0 = 1_800_000_000.0          # wall time of the tour clock's zero
SPEAKERS_T0 = WALL0 - 2.0        # the simulator's speakers started 2 s before it

MISSION = """<?xml version="1.0"?>
<root BTCPP_format="4" main_tree_to_execute="Mini">
  <BehaviorTree ID="Mini">
    <Sequence name="Tour">
      <SetOvertAttentionMode mode="scanning"/>
      <SubTree ID="Walk" _autoremap="true"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Walk">
    <Sequence name="Go">
      <SetOvertAttentionMode mode="location" location_x="{x}" location_y="{y}"/>
      <Navigate goal_x="{gx}" goal_y="{gy}"/>
      <SetOvertAttentionMode mode="social"/>
    </Sequence>
  </BehaviorTree>
</root>
"""

ENVIRONMENT = """tour_specification: [1, 2]
locations:
  1:
    robot_location_description: "Welcome point"
    robot_location_pose: {x: 1.0, y: 1.0, theta: 0.0}
    gesture_target: {x: 2.0, y: 1.0, z: 1.0}
  2:
    robot_location_description: "Tea garden model"
    robot_location_pose: {x: 3.0, y: 2.5, theta: 90.0}
    gesture_target: {x: 3.0, y: 3.5, z: 1.0}
"""


def _png(path, rows):
    """A tiny greyscale PNG (the map image)."""
    raw = b"".join(b"\x00" + bytes(r) for r in rows)
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    ihdr = struct.pack(">IIBBBBB", len(rows[0]), len(rows), 8, 0, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw)) +
                     chunk(b"IEND", b""))


def _tone(seconds, rate=16000, freq=440.0):
    t = np.arange(int(seconds * rate)) / rate
    return (0.3 * np.sin(2 * np.pi * freq * t)).astype(np.float32)


EVENTS = [
    (0.4, "info", "behavior_controller", "mission_started", "mission 'Mini' started", {}),
    (0.5, "debug", "Mini/Tour/SetOvertAttentionMode", "status", "INVALID -> RUNNING", {"new": "RUNNING"}),
    (0.7, "debug", "Mini/Tour/SetOvertAttentionMode", "status", "RUNNING -> SUCCESS", {"new": "SUCCESS"}),
    (1.0, "info", "Mini/Tour/Visit/Greet/TTS", "robot_speech", "Hello, I am Pepper.", {}),
    (1.0, "info", "Mini/Tour/Visit/Greet/Gesture", "robot_gesture", "welcome", {}),
    (5.0, "info", "Mini/Tour/Listen/GetVisitorResponse", "visitor_speech", "Yes please", {}),
    (5.1, "info", "Mini/Tour/Listen/LogEvent", "visitor_intent", "AFFIRMATIVE", {}),
    (6.0, "info", "Mini/Tour/Walk/Go/SelectExhibit", "exhibit_selected", "Tea garden model", {"location_id": "2"}),
    (6.1, "debug", "Mini/Tour/Walk/Go/SetOvertAttentionMode", "status", "INVALID -> RUNNING", {"new": "RUNNING"}),
    (6.2, "debug", "Mini/Tour/Walk/Go/SetOvertAttentionMode", "status", "RUNNING -> SUCCESS", {"new": "SUCCESS"}),
    (6.3, "debug", "Mini/Tour/Walk/Go/Navigate", "status", "INVALID -> RUNNING", {"new": "RUNNING"}),
    (9.0, "warn", "Mini/Tour/Walk/Go/Navigate", "navigation_failed", "blocked by an obstacle", {}),
    (9.5, "debug", "Mini/Tour/Walk/Go/Navigate", "status", "RUNNING -> SUCCESS", {"new": "SUCCESS"}),
    (9.6, "debug", "Mini/Tour/Walk/Go/SetOvertAttentionMode", "status", "INVALID -> RUNNING", {"new": "RUNNING"}),
    (9.7, "debug", "Mini/Tour/Walk/Go/SetOvertAttentionMode", "status", "RUNNING -> SUCCESS", {"new": "SUCCESS"}),
    (10.0, "info", "Mini/Tour/Walk/Go/TTS", "robot_speech", "Here is the tea garden model.", {}),
    (14.0, "info", "Mini/Tour/LogEvent", "exhibit_presented", "Tea garden model", {}),
    (14.5, "info", "Mini/Tour/LogEvent", "tour_finished", "goodbye said", {}),
    (14.6, "info", "behavior_controller", "mission_finished", "mission 'Mini' ended with SUCCESS",
     {"status": "SUCCESS"}),
]


@pytest.fixture
def run_dir(tmp_path):
    """A run folder as a short simulated tour leaves it."""
    run = tmp_path / "20260101-120000-tour_sim"
    (run / "params").mkdir(parents=True)
    maps = tmp_path / "maps"
    maps.mkdir()
    rows = [[0] * 100] + [[0] + [254] * 98 + [0] for _ in range(78)] + [[0] * 100]   # 5 x 4 m room, 5 cm cells
    _png(maps / "room.png", rows)
    (maps / "room.yaml").write_text("image: room.png\nmode: trinary\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n"
                                    "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    (tmp_path / "mini.xml").write_text(MISSION)
    (tmp_path / "env.yaml").write_text(ENVIRONMENT)
    (run / "params" / "behavior_controller.yaml").write_text(
        f"/behavior_controller:\n  ros__parameters:\n    environment_knowledge_base: {tmp_path / 'env.yaml'}\n"
        f"    scenario_specification: {tmp_path / 'mini.xml'}\n")
    with open(run / "tour_events.jsonl", "w") as f:
        for t, level, source, event, message, values in EVENTS:
            f.write(json.dumps({"t": t, "level": level, "source": source, "event": event, "message": message,
                                **values}) + "\n")
    log = [f"[INFO] [{WALL0 + t + 0.002:.9f}] [behavior_controller]: [{t:7.1f} s] {event}"
           for t, level, _, event, _, _ in EVENTS if level != "debug"]
    (run / "behavior_controller.log").write_text("\n".join(log) + "\n")
    (run / "text_to_speech.log").write_text("[WARN] [1800000003.0] [text_to_speech]: a slow voice\n")
    (run / "launch.log").write_text("[launch] all 11 nodes up\n[launch] restarting face_detection in 1.0 s\n")
    truth = [{"kind": "world", "wall": WALL0 - 2.0, "scenario": "mini", "scene": "mini_scene.yaml",
              "map": str(maps / "room.yaml"), "robot_start": [1.0, 1.0, 0.0],
              "exhibits": [{"name": "Tea garden model", "x": 3.0, "y": 3.5},
                           {"name": "Welcome board", "x": 2.0, "y": 1.0}],
              "obstacles": [{"x_min": 4.0, "y_min": 0.5, "x_max": 4.5, "y_max": 1.5}],
              "speakers_t0_wall": SPEAKERS_T0}]
    for i in range(31):                       # the robot drives from (1, 1) to (3, 2.5) between 6 and 9 s
        t = i * 0.5
        f = min(1.0, max(0.0, (t - 6.0) / 3.0))
        truth.append({"kind": "pose", "wall": WALL0 + t, "t": t + 2.0, "robot": [1.0 + 2.0 * f, 1.0 + 1.5 * f, 0.6],
                      "visitors": [{"id": "amina", "x": 1.8 + 2.0 * f, "y": 1.2 + 1.3 * f, "view": "front"}]})
    (run / "sim_truth.jsonl").write_text("\n".join(json.dumps(x) for x in truth) + "\n")
    write_wav(run / "visitor_audio" / "0001_amina.wav", _tone(1.2, freq=300.0), 16000)
    (run / "visitor_audio" / "index.jsonl").write_text(json.dumps(
        {"wall": WALL0 + 3.6, "t": 5.6, "visitor": "amina", "text": "Yes please", "file": "0001_amina.wav",
         "duration": 1.2}) + "\n")
    track = np.zeros(16000 * 18, dtype=np.float32)            # the speakers' session: two utterances
    for start, seconds in ((1.0, 2.0), (10.0, 3.0)):
        i = int((start + 2.0) * 16000)
        track[i:i + int(seconds * 16000)] = _tone(seconds)
    write_wav(run / "robot_audio" / "robot_speakers_session.wav", track, 16000)
    (run / "summary.txt").write_text("Tour summary: SUCCESS after 14.6 s\n  exhibits presented: 1\n")
    (run / "tick_stats.json").write_text(json.dumps({"ticks": 730, "p50_ms": 20.0, "p99_ms": 31.5, "max_ms": 44.0,
                                                     "jitter_ms": 2.5, "window_monotonic_s": [1.0, 15.0]}))
    return run


def test_the_run_folder_is_read_on_one_clock(run_dir):
    data = load_run(run_dir)
    assert wall_offset(run_dir / "behavior_controller.log") == pytest.approx(WALL0, abs=0.01)
    assert len(data.robot_path) == 31 and data.path_source.startswith("simulator")
    assert data.robot_path[0].t == pytest.approx(0.0, abs=0.01) and data.robot_path[-1].x == pytest.approx(3.0)
    assert list(data.visitor_paths) == ["amina"]
    [clip] = data.visitor_clips
    assert clip.t == pytest.approx(3.6, abs=0.01) and clip.duration == pytest.approx(1.2, abs=0.01)
    assert [round(c.duration) for c in data.robot_clips] == [2, 3]       # cut from the session track
    assert data.occupancy is not None and data.occupancy.grid.shape == (80, 100)
    assert [e["name"] for e in data.exhibits] == ["Tea garden model", "Welcome board"]
    sources = {where for where, _ in data.problems}
    assert {"text_to_speech.log", "launch.log"} <= sources
    assert any("navigation_failed" in line for _, line in data.problems)


def test_timeline_names_what_each_module_did(run_dir):
    data = load_run(run_dir)
    assert attention_modes(data.mission_path) == {"Mini/Tour/SetOvertAttentionMode": ["scanning"],
                                                  "Walk/Go/SetOvertAttentionMode": ["location ({x}, {y})",
                                                                                    "social"]}
    entries = timeline(data)
    by_lane = {}
    for e in entries:
        by_lane.setdefault(e.lane, []).append(e)
    assert [e.label for e in by_lane["attention"]] == ["mode scanning", "mode location (3.0, 3.5)", "mode social"]
    assert [e.label for e in by_lane["speech"]] == ["Hello, I am Pepper.", "Here is the tea garden model."]
    assert by_lane["speech"][0].end == pytest.approx(3.0, abs=0.1)
    assert [e.label for e in by_lane["gesture"]] == ["welcome"]
    nav = by_lane["navigation"]
    assert nav[0].label == "navigating" and (nav[0].t, nav[0].end) == (6.3, 9.5)
    assert "navigation_failed: blocked by an obstacle" in [e.label for e in nav]
    assert [e.label for e in by_lane["listening"]] == ['heard "Yes please"']
    assert [e.label for e in by_lane["answers"]] == ["visitor_intent: AFFIRMATIVE"]
    assert by_lane["problems"][0].level == "warn"
    assert navigation_goals(data) == [{"t": 6.3, "x": 3.0, "y": 2.5, "label": "Tea garden model"}]


def test_the_attention_mode_events_are_preferred_to_the_mission_file(run_dir):
    asked = {0.5: ("seeking", {}), 6.1: ("location", {"x": "1.250", "y": "2.500", "z": "1.000"}),
             9.6: ("social", {})}
    with open(run_dir / "tour_events.jsonl", "w") as f:
        for t, level, source, event, message, values in EVENTS:
            if t in asked:
                mode, where = asked[t]
                f.write(json.dumps({"t": t, "level": "info", "source": source, "event": "attention_mode",
                                    "message": mode, "mode": mode, **where}) + "\n")
            f.write(json.dumps({"t": t, "level": level, "source": source, "event": event, "message": message,
                                **values}) + "\n")
    labels = [e.label for e in timeline(load_run(run_dir)) if e.lane == "attention"]
    assert labels == ["mode seeking", "mode location (1.250, 2.500)", "mode social"]   # not the XML's scanning


def test_report_html_and_png(run_dir):
    page, image = write_report(run_dir)
    text = page.read_text(encoding="utf-8")
    assert "<script src=" not in text and "http://" not in text.replace("http://www.w3.org/2000/svg", "")
    for svg in ("map", "timeline"):                     # well-formed SVG, as a browser needs it
        ET.fromstring(re.search(rf'<svg id="{svg}".*?</svg>', text, re.S).group(0))
    # the map: grid image, exhibits, stops, the obstacle, the robot's and the visitor's paths, the goal
    assert 'class="grid" href="data:image/png;base64,' in text
    for name in ("Tea garden model", "Welcome board"):
        assert f'data-name="{name}"' in text
    assert text.count('class="stop"') == 2 and text.count('class="obstacle"') == 1
    robot = re.search(r'<polyline class="robot-path" points="([^"]+)"', text).group(1).split()
    assert len(robot) == 31
    x, y = (float(v) for v in robot[-1].split(","))
    assert (x, y) == pytest.approx((3.0 * 60, (4.0 - 2.5) * 60))     # 60 px per metre, y down from the top
    assert re.search(r'<polyline class="visitor-path" data-visitor="amina" points="[^"]+"', text)
    assert text.count('class="goal"') == 1
    # the timeline: lanes and entries with their times
    for lane in ("speech", "gesture", "attention", "navigation", "listening", "answers", "problems", "mission"):
        assert f'data-lane="{lane}"' in text, lane
    assert "mode location (3.0, 3.5)" in text and "navigation_failed: blocked by an obstacle" in text
    assert re.search(r'data-lane="navigation" data-t="6.300" x="[\d.]+" y="[\d.]+" width="[\d.]+"', text)
    # the transcript with the robot's and the visitor's audio
    transcript = text[text.index("id='transcript'"):text.index("id='summary'")]
    assert transcript.count("<audio") == 3 and transcript.count("data:audio/wav;base64,") == 3
    assert transcript.count("data-speaker='Pepper'") == 2 and transcript.count("data-speaker='amina'") == 1
    assert "Here is the tea garden model." in transcript and "Visitor amina" in transcript
    assert "heard" in transcript and transcript.index("Hello, I am Pepper.") < transcript.index("Yes please")
    # the summary, the tick statistics, warnings and errors
    assert "Tour summary: SUCCESS after 14.6 s" in text
    assert "<td>p99_ms</td><td>31.5</td>" in text
    assert "a slow voice" in text and "restarting face_detection" in text
    assert image.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and image.stat().st_size > 5000


def test_a_run_folder_without_simulator_records_still_gets_a_report(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    (run / "tour_events.jsonl").write_text(json.dumps({"t": 0.1, "level": "info", "source": "behavior_controller",
                                                       "event": "mission_started", "message": "started"}) + "\n")
    page, image = write_report(run)
    text = page.read_text()
    assert "mission_started: started" in text and "(none recorded)" in text and image.is_file()


@pytest.mark.skipif(find_browser() is None, reason="no headless browser (chromium, google-chrome, firefox) here")
def test_the_report_renders_in_a_headless_browser(run_dir):
    page, _ = write_report(run_dir, png=False)
    shot = screenshot(page, run_dir / "shot.png")
    assert shot is not None and shot.stat().st_size > 20_000      # a rendered page, not a blank one


# ---------------------------------------------------------------------- scenario outcomes
def _events(*items):
    return [{"t": float(i), "level": lvl, "source": "s", "event": ev, "message": msg, **extra}
            for i, (lvl, ev, msg, extra) in enumerate(items)]


def test_scenario_outcome_checker():
    events = _events(("info", "visitor_intent", "NEGATIVE", {}), ("info", "robot_speech", "No problem. Enjoy!", {}),
                     ("info", "tour_finished", "goodbye", {}),
                     ("info", "mission_finished", "done", {"status": "SUCCESS"}))
    assert check_outcome(events, {"status": "SUCCESS", "intents": ["NEGATIVE"], "presented": [],
                                  "events": ["tour_finished"], "absent": ["question_answered"],
                                  "robot_says": ["no problem"]}) == []
    problems = check_outcome(events, {"status": "FAILURE", "intents": ["AFFIRMATIVE"], "presented": {"min": 1},
                                      "events": ["visitor_lost"], "absent": ["tour_finished"],
                                      "robot_says": ["goodbye"]})
    assert len(problems) == 6, problems
    assert "missing event(s) ['visitor_lost']" in problems
    errors = _events(("error", "node_error", "boom", {}))
    assert check_outcome(errors, {}) == ["error events ['node_error: boom']"]
    assert check_outcome(errors, {"errors": True}) == []


def test_scenario_outcome_checker_questions_answered_during_the_tour():
    asked = ("info", "question_answered", "Well, how does mobile money work?", {})
    answer = ("info", "robot_speech", "Mobile money lets you pay with your phone.", {})
    presented = ("info", "exhibit_presented", "Smart farming kiosk", {})
    assert check_outcome(_events(presented, asked, answer), {"answered": ["mobile money"]}) == []
    for events in (_events(asked, answer, presented),          # before any exhibit: the offer, not a question
                   _events(presented, asked),                   # never answered aloud
                   _events(presented, ("info", "question_answered", "what is a drone", {}), answer)):
        problems = check_outcome(events, {"answered": ["mobile money"]})
        assert len(problems) == 1 and "no question with ['mobile money'] answered after an exhibit" in problems[0]


def test_every_scenario_test_section_loads():
    names = scenario_tests()
    assert {"visitor_declines", "visitor_never_answers", "visitor_accepts_and_asks", "visitor_leaves_mid_tour",
            "two_visitors", "visitor_says_stop", "exhibit_blocked"} <= set(names)
    for name in names:
        test = load_scenario_test(name)
        assert test.tour and test.expect and test.description
    assert load_scenario_test("exhibit_blocked").requires == ["navigation"]


def test_dec_report_verb_and_the_launchers_end_of_run_report(run_dir, tmp_path, capsys):
    from dec_launch import cli
    from dec_launch.verbs.launch import tour_report
    assert cli.main(["report", str(run_dir), "--no-png"]) == 0
    assert f"report: {run_dir / 'report.html'}" in capsys.readouterr().out
    assert (run_dir / "report.html").is_file() and not (run_dir / "report.png").exists()
    assert cli.main(["report", str(tmp_path / "nowhere")]) == 1
    tour_report(run_dir)                                     # what dec launch does after the run
    assert "tour report:" in capsys.readouterr().out and (run_dir / "report.png").is_file()
    plain = tmp_path / "no_tour"
    plain.mkdir()
    tour_report(plain)                                       # a run without TourEvents gets no report
    assert not (plain / "report.html").exists()
