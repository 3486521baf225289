"""What the bridge is asked to do, checked and handed to the backend: joint commands, velocities with their
watchdog, speech, LED and speech goals (no rclpy)."""
from __future__ import annotations

import math
import queue
import threading
import time
from dataclasses import dataclass
from typing import Any, Callable, Container, Optional, Sequence

from dec_common.pepper import LedError, check_command, expand_names, resolve_leds
from dec_common.robot_backend import BackendError, RobotBackend
from naoqi_bridge_msgs.action import RunLed


class CommandError(ValueError):
    """A command that is refused; the message names the joint or field. ``clamped``: what was clamped before
    the command was refused."""

    def __init__(self, message: str, clamped: Sequence[str] = ()):
        super().__init__(message)
        self.clamped = list(clamped)


@dataclass
class AnglesCommand:
    names: list[str]
    angles: list[float]
    speed: float
    relative: bool
    clamped: list[str]


@dataclass
class TrajectoryCommand:
    names: list[str]
    keyframes: list[list[float]]
    times: list[list[float]]
    clamped: list[str]


def joint_angles(names: Sequence[str], angles: Sequence[float], speed: float, relative: bool,
                 current: Optional[dict[str, float]]) -> AnglesCommand:
    """Check a JointAnglesWithSpeed: unknown joints, wheels, NaN or a speed outside (0, 1] raise CommandError
    (a speed above 1 is capped); angles outside the limits are clamped and listed in ``clamped``."""
    check = check_command(list(names), list(angles), relative, current)
    if not check.ok:
        raise CommandError("; ".join(check.rejected))
    speed = float(speed)
    if math.isnan(speed) or speed <= 0:
        raise CommandError(f"speed {speed} must be in (0, 1]", check.clamped)
    return AnglesCommand(check.names, check.angles, min(speed, 1.0), relative, check.clamped)


def joint_trajectory(names: Sequence[str], angles: Sequence[float], times: Sequence[float], relative: bool,
                     current: dict[str, float]) -> TrajectoryCommand:
    """Unflatten a JointAnglesTrajectory (joint-major keyframes) and check it against the limits.

    Unknown joints, NaN, mismatched lengths or non-increasing times raise CommandError; angles outside the
    limits are clamped and listed in ``clamped``.
    """
    names = expand_names(list(names))
    if not names:
        raise CommandError("joint_names is empty")
    if len(angles) != len(times):
        raise CommandError(f"joint_angles has {len(angles)} values but times has {len(times)}")
    if len(angles) % len(names) != 0 or not angles:
        raise CommandError(f"{len(angles)} joint_angles do not divide into {len(names)} joints")
    per_joint = len(angles) // len(names)
    keyframes, out_times, clamped = [], [], []
    for j, name in enumerate(names):
        rows = [float(a) for a in angles[j * per_joint:(j + 1) * per_joint]]
        ts = [float(t) for t in times[j * per_joint:(j + 1) * per_joint]]
        if any(math.isnan(t) or math.isinf(t) for t in ts) or ts[0] <= 0 or \
                any(b <= a for a, b in zip(ts, ts[1:])):
            raise CommandError(f"joint '{name}': times must be positive and strictly increasing, got {ts}")
        check = check_command([name] * per_joint, rows, relative, current)
        if not check.ok:
            raise CommandError("; ".join(sorted(set(check.rejected))))
        keyframes.append([a + current.get(name, 0.0) if relative else a for a in check.angles])
        out_times.append(ts)
        clamped.extend(check.clamped)
    return TrajectoryCommand(names, keyframes, out_times, clamped)


def pan_gains(pan: float) -> tuple[float, float]:
    """Left/right gains for a pan in -1..1 (constant power)."""
    angle = (max(-1.0, min(1.0, pan)) + 1.0) * math.pi / 4.0
    return min(1.0, math.sqrt(2) * math.cos(angle)), min(1.0, math.sqrt(2) * math.sin(angle))


