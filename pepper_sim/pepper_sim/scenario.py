"""Scripted visitors: when they arrive and where, how they face the robot, what they say and answer,
when they follow, turn away or leave (no rclpy). Scenario files live in config/sim/.

A scenario's coordinates (visitor positions, ``moves`` positions and ``walk_to`` points, ``exit``, obstacle
boxes) are in the frame named by ``relative_to``: ``map`` (the default: map coordinates), ``start`` (the
robot's start pose: x ahead of the robot, y to its left) or ``first_exhibit`` (the first exhibit panel: x
out of its front, y to the left seen from the front), so one scenario serves any map. ``place_scenario``
puts a scenario into a scene's map and refuses, naming the visitor, a point in a wall, on unknown cells or
outside the map."""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Optional

import yaml

from dec_common.occupancy_map import OCCUPIED, UNKNOWN

from .scene import PHOTOS, Scene

VIEWS = ("front", "side", "back")
FRAMES = ("map", "start", "first_exhibit")
#: what a scripted move may say: when (time ``at``, robot within ``robot_within`` m) and what changes
MOVE_KEYS = {"at", "robot_within", "view", "position", "walk_to", "follow"}


class ScenarioError(ValueError):
    """A scenario file that cannot be used; names the file, visitor and key."""


@dataclass
class Utterance:
    text: str
    at: float = 0.0          # s (for "says")
    when: str = ""           # keyword in the robot's utterance (for "answers")
    delay: float = 1.0       # s after the robot stops speaking (over_robot: after it began)
    over_robot: bool = False  # an answer that interrupts: spoken while the robot still speaks (barge-in)


@dataclass
class Visitor:
    id: str
    photo: str
    height: float
    x: float
    y: float
    arrive_at: float
    leave_at: float
    view: str = "front"
    voice: str = "en-us"
    shirt: tuple = (60, 70, 120)
    follow: bool = False
    follow_distance: float = 1.2
    walk_speed: float = 0.8
    exit: tuple = (0.5, 0.5)
    says: list[Utterance] = field(default_factory=list)
    answers: list[Utterance] = field(default_factory=list)
    moves: list[dict] = field(default_factory=list)
    leave_after: Optional[Utterance] = None   # leave once the robot has said this keyword (text unused)
    # live state
    walk_target: Optional[tuple[float, float]] = None
    present: bool = False
    gone: bool = False
    leaving: bool = False

    @property
    def looks_at_robot(self) -> bool:
        return self.present and self.view == "front"


@dataclass
class Scenario:
    name: str
    scene: str
    robot_start: tuple[float, float, float]
    seed: int
    room_noise: float
    visitors: list[Visitor]
    # boxes the simulator adds to the room (x_min, y_min, x_max, y_max in m): not on the robot's map
    obstacles: list[tuple[float, float, float, float]] = field(default_factory=list)
    relative_to: str = "map"          # the frame of the file's coordinates (FRAMES)
    source: str = ""                  # the file it came from


def _num(data: dict, key: str, where: str, default=None) -> float:
    value = data.get(key, default)
    if value is None:
        raise ScenarioError(f"{where}: missing key '{key}'")
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ScenarioError(f"{where}: '{key}' must be a number, got {value!r}")
    return float(value)


def _utterances(items, where: str, kind: str) -> list[Utterance]:
    out = []
    for i, item in enumerate(items or []):
        w = f"{where}: {kind}[{i}]"
        if not isinstance(item, dict) or not isinstance(item.get("text"), str) or not item["text"].strip():
            raise ScenarioError(f"{w}: needs a non-empty 'text'")
        if kind == "answers" and not isinstance(item.get("when"), str):
            raise ScenarioError(f"{w}: needs 'when' (a keyword of the robot's question)")
        over_robot = item.get("over_robot", False)
        if not isinstance(over_robot, bool):
            raise ScenarioError(f"{w}: 'over_robot' must be true or false, got {over_robot!r}")
        out.append(Utterance(text=item["text"], at=_num(item, "at", w, 0.0), when=str(item.get("when", "")).lower(),
                             delay=_num(item, "delay", w, 1.0), over_robot=over_robot))
    return out


