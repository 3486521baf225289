"""Simulated visitor scenarios run as whole tours, and their outcome read from the TourEvents (no rclpy).

A scenario file in config/sim/ may carry a ``test:`` section: the tour specification the test runs (a few
exhibits of the environment knowledge base, so it stays short), what the run needs (``requires:
[navigation]``), the tour_sim profile arguments it runs with (``arguments: {map: ..., environment: ...}``:
another site; the tour specification then applies to that environment knowledge base) and the outcome the
TourEvents must show (``expect:``):

  status: SUCCESS                 mission_finished's status
  intents: [AFFIRMATIVE]          the visitor_intent messages, in order
  presented: [name, ...]          the exhibit_presented messages, in order; or {min: n} / {max: n}
  events: [tour_finished, ...]    events that must occur
  absent: [question_answered]     events that must not occur
  answered: ["mobile money"]      questions answered during the tour (after an exhibit or at its end): each
                                  phrase is in the heard question of a question_answered event that comes
                                  after an exhibit_presented, and the robot spoke after it
  robot_says: ["goodbye"]         phrases some robot_speech contains (case-insensitive)
  errors: false                   whether error-level events are allowed (default false)
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

import yaml

from dec_common.occupancy_map import resolve_map_yaml
from dec_common.paths import config_dir, resolve_config_path

EXPECT_KEYS = {"status", "intents", "presented", "events", "absent", "robot_says", "answered", "errors"}


class ScenarioSpecError(ValueError):
    """A scenario's test section that cannot be used; names the file and the key."""


@dataclass
class ScenarioTest:
    name: str
    path: Path
    description: str
    tour: list[int]
    expect: dict[str, Any]
    requires: list[str] = field(default_factory=list)
    arguments: dict[str, Any] = field(default_factory=dict)


def scenario_path(name: str) -> Path:
    path = Path(name)
    return path if path.is_file() else config_dir() / "sim" / f"{name}.yaml"


def load_scenario_test(name: str) -> ScenarioTest:
    """The test section of a scenario file (config/sim/<name>.yaml, or a path)."""
    path = scenario_path(name)
    data = yaml.safe_load(path.read_text()) or {}
    test = data.get("test")
    if not isinstance(test, dict):
        raise ScenarioSpecError(f"{path}: no 'test' section")
    expect = test.get("expect") or {}
    unknown = set(expect) - EXPECT_KEYS
    if unknown:
        raise ScenarioSpecError(f"{path}: test.expect: unknown key(s) {sorted(unknown)} "
                                f"(known: {sorted(EXPECT_KEYS)})")
    tour = test.get("tour") or []
    if not tour or not all(isinstance(i, int) for i in tour):
        raise ScenarioSpecError(f"{path}: test.tour must be a list of location ids")
    arguments = test.get("arguments") or {}
    if not isinstance(arguments, dict) or not all(isinstance(k, str) and "." not in k for k in arguments):
        raise ScenarioSpecError(f"{path}: test.arguments must map profile argument names to values")
    return ScenarioTest(name=path.stem, path=path, description=" ".join(str(data.get("description", "")).split()),
                        tour=list(tour), expect=dict(expect), requires=list(test.get("requires") or []),
                        arguments=dict(arguments))


def scenario_tests() -> list[str]:
    """The names of the scenarios in config/sim/ that have a test section."""
    names = []
    for path in sorted((config_dir() / "sim").glob("*.yaml")):
        data = yaml.safe_load(path.read_text()) or {}
        if isinstance(data, dict) and isinstance(data.get("test"), dict):
            names.append(path.stem)
    return names


def load_events(run_dir: Path) -> list[dict]:
    path = Path(run_dir) / "tour_events.jsonl"
    if not path.is_file():
        return []
    events = []
    for line in path.read_text(encoding="utf-8", errors="replace").splitlines():
        try:
            events.append(json.loads(line))
        except ValueError:
            continue
    return events


def check_outcome(events: list[dict], expect: dict[str, Any]) -> list[str]:
    """What in the TourEvents differs from the expected outcome (empty: as expected)."""
    problems = []
    names = [e.get("event") for e in events]
    if "status" in expect:
        finished = [e for e in events if e.get("event") == "mission_finished"]
        status = finished[-1].get("status") if finished else None
        if status != expect["status"]:
            problems.append(f"mission status {status or 'never finished'}, expected {expect['status']}")
    if "intents" in expect:
        intents = [e.get("message") for e in events if e.get("event") == "visitor_intent"]
        if intents != list(expect["intents"]):
            heard = [e.get("message") for e in events if e.get("event") == "visitor_speech"]
            problems.append(f"intents {intents}, expected {list(expect['intents'])} (heard: {heard})")
    if "presented" in expect:
        presented = [e.get("message") for e in events if e.get("event") == "exhibit_presented"]
        rule = expect["presented"]
        if isinstance(rule, dict):
            if "min" in rule and len(presented) < int(rule["min"]):
                problems.append(f"{len(presented)} exhibit(s) presented {presented}, expected at least {rule['min']}")
            if "max" in rule and len(presented) > int(rule["max"]):
                problems.append(f"{len(presented)} exhibit(s) presented {presented}, expected at most {rule['max']}")
        elif presented != list(rule):
            problems.append(f"presented {presented}, expected {list(rule)}")
    missing = [name for name in expect.get("events", []) if name not in names]
    if missing:
        problems.append(f"missing event(s) {missing}")
    present = [name for name in expect.get("absent", []) if name in names]
    if present:
        problems.append(f"unexpected event(s) {present}")
    problems += _unanswered(events, expect.get("answered", []))
    said = " | ".join(e.get("message", "") for e in events if e.get("event") == "robot_speech").lower()
    unsaid = [phrase for phrase in expect.get("robot_says", []) if phrase.lower() not in said]
    if unsaid:
        problems.append(f"the robot never said {unsaid}")
    if not expect.get("errors", False):
        errors = [f"{e.get('event')}: {e.get('message')}" for e in events if e.get("level") == "error"]
        if errors:
            problems.append(f"error events {errors[:5]}")
    return problems


