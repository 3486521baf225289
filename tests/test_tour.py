"""The simulated tour end to end: the mission of `make tour` (config/tour/dec_tour.xml) through the same
launch profile (tour_sim), with a one-exhibit environment knowledge base so it stays short: every node
comes up, the running graph matches the interface registry (`dec graph check --profile tour_sim`), tf
connects the map to the head camera (`dec tf echo`), the mission greets, drives to each exhibit (localised
on the laser: the simulator's true pose, read here by the test alone, is within the goal tolerance where
the navigator reported success), points at and describes it, drives back to the start, says goodbye and
ends the launch with exit 0; on the way it asks whether the visitor wants a tour and routes on the intent
of the spoken answer (speech_event, conversation_manager), and answers the visitor's question at the end
of the tour from the knowledge base; the run folder keeps the TourEvents, the transcript, the summary and
the robot's audio."""
import json
import math
import subprocess
import sys
import threading

import pytest
import yaml
from nav_msgs.msg import Odometry

from dec_common.geometry import yaw_of
from dec_common.paths import config_dir
from dec_common.process_stats import end_process
from dec_common.qos import RELIABLE_SENSOR_QOS
from dec_common.testing import RosHarness, ros_env
from dec_interfaces.msg import TourEvent

TOLERANCE = 0.15 + 0.10          # the navigator's xy goal tolerance, and localization's error beside it

# the walk takes minutes on a loaded machine: more than the suite's 300 s per test
pytestmark = [pytest.mark.process, pytest.mark.timeout(900)]


def _why(run_dir) -> str:
    """What the mission said when it failed: its warnings and errors, and the last TourEvents."""
    lines = []
    log = run_dir / "behavior_controller.log"
    if log.is_file():
        lines += [line for line in log.read_text(errors="replace").splitlines()
                  if "WARN" in line or "ERROR" in line][-25:]
    events = run_dir / "tour_events.jsonl"
    if events.is_file():
        lines += events.read_text().splitlines()[-15:]
    return "\n--- behavior_controller ---\n" + "\n".join(lines)


def _assert_only_the_test_reads_ground_truth(graph_check: str) -> None:
    """`graph check --no-ground-truth` listed the sim/ topics' subscribers: no module among them, and this
    test's probe seen on the true pose (the check looked at the running subscribers)."""
    rows = [line.split() for line in graph_check.splitlines()]
    assert not [r for r in rows if r[:3] == ["reads", "ground", "truth"]], graph_check[-3000:]
    assert _probe_seen_on_pose(graph_check), graph_check[-3000:]


def _probe_seen_on_pose(graph_check: str) -> bool:
    rows = [line.split() for line in graph_check.splitlines()]
    pose = [r for r in rows if "/sim/robot_pose" in r and r[:2] == ["truth", "readers"]]
    return bool(pose) and "/tour_probe" in [w.rstrip(",") for w in pose[0]]