def load_scenario(path: str | Path) -> Scenario:
    """Load and validate a scenario YAML."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except (OSError, yaml.YAMLError) as exc:
        raise ScenarioError(f"{path}: cannot read scenario: {exc}") from exc
    start = data.get("robot_start") or {}
    robot_start = (_num(start, "x", f"{path}: robot_start", 1.0), _num(start, "y", f"{path}: robot_start", 1.0),
                   _num(start, "theta", f"{path}: robot_start", 0.0))
    visitors = []
    ids = set()
    for i, v in enumerate(data.get("visitors") or []):
        where = f"{path}: visitors[{i}] ({v.get('id', '?') if isinstance(v, dict) else '?'})"
        if not isinstance(v, dict) or not isinstance(v.get("id"), str):
            raise ScenarioError(f"{where}: needs an 'id'")
        if v["id"] in ids:
            raise ScenarioError(f"{where}: id used twice")
        ids.add(v["id"])
        photo = v.get("photo", PHOTOS[i % len(PHOTOS)])
        if photo not in PHOTOS:
            raise ScenarioError(f"{where}: photo must be one of {', '.join(PHOTOS)}, got {photo!r}")
        view = v.get("view", "front")
        if view not in VIEWS:
            raise ScenarioError(f"{where}: view must be one of {', '.join(VIEWS)}, got {view!r}")
        pos = v.get("position") or {}
        leave = v.get("leave_at", "never")
        visitor = Visitor(
            id=v["id"], photo=photo, height=_num(v, "height", where, 1.7),
            x=_num(pos, "x", where + " position"), y=_num(pos, "y", where + " position"),
            arrive_at=_num(v, "arrive_at", where, 0.0),
            leave_at=math.inf if leave == "never" else _num(v, "leave_at", where),
            view=view, voice=str(v.get("voice", "en-us")), shirt=tuple(v.get("shirt", (60, 70, 120))),
            follow=bool(v.get("follow", False)), follow_distance=_num(v, "follow_distance", where, 1.2),
            walk_speed=_num(v, "walk_speed", where, 0.8),
            exit=tuple((v.get("exit") or {}).get(k, d) for k, d in (("x", 0.5), ("y", 0.5))),
            says=_utterances(v.get("says"), where, "says"),
            answers=_utterances(v.get("answers"), where, "answers"),
            moves=list(v.get("moves") or []))
        if v.get("leave_after") is not None:
            item = v["leave_after"]
            if not isinstance(item, dict) or not isinstance(item.get("when"), str) or not item["when"].strip():
                raise ScenarioError(f"{where}: leave_after needs 'when' (a keyword of what the robot says)")
            visitor.leave_after = Utterance(text="", when=item["when"].lower(),
                                            delay=_num(item, "delay", f"{where}: leave_after", 1.0))
        for j, move in enumerate(visitor.moves):
            if not ({"at", "robot_within"} & set(move)) or not set(move) <= MOVE_KEYS:
                raise ScenarioError(f"{where}: moves[{j}] needs 'at' or 'robot_within' and only "
                                    "view/position/walk_to/follow")
            for key in ("at", "robot_within"):
                if key in move:
                    _num(move, key, f"{where}: moves[{j}]")
            for key in ("position", "walk_to"):
                if key in move:
                    point = move[key] if isinstance(move[key], dict) else {}
                    _num(point, "x", f"{where}: moves[{j}] {key}")
                    _num(point, "y", f"{where}: moves[{j}] {key}")
            if "view" in move and move["view"] not in VIEWS:
                raise ScenarioError(f"{where}: moves[{j}]: view must be one of {', '.join(VIEWS)}")
        if visitor.height < 0.5 or visitor.height > 2.3:
            raise ScenarioError(f"{where}: height {visitor.height} m is not a plausible visitor height")
        visitors.append(visitor)
    obstacles = []
    for i, box in enumerate(data.get("obstacles") or []):
        where = f"{path}: obstacles[{i}]"
        if not isinstance(box, dict):
            raise ScenarioError(f"{where}: needs x_min, y_min, x_max, y_max (m)")
        x0, y0, x1, y1 = (_num(box, k, where) for k in ("x_min", "y_min", "x_max", "y_max"))
        if x1 <= x0 or y1 <= y0:
            raise ScenarioError(f"{where}: x_max and y_max must exceed x_min and y_min")
        obstacles.append((x0, y0, x1, y1))
    relative_to = data.get("relative_to", "map")
    if relative_to not in FRAMES:
        raise ScenarioError(f"{path}: relative_to must be one of {', '.join(FRAMES)}, got {relative_to!r}")
    return Scenario(name=path.stem, scene=str(data.get("scene", "dec_exhibition_scene.yaml")),
                    robot_start=robot_start, seed=int(data.get("seed", 0)),
                    room_noise=_num(data, "room_noise", str(path), 0.003), visitors=visitors, obstacles=obstacles,
                    relative_to=relative_to, source=str(path))


def _frame(scenario: Scenario, scene: Scene, robot_start: tuple[float, float, float]) -> tuple[float, float, float]:
    if scenario.relative_to == "start":
        return robot_start
    if scenario.relative_to == "first_exhibit":
        if not scene.quads:
            raise ScenarioError(f"{scenario.source}: relative_to: first_exhibit, but the scene has no exhibits")
        first = scene.quads[0]
        return first.x, first.y, first.yaw
    return 0.0, 0.0, 0.0


def _where_not_free(room, x: float, y: float) -> str:
    """'' on a free cell, else what is there (a wall, unknown cells, outside the map)."""
    row, col = room.world_to_cell(x, y)
    if not (0 <= row < room.grid.shape[0] and 0 <= col < room.grid.shape[1]):
        return "outside the map"
    value = int(room.grid[row, col])
    if value == OCCUPIED:
        return "inside a wall"
    if value == UNKNOWN:
        return "on an unknown cell"
    return ""


def place_scenario(scenario: Scenario, scene: Scene) -> Scenario:
    """The scenario in the scene's map frame (changed in place and returned): the robot starts at the
    scene's start pose where it has one (an environment knowledge base: the pose every other node uses),
    else at the file's ``robot_start`` (map coordinates); the file's coordinates are moved from its
    ``relative_to`` frame into the map, and every visitor's position, move target and exit is checked to be
    on a free cell of the scene's room (ScenarioError names the visitor otherwise)."""
    if scene.robot_start is not None:
        scenario.robot_start = tuple(float(v) for v in scene.robot_start)
    fx, fy, fth = _frame(scenario, scene, scenario.robot_start)
    c, s = math.cos(fth), math.sin(fth)

    def to_map(x: float, y: float) -> tuple[float, float]:
        return fx + c * x - s * y, fy + s * x + c * y

    if scenario.relative_to != "map":
        for v in scenario.visitors:
            v.x, v.y = to_map(v.x, v.y)
            v.exit = to_map(*v.exit)
            for move in v.moves:
                for key in ("position", "walk_to"):
                    if key in move:
                        mx, my = to_map(float(move[key]["x"]), float(move[key]["y"]))
                        move[key] = {"x": mx, "y": my}
        boxes = []
        for x0, y0, x1, y1 in scenario.obstacles:
            corners = [to_map(x, y) for x in (x0, x1) for y in (y0, y1)]
            xs, ys = [p[0] for p in corners], [p[1] for p in corners]
            boxes.append((min(xs), min(ys), max(xs), max(ys)))
        scenario.obstacles = boxes
    room = scene.room
    rx, ry, _ = scenario.robot_start
    problem = _where_not_free(room, rx, ry)
    if problem:
        raise ScenarioError(f"{scenario.source}: the robot's start ({rx:.2f}, {ry:.2f}) lies {problem} of "
                            f"{room.source or 'the room'}")
    for v in scenario.visitors:
        points = [("position", (v.x, v.y)), ("exit", v.exit)]
        for j, move in enumerate(v.moves):
            for key in ("position", "walk_to"):
                if key in move:
                    points.append((f"moves[{j}] {key}", (float(move[key]["x"]), float(move[key]["y"]))))
        for what, (x, y) in points:
            problem = _where_not_free(room, x, y)
            if problem:
                frame = "" if scenario.relative_to == "map" else f" (relative_to: {scenario.relative_to})"
                raise ScenarioError(f"{scenario.source}: visitor '{v.id}': {what} ({x:.2f}, {y:.2f}) in the map"
                                    f"{frame} lies {problem} of {room.source or 'the room'}")
    return scenario


