"""What the bridge's sensor loops and timers publish: each reads the backend, converts the reading and hands
the messages, keyed like the node's publishers, to ``publish`` (no rclpy)."""
from __future__ import annotations

import time
from typing import Any, Callable, Optional

import numpy as np
from diagnostic_msgs.msg import KeyValue

from dec_common.robot_backend import RobotBackend

from . import conversions as convert
from . import frames

CAMERA_KEYS = ("color", "color_info", "compressed", "depth", "depth_info", "sim_faces")
OPTICAL_FRAMES = {"pepper": "CameraTop_optical_frame", "realsense": "camera_color_optical_frame"}


class SensorStreams:
    """``poll(call, what)`` runs a backend read (None when it failed or the robot is away);
    ``publish(messages)`` sends each message on the publisher of its key."""

    def __init__(self, backend: RobotBackend, poll: Callable[[Callable[[], Any], str], Any],
                 publish: Callable[[dict], None], params: dict[str, Any],
                 wanted: Callable[[str], bool] = lambda key: True):
        """``wanted(key)``: whether anyone subscribes to that key's topic (a frame nobody takes is not read,
        a JPEG or depth image nobody takes is not encoded)."""
        self.backend, self._poll, self._publish, self._wanted = backend, poll, publish, wanted
        self.laser_rate = params["laser_rate"]
        self.optical_frame = OPTICAL_FRAMES[params["camera_type"]]
        self.jpeg_quality: Optional[int] = params["jpeg_quality"] if params["publish_compressed"] else None
        self.depth = params["publish_depth"]
        self._contacts: dict[str, bool] = {}
        self._sim_contacts_sent = 0
        self._efforts_t, self._last_efforts = 0.0, None
        self._payloads = convert.PayloadCache()

    def joint_states(self) -> None:
        state = self._poll(self.backend.joint_states, "joint_states")
        if state is not None:
            self._publish({"joint_states": convert.joint_state(*state, self._efforts())})

    def _efforts(self) -> Optional[dict]:
        """The joints' efforts where the robot measures them (a real Pepper's motor currents), read at most 10
        times a second (one more ALMemory call)."""
        now = time.monotonic()
        if now - self._efforts_t >= 0.1:
            self._efforts_t = now
            self._last_efforts = self._poll(self.backend.joint_efforts, "joint efforts") or self._last_efforts
        return self._last_efforts

    def odometry(self) -> None:
        """The odometry message and odom -> base_footprint on tf, with the same stamp."""
        odom = self._poll(self.backend.odometry, "odometry")
        if odom is None:
            return
        msg = convert.odometry(odom)
        out: dict = {"odom": msg}
        if self._wanted("tf"):
            tf = frames.tf_message([frames.odom_frame(odom.x, odom.y, odom.theta)], 0.0)
            tf.transforms[0].header.stamp = msg.header.stamp
            out["tf"] = tf
        self._publish(out)

    def joint_frames(self) -> None:
        """The frames that move with the joints (base_link, Head) on tf."""
        if not self._wanted("tf"):
            return
        state = self._poll(self.backend.joint_states, "joint_states")
        if state is not None:
            names, positions, _ = state
            self._publish({"tf": frames.tf_message(frames.joint_frames(dict(zip(names, positions))), time.time())})

    def static_frames(self) -> None:
        """The fixed mounts, once on tf_static (latched)."""
        self._publish({"tf_static": frames.tf_message(frames.mount_frames(), time.time())})

    def laser(self) -> None:
        reading = self._poll(self.backend.laser_reading, "laser")
        if reading is not None:
            self._publish({"laser": convert.laser_scan(reading.ranges, self.backend.laser_geometry(), self.laser_rate,
                                                       reading.stamp)})

    def camera(self) -> None:
        wanted = self._wanted
        if not any(wanted(key) for key in CAMERA_KEYS):
            return
        frame = self._poll(lambda: self.backend.camera("front"), "camera")
        if frame is not None:
            jpeg = self.jpeg_quality if wanted("compressed") else None
            depth = self.depth and (wanted("depth") or wanted("depth_info"))
            self._publish(convert.camera_messages(frame, self.optical_frame, self.backend.camera_model,
                                                  jpeg, depth, self._payloads))

    def robot_sensors(self) -> None:
        """The robot's IMUs, sonars and contact events (pressed / released when a sensor changes): what the
        backend has of them."""
        messages: dict = {}
        for which in ("torso", "base"):
            reading = self._poll(lambda w=which: self.backend.imu(w), f"imu {which}")
            if reading is not None:
                messages[f"imu_{which}"] = convert.imu(reading, convert.IMU_FRAMES[which])
        sonars = self._poll(self.backend.sonars, "sonars")
        for which, distance in (sonars or {}).items():
            messages[f"sonar_{which}"] = convert.sonar(which, distance)
        self._publish(messages)
        contacts = self._poll(self.backend.contacts, "contacts") or {}
        for name, pressed in contacts.items():
            if pressed != self._contacts.get(name, False):
                self._publish({"contacts": KeyValue(key=name, value="pressed" if pressed else "released")})
            self._contacts[name] = pressed

    def microphones(self, samples: np.ndarray, rate: int, channel_map: list) -> None:
        self._publish({"audio": convert.audio_buffer(samples, rate, channel_map)})

    def ground_truth(self) -> None:
        truth = self.backend.ground_truth()
        if truth is not None:
            self._publish(convert.ground_truth(truth))
            for c in truth.contacts[self._sim_contacts_sent:]:
                self._publish({"sim_contacts": convert.contact(c)})
            self._sim_contacts_sent = len(truth.contacts)
