"""Chaos in the simulated tour: gesture_execution is killed (SIGKILL) while it points at an exhibit and
text_to_speech while it describes the next one. The launcher brings both back to active, the mission
notices the lost goals (a TourEvent naming the server) within seconds instead of waiting for ever, and the
tour ends by itself."""
import importlib.util
import sys
from pathlib import Path

import pytest

# a tour takes minutes on a loaded machine: more than the suite's 300 s per test
pytestmark = [pytest.mark.process, pytest.mark.timeout(900)]
ROOT = Path(__file__).resolve().parents[1]


def chaos():
    spec = importlib.util.spec_from_file_location("chaos", ROOT / "tools" / "chaos.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["chaos"] = module          # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def test_the_tour_survives_killed_nodes(tmp_path):
    tools = chaos()
    kills = [tools.Kill("gesture_execution", "robot_gesture", contains="points at", delay=0.5),
             tools.Kill("text_to_speech", "robot_gesture", contains="points at", occurrence=2, delay=1.5)]
    outcome = tools.run_tour(kills, tmp_path / "run", timeout=720.0, exhibits=(1, 2, 4))
    story = [f"{e['t']:.1f} {e['event']}: {e['message'][:100]}" for e in outcome.events if e["event"] != "status"]
    why = outcome.output[-2500:] + "\n".join(story)
    assert all(k.killed_at for k in kills), "a kill never happened: " + why
    assert outcome.exit_code == 0, why
    assert outcome.status == "SUCCESS", why
    assert {"gesture_execution", "text_to_speech"} <= set(outcome.restarts), why
    problems = [e for e in outcome.events if e["event"] in ("goal_failed", "server_problem")]
    assert any("/gesture_execution" in e["message"] for e in problems), why
    assert any("/text_to_speech" in e["message"] for e in problems), why
    assert outcome.seconds_after_kill < 150, why
    presented = [e["message"] for e in outcome.events if e["event"] == "exhibit_selected"]
    assert len(presented) == 2, why
