"""overt_attention: the attention controller (lifecycle). Faces and saliency peaks in, head commands out."""
from __future__ import annotations

import math
import threading
import time
from typing import Any, Optional

from geometry_msgs.msg import Twist, Vector3, Vector3Stamped
from nav_msgs.msg import Odometry
from rclpy.callback_groups import ReentrantCallbackGroup
from sensor_msgs.msg import CameraInfo, JointState
from std_srvs.srv import SetBool

from dec_common.geometry import yaw_of
from dec_common.lifecycle_node import DecLifecycleNode, spin_node
from dec_common.on_demand import OnDemandSubscription
from dec_common.parameters import ParamSpec
from dec_common.periodic import PeriodicThread
from dec_common.time_stamps import stamp_seconds
from dec_interfaces.msg import AttentionState, FaceDetection, SaliencyPeaks, SalientPoint
from dec_interfaces.srv import SetAttentionMode
from naoqi_bridge_msgs.msg import JointAnglesWithSpeed

from .attention import (
    AttentionController,
    Candidate,
    HeadHistory,
    Settings,
    face_candidates,
    peak_candidates,
    sound_target,
)
from .location import LocationTurn, location_angles, location_error
from .seeking import Seeking

MODES = ("social", "scanning", "seeking", "location", "disabled")
#: the inputs each mode reads; the others are not subscribed to while it runs (the joint states alone, at
#: 50 Hz, cost more than the controller's own work), so disabled attention reads nothing
MODE_INPUTS = {"scanning": ("faces", "saliency_peaks", "joint_states"), "social": ("faces", "joint_states",
               "speech_direction"), "seeking": ("faces", "joint_states"), "location": ("joint_states",),
               "disabled": ()}
INPUT_WARMUP = 0.5    # s a mode waits for the first message of an input it just subscribed to
JOINTS_DEPTH = 50     # joint states the DDS keeps between two ticks (1 s at 50 Hz)
INFO_REFRESH = 30.0   # s between camera_info refreshes (each one a new subscription, discovered by every process)


