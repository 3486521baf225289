"""What a robot backend offers naoqi_bridge: the same calls for a real Pepper (naoqi_bridge's NAOqi backend)
and for the simulated one (pepper_sim). Here, not in naoqi_bridge, because both packages implement it and
the bridge depends on pepper_sim (no rclpy)."""
from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any, Callable, Optional, Sequence

import numpy as np

from .pepper import PEPPER_LASER, CameraModel, LaserGeometry

#: log(level, text) with level "info", "warn" or "error"
Log = Callable[[str, str], None]


@dataclass
class Odometry:
    x: float
    y: float
    theta: float
    vx: float = 0.0
    vy: float = 0.0
    wz: float = 0.0
    #: time.time() of the instant the reading describes; None: when it was read (the bridge stamps it then)
    stamp: Optional[float] = None


@dataclass
class LaserReading:
    """Ranges along ``laser_geometry().angles()`` and the instant they describe (time.time(); None: when
    they were read)."""
    ranges: np.ndarray
    stamp: Optional[float] = None


@dataclass
class ImuReading:
    """An inertial unit in its own frame (x forward, y left, z up): orientation as roll, pitch, yaw (rad;
    None when the unit does not estimate it), angular velocity (rad/s), linear acceleration including
    gravity (m/s^2)."""
    orientation_rpy: Optional[tuple[float, float, float]]
    angular_velocity: tuple[float, float, float]
    linear_acceleration: tuple[float, float, float]


@dataclass
class ImageFace:
    """A face as it appears in one image (pixels; depth along the optical axis in metres)."""
    id: str
    u: float
    v: float
    width: float
    height: float
    depth: float
    mutual_gaze: bool
    head_yaw: float


@dataclass
class CameraFrame:
    rgb: np.ndarray              # H x W x 3 uint8
    depth_m: Optional[np.ndarray]  # H x W float32 metres (0 = no return)
    stamp: float                 # time.time() of the capture (a real robot's: of the reception)
    faces: Optional[list[ImageFace]] = None  # ground truth (a simulator): every visible face in this image
    #: the depth image's own optical frame when it comes from a separate sensor (a real Pepper's depth camera,
    #: with its own intrinsics and not registered to rgb); None: aligned with rgb, in the colour frame
    depth_frame: Optional[str] = None


@dataclass
class VisitorTruth:
    """Where a simulated visitor is (map frame) and how they stand."""
    id: str
    x: float
    y: float
    height: float
    view: str                    # front, side or back: the way they face the robot
    looks_at_robot: bool


@dataclass
class Contact:
    """The simulated base touching something: when (simulator seconds), what ("wall", or "visitor <id>"),
    where the base was (map frame) and its speed."""
    t: float
    what: str
    x: float
    y: float
    speed: float


@dataclass
class GroundTruth:
    """What a simulator knows exactly, for tests and benchmarks."""
    robot: tuple[float, float, float]          # x, y, theta in the map
    visitors: list[VisitorTruth] = field(default_factory=list)
    leds: dict[str, tuple[float, float, float]] = field(default_factory=dict)
    blocked: bool = False                      # the base is pressed against a wall
    sim_time: float = 0.0
    contacts: list[Contact] = field(default_factory=list)   # every contact since the start, oldest first
    stamp: Optional[float] = None              # time.time() of the state; None: when it was read


class BackendError(RuntimeError):
    """A robot call that failed (not connected, NAOqi error); the node reports it and goes on."""


class RobotBackend(ABC):
    """The robot, whatever it is. Blocking calls are made from the bridge's worker threads."""

    name = "abstract"

    @classmethod
    @abstractmethod
    def from_params(cls, params: dict[str, Any], log: Log) -> "RobotBackend":
        """The backend the bridge's parameters describe (not started)."""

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
            should_stop: Callable[[], bool] = lambda: False,
            on_word: Optional[Callable[[str, str], None]] = None) -> float:
        """Speak with the robot's own synthesiser, blocking until done; returns seconds spoken.
        ``on_word(word, bookmark)`` is called as each word starts (the synthesiser's word events where it has
        them, else estimated: dec_common.speech_words); ``text`` may hold NAOqi bookmarks (\\mrk=N\\)."""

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

    @abstractmethod
    def camera_model(self, which: str, width: int, height: int) -> CameraModel:
        """The intrinsics of an image of this size from camera ``which`` ('front' or 'depth')."""

    def laser(self) -> Optional[np.ndarray]:
        """Ranges of the base laser along ``laser_geometry().angles()``, or None."""
        return None

    def laser_reading(self) -> Optional[LaserReading]:
        """The laser's ranges with the instant they describe where the backend knows it (a simulator)."""
        ranges = self.laser()
        return None if ranges is None else LaserReading(ranges)

    def laser_geometry(self) -> LaserGeometry:
        """Angles and range limits of the ranges ``laser()`` returns."""
        return PEPPER_LASER

    def imu(self, which: str = "base") -> Optional[ImuReading]:
        """The latest reading of an inertial unit ('base' or 'torso'), or None when the robot has none."""
        return None

    def activate(self, awake: bool) -> None:
        """The bridge was activated (True: a real robot wakes up and stiffens) or deactivated (False); a
        simulated robot is always ready."""

    def joint_efforts(self) -> dict[str, float]:
        """Each joint's effort (a real Pepper: motor current, A) by name; empty when not measured."""
        return {}

    def sonars(self) -> dict[str, float]:
        """Range (m) of each sonar by name ('front', 'back'); empty when the robot has none."""
        return {}

    def contacts(self) -> dict[str, bool]:
        """Whether each bumper and touch sensor is pressed now, by name; empty when there are none."""
        return {}

    def set_microphone_callback(self, callback: Optional[Callable[[np.ndarray, int, list], None]]) -> None:
        """callback(int16 interleaved samples, sample rate, channel map) for each microphone block."""
        self._mic_callback = callback

    def robot_said(self, text: str) -> None:
        """Robot-speech hook: the robot finished saying ``text`` through another path (text_to_speech's
        streamed audio). A simulator tells its visitors; a real robot's listeners heard it themselves."""

    @property
    def has_ground_truth(self) -> bool:
        """Whether ground_truth() answers and camera frames carry the faces in view (a simulator)."""
        return False

    def ground_truth(self) -> Optional[GroundTruth]:
        """A simulator's exact state; None from a real robot."""
        return None