def led_goal_error(goal) -> Optional[str]:
    """Why a RunLed goal is refused, or None."""
    try:
        resolve_leds(goal.target)
    except LedError as exc:
        return str(exc)
    if goal.mode > RunLed.Goal.MODE_OFF:
        return f"mode {goal.mode} is not one of MODE_SET_INTENSITY..MODE_OFF (0..5)"
    if not 0.0 <= goal.intensity <= 1.0 or math.isnan(goal.intensity):
        return f"intensity {goal.intensity} must be in 0..1"
    if not 0.0 <= goal.duration <= 30.0 or math.isnan(goal.duration):
        return f"duration {goal.duration} s must be in 0..30"
    color = (goal.color.r, goal.color.g, goal.color.b)
    if any(not 0.0 <= c <= 1.0 for c in color):
        return f"color {color} components must be in 0..1"
    return None


def play_goal_error(goal, loaded: Container[str]) -> Optional[str]:
    """Why a PlayAudio goal is refused, or None."""
    if goal.file_id not in loaded:
        return f"no loaded file with id '{goal.file_id}' (load it with /naoqi_driver/load_audio_file)"
    if not 0.0 < goal.volume <= 1.0:
        return f"volume {goal.volume} must be in (0, 1]"
    if not -1.0 <= goal.pan <= 1.0:
        return f"pan {goal.pan} must be in -1..1"
    return None


def speech_goal_error(goal) -> Optional[str]:
    """Why a SpeechWithFeedback goal is refused, or None."""
    if not goal.say.strip():
        return "say is empty"
    if goal.body_language_mode not in ("", "contextual", "random", "disabled"):
        return f"body_language_mode '{goal.body_language_mode}' is not contextual, random or disabled"
    return None


class BaseWatchdog:
    """Stops the base when velocity commands stop coming: ``command`` for each cmd_vel, ``expired`` polled."""

    def __init__(self) -> None:
        self._last, self._moving = 0.0, False

    def command(self, values: Sequence[float]) -> None:
        """Note a velocity command; CommandError for a NaN or infinite value."""
        if any(math.isnan(v) or math.isinf(v) for v in values):
            raise CommandError(f"not a number in {tuple(values)}")
        self._last, self._moving = time.monotonic(), any(abs(v) > 1e-6 for v in values)

    def expired(self, timeout: float) -> bool:
        """True once (then the base counts as stopped) when the base moves and no command came for ``timeout``."""
        if timeout > 0 and self._moving and time.monotonic() - self._last > timeout:
            self._moving = False
            return True
        return False


class SpeechQueue:
    """/speech texts said one after the other by ``say(text)`` in a worker thread."""

    def __init__(self, say: Callable[[str], None]):
        self._say = say
        self._queue: queue.Queue = queue.Queue()
        self._thread: Optional[threading.Thread] = None

    def start(self) -> None:
        self._thread = threading.Thread(target=self._work, name="speech", daemon=True)
        self._thread.start()

    def put(self, text: str) -> None:
        if text.strip():
            self._queue.put(text.strip())

    def stop(self, timeout: float = 10.0) -> None:
        """Ends the worker after the text being said (``say`` should watch for the stop itself)."""
        self._queue.put(None)
        if self._thread is not None:
            self._thread.join(timeout=timeout)
            self._thread = None

    def _work(self) -> None:
        for text in iter(self._queue.get, None):
            self._say(text)


def run_led(backend: RobotBackend, goal) -> tuple[bool, str, dict]:
    """A checked RunLed goal on the robot: (success, message, result fields)."""
    try:
        backend.led(goal.target, goal.mode, (goal.color.r, goal.color.g, goal.color.b), goal.intensity, goal.duration)
    except BackendError as exc:
        return False, str(exc), {}
    return True, f"{goal.target} set", {}


def speak(backend: RobotBackend, goal, stop_requested: Callable[[], bool],
          on_word: Optional[Callable[[str, str], None]] = None) -> tuple[bool, str, dict]:
    """A checked SpeechWithFeedback goal, animated: (success, message, result fields); ``on_word(word,
    bookmark)`` as each word starts."""
    try:
        backend.say(goal.say, animated=True, body_language=goal.body_language_mode or "contextual",
                    should_stop=stop_requested, on_word=on_word)
    except BackendError as exc:
        return False, str(exc), {}
    return not stop_requested(), "spoken" if not stop_requested() else "stopped", {}


def backend_call(call: Callable[[], Any], done: str) -> tuple[bool, str]:
    """(success, message) of a service's backend call: ``done``, or the failure."""
    try:
        call()
    except BackendError as exc:
        return False, str(exc)
    return True, done