class OvertAttentionNode(DecLifecycleNode):
    PARAMETERS = (
        ParamSpec("use_compressed", False, "Shared key (the controller reads no images)."),
        ParamSpec("camera_type", "pepper", "Camera topics of the topic map.", choices=("pepper", "realsense")),
        ParamSpec("start_enabled", True, "Attend as soon as active."),
        ParamSpec("start_mode", "scanning", "Mode when active.", choices=MODES),
        ParamSpec("move_to_default_on_disable", True, "Head to default_yaw/default_pitch when disabled."),
        ParamSpec("default_yaw", 0.0, "Default head yaw (rad).", minimum=-2.0857, maximum=2.0857),
        ParamSpec("default_pitch", -0.2, "Default head pitch (rad).", minimum=-0.7068, maximum=0.637),
        ParamSpec("default_move_speed", 0.1, "Speed of the move to the default pose.", minimum=0.01, maximum=1.0),
        ParamSpec("head_speed", 0.2, "Speed of attention head commands.", minimum=0.01, maximum=1.0),
        ParamSpec("saliency_yaw_lim", 1.2, "Largest yaw toward a saliency peak (rad).", minimum=0.0, maximum=2.0857),
        ParamSpec("saliency_pitch_up", 0.3, "Largest upward pitch toward a peak (rad).", minimum=0.0, maximum=0.7068),
        ParamSpec("saliency_pitch_dn", -0.3, "Largest downward pitch toward a peak (rad, negative = down).",
                  minimum=-0.637, maximum=0.0),
        ParamSpec("face_max_dwell", 6.0, "A face attended this long without mutual gaze enters inhibition of return "
                  "and is not attended again for its IOR time (s).", minimum=0.5, maximum=120.0),
        ParamSpec("face_timeout", 2.0, "No face for this long: back to saliency (s).", minimum=0.1, maximum=30.0),
        ParamSpec("sound_min_confidence", 0.3, "Social mode with nobody in view turns to a voice whose direction "
                  "is at least this sure (0..1).", minimum=0.0, maximum=1.0),
        ParamSpec("sound_max_age", 0.5, "Oldest sound direction the head still turns to (s).", minimum=0.05,
                  maximum=5.0),
        ParamSpec("engaged_priority_bonus", 2.0, "Priority factor of mutual-gaze faces.", minimum=1.0, maximum=10.0),
        ParamSpec("face_switch_cooldown", 1.0, "Least time before another face (s).", minimum=0.0, maximum=30.0),
        ParamSpec("prefer_closer_faces", True, "Nearer faces rank higher."),
        ParamSpec("max_face_distance", 5.0, "Faces farther than this are ignored (m).", minimum=0.1, maximum=20.0),
        ParamSpec("min_angular_change_deg", 2.0, "Smaller head moves are not sent (deg).", minimum=0.0, maximum=20.0),
        ParamSpec("target_smoothing_alpha", 0.4, "Exponential smoothing of head commands.", minimum=0.01, maximum=1.0),
        ParamSpec("saliency_min_score", 0.30, "Least score of a saliency candidate.", minimum=0.0, maximum=1.0),
        ParamSpec("saliency_min_cooldown", 1.5, "Least time before another peak (s).", minimum=0.0, maximum=30.0),
        ParamSpec("saliency_max_dwell", 3.0, "Longest dwell on one peak (s).", minimum=0.1, maximum=60.0),
        ParamSpec("switch_score_ratio", 1.4, "Score ratio needed to switch peaks.", minimum=1.0, maximum=10.0),
        ParamSpec("same_target_threshold_deg", 5.0, "Peaks this close are the same target (deg).",
                  minimum=0.0, maximum=45.0),
        ParamSpec("enable_ior", True, "Inhibition of return."),
        ParamSpec("ior_max_suppression", 0.9, "Suppression right after attending a place.", minimum=0.0, maximum=1.0),
        ParamSpec("ior_half_life", 3.0, "Half-life of the suppression (s).", minimum=0.1, maximum=60.0),
        ParamSpec("ior_radius_deg", 15.0, "Radius of the suppression (deg).", minimum=1.0, maximum=90.0),
        ParamSpec("location_max_head_yaw", 1.5, "Location mode: a point further to the side than this head yaw "
                  "turns the base toward it (rad).", minimum=0.3, maximum=2.0857),
        ParamSpec("location_turn_speed", 0.4, "Location mode: base turn speed (rad/s).", minimum=0.05, maximum=1.0),
        ParamSpec("control_rate", 25.0, "Controller loop rate (Hz).", minimum=1.0, maximum=100.0),
        ParamSpec("seeking_yaw_range", 1.0, "Seeking with no face in view sweeps the head yaw over +-this (rad).",
                  minimum=0.0, maximum=2.0857),
        ParamSpec("seeking_scan_dwell", 1.0, "Time at each point of the seeking scan (s).", minimum=0.2, maximum=10.0),
        ParamSpec("seeking_timeout", 10.0, "Seeking mode gives up after this long (s).", minimum=0.5, maximum=120.0),
        ParamSpec("seeking_gaze_duration", 0.5, "Mutual gaze needed for seeking success (s).", minimum=0.0,
                  maximum=10.0),
    )

    def __init__(self, **kwargs: Any):
        super().__init__("overt_attention", **kwargs)
        self.head_pub = self.target_pub = self.state_pub = self.cmd_pub = None
        self.turn: Optional[LocationTurn] = None
        self.legs: dict[str, float] = {}
        self.srvs: list = []
        self.inputs: dict[str, OnDemandSubscription] = {}
        self._input_since: dict[str, float] = {}
        self.loop: Optional[PeriodicThread] = None
        self._lock = threading.Lock()
        self.faces: Optional[FaceDetection] = None
        self.faces_t = -math.inf
        self.sound: Optional[Vector3Stamped] = None     # speech_event's latest voice direction
        self.sound_t = -math.inf
        self.peaks: Optional[SaliencyPeaks] = None
        self.info: Optional[CameraInfo] = None
        self.head_history = HeadHistory()
        self.pose: Optional[Odometry] = None
        self.info_sub: Optional[OnDemandSubscription] = None
        self.info_t = -math.inf
        self.pose_sub: Optional[OnDemandSubscription] = None

    # ------------------------------------------------------------------ lifecycle
    def acquire(self, params: dict[str, Any]) -> None:
        publisher = self.create_lifecycle_publisher
        self.head_pub = publisher(JointAnglesWithSpeed, self.interface("joint_angles"),
                                  self.interface_qos("joint_angles"))
        self.cmd_pub = publisher(Twist, self.interface("cmd_vel"), self.interface_qos("cmd_vel"))
        self.turn = LocationTurn(params["location_max_head_yaw"], params["location_turn_speed"])
        self.target_pub = publisher(Vector3, self.interface("attention_target"), self.interface_qos("attention_target"))
        self.state_pub = publisher(AttentionState, self.interface("attention_state"),
                                   self.interface_qos("attention_state"))
        group = ReentrantCallbackGroup()
        self.srvs = [self.create_service(SetBool, self.interface("attention_set_enabled"), self._set_enabled,
                                         callback_group=group),
                     self.create_service(SetAttentionMode, self.interface("attention_set_mode"), self._set_mode,
                                         callback_group=group)]
        s = Settings(**{k: params[k] for k in Settings.__dataclass_fields__})
        self.controller = AttentionController(s, params["default_yaw"], params["default_pitch"])
        self.mode = params["start_mode"] if params["start_enabled"] else "disabled"
        self.location = (0.0, 0.0, 0.0)
        self.seeking = Seeking(params["seeking_timeout"], params["seeking_gaze_duration"],
                               yaw_range=params["seeking_yaw_range"], dwell=params["seeking_scan_dwell"])

    def start(self) -> None:
        # each input only while a mode that reads it runs (_hold_inputs)
        # the 50 Hz joint states are only read in the tick: polled there (no executor wake-up per message;
        # JOINTS_DEPTH holds what comes between two ticks, with room for a late one)
        self.inputs = {logical: OnDemandSubscription(self, kind, self.interface(logical), callback,
                                                     self.interface_qos(logical), polled=polled,
                                                     depth=JOINTS_DEPTH if polled else None)
                       for kind, logical, callback, polled in (
                           (FaceDetection, "faces", self._on_faces, False),
                           (SaliencyPeaks, "saliency_peaks", lambda m: setattr(self, "peaks", m), False),
                           (JointState, "joint_states", self._on_joints, True),
                           (Vector3Stamped, "speech_direction", self._on_sound, False))}
        self._input_since = {}
        # only location mode needs the robot's pose: the subscription is held while that mode is on
        self.pose = None
        self.pose_sub = OnDemandSubscription(self, Odometry, self.interface("localization"),
                                             lambda m: setattr(self, "pose", m), self.interface_qos("localization"))
        # the intrinsics do not change from frame to frame: camera_info (15 Hz) is taken once, then
        # refreshed every INFO_REFRESH s, instead of costing a subscription all the time
        self.info_sub = OnDemandSubscription(self, CameraInfo, self.interface("color_info"), self._on_info,
                                             self.interface_qos("color_info"))
        self.info_t = -math.inf
        self.info_sub.acquire()
        self.seeking.resume(time.monotonic())
        self.loop = PeriodicThread(self.params["control_rate"], self._tick, "overt_attention",
                                   on_error=lambda e: self.get_logger().error(f"attention tick: {e}")).start()

    def stop(self) -> None:
        if self.loop is not None:
            self.loop.stop()
            self.loop = None
        self._base(self.turn.stop())
        for on_demand in (self.info_sub, self.pose_sub, *self.inputs.values()):
            if on_demand is not None:
                on_demand.close()
        self.info_sub = self.pose_sub = None
        self.inputs = {}
        self._forget("faces", "saliency_peaks", "joint_states", "speech_direction")

    def release(self) -> None:
        for srv in self.srvs:
            self.destroy_service(srv)
        for pub in (self.head_pub, self.target_pub, self.state_pub, self.cmd_pub):
            if pub is not None:
                self.destroy_lifecycle_publisher(pub)
        self.srvs, self.head_pub, self.target_pub, self.state_pub, self.cmd_pub = [], None, None, None, None

    # ------------------------------------------------------------------ inputs
    def _on_info(self, msg: CameraInfo) -> None:
        self.info, self.info_t = msg, time.monotonic()

    def _refresh_info(self, now: float) -> None:
        """Hold camera_info until a fresh one came, then let it go until the next refresh."""
        sub = self.info_sub
        if sub is None:
            return
        fresh = now - self.info_t < INFO_REFRESH
        if fresh and sub.subscribed:
            sub.release()
        elif not fresh and not sub.subscribed:
            sub.acquire()

    def _hold_pose(self, needed: bool) -> None:
        """Subscribe to the pose while location mode runs; let it go (and forget the pose) otherwise."""
        sub = self.pose_sub
        if sub is None or needed == sub.subscribed:
            return
        if needed:
            sub.acquire()
        else:
            sub.release()
            self.pose = None

    def _hold_inputs(self, mode: str, now: float) -> bool:
        """Subscribe to the inputs this mode reads and let the others go (forgetting what they said);
        True while one just subscribed to has a publisher but no first message yet (for INPUT_WARMUP s)."""
        wanted = MODE_INPUTS[mode]
        warming = False
        for logical, sub in list(self.inputs.items()):
            if logical in wanted:
                if not sub.subscribed:
                    sub.acquire()
                    self._input_since[logical] = now
                if not sub.received and now - self._input_since.get(logical, now) < INPUT_WARMUP and \
                        self.count_publishers(sub.topic) > 0:
                    warming = True
            elif sub.subscribed:
                sub.release()
                self._forget(logical)
        return warming

    def _forget(self, *logicals: str) -> None:
        """Drop what an input said (its subscription is gone: it would only go stale)."""
        if "faces" in logicals:
            self.faces, self.faces_t = None, -math.inf
        if "saliency_peaks" in logicals:
            self.peaks = None
        if "joint_states" in logicals:
            self.head_history, self.legs = HeadHistory(), {}
        if "speech_direction" in logicals:
            self.sound, self.sound_t = None, -math.inf

    def _on_faces(self, msg: FaceDetection) -> None:
        self.faces, self.faces_t = msg, time.monotonic()

    def _on_sound(self, msg: Vector3Stamped) -> None:
        self.sound, self.sound_t = msg, time.monotonic()

    def _sound_yaw(self, now: float) -> Optional[float]:
        """Social mode, nobody in view: the head yaw towards the last voice speech_event located."""
        if self.sound is None:
            return None
        return sound_target(self.sound.vector.x, self.sound.vector.z, now - self.sound_t,
                            self._head_at(self.sound.header.stamp)[0], self.params["sound_min_confidence"],
                            self.params["sound_max_age"])

    def _on_joints(self, msg: JointState) -> None:
        pos = dict(zip(msg.name, msg.position))
        self.legs = {j: pos[j] for j in ("HipRoll", "HipPitch", "KneePitch") if j in pos}
        if "HeadYaw" in pos and "HeadPitch" in pos:
            self.head_history.add(stamp_seconds(msg.header.stamp), pos["HeadYaw"], pos["HeadPitch"])

    def _head_at(self, stamp) -> tuple[float, float]:
        """The head angles when the image with this stamp was taken (the default pose before any joints)."""
        t = stamp_seconds(stamp)
        head = self.head_history.at(t) if t > 0 else self.head_history.latest()
        return head if head is not None else (self.params["default_yaw"], self.params["default_pitch"])

    def _intrinsics(self):
        if self.info is None or self.info.k[0] <= 0:
            return None
        k = self.info.k
        return k[0], k[4], k[2], k[5]

    def candidates(self, now: float) -> list[Candidate]:
        intr = self._intrinsics()
        if intr is None:
            return []
        out = []
        if self.faces is not None and now - self.faces_t < self.params["face_timeout"]:
            out += face_candidates(self.faces.faces, intr, self._head_at(self.faces.header.stamp))
        if self.peaks is not None and self.mode == "scanning":
            out += peak_candidates(self.peaks.peaks, intr, self._head_at(self.peaks.header.stamp))
        return out

    # ------------------------------------------------------------------ loop
    def _tick(self) -> None:
        now = time.monotonic()
        self._refresh_info(now)
        with self._lock:
            mode = self.mode
        self._hold_pose(mode == "location")
        for sub in self.inputs.values():
            if sub.polled:
                sub.poll()     # the joint states since the last tick, into the head history, in order
        warming = self._hold_inputs(mode, now)
        state = AttentionState(mode=mode, target_kind="none")
        state.header.stamp = self.get_clock().now().to_msg()
        if mode != "location":
            self._base(self.turn.stop())
        if mode == "location":
            target = self._location_angles()
            if target is not None:
                self._base(self.turn.update(target[0]))
                self._send(self.controller.head_command(target, "face"), 1.0)
                state.target_kind, state.target_id = "location", "location"
        elif mode != "disabled" and not warming:    # not before the mode's inputs have spoken
            chosen = self.controller.select(self.candidates(now), now, faces_only=mode in ("social", "seeking"),
                                            explore=mode == "scanning")
            if chosen is not None:
                self._send(self.controller.head_command((chosen.yaw, chosen.pitch), chosen.kind), chosen.score)
                state.target_kind, state.target_id = chosen.kind, chosen.id
                if mode == "seeking":
                    self._seek(chosen, now)
            elif mode == "social" and (yaw := self._sound_yaw(now)) is not None:
                self._send(self.controller.head_command((yaw, self.params["default_pitch"]), "face"), 0.5)
                state.target_kind, state.target_id = "sound", "voice"
            elif mode == "seeking":
                self._seek(None, now)
                point = self.seeking.scan_point(now)
                if point is not None:      # nobody in view: look around the seeking range
                    self._send(self.controller.head_command(point, "face"), 0.0)
                    state.target_id = "scan"
        state.yaw, state.pitch = float(self.controller.command[0]), float(self.controller.command[1])
        state.gaze_established = self.seeking.gaze_established
        state.seeking_status = self.seeking.status if mode == "seeking" else ""
        for entry in self.controller.ior.entries:
            state.inhibited.append(SalientPoint(x=float(entry.yaw), y=float(entry.pitch),
                                                score=float(self.controller.ior.weight(entry, now)), depth=math.nan))
        if self.state_pub is not None:
            self.state_pub.publish(state)

    def _seek(self, chosen: Optional[Candidate], now: float) -> None:
        line = self.seeking.update(chosen, now)
        if line is not None:
            self.get_logger().info(line)

    def _location_angles(self) -> Optional[tuple[float, float]]:
        if self.pose is None:
            return None
        p = self.pose.pose.pose
        return location_angles(self.location, p.position.x, p.position.y, yaw_of(p.orientation), self.legs)

    def _base(self, wz: Optional[float]) -> None:
        """A location-mode base turn command (None: nothing to send)."""
        if wz is not None and self.cmd_pub is not None and self.cmd_pub.is_activated:
            twist = Twist()
            twist.angular.z = float(wz)
            self.cmd_pub.publish(twist)

    def _send(self, command, confidence: float) -> None:
        if command is None or self.head_pub is None:
            return
        self.head_pub.publish(JointAnglesWithSpeed(joint_names=["HeadYaw", "HeadPitch"],
                                                   joint_angles=[float(command[0]), float(command[1])],
                                                   speed=float(self.params["head_speed"])))
        self.target_pub.publish(Vector3(x=float(command[0]), y=float(command[1]), z=float(confidence)))

    # ------------------------------------------------------------------ services
    def _go_default(self) -> None:
        p = self.params
        if p["move_to_default_on_disable"] and self.head_pub is not None and self.head_pub.is_activated:
            self.head_pub.publish(JointAnglesWithSpeed(joint_names=["HeadYaw", "HeadPitch"],
                                                       joint_angles=[p["default_yaw"], p["default_pitch"]],
                                                       speed=float(p["default_move_speed"])))
            self.controller.reset_command(p["default_yaw"], p["default_pitch"])

    def _set_enabled(self, request: SetBool.Request, response: SetBool.Response):
        with self._lock:
            if request.data:
                if self.mode == "disabled":
                    self.mode = self.params["start_mode"] if self.params["start_mode"] != "disabled" else "scanning"
            else:
                self.mode = "disabled"
        if not request.data:
            self._go_default()
        response.success, response.message = True, f"attention {'enabled' if request.data else 'disabled'}"
        return response

    def _set_mode(self, request: SetAttentionMode.Request, response: SetAttentionMode.Response):
        mode = request.mode.strip().lower()
        if mode not in MODES:
            response.success, response.message = False, f"unknown mode '{request.mode}' (modes: {', '.join(MODES)})"
            return response
        location = (request.location_x, request.location_y, request.location_z)
        reason = location_error(location) if mode == "location" else None
        if reason is not None:
            response.success, response.message = False, reason
            return response
        with self._lock:
            self.mode = mode
            self.location = location
            self.seeking.restart(time.monotonic())
        if mode == "disabled":
            self._go_default()
        response.success, response.message = True, f"mode {mode}"
        return response


def main(args: Optional[list[str]] = None) -> None:
    spin_node(OvertAttentionNode, args, threads=4)


if __name__ == "__main__":
    main()
