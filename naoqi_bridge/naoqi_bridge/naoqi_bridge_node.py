"""naoqi_bridge: the only node that touches the robot. naoqi_driver2's ROS interface plus the DEC fork's
additions, over a simulated Pepper (backend: sim) or a real one through libqi (backend: naoqi)."""
from __future__ import annotations

import array
import itertools
import math
import os
import queue
import threading
import time
from pathlib import Path
from typing import Any, Optional

import numpy as np
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, JointState, LaserScan
from std_msgs.msg import Header, String
from std_srvs.srv import Trigger

from dec_common.action_server import DecActionServer
from dec_common.audio import AudioError, read_wav
from dec_common.callback_gate import CallbackGate
from dec_common.geometry import yaw_quaternion
from dec_common.lifecycle_node import DecLifecycleNode, spin_node
from dec_common.parameters import ParamSpec
from dec_common.periodic import PeriodicThread
from dec_common.paths import resolve_config_path
from dec_common.pepper import check_command
from dec_common.qos import COMMAND_QOS, RELIABLE_SENSOR_QOS, SENSOR_QOS
from dec_common.topic_map import TopicMap
from dec_interfaces.msg import Face, FaceDetection, Person, PersonDetection, TourEvent
from naoqi_bridge_msgs.action import PlayAudio, RunLed, SpeechWithFeedback
from naoqi_bridge_msgs.msg import AudioBuffer, JointAnglesTrajectory, JointAnglesWithSpeed
from naoqi_bridge_msgs.srv import LoadAudioFile, SendAudioBuffer, UnloadAudioFile

from .backend import BackendError, RobotBackend
from .commands import CommandError, joint_trajectory, pan_gains
from .leds import LedError, resolve_leds


def _stamp(t: float) -> Time:
    return Time(sec=int(t), nanosec=int((t % 1.0) * 1e9))


