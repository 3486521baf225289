"""What a robot backend offers the bridge node: the same calls for the simulator and for NAOqi."""
from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Callable, Optional, Sequence

import numpy as np


@dataclass
class Odometry:
    x: float
    y: float
    theta: float
    vx: float = 0.0
    vy: float = 0.0
    wz: float = 0.0


@dataclass
class CameraFrame:
    rgb: np.ndarray              # H x W x 3 uint8
    depth_m: Optional[np.ndarray]  # H x W float32 metres (0 = no return), aligned with rgb
    stamp: float                 # time.time() of the capture
    faces: list = field(default_factory=list)  # sim only: ground-truth ImageFace list for this image


class BackendError(RuntimeError):
    """A robot call that failed (not connected, NAOqi error); the node reports it and goes on."""


class RobotBackend(ABC):
    """The robot, whatever it is. Blocking calls are made from the bridge's worker threads."""

    name = "abstract"

    @abstractmethod
    def start(self) -> None:
        """Connect / start simulating."""

    @abstractmethod
    def stop(self) -> None:
        """Disconnect / stop; releases threads, sockets and files."""

    @property
    def connected(self) -> bool:
        return True

    @abstractmethod
    def joint_states(self) -> tuple[list[str], list[float], list[float]]:
        """(names, positions, velocities) of every joint."""

    @abstractmethod
    def odometry(self) -> Odometry:
        """Pose and velocity in the odometry frame."""

    @abstractmethod
    def reset_odometry(self) -> None:
        """Make the current pose the odometry origin."""

    @abstractmethod
    def set_angles(self, names: Sequence[str], angles: Sequence[float], speed: float, relative: bool) -> None:
        """ALMotion.setAngles / changeAngles (already validated and clamped)."""

    @abstractmethod
    def trajectory(self, names: Sequence[str], keyframes: Sequence[Sequence[float]],
                   times: Sequence[Sequence[float]], bezier: bool) -> float:
        """angleInterpolationBezier / angleInterpolation, non-blocking; returns the duration."""

    @abstractmethod
    def move(self, vx: float, vy: float, wz: float) -> None:
        """ALMotion.move (body frame)."""

    @abstractmethod
    def say(self, text: str, animated: bool = False, body_language: str = "contextual",
            should_stop: Callable[[], bool] = lambda: False) -> float:
        """Speak with the robot's own synthesiser, blocking until done; returns seconds spoken."""

    @abstractmethod
    def led(self, target: str, mode: int, rgb: tuple[float, float, float], intensity: float,
            duration: float) -> None:
        """ALLeds call for a RunLed goal (blocking for a fade's duration)."""

    @abstractmethod
    def play(self, samples: np.ndarray, rate: int, label: str, should_stop: Callable[[], bool],
             on_progress: Optional[Callable[[float], None]] = None) -> tuple[str, float]:
        """Play audio (frames x channels float) on the robot's speakers, blocking; (status, seconds)."""

    @abstractmethod
    def stream(self, pcm_stereo: np.ndarray) -> None:
        """ALAudioDevice.sendRemoteBufferToOutput of int16 frames x 2 at 48 kHz (blocking back-pressure)."""

    def camera(self, which: str) -> Optional[CameraFrame]:
        """The latest frame of a camera ('front'), or None."""
        return None

    def laser(self) -> Optional[np.ndarray]:
        """Ranges of the base laser (angles from the node's laser parameters), or None."""
        return None

    def set_microphone_callback(self, callback: Optional[Callable[[np.ndarray, int, list], None]]) -> None:
        """callback(int16 interleaved samples, sample rate, channel map) for each microphone block."""
        self._mic_callback = callback

    def leds(self) -> dict[str, tuple[float, float, float]]:
        return {}

    def ground_truth(self) -> Optional[dict]:
        """Simulator only: {'robot': (x, y, theta), 'visitors': [...]}."""
        return None