def with_obstacles(scene: Scene, obstacles: list[tuple[float, float, float, float]]) -> Scene:
    """The scene with the scenario's boxes as occupied cells of its room (a copy: scenes may be shared):
    the base stops at them, the laser and the cameras see them, the robot's own map does not have them."""
    if not obstacles:
        return scene
    room = scene.room
    grid = room.grid.copy()
    for x0, y0, x1, y1 in obstacles:
        r0, c0 = room.world_to_cell(x0, y0)
        r1, c1 = room.world_to_cell(x1, y1)
        grid[max(0, int(r0)):max(0, int(r1) + 1), max(0, int(c0)):max(0, int(c1) + 1)] = OCCUPIED
    return replace(scene, room=replace(room, grid=grid))


class ScenarioRunner:
    """Advances visitors with time and answers the robot (no rclpy, no audio: it returns what to say)."""

    def __init__(self, scenario: Scenario):
        self.scenario = scenario
        self.t = 0.0
        self._said: set = set()
        self._moved: set = set()
        self._pending: list[tuple[float, Visitor, str]] = []
        self._answered: set = set()

    def step(self, t: float, robot_xy: tuple[float, float], dt: float) -> list[tuple[Visitor, str]]:
        """Advance to time t (s since start); returns (visitor, text) utterances that start now."""
        self.t = t
        speech = []
        for v in self.scenario.visitors:
            if v.gone:
                continue
            if not v.present and t >= v.arrive_at:
                v.present = True
            if not v.present:
                continue
            for j, move in enumerate(v.moves):
                key = (v.id, j)
                if key in self._moved or t < float(move.get("at", 0.0)):
                    continue
                if "robot_within" in move and \
                        math.hypot(robot_xy[0] - v.x, robot_xy[1] - v.y) > float(move["robot_within"]):
                    continue
                self._moved.add(key)
                if "view" in move:
                    v.view = move["view"]
                if "position" in move:
                    v.x, v.y = float(move["position"]["x"]), float(move["position"]["y"])
                if "walk_to" in move:
                    v.walk_target = (float(move["walk_to"]["x"]), float(move["walk_to"]["y"]))
                if "follow" in move:
                    v.follow = bool(move["follow"])
            if t >= v.leave_at and not v.leaving:
                v.leaving, v.follow, v.view = True, False, "back"
            if v.leaving:
                if self._walk(v, v.exit, 0.05, dt):
                    v.present, v.gone = False, True
                continue
            if v.follow:
                self._walk(v, robot_xy, v.follow_distance, dt)
            elif v.walk_target is not None and self._walk(v, v.walk_target, 0.0, dt):
                v.walk_target = None
            for i, utt in enumerate(v.says):
                key = (v.id, "says", i)
                if key not in self._said and t >= utt.at:
                    self._said.add(key)
                    speech.append((v, utt.text))
        due = [p for p in self._pending if p[0] <= t]
        self._pending = [p for p in self._pending if p[0] > t]
        for _, v, text in due:
            if v.present and not v.leaving:
                speech.append((v, text))
        return speech

    @staticmethod
    def _walk(v: Visitor, goal: tuple[float, float], keep: float, dt: float) -> bool:
        """Step the visitor toward goal, stopping ``keep`` metres short; True once there."""
        dx, dy = goal[0] - v.x, goal[1] - v.y
        dist = math.hypot(dx, dy)
        if dist <= keep + 1e-3:
            return True
        step = min(v.walk_speed * dt, dist - keep)
        v.x += dx / dist * step
        v.y += dy / dist * step
        return False

    def robot_began(self, text: str, started_at: float) -> None:
        """The robot began to say ``text`` at ``started_at``: queue the answers that interrupt it."""
        self._answer(text, started_at, over_robot=True)

    def robot_said(self, text: str, ended_at: float) -> None:
        """The robot finished saying ``text`` at ``ended_at``: queue the visitors' answers to it."""
        self._answer(text, ended_at, over_robot=False)

    def _answer(self, text: str, at: float, over_robot: bool) -> None:
        lowered = text.lower()
        ended_at = at
        for v in self.scenario.visitors:
            if not v.present or v.leaving:
                continue
            if not over_robot and v.leave_after is not None and v.leave_after.when in lowered:
                v.leave_at = min(v.leave_at, ended_at + v.leave_after.delay)
            for i, ans in enumerate(v.answers):
                key = (v.id, i)
                if key in self._answered or ans.over_robot != over_robot or ans.when not in lowered:
                    continue
                self._answered.add(key)
                self._pending.append((ended_at + ans.delay, v, ans.text))
                break

    def present(self) -> list[Visitor]:
        return [v for v in self.scenario.visitors if v.present]
