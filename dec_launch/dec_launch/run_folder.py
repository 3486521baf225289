"""A tour's run folder read back for the report (no rclpy): TourEvents, the simulator's records, audio,
summary, tick statistics, the map and exhibits, and the warnings of every log.

Times: every record is put on the TourEvents' clock (``t``, seconds since behavior_controller opened its
record). The wall-clock offset of that clock comes from behavior_controller.log, whose ROS log lines carry
both the wall time and the event's ``[  t s]``; the simulator's records carry wall times.

What is read when present:
  tour_events.jsonl, transcript.txt, summary.txt, tick_stats.json      behavior_controller
  sim_truth.jsonl, visitor_audio/index.jsonl + *.wav                     the simulator (pepper_sim.run_record)
  robot_audio/robot_speakers_session.wav (+ per-burst *.wav)            the simulator's speakers
  robot_path.jsonl  {"wall" or "t", "x", "y", "theta", "source"}       any recorder of the robot's pose
  params/*.yaml, *.log, launch.log                                     dec_launch
"""
from __future__ import annotations

import json
import re
import statistics
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

import yaml

LOG_LINE = re.compile(r"^\[(?:INFO|WARN|ERROR|DEBUG|FATAL)\] \[(\d+\.\d+)\] \[behavior_controller\]: "
                      r"\[\s*(\d+\.\d+) s\]")
PROBLEM = re.compile(r"\[(WARN|ERROR|FATAL)\]|Traceback|Error:|Exception")
LAUNCH_PROBLEM = re.compile(r"WARNING|FAILED|died|restarting|did not|escalating")
MAX_LOG_PROBLEMS = 200


@dataclass
class Pose:
    t: float
    x: float
    y: float
    theta: float = 0.0


@dataclass
class Clip:
    """An utterance with its audio (mono float samples) on the tour clock."""
    t: float
    speaker: str
    text: str
    samples: Any = None           # numpy array or None
    rate: int = 16000

    @property
    def duration(self) -> float:
        return 0.0 if self.samples is None else len(self.samples) / float(self.rate)


@dataclass
class RunData:
    run_dir: Path
    events: list[dict] = field(default_factory=list)
    wall_offset: Optional[float] = None          # wall time of the tour clock's zero
    world: dict = field(default_factory=dict)    # the simulator's world line
    robot_path: list[Pose] = field(default_factory=list)
    path_source: str = ""
    visitor_paths: dict[str, list[Pose]] = field(default_factory=dict)
    visitor_clips: list[Clip] = field(default_factory=list)
    robot_clips: list[Clip] = field(default_factory=list)
    robot_audio_files: list[Path] = field(default_factory=list)
    summary: str = ""
    tick_stats: dict = field(default_factory=dict)
    problems: list[tuple[str, str]] = field(default_factory=list)     # (where, line)
    map_path: Optional[Path] = None
    occupancy: Any = None                        # dec_common.occupancy_map.OccupancyMap
    exhibits: list[dict] = field(default_factory=list)       # {name, x, y}
    locations: dict[str, dict] = field(default_factory=dict)  # environment knowledge base locations by id
    robot_start: Optional[tuple] = None
    obstacles: list[dict] = field(default_factory=list)
    mission_path: Optional[Path] = None

    @property
    def duration(self) -> float:
        ts = [e.get("t", 0.0) for e in self.events] + [p.t for p in self.robot_path]
        ts += [c.t + c.duration for c in self.robot_clips + self.visitor_clips]
        return max(ts) if ts else 0.0


def _jsonl(path: Path) -> list[dict]:
    if not path.is_file():
        return []
    out = []
    for line in path.read_text(encoding="utf-8", errors="replace").splitlines():
        try:
            item = json.loads(line)
        except ValueError:
            continue
        if isinstance(item, dict):
            out.append(item)
    return out


def read_wav(path: Path):
    """(mono float32 samples, rate) of a 16-bit PCM WAV file."""
    from dec_common.audio import read_wav as decode
    samples, rate = decode(Path(path).read_bytes())
    return samples.mean(axis=1) if samples.shape[1] > 1 else samples[:, 0], rate


def wall_offset(log_path: Path) -> Optional[float]:
    """The wall time of the tour clock's zero, from behavior_controller's log (median over its lines)."""
    if not log_path.is_file():
        return None
    offsets = []
    for line in log_path.read_text(errors="replace").splitlines():
        m = LOG_LINE.match(line)
        if m:
            offsets.append(float(m.group(1)) - float(m.group(2)))
    return statistics.median(offsets) if offsets else None