def test_the_tour_runs_to_the_end(tmp_path):
    env = yaml.safe_load((config_dir() / "tour" / "dec_environment.yaml").read_text())
    env["tour_specification"] = [1, 2]          # one exhibit: there and back to the start
    kb = tmp_path / "short_environment.yaml"
    kb.write_text(yaml.safe_dump(env))
    run_dir = tmp_path / "run"
    proc = subprocess.Popen(
        [sys.executable, "-m", "dec_launch.cli", "launch", "tour_sim", "--quiet", "--run-dir", str(run_dir),
         "--set", f"behavior_controller.environment_knowledge_base={kb}",
         "--set", "naoqi_bridge.camera_fps=10.0", "--duration", "480",
         "--transition-timeout", "60"],     # a loaded machine: speech_event's models take a while to load
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=ros_env())
    lines, up = [], threading.Event()

    def read():
        for line in proc.stdout:
            lines.append(line)
            if "nodes up" in line:
                up.set()

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    harness = RosHarness()
    probe = harness.make_node("tour_probe")
    truth = {"pose": None}
    reached = []                  # (navigation_succeeded event, the true pose then)
    probe.create_subscription(Odometry, "/sim/robot_pose", lambda m: truth.__setitem__("pose", m.pose.pose),
                              RELIABLE_SENSOR_QOS)

    def on_event(msg):
        if msg.event == "navigation_succeeded" and truth["pose"] is not None:
            p = truth["pose"]
            reached.append((dict(zip(msg.keys, msg.values)), (p.position.x, p.position.y, yaw_of(p.orientation))))
    probe.create_subscription(TourEvent, "/behavior_controller/events", on_event, 50)
    try:
        assert up.wait(150), "".join(lines)[-2500:]
        for _ in range(3):   # a loaded machine: the new participant may learn the probe's endpoint late
            graph = subprocess.run([sys.executable, "-m", "dec_launch.cli", "graph", "check", "--profile",
                                    "tour_sim", "--no-ground-truth", "--spin-time", "20"],
                                   capture_output=True, text=True, timeout=90, env=ros_env())
            if graph.returncode != 0 or _probe_seen_on_pose(graph.stdout):
                break
        tf = subprocess.run([sys.executable, "-m", "dec_launch.cli", "tf", "echo", "map", "CameraTop_optical_frame",
                             "--times", "1", "--timeout", "30"], capture_output=True, text=True, timeout=90,
                            env=ros_env())
        proc.wait(timeout=540)
    finally:
        harness.close()
        end_process(proc)
    reader.join(10)
    out = "".join(lines)
    assert graph.returncode == 0, graph.stdout[-3000:] + graph.stderr[-1000:]
    assert "present" in graph.stdout and " 0 mismatches" in graph.stdout
    _assert_only_the_test_reads_ground_truth(graph.stdout)
    assert tf.returncode == 0 and "Translation" in tf.stdout, tf.stdout[-1000:] + tf.stderr[-1000:]
    assert proc.returncode == 0, out[-2500:] + _why(run_dir)
    assert "behavior_controller ends the launch" in out, out[-3000:]
    events = [json.loads(line) for line in (run_dir / "tour_events.jsonl").read_text().splitlines()]
    names = [e["event"] for e in events]
    for expected in ("mission_started", "visitor_discovered", "robot_gesture", "exhibit_selected",
                     "exhibit_presented", "tour_finished", "mission_finished"):
        assert expected in names, expected
    # asked whether they want a tour, the visitor's answer was heard and understood as a yes
    intents = [e["message"] for e in events if e["event"] == "visitor_intent"]
    assert intents == ["AFFIRMATIVE"], [e for e in events if e["event"] in ("visitor_speech", "visitor_intent")]
    assert any(e["event"] == "visitor_speech" for e in events)        # (tiny.en may mishear "tour")
    # and their question at the end was answered from the knowledge base: the answer was spoken next
    asked = [i for i, e in enumerate(events) if e["event"] == "question_answered"]
    assert asked, _why(run_dir)
    answer = next((e["message"] for e in events[asked[0]:] if e["event"] == "robot_speech"), "")
    assert answer and "goodbye" not in answer.lower(), (answer, _why(run_dir))
    presented = [e["message"] for e in events if e["event"] == "exhibit_presented"]
    assert presented == ["Smart farming kiosk"]
    # driven to each exhibit's pose and back to the start (theta: the knowledge base's degrees in radians)
    goals = [(float(e["goal_x"]), float(e["goal_y"]), float(e["goal_theta"]))
             for e in events if e["event"] == "navigation_goal"]
    assert goals == [(3.0, 7.6, pytest.approx(math.pi / 2, abs=1e-3)), (1.5, 4.5, 0.0)], goals
    assert [e["message"] for e in events if e["event"] == "exhibit_reached"] == presented
    assert "returned_to_start" in names and "exhibit_skipped" not in names, _why(run_dir)
    succeeded = [e for e in events if e["event"] == "navigation_succeeded"]
    assert len(succeeded) == 2, _why(run_dir)
    for event, (x, y, _) in zip(succeeded, goals):    # where the navigator (from localization) said it was
        assert math.hypot(float(event["x"]) - x, float(event["y"]) - y) <= TOLERANCE, (event, x, y)
    assert len(reached) == 2, reached                        # and where the simulated robot really was
    for (_, (tx, ty, tth)), (x, y, theta) in zip(reached, goals):
        assert math.hypot(tx - x, ty - y) <= TOLERANCE, (tx, ty, x, y)
        assert abs(math.remainder(tth - theta, 2 * math.pi)) <= 0.15 + 0.10, (tth, theta)
    finished = [e for e in events if e["event"] == "mission_finished"][-1]
    assert finished["status"] == "SUCCESS"
    assert not [e for e in events if e["level"] == "error"], [e for e in events if e["level"] == "error"]
    transcript = (run_dir / "transcript.txt").read_text()
    assert 'Pepper says: "Over here is the smart farming kiosk.' in transcript
    assert "Tour summary: SUCCESS" in (run_dir / "summary.txt").read_text()
    audio = list((run_dir / "robot_audio").glob("*.wav"))
    assert len(audio) >= 2 and sum(p.stat().st_size for p in audio) > 500_000   # minutes of robot speech
