"""The first simulated tour end to end, through the same launch profile as `make tour` (tour_sim), with a
two-exhibit environment knowledge base so it stays short: every node comes up, the running graph matches
the interface registry (`dec graph check --profile tour_sim`), the mission greets, points at and describes
each exhibit, says goodbye and ends the launch with exit 0; on the way it asks whether the visitor wants a
tour and routes on the intent of the spoken answer, and answers the visitor's question at the end; the run
folder keeps the TourEvents, the transcript, the summary and the robot's audio."""
import json
import subprocess
import sys
import threading

import pytest
import yaml

from dec_common.paths import config_dir
from dec_common.testing import ros_env

pytestmark = pytest.mark.process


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


def test_first_tour_runs_to_the_end(tmp_path):
    env = yaml.safe_load((config_dir() / "tour" / "dec_environment.yaml").read_text())
    env["tour_specification"] = [1, 2, 4]
    kb = tmp_path / "short_environment.yaml"
    kb.write_text(yaml.safe_dump(env))
    run_dir = tmp_path / "run"
    proc = subprocess.Popen(
        [sys.executable, "-m", "dec_launch.cli", "launch", "tour_sim", "--quiet", "--run-dir", str(run_dir),
         "--set", f"behavior_controller.environment_knowledge_base={kb}",
         "--set", "naoqi_bridge.camera_fps=10.0", "--duration", "240"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=ros_env())
    lines, up = [], threading.Event()

    def read():
        for line in proc.stdout:
            lines.append(line)
            if "nodes up" in line:
                up.set()

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    try:
        assert up.wait(150), "".join(lines)[-2500:]
        graph = subprocess.run([sys.executable, "-m", "dec_launch.cli", "graph", "check", "--profile", "tour_sim"],
                               capture_output=True, text=True, timeout=60, env=ros_env())
        proc.wait(timeout=300)
    finally:
        if proc.poll() is None:   # the launcher shuts its nodes down on SIGTERM
            proc.terminate()
            try:
                proc.wait(60)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(10)
    reader.join(10)
    out = "".join(lines)
    assert graph.returncode == 0, graph.stdout[-3000:] + graph.stderr[-1000:]
    assert "present" in graph.stdout and " 0 mismatches" in graph.stdout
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
    # and their question at the end was answered from the knowledge base
    assert [e["message"] for e in events if e["event"] == "question_answered"], _why(run_dir)
    presented = [e["message"] for e in events if e["event"] == "exhibit_presented"]
    assert presented == ["Smart farming kiosk", "Drone delivery model"]
    finished = [e for e in events if e["event"] == "mission_finished"][-1]
    assert finished["status"] == "SUCCESS"
    assert not [e for e in events if e["level"] == "error"], [e for e in events if e["level"] == "error"]
    transcript = (run_dir / "transcript.txt").read_text()
    assert 'Pepper says: "Over here is the smart farming kiosk.' in transcript
    assert "Tour summary: SUCCESS" in (run_dir / "summary.txt").read_text()
    audio = list((run_dir / "robot_audio").glob("*.wav"))
    assert len(audio) >= 2 and sum(p.stat().st_size for p in audio) > 500_000   # minutes of robot speech