def _params(run_dir: Path, node: str) -> dict:
    path = run_dir / "params" / f"{node}.yaml"
    if not path.is_file():
        return {}
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError:
        return {}
    for value in data.values():
        if isinstance(value, dict) and isinstance(value.get("ros__parameters"), dict):
            return value["ros__parameters"]
    return {}


def _default_param(package: str, key: str) -> Optional[str]:
    try:
        from .executables import resolve_params_file
        data = yaml.safe_load(resolve_params_file(f"{package}_configuration.yaml", package).read_text()) or {}
    except Exception:
        return None
    for value in data.values():
        params = value.get("ros__parameters", {}) if isinstance(value, dict) else {}
        if key in params:
            return params[key]
    return None


def _config_file(value: Optional[str], subdir: str, suffix: str) -> Optional[Path]:
    if not value:
        return None
    try:
        from dec_common.paths import resolve_config_path
        return resolve_config_path(str(value), subdir, (suffix,))
    except (FileNotFoundError, OSError):
        return None


def _tour_clock(data: RunData, wall: Optional[float], t_sim: Optional[float] = None) -> Optional[float]:
    if wall is not None and data.wall_offset is not None:
        return float(wall) - data.wall_offset
    return t_sim


def _sound_span(samples, rate: int, start: int, limit: int, gap: float = 0.8, threshold: float = 0.01):
    """[begin, end) samples of the first sound at or after ``start`` until ``gap`` s of silence."""
    import numpy as np
    frame = max(1, rate // 50)
    seg = samples[start:limit]
    n = len(seg) // frame
    if n == 0:
        return None
    rms = np.sqrt((seg[: n * frame].reshape(n, frame) ** 2).mean(axis=1))
    loud = np.flatnonzero(rms > threshold)
    if loud.size == 0 or loud[0] * frame > 3 * rate:     # nothing within 3 s: not this utterance
        return None
    first, last = loud[0], loud[0]
    max_gap = int(gap * 50)
    for i in loud[1:]:
        if i - last > max_gap:
            break
        last = i
    return start + first * frame, start + (last + 1) * frame


def _robot_clips(data: RunData) -> None:
    """Each robot_speech event's audio, cut from the speakers' session track."""
    track = data.run_dir / "robot_audio" / "robot_speakers_session.wav"
    t0_wall = data.world.get("speakers_t0_wall")
    said = [e for e in data.events if e.get("event") == "robot_speech"]
    if not track.is_file() or t0_wall is None or data.wall_offset is None or not said:
        return
    try:
        samples, rate = read_wav(track)
    except (OSError, ValueError, RuntimeError):
        return
    for i, event in enumerate(said):
        start_s = event["t"] + data.wall_offset - t0_wall
        next_s = said[i + 1]["t"] + data.wall_offset - t0_wall if i + 1 < len(said) else start_s + 90.0
        start, limit = max(0, int(start_s * rate)), min(len(samples), int(max(next_s, start_s + 1.0) * rate))
        span = _sound_span(samples, rate, start, limit) if start < len(samples) else None
        clip = samples[span[0]:span[1]].copy() if span else None
        data.robot_clips.append(Clip(event["t"], "Pepper", event.get("message", ""), clip, rate))


def _problems(data: RunData) -> None:
    for e in data.events:
        if e.get("level") in ("warn", "error"):
            data.problems.append((f"TourEvent {e.get('level')} {e.get('source', '')}",
                                  f"[{e.get('t', 0):.1f} s] {e.get('event')}: {e.get('message', '')}"))
    for log in sorted(data.run_dir.glob("*.log")):
        pattern = LAUNCH_PROBLEM if log.name == "launch.log" else PROBLEM
        try:
            lines = log.read_text(errors="replace").splitlines()
        except OSError:
            continue
        for line in lines:
            if pattern.search(line) and len(data.problems) < MAX_LOG_PROBLEMS:
                data.problems.append((log.name, line.strip()[:400]))


def load_run(run_dir: Path) -> RunData:
    """Everything the report shows, from a run folder; whatever is missing stays empty."""
    run_dir = Path(run_dir)
    data = RunData(run_dir=run_dir)
    data.events = _jsonl(run_dir / "tour_events.jsonl")
    data.wall_offset = wall_offset(run_dir / "behavior_controller.log")
    truth = _jsonl(run_dir / "sim_truth.jsonl")
    worlds = [line for line in truth if line.get("kind") == "world"]
    data.world = worlds[-1] if worlds else {}
    for line in truth:
        if line.get("kind") != "pose":
            continue
        t = _tour_clock(data, line.get("wall"), line.get("t"))
        x, y, theta = (list(line.get("robot") or []) + [0.0, 0.0, 0.0])[:3]
        data.robot_path.append(Pose(t, float(x), float(y), float(theta)))
        for v in line.get("visitors") or []:
            data.visitor_paths.setdefault(str(v.get("id")), []).append(Pose(t, float(v["x"]), float(v["y"])))
    if data.robot_path:
        data.path_source = "simulator (true pose)"
    else:
        for line in _jsonl(run_dir / "robot_path.jsonl"):
            t = _tour_clock(data, line.get("wall"), line.get("t"))
            if t is not None and "x" in line and "y" in line:
                data.robot_path.append(Pose(t, float(line["x"]), float(line["y"]), float(line.get("theta", 0.0))))
                data.path_source = str(line.get("source", "robot_path.jsonl"))
    for line in _jsonl(run_dir / "visitor_audio" / "index.jsonl"):
        t = _tour_clock(data, line.get("wall"), line.get("t"))
        samples, rate = None, 16000
        try:
            samples, rate = read_wav(run_dir / "visitor_audio" / str(line.get("file")))
        except (OSError, ValueError, RuntimeError):
            pass
        data.visitor_clips.append(Clip(t if t is not None else 0.0, str(line.get("visitor", "visitor")),
                                       str(line.get("text", "")), samples, rate))
    _robot_clips(data)
    audio_dir = run_dir / "robot_audio"
    if audio_dir.is_dir():
        data.robot_audio_files = sorted(p for p in audio_dir.glob("*.wav") if p.name != "robot_speakers_session.wav")
    if (run_dir / "summary.txt").is_file():
        data.summary = (run_dir / "summary.txt").read_text(errors="replace")
    try:
        data.tick_stats = json.loads((run_dir / "tick_stats.json").read_text())
    except (OSError, ValueError):
        data.tick_stats = {}
    _problems(data)
    _places(data)
    return data


def _places(data: RunData) -> None:
    """The map, the exhibits, the robot's stops and start: the simulator's world first, else the run's
    parameters, else the project's defaults."""
    bc = _params(data.run_dir, "behavior_controller")
    env = _config_file(bc.get("environment_knowledge_base") or _default_param("behavior_controller",
                                                                                 "environment_knowledge_base"),
                       "tour", ".yaml")
    data.mission_path = _config_file(bc.get("scenario_specification") or
                                     _default_param("behavior_controller", "scenario_specification"), "tour", ".xml")
    if env is not None:
        try:
            kb = yaml.safe_load(env.read_text()) or {}
            data.locations = {str(k): v for k, v in (kb.get("locations") or {}).items() if isinstance(v, dict)}
        except (OSError, yaml.YAMLError):
            pass
    map_value = data.world.get("map")
    if not map_value:
        for node in ("map_server", "localization", "navigator"):
            map_value = _params(data.run_dir, node).get("yaml_filename") or map_value
    if not map_value:
        map_value = _default_param("pepper_navmap", "yaml_filename") or "maps/dec_exhibition.yaml"
    data.map_path = Path(map_value) if Path(str(map_value)).is_file() else _config_file(map_value, "", ".yaml")
    if data.map_path is not None:
        try:
            from dec_common.occupancy_map import load_map
            data.occupancy = load_map(data.map_path)
        except Exception:
            data.occupancy = None
    if data.world.get("exhibits"):
        data.exhibits = [dict(e) for e in data.world["exhibits"]]
    else:
        for loc in data.locations.values():
            target = loc.get("gesture_target") or {}
            if "x" in target and "y" in target:
                data.exhibits.append({"name": str(loc.get("robot_location_description", "")),
                                      "x": float(target["x"]), "y": float(target["y"])})
    if data.world.get("robot_start"):
        data.robot_start = tuple(data.world["robot_start"])
    data.obstacles = list(data.world.get("obstacles") or [])