def _unanswered(events: list[dict], phrases: list[str]) -> list[str]:
    """The phrases no question answered after an exhibit (with robot speech after it) contains."""
    first = next((i for i, e in enumerate(events) if e.get("event") == "exhibit_presented"), None)
    answered = []
    for i, e in enumerate(events):
        if e.get("event") != "question_answered" or first is None or i < first:
            continue
        if any(later.get("event") == "robot_speech" for later in events[i + 1:]):
            answered.append(str(e.get("message", "")).lower())
    missing = [p for p in phrases if not any(p.lower() in question for question in answered)]
    if not missing:
        return []
    heard = [e.get("message") for e in events if e.get("event") == "question_answered"]
    return [f"no question with {missing} answered after an exhibit (answered: {heard})"]


def profile_has_navigation(profile: str = "tour_sim") -> bool:
    """Whether the launch profile runs a navigator (pepper_navmap's navigation action server)."""
    from .profile import load_profile
    return any(spec.package == "pepper_navmap" and "navigat" in spec.executable
               for spec in load_profile(profile).nodes)


def short_knowledge_base(tour: list[int], out: Path, source: Optional[Path] = None) -> Path:
    """An environment knowledge base (default: the project's) with another tour specification."""
    env = yaml.safe_load(Path(source or config_dir() / "tour" / "dec_environment.yaml").read_text())
    env["tour_specification"] = list(tour)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(yaml.safe_dump(env, sort_keys=False))
    return out


@dataclass
class ScenarioRun:
    name: str
    run_dir: Path
    returncode: Optional[int]
    duration: float
    output: str
    events: list[dict]


def run_scenario(test: ScenarioTest, run_dir: Path, duration: float = 720.0, env: Optional[dict] = None,
                 extra_sets: tuple[str, ...] = ()) -> ScenarioRun:
    """Run the tour_sim profile with the scenario's visitors and tour until the mission ends the launch."""
    run_dir = Path(run_dir)
    arguments = dict(test.arguments)
    source = None
    if "environment" in arguments:
        name = str(arguments["environment"])       # a path, under config/ or a name under config/tour/
        source = config_dir() / name if (config_dir() / name).is_file() else resolve_config_path(name, "tour",
                                                                                                     (".yaml",))
    kb = short_knowledge_base(test.tour, run_dir.parent / f"{test.name}_environment.yaml", source)
    if "map" in arguments:         # another site: its knowledge base reaches every node through the argument
        arguments["map"] = str(resolve_map_yaml(str(arguments["map"])))
        arguments["environment"] = str(kb)
        sets = [f"{name}={value}" for name, value in arguments.items()]
    else:
        sets = [f"{name}={value}" for name, value in arguments.items() if name != "environment"]
        sets.append(f"behavior_controller.environment_knowledge_base={kb}")
    command = [sys.executable, "-m", "dec_launch.cli", "launch", "tour_sim", "--quiet", "--run-dir", str(run_dir),
               "--set", f"naoqi_bridge.scenario={test.path}",
               "--set", "naoqi_bridge.camera_fps=10.0", "--duration", str(duration),
               "--transition-timeout", "60"]     # a loaded machine: speech_event's models take a while to load
    for item in sets:
        command += ["--set", item]
    for item in extra_sets:
        command += ["--set", item]
    started = time.monotonic()
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env=env or dict(os.environ))
    try:
        output, _ = proc.communicate(timeout=duration + 120)
    except subprocess.TimeoutExpired:
        proc.terminate()          # the launcher shuts its nodes down on SIGTERM
        try:
            output, _ = proc.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            proc.kill()
            output, _ = proc.communicate(timeout=10)
    return ScenarioRun(test.name, run_dir, proc.returncode, time.monotonic() - started, output or "",
                       load_events(run_dir))


def outcome_line(events: list[dict]) -> str:
    """One line for a table: status, intents, exhibits presented, questions answered."""
    finished = [e for e in events if e.get("event") == "mission_finished"]
    status = finished[-1].get("status", "?") if finished else "unfinished"
    intents = [e.get("message") for e in events if e.get("event") == "visitor_intent"]
    presented = sum(1 for e in events if e.get("event") == "exhibit_presented")
    answered = sum(1 for e in events if e.get("event") == "question_answered")
    return f"{status}, intents {intents or '-'}, {presented} presented, {answered} answered"
