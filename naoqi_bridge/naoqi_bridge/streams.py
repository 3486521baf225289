"""What the bridge's sensor loops and timers publish: each reads the backend, converts the reading and hands
the messages, keyed like the node's publishers, to ``publish`` (no rclpy)."""
from __future__ import annotations

from typing import Any, Callable, Optional

import numpy as np

from dec_common.robot_backend import RobotBackend

from . import conversions as convert

OPTICAL_FRAMES = {"pepper": "CameraTop_optical_frame", "realsense": "camera_color_optical_frame"}


class SensorStreams:
    """``poll(call, what)`` runs a backend read (None when it failed or the robot is away);
    ``publish(messages)`` sends each message on the publisher of its key."""

    def __init__(self, backend: RobotBackend, poll: Callable[[Callable[[], Any], str], Any],
                 publish: Callable[[dict], None], params: dict[str, Any]):
        self.backend, self._poll, self._publish = backend, poll, publish
        self.laser_rate = params["laser_rate"]
        self.optical_frame = OPTICAL_FRAMES[params["camera_type"]]
        self.jpeg_quality: Optional[int] = params["jpeg_quality"] if params["publish_compressed"] else None
        self.depth = params["publish_depth"]

    def joint_states(self) -> None:
        state = self._poll(self.backend.joint_states, "joint_states")
        if state is not None:
            self._publish({"joint_states": convert.joint_state(*state)})

    def odometry(self) -> None:
        odom = self._poll(self.backend.odometry, "odometry")
        if odom is not None:
            self._publish({"odom": convert.odometry(odom)})

    def laser(self) -> None:
        ranges = self._poll(self.backend.laser, "laser")
        if ranges is not None:
            self._publish({"laser": convert.laser_scan(ranges, self.backend.laser_geometry(), self.laser_rate)})

    def imu_base(self) -> None:
        reading = self._poll(lambda: self.backend.imu("base"), "imu_base")
        if reading is not None:
            self._publish({"imu_base": convert.imu(reading)})

    def camera(self) -> None:
        frame = self._poll(lambda: self.backend.camera("front"), "camera")
        if frame is not None:
            self._publish(convert.camera_messages(frame, self.optical_frame, self.backend.camera_model,
                                                  self.jpeg_quality, self.depth))

    def microphones(self, samples: np.ndarray, rate: int, channel_map: list) -> None:
        self._publish({"audio": convert.audio_buffer(samples, rate, channel_map)})

    def ground_truth(self) -> None:
        truth = self.backend.ground_truth()
        if truth is not None:
            self._publish(convert.ground_truth(truth))