class NaoqiBridgeNode(DecLifecycleNode):
    """The robot's ROS interface (see the package README for every topic, service and action)."""

    PARAMETERS = (
        ParamSpec("backend", "sim", "sim: the simulated Pepper; naoqi: a real robot through libqi.",
                  choices=("sim", "naoqi")),
        ParamSpec("robot_ip", "127.0.0.1", "NAOqi address of the robot (naoqi backend)."),
        ParamSpec("port", 9559, "NAOqi port (9559; 9503 for NAOqi 2.9 with TLS).", minimum=1, maximum=65535),
        ParamSpec("transport", "tcp", "tcp, or tcps for NAOqi 2.9 (then user and password are used).",
                  choices=("tcp", "tcps")),
        ParamSpec("user", "", "NAOqi 2.9 user name (tcps)."),
        ParamSpec("password", "", "NAOqi 2.9 password (tcps); never logged."),
        ParamSpec("call_timeout", 2.0, "Longest wait for one NAOqi call (s) before it counts as failed.",
                  minimum=0.1, maximum=30.0),
        ParamSpec("reconnect_max_delay", 10.0, "Longest wait between reconnection attempts (s).",
                  minimum=0.5, maximum=120.0),
        ParamSpec("camera_type", "pepper", "Camera topics of the topic map: pepper or realsense.",
                  choices=("pepper", "realsense")),
        ParamSpec("topic_map_file", "", "Topic map YAML (empty: config/pepper_topics.yaml)."),
        ParamSpec("topic_overrides", [], "Topic map entries to override, as logical_name=/ros/name.", list_of=str),
        ParamSpec("joint_states_rate", 50.0, "Rate of /joint_states (Hz).", minimum=1.0, maximum=200.0),
        ParamSpec("odom_rate", 15.0, "Rate of the odometry (Hz).", minimum=1.0, maximum=100.0),
        ParamSpec("laser_rate", 10.0, "Rate of the laser scan (Hz).", minimum=0.0, maximum=40.0),
        ParamSpec("camera_fps", 15.0, "Front camera frame rate (Hz); 0 = no camera.", minimum=0.0, maximum=30.0),
        ParamSpec("camera_width", 640, "Camera image width (px).", minimum=80, maximum=1280),
        ParamSpec("camera_height", 480, "Camera image height (px).", minimum=60, maximum=960),
        ParamSpec("publish_depth", True, "Publish the aligned depth image (16UC1, mm) and its camera_info."),
        ParamSpec("publish_compressed", True, "Also publish the colour image as JPEG on <topic>/compressed."),
        ParamSpec("jpeg_quality", 80, "JPEG quality of the compressed image.", minimum=10, maximum=100),
        ParamSpec("cmd_vel_timeout", 1.0, "Stop the base when no cmd_vel arrives for this long (s); 0 = never.",
                  minimum=0.0, maximum=10.0),
        ParamSpec("max_audio_file_bytes", 50_000_000, "Largest WAV accepted by load_audio_file.",
                  minimum=1000, maximum=500_000_000),
        ParamSpec("scenario", "tour_default", "Simulated visitors: a file, or a name under config/sim/."),
        ParamSpec("seed", -1, "Random seed of the simulation (-1: the scenario's).", minimum=-1),
        ParamSpec("physics_rate", 100.0, "Simulation step rate (Hz).", minimum=20.0, maximum=500.0),
        ParamSpec("odom_scale_error", 0.0, "Simulated odometry: relative error of measured distance.",
                  minimum=-0.2, maximum=0.2),
        ParamSpec("odom_yaw_drift", 0.0, "Simulated odometry: heading drift (rad per metre).",
                  minimum=-0.2, maximum=0.2),
        ParamSpec("odom_noise", 0.0, "Simulated odometry: velocity noise (m/s standard deviation).",
                  minimum=0.0, maximum=0.2),
        ParamSpec("render_scale", 0.5, "Simulated camera: resolution of walls and floor (visitors and exhibits "
                  "are always drawn at full resolution).", minimum=0.25, maximum=1.0),
        ParamSpec("visitor_gain", 0.6, "Simulated microphones: loudness of a visitor at 1 m (full scale).",
                  minimum=0.0, maximum=1.0),
        ParamSpec("speaker_echo_gain", 0.0, "Simulated microphones: how loud the robot hears itself "
                  "(0: NAOqi's echo cancellation removes it).", minimum=0.0, maximum=1.0),
        ParamSpec("audio_chunk_frames", 4096, "Microphone frames per AudioBuffer message.",
                  minimum=256, maximum=16384),
        ParamSpec("output_dir", "", "Where the simulator writes robot audio (empty: $DEC_RUN_DIR, else "
                  "runs/<time>-naoqi_bridge)."),
        ParamSpec("robot_speech_events_topic", "/behavior_controller/events",
                  "TourEvents whose event is 'robot_speech' tell the simulated visitors what the robot said."),
    )

    def __init__(self, **kwargs: Any):
        super().__init__("naoqi_bridge", **kwargs)
        self.backend: Optional[RobotBackend] = None
        self._pubs: dict = {}
        self._gate = CallbackGate()
        self._action_servers: list = []
        self._bridge_services: list = []
        self._subs: list = []
        self._bridge_timers: list = []
        self._loops: list = []
        self._audio_files: dict[str, tuple[np.ndarray, int]] = {}
        self._file_ids = itertools.count(1)
        self._last_cmd_vel = 0.0
        self._base_moving = False
        self._speech_queue: queue.Queue = queue.Queue()
        self._speech_thread: Optional[threading.Thread] = None

    # ================================================================== lifecycle hooks
    def acquire(self, params: dict[str, Any]) -> None:
        topic_map = TopicMap.load(params["topic_map_file"] or None).with_overrides(params["topic_overrides"])
        cam = params["camera_type"]
        self.topics = {name: topic_map.resolve(name, cam) for name in (
            "joint_states", "joint_angles", "joint_angles_trajectory", "cmd_vel", "speech", "odom", "audio",
            "laser", "color_image", "color_info", "depth_image", "depth_info")}
        self.topics["color_compressed"] = topic_map.resolve("color_image", cam, compressed=True)
        self.backend = self._make_backend(params)
        self.backend.set_microphone_callback(self._on_microphones)
        self.backend.start()
        pub = self.create_lifecycle_publisher
        self._pubs = {
            "joint_states": pub(JointState, self.topics["joint_states"], RELIABLE_SENSOR_QOS),
            "odom": pub(Odometry, self.topics["odom"], RELIABLE_SENSOR_QOS),
            "audio": pub(AudioBuffer, self.topics["audio"], RELIABLE_SENSOR_QOS),
            "laser": pub(LaserScan, self.topics["laser"], SENSOR_QOS),
            "color": pub(Image, self.topics["color_image"], SENSOR_QOS),
            "color_info": pub(CameraInfo, self.topics["color_info"], SENSOR_QOS),
        }
        if params["publish_compressed"]:
            self._pubs["compressed"] = pub(CompressedImage, self.topics["color_compressed"], SENSOR_QOS)
        if params["publish_depth"]:
            self._pubs["depth"] = pub(Image, self.topics["depth_image"], SENSOR_QOS)
            self._pubs["depth_info"] = pub(CameraInfo, self.topics["depth_info"], SENSOR_QOS)
        if params["backend"] == "sim":
            self._pubs["sim_pose"] = pub(Odometry, "/sim/robot_pose", RELIABLE_SENSOR_QOS)
            self._pubs["sim_visitors"] = pub(PersonDetection, "/sim/visitors", RELIABLE_SENSOR_QOS)
            self._pubs["sim_leds"] = pub(DiagnosticStatus, "/sim/leds", RELIABLE_SENSOR_QOS)
            self._pubs["sim_faces"] = pub(FaceDetection, "/sim/face_detection/data", RELIABLE_SENSOR_QOS)
        group = ReentrantCallbackGroup()
        self._bridge_services = [
            self.create_service(LoadAudioFile, "/naoqi_driver/load_audio_file", self._load_audio, callback_group=group),
            self.create_service(UnloadAudioFile, "/naoqi_driver/unload_audio_file", self._unload_audio,
                                callback_group=group),
            self.create_service(SendAudioBuffer, "/naoqi_driver/send_audio_buffer", self._send_audio,
                                callback_group=group),
            self.create_service(Trigger, "/naoqi_driver/reset_odometry", self._reset_odometry, callback_group=group),
        ]
        self._action_servers = [
            DecActionServer(self, RunLed, "/naoqi_driver/run_led", self._run_led, validate=self._check_led,
                            preempt=False, callback_group=group),
            DecActionServer(self, PlayAudio, "/naoqi_driver/play_audio", self._play_audio,
                            validate=self._check_play, preempt=True, callback_group=group,
                            failure_fields={"status": "failed"}),
            DecActionServer(self, SpeechWithFeedback, "/naoqi_driver/speech_with_feedback", self._speak_feedback,
                            validate=self._check_speech, preempt=False, callback_group=group),
        ]
        self.debug(f"topics: {self.topics}")

    def _make_backend(self, params: dict[str, Any]) -> RobotBackend:
        if params["backend"] == "naoqi":
            from .naoqi_backend import NaoqiBackend
            url = f"{params['transport']}://{params['robot_ip']}:{params['port']}"
            self.get_logger().info(f"naoqi backend: robot at {url}" + (f" as {params['user']}" if params["user"] else ""))
            return NaoqiBackend(url, params["user"], params["password"], log=self._log,
                                reconnect_max_delay=params["reconnect_max_delay"],
                                camera_size=(params["camera_width"], params["camera_height"]),
                                camera_fps=int(params["camera_fps"] or 1), cameras=params["camera_fps"] > 0,
                                call_timeout=params["call_timeout"])
        from pepper_sim.backend import SimBackend
        from pepper_sim.scenario import load_scenario
        from pepper_sim.scene import load_scene
        scenario_path = resolve_config_path(params["scenario"], "sim", (".yaml",))
        scenario = load_scenario(scenario_path)
        if params["seed"] >= 0:
            scenario.seed = params["seed"]
        scene = load_scene(resolve_config_path(scenario.scene, "sim", (".yaml",))
                           if not Path(scenario.scene).is_absolute() else Path(scenario.scene))
        out = params["output_dir"] or os.environ.get("DEC_RUN_DIR")
        if not out:
            from dec_common.paths import workspace_root
            out = str(workspace_root() / "runs" / (time.strftime("%Y%m%d-%H%M%S") + "-naoqi_bridge"))
        self.output_dir = Path(out)
        self.get_logger().info(f"sim backend: scenario '{scenario.name}' ({len(scenario.visitors)} visitors), "
                               f"robot audio to {self.output_dir / 'robot_audio'}")
        return SimBackend(scene, scenario, self.output_dir, camera_type=params["camera_type"],
                          width=params["camera_width"], height=params["camera_height"],
                          physics_rate=params["physics_rate"], odom_scale_error=params["odom_scale_error"],
                          odom_yaw_drift=params["odom_yaw_drift"], odom_noise=params["odom_noise"],
                          mic_chunk_frames=params["audio_chunk_frames"], visitor_gain=params["visitor_gain"],
                          speaker_echo_gain=params["speaker_echo_gain"], render_scale=params["render_scale"])

    def _log(self, level: str, text: str) -> None:
        # one call site per severity: rclpy refuses a call site whose severity changes
        if level == "warn":
            self.get_logger().warning(text)
        elif level == "error":
            self.get_logger().error(text)
        else:
            self.get_logger().info(text)

    def start(self) -> None:
        p = self.params
        group = ReentrantCallbackGroup()
        gate = self._gate.wrap
        self._subs = [
            self.create_subscription(JointAnglesWithSpeed, self.topics["joint_angles"],
                                     gate(self._on_joint_angles), COMMAND_QOS, callback_group=group),
            self.create_subscription(JointAnglesTrajectory, self.topics["joint_angles_trajectory"],
                                     gate(self._on_trajectory), COMMAND_QOS, callback_group=group),
            self.create_subscription(Twist, self.topics["cmd_vel"], gate(self._on_cmd_vel), COMMAND_QOS,
                                     callback_group=group),
            self.create_subscription(String, self.topics["speech"], gate(self._on_speech), COMMAND_QOS,
                                     callback_group=group),
        ]
        if p["backend"] == "sim" and p["robot_speech_events_topic"]:
            self._subs.append(self.create_subscription(TourEvent, p["robot_speech_events_topic"],
                                                       gate(self._on_tour_event), COMMAND_QOS, callback_group=group))

        def timer(rate, callback):
            if rate > 0:
                self._bridge_timers.append(self.create_timer(1.0 / rate, gate(callback),
                                                      callback_group=MutuallyExclusiveCallbackGroup()))

        # joint states and odometry keep their rate in their own threads (executor timers drop ticks
        # while a camera frame is being rendered)
        self._loops = [PeriodicThread(p["joint_states_rate"], self._publish_joint_states, "joint_states",
                                      on_error=self._loop_error).start(),
                       PeriodicThread(p["odom_rate"], self._publish_odometry, "odometry",
                                      on_error=self._loop_error).start()]
        timer(p["laser_rate"], self._publish_laser)
        timer(p["camera_fps"], self._publish_camera)
        timer(10.0, self._watchdog)
        if p["backend"] == "sim":
            timer(10.0, self._publish_ground_truth)
        self._speech_thread = threading.Thread(target=self._speech_worker, daemon=True)
        self._speech_thread.start()
        self._gate.open()

    def _loop_error(self, exc: BaseException) -> None:
        self.get_logger().error(f"publishing loop: {type(exc).__name__}: {exc}", throttle_duration_sec=5.0)

    def stop(self) -> None:
        # no new callback starts; one still running (a camera frame being rendered in another executor
        # thread) finishes before anything it uses goes
        if not self._gate.close(timeout=5.0):
            self.get_logger().warning("a sensor callback was still running 5 s after deactivation")
        for loop in self._loops:
            loop.stop()
        self._loops = []
        for t in self._bridge_timers:
            self.destroy_timer(t)
        for s in self._subs:
            self.destroy_subscription(s)
        self._bridge_timers, self._subs = [], []
        self._speech_queue.put(None)
        if self._speech_thread is not None:
            self._speech_thread.join(timeout=10.0)
            self._speech_thread = None
        for server in self._action_servers:
            server.stop_active()
        self._safe(lambda: self.backend.move(0.0, 0.0, 0.0), "stop the base")

    def release(self) -> None:
        for server in self._action_servers:
            server.destroy()
        for srv in self._bridge_services:
            self.destroy_service(srv)
        for p in self._pubs.values():
            self.destroy_lifecycle_publisher(p)
        self._action_servers, self._bridge_services, self._pubs = [], [], {}
        if self.backend is not None:
            self.backend.stop()
            self.backend = None
        self._audio_files.clear()

    def _poll(self, call, what: str):
        """A periodic read: skipped quietly while the robot is not connected (the connection logs that)."""
        if self.backend is None or not self.backend.connected:
            return None
        return self._safe(call, what)

    def _safe(self, call, what: str):
        """Run a backend call; a failure is logged (throttled), never raised into a callback."""
        try:
            return call()
        except BackendError as exc:
            self.get_logger().warning(f"{what}: {exc}", throttle_duration_sec=5.0)
        except Exception as exc:  # a robot that answers nonsense must not take the node down
            self.get_logger().error(f"{what}: {type(exc).__name__}: {exc}", throttle_duration_sec=5.0)
        return None

    # ================================================================== commands
    def _current_angles(self) -> dict[str, float]:
        names, positions, _ = self._safe(self.backend.joint_states, "read joint angles") or ([], [], [])
        return dict(zip(names, positions))

    def _on_joint_angles(self, msg: JointAnglesWithSpeed) -> None:
        relative = bool(msg.relative)
        check = check_command(list(msg.joint_names), list(msg.joint_angles), relative,
                              self._current_angles() if relative else None)
        if not check.ok:
            self.get_logger().error(f"joint_angles rejected: {'; '.join(check.rejected)}")
            return
        for note in check.clamped:
            self.get_logger().warning(f"joint_angles clamped to the joint limits: {note}")
        speed = float(msg.speed)
        if math.isnan(speed) or speed <= 0:
            self.get_logger().error(f"joint_angles rejected: speed {speed} must be in (0, 1]")
            return
        self._safe(lambda: self.backend.set_angles(check.names, check.angles, min(speed, 1.0), relative),
                   "joint_angles")

    def _on_trajectory(self, msg: JointAnglesTrajectory) -> None:
        try:
            cmd = joint_trajectory(list(msg.joint_names), list(msg.joint_angles), list(msg.times),
                                   bool(msg.relative), self._current_angles())
        except CommandError as exc:
            self.get_logger().error(f"joint_angles_trajectory rejected: {exc}")
            return
        for note in cmd.clamped:
            self.get_logger().warning(f"joint_angles_trajectory clamped to the joint limits: {note}")
        duration = self._safe(lambda: self.backend.trajectory(cmd.names, cmd.keyframes, cmd.times, msg.use_bezier),
                              "joint_angles_trajectory")
        if duration is not None:
            self.debug(f"trajectory of {len(cmd.names)} joints, {duration:.2f} s, "
                       f"{'bezier' if msg.use_bezier else 'linear'}")

    def _on_cmd_vel(self, msg: Twist) -> None:
        values = (msg.linear.x, msg.linear.y, msg.angular.z)
        if any(math.isnan(v) or math.isinf(v) for v in values):
            self.get_logger().error(f"cmd_vel rejected: not a number in {values}")
            return
        self._last_cmd_vel = time.monotonic()
        self._base_moving = any(abs(v) > 1e-6 for v in values)
        self._safe(lambda: self.backend.move(*values), "cmd_vel")

    def _watchdog(self) -> None:
        timeout = self.params["cmd_vel_timeout"]
        if timeout > 0 and self._base_moving and time.monotonic() - self._last_cmd_vel > timeout:
            self._base_moving = False
            self.get_logger().warning(f"no cmd_vel for {timeout:.1f} s: stopping the base")
            self._safe(lambda: self.backend.move(0.0, 0.0, 0.0), "stop the base")

    def _on_speech(self, msg: String) -> None:
        text = msg.data.strip()
        if text:
            self._speech_queue.put(text)

    def _speech_worker(self) -> None:
        while True:
            text = self._speech_queue.get()
            if text is None:
                return
            self._safe(lambda: self.backend.say(text, should_stop=lambda: not self._gate.is_open), "speech")

    def _on_tour_event(self, msg: TourEvent) -> None:
        if msg.event == "robot_speech" and msg.message and hasattr(self.backend, "robot_said"):
            self.backend.robot_said(msg.message)

    # ================================================================== publishers
    def _header(self, frame: str, stamp: Optional[float] = None) -> Header:
        return Header(stamp=_stamp(stamp if stamp is not None else time.time()), frame_id=frame)

    def _publish_joint_states(self) -> None:
        state = self._poll(self.backend.joint_states, "joint_states")
        if state is None:
            return
        names, positions, velocities = state
        self._pubs["joint_states"].publish(JointState(header=self._header("base_link"), name=names,
                                                      position=[float(p) for p in positions],
                                                      velocity=[float(v) for v in velocities]))

    def _publish_odometry(self) -> None:
        odom = self._poll(self.backend.odometry, "odometry")
        if odom is None:
            return
        msg = Odometry(header=self._header("odom"), child_frame_id="base_footprint")
        msg.pose.pose.position.x, msg.pose.pose.position.y = float(odom.x), float(odom.y)
        q = yaw_quaternion(odom.theta)
        o = msg.pose.pose.orientation
        o.x, o.y, o.z, o.w = q
        msg.twist.twist.linear.x, msg.twist.twist.linear.y = float(odom.vx), float(odom.vy)
        msg.twist.twist.angular.z = float(odom.wz)
        self._pubs["odom"].publish(msg)

    def _publish_laser(self) -> None:
        ranges = self._poll(self.backend.laser, "laser")
        if ranges is None:
            return
        angles = getattr(self.backend, "laser_angles", None)
        msg = LaserScan(header=self._header("base_footprint"), range_min=0.1,
                        range_max=float(getattr(self.backend, "laser_range", 5.0)))
        msg.angle_min, msg.angle_max = float(angles[0]), float(angles[-1])
        msg.angle_increment = float(angles[1] - angles[0])
        msg.scan_time = 1.0 / max(self.params["laser_rate"], 1e-3)
        msg.ranges = [float(r) for r in ranges]
        self._pubs["laser"].publish(msg)

    def _camera_info(self, header: Header, width: int, height: int) -> CameraInfo:
        model = getattr(self.backend, "camera_model", None)
        info = CameraInfo(header=header, width=width, height=height, distortion_model="plumb_bob",
                          d=[0.0] * 5)
        if model is not None:
            k = model.K()
        else:  # a real Pepper's top camera from its field of view
            from pepper_sim.camera import PEPPER_FRONT_FOV, CameraModel
            k = CameraModel(width, height, *PEPPER_FRONT_FOV).K()
        info.k = k
        info.r = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
        info.p = [k[0], 0.0, k[2], 0.0, 0.0, k[4], k[5], 0.0, 0.0, 0.0, 1.0, 0.0]
        return info

    def _publish_camera(self) -> None:
        frame = self._poll(lambda: self.backend.camera("front"), "camera")
        if frame is None:
            return
        optical = "CameraTop_optical_frame" if self.params["camera_type"] == "pepper" else "camera_color_optical_frame"
        header = self._header(optical, frame.stamp)
        h, w = frame.rgb.shape[:2]
        self._pubs["color"].publish(Image(header=header, height=h, width=w, encoding="rgb8", step=w * 3,
                                          data=frame.rgb.tobytes()))
        self._pubs["color_info"].publish(self._camera_info(header, w, h))
        if "sim_faces" in self._pubs:   # ground truth in face_detection's format, for the image just sent
            self._pubs["sim_faces"].publish(FaceDetection(header=header, faces=[
                Face(label_id=f.id, centroid=Point(x=f.u, y=f.v, z=f.depth), width=float(f.width),
                     height=float(f.height), confidence=1.0, mutual_gaze=f.mutual_gaze, head_yaw=float(f.head_yaw))
                for f in frame.faces]))
        if "compressed" in self._pubs:
            import cv2
            ok, jpeg = cv2.imencode(".jpg", cv2.cvtColor(frame.rgb, cv2.COLOR_RGB2BGR),
                                    [cv2.IMWRITE_JPEG_QUALITY, self.params["jpeg_quality"]])
            if ok:
                self._pubs["compressed"].publish(CompressedImage(header=header, format="jpeg", data=jpeg.tobytes()))
        if "depth" in self._pubs and frame.depth_m is not None:
            mm = np.clip(frame.depth_m * 1000.0, 0, 65535).astype(np.uint16)
            dh, dw = mm.shape
            self._pubs["depth"].publish(Image(header=header, height=dh, width=dw, encoding="16UC1", step=dw * 2,
                                              data=mm.tobytes()))
            self._pubs["depth_info"].publish(self._camera_info(header, dw, dh))

    def _on_microphones(self, samples: np.ndarray, rate: int, channel_map: list) -> None:
        self._gate.run(self._publish_audio, samples, rate, channel_map)

    def _publish_audio(self, samples: np.ndarray, rate: int, channel_map: list) -> None:
        pub = self._pubs.get("audio")
        if pub is None:
            return
        msg = AudioBuffer(header=self._header("Head"), frequency=rate, channel_map=channel_map)
        msg.data = array.array("h", samples.astype(np.int16).tobytes())
        pub.publish(msg)

    def _publish_ground_truth(self) -> None:
        truth = self.backend.ground_truth()
        if not truth:
            return
        x, y, theta = truth["robot"]
        pose = Odometry(header=self._header("map"), child_frame_id="base_footprint")
        pose.pose.pose.position.x, pose.pose.pose.position.y = float(x), float(y)
        o = pose.pose.pose.orientation
        o.x, o.y, o.z, o.w = yaw_quaternion(theta)
        self._pubs["sim_pose"].publish(pose)
        people = PersonDetection(header=self._header("map"))
        for v in truth["visitors"]:
            people.persons.append(Person(label_id=v["id"], class_name=v["view"],
                                         confidence=1.0 if v["looks_at_robot"] else 0.5,
                                         position=Point(x=float(v["x"]), y=float(v["y"]), z=float(v["height"])),
                                         centroid=Point(x=math.nan, y=math.nan, z=math.nan)))
        self._pubs["sim_visitors"].publish(people)
        leds = self.backend.leds()
        self._pubs["sim_leds"].publish(DiagnosticStatus(
            name="leds", message=f"{sum(1 for c in leds.values() if any(c))} of {len(leds)} lit",
            values=[KeyValue(key=k, value=" ".join(f"{c:.3f}" for c in rgb)) for k, rgb in leds.items()]))

    # ================================================================== services
    def _load_audio(self, request: LoadAudioFile.Request, response: LoadAudioFile.Response):
        data = bytes(request.audio_data)
        if len(data) > self.params["max_audio_file_bytes"]:
            response.success, response.message = False, (f"audio_data is {len(data)} bytes; the limit is "
                                                         f"{self.params['max_audio_file_bytes']}")
            return response
        try:
            samples, rate = read_wav(data)
        except AudioError as exc:
            response.success, response.message = False, f"audio_data: {exc}"
            return response
        file_id = f"audio_{next(self._file_ids)}"
        self._audio_files[file_id] = (samples, rate)
        response.success, response.file_id = True, file_id
        response.message = f"{len(samples) / rate:.2f} s at {rate} Hz, {samples.shape[1]} channel(s)"
        self.debug(f"loaded {file_id}: {response.message}")
        return response

    def _unload_audio(self, request: UnloadAudioFile.Request, response: UnloadAudioFile.Response):
        if self._audio_files.pop(request.file_id, None) is None:
            response.success, response.message = False, f"no loaded file with id '{request.file_id}'"
        else:
            response.success, response.message = True, f"unloaded {request.file_id}"
        return response

    def _send_audio(self, request: SendAudioBuffer.Request, response: SendAudioBuffer.Response):
        pcm = np.asarray(request.audio_data, dtype=np.int16)
        if pcm.size == 0 or pcm.size % 2:
            response.success, response.message = False, (f"audio_data must be stereo interleaved (an even, "
                                                         f"non-zero number of samples), got {pcm.size}")
            return response
        if pcm.size // 2 > 16384:
            response.success, response.message = False, f"{pcm.size // 2} frames; at most 16384 per call"
            return response
        try:
            self.backend.stream(pcm.reshape(-1, 2))
        except BackendError as exc:
            response.success, response.message = False, str(exc)
            return response
        response.success, response.message = True, f"{pcm.size // 2} frames queued"
        return response

    def _reset_odometry(self, request: Trigger.Request, response: Trigger.Response):
        try:
            self.backend.reset_odometry()
            response.success, response.message = True, "odometry reset to the current pose"
        except BackendError as exc:
            response.success, response.message = False, str(exc)
        return response

    # ================================================================== actions
    @staticmethod
    def _check_led(goal) -> Optional[str]:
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

    def _run_led(self, ctx):
        g = ctx.goal
        try:
            self.backend.led(g.target, g.mode, (g.color.r, g.color.g, g.color.b), g.intensity, g.duration)
        except BackendError as exc:
            return False, str(exc), {}
        return True, f"{g.target} set", {}

    def _check_play(self, goal) -> Optional[str]:
        if goal.file_id not in self._audio_files:
            return f"no loaded file with id '{goal.file_id}' (load it with /naoqi_driver/load_audio_file)"
        if not 0.0 < goal.volume <= 1.0:
            return f"volume {goal.volume} must be in (0, 1]"
        if not -1.0 <= goal.pan <= 1.0:
            return f"pan {goal.pan} must be in -1..1"
        return None

    def _play_audio(self, ctx):
        samples, rate = self._audio_files[ctx.goal.file_id]
        left, right = pan_gains(ctx.goal.pan)
        mono = samples.mean(axis=1) if samples.shape[1] > 1 else samples[:, 0]
        stereo = np.stack([mono * left, mono * right], axis=1) * ctx.goal.volume
        total = 0.0
        while True:
            try:
                status, played = self.backend.play(stereo, rate, ctx.goal.file_id, lambda: ctx.stop_requested,
                                                   lambda pos: ctx.feedback(position_secs=float(total + pos)))
            except BackendError as exc:
                return False, str(exc), {"status": "failed", "played_secs": total}
            total += played
            if status != "completed" or not ctx.goal.loop or ctx.stop_requested:
                break
        status = "completed" if not ctx.stop_requested else "cancelled"
        return status == "completed", status, {"status": status, "played_secs": float(total)}

    @staticmethod
    def _check_speech(goal) -> Optional[str]:
        if not goal.say.strip():
            return "say is empty"
        if goal.body_language_mode not in ("", "contextual", "random", "disabled"):
            return f"body_language_mode '{goal.body_language_mode}' is not contextual, random or disabled"
        return None

    def _speak_feedback(self, ctx):
        ctx.feedback(force=True, started=True)
        try:
            self.backend.say(ctx.goal.say, animated=True, body_language=ctx.goal.body_language_mode or "contextual",
                             should_stop=lambda: ctx.stop_requested)
        except BackendError as exc:
            return False, str(exc), {}
        return not ctx.stop_requested, "spoken" if not ctx.stop_requested else "stopped", {}


def main(args: Optional[list[str]] = None) -> None:
    # robot calls block for up to call_timeout: enough threads that commands are never starved by sensors
    spin_node(NaoqiBridgeNode, args, threads=8)


if __name__ == "__main__":
    main()
