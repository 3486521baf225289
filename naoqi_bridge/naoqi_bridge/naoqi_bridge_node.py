"""naoqi_bridge: the only node that touches the robot. naoqi_driver2's ROS interface plus the DEC fork's
additions, over a simulated Pepper (backend: sim, from pepper_sim) or a real one through libqi (backend: naoqi).
The ROS layer only: the work is in commands, audio_files, streams and conversions."""
from __future__ import annotations

from typing import Any, Optional

from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, Imu, JointState, LaserScan, Range
from std_msgs.msg import String
from std_srvs.srv import Trigger

from dec_common.action_server import DecActionServer
from dec_common.callback_gate import CallbackGate
from dec_common.lifecycle_node import DecLifecycleNode, spin_node
from dec_common.periodic import PeriodicThread
from dec_common.robot_backend import RobotBackend
from dec_interfaces.msg import FaceDetection, PersonDetection, TourEvent
from naoqi_bridge_msgs.action import PlayAudio, RunLed, SpeechWithFeedback
from naoqi_bridge_msgs.msg import AudioBuffer, FadeRGB, JointAnglesTrajectory, JointAnglesWithSpeed
from naoqi_bridge_msgs.srv import LoadAudioFile, SendAudioBuffer, UnloadAudioFile

from .audio_files import AudioFiles, stream_frames
from .commands import (
    BaseWatchdog,
    CommandError,
    SpeechQueue,
    backend_call,
    joint_angles,
    joint_trajectory,
    led_goal_error,
    play_goal_error,
    run_led,
    speak,
    speech_goal_error,
)
from .guarded import GuardedCalls
from .parameters import PARAMETERS as BRIDGE_PARAMETERS
from .streams import SensorStreams

try:
    from tf2_msgs.msg import TFMessage
except ImportError:   # the workspace's tf2_msgs package not built: no tf, the topics still work
    TFMessage = None

#: publisher key: (type, registry name, compressed stream); conversions build messages under the same keys
PUBLISHERS = {
    "joint_states": (JointState, "joint_states", False), "odom": (Odometry, "odom", False),
    "audio": (AudioBuffer, "audio", False), "laser": (LaserScan, "laser", False),
    "color": (Image, "color_image", False), "color_info": (CameraInfo, "color_info", False),
    "compressed": (CompressedImage, "color_image", True),
    "depth": (Image, "depth_image", False), "depth_info": (CameraInfo, "depth_info", False),
    "sim_pose": (Odometry, "sim_robot_pose", False), "sim_visitors": (PersonDetection, "sim_visitors", False),
    "sim_leds": (DiagnosticStatus, "sim_leds", False), "sim_faces": (FaceDetection, "sim_faces", False),
    "sim_contacts": (DiagnosticStatus, "sim_contacts", False),
    "imu_torso": (Imu, "imu_torso", False), "imu_base": (Imu, "imu_base", False),
    "sonar_front": (Range, "sonar_front", False), "sonar_back": (Range, "sonar_back", False),
    "contacts": (KeyValue, "contacts", False),
}
if TFMessage is not None:
    PUBLISHERS.update({"tf": (TFMessage, "tf", False), "tf_static": (TFMessage, "tf_static", False)})
GROUND_TRUTH = ("sim_pose", "sim_visitors", "sim_leds", "sim_faces", "sim_contacts")


class NaoqiBridgeNode(DecLifecycleNode):
    """The robot's ROS interface (see the package README for every topic, service and action)."""

    PARAMETERS = BRIDGE_PARAMETERS

    def __init__(self, **kwargs: Any):
        super().__init__("naoqi_bridge", **kwargs)
        self.backend: Optional[RobotBackend] = None
        self._pubs: dict = {}
        self._gate, self._calls = CallbackGate(), GuardedCalls(self.get_logger(), lambda: self.backend)
        self._action_servers, self._bridge_services, self._subs, self._bridge_timers, self._loops = [], [], [], [], []
        self._audio, self._base = AudioFiles(0), BaseWatchdog()
        self._speech = SpeechQueue(lambda text: self._calls.safe(lambda: self.backend.say(
            text, should_stop=lambda: not self._gate.is_open), "speech"))

    # ================================================================== lifecycle hooks
    def acquire(self, params: dict[str, Any]) -> None:
        if params["backend"] == "naoqi":
            from .naoqi_backend import NaoqiBackend as Backend
        else:
            from pepper_sim.backend import SimBackend as Backend
        self.backend = Backend.from_params(params, self._calls.log)
        self._streams = SensorStreams(self.backend, self._calls.poll, self._publish, params, self._wanted)
        self.backend.set_microphone_callback(lambda *block: self._gate.run(self._streams.microphones, *block))
        self.backend.start()
        self._audio.max_bytes = params["max_audio_file_bytes"]
        wanted = {"compressed": params["publish_compressed"], "depth": params["publish_depth"],
                  "depth_info": params["publish_depth"], **{k: self.backend.has_ground_truth for k in GROUND_TRUTH}}
        self._pubs = {key: self.create_lifecycle_publisher(kind, self.interface(logical, compressed),
                                                           self.interface_qos(logical))
                      for key, (kind, logical, compressed) in PUBLISHERS.items() if wanted.get(key, True)}
        group = ReentrantCallbackGroup()
        services = ((LoadAudioFile, "load_audio_file", self._load_audio),
                    (UnloadAudioFile, "unload_audio_file", self._unload_audio),
                    (SendAudioBuffer, "send_audio_buffer", self._send_audio),
                    (Trigger, "reset_odometry", self._reset_odometry))
        self._bridge_services = [self.create_service(kind, self.interface(key), callback, callback_group=group)
                                 for kind, key, callback in services]
        self._action_servers = [
            DecActionServer(self, RunLed, self.interface("run_led"), lambda ctx: run_led(self.backend, ctx.goal),
                            validate=led_goal_error, preempt=False, concurrent=True,   # fades of several LEDs
                            callback_group=group),
            DecActionServer(self, PlayAudio, self.interface("play_audio"), self._play_audio, preempt=True,
                            validate=lambda goal: play_goal_error(goal, self._audio), callback_group=group,
                            failure_fields={"status": "failed"}),
            DecActionServer(self, SpeechWithFeedback, self.interface("speech_with_feedback"), self._speak_feedback,
                            validate=speech_goal_error, preempt=False, callback_group=group)]

    def start(self) -> None:
        p, gate, group = self.params, self._gate.wrap, ReentrantCallbackGroup()
        subscriptions = [(JointAnglesWithSpeed, "joint_angles", self._on_joint_angles),
                         (JointAnglesTrajectory, "joint_angles_trajectory", self._on_trajectory),
                         (Twist, "cmd_vel", self._on_cmd_vel), (String, "speech", self._on_speech),
                         (FadeRGB, "led_fade", self._on_led_fade)]
        if p["hear_robot_speech"]:
            subscriptions.append((TourEvent, "tour_events", self._on_tour_event))
        self._subs = [self.create_subscription(kind, self.interface(logical), gate(callback),
                                               self.interface_qos(logical), callback_group=group)
                      for kind, logical, callback in subscriptions]
        # joint states and odometry keep their rate in their own threads (executor timers drop ticks
        # while a camera frame is being rendered)
        self._loops = [PeriodicThread(rate, callback, name, on_error=self._loop_error).start() for rate, callback, name
                       in ((p["joint_states_rate"], self._streams.joint_states, "joint_states"),
                           (p["odom_rate"], self._streams.odometry, "odometry"))]
        truth_rate = 10.0 if self.backend.has_ground_truth else 0.0
        tf_rate = p["tf_rate"] if "tf" in self._pubs else 0.0
        if "tf_static" in self._pubs:
            self._streams.static_frames()
        timers = ((p["laser_rate"], self._streams.laser), (p["camera_fps"], self._streams.camera),
                  (tf_rate, self._streams.joint_frames),
                  (p["imu_rate"], self._streams.robot_sensors),
                  (10.0, self._watchdog), (truth_rate, self._streams.ground_truth))
        self._bridge_timers = [self.create_timer(1.0 / rate, gate(callback),
                                                 callback_group=MutuallyExclusiveCallbackGroup())
                               for rate, callback in timers if rate > 0]
        # a real robot wakes up (NAOqi refuses motion while it rests)
        self._calls.safe(lambda: self.backend.activate(True), "wake the robot up")
        self._speech.start()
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
        for timer in self._bridge_timers:
            self.destroy_timer(timer)
        for sub in self._subs:
            self.destroy_subscription(sub)
        self._loops, self._bridge_timers, self._subs = [], [], []
        self._speech.stop(timeout=10.0)
        for server in self._action_servers:
            server.stop_active()
        self._calls.safe(lambda: self.backend.move(0.0, 0.0, 0.0), "stop the base")
        self._calls.safe(lambda: self.backend.activate(False), "put the robot to rest")

    def release(self) -> None:
        for server in self._action_servers:
            server.destroy()
        for srv in self._bridge_services:
            self.destroy_service(srv)
        for pub in self._pubs.values():
            self.destroy_lifecycle_publisher(pub)
        self._action_servers, self._bridge_services, self._pubs = [], [], {}
        if self.backend is not None:
            self.backend.stop()
            self.backend = None
        self._audio.clear()

    # ================================================================== commands
    def _current_angles(self) -> dict[str, float]:
        names, positions, _ = self._calls.safe(self.backend.joint_states, "read joint angles") or ([], [], [])
        return dict(zip(names, positions))

    def _on_joint_angles(self, msg: JointAnglesWithSpeed) -> None:
        cmd = self._calls.checked("joint_angles", lambda: joint_angles(
            msg.joint_names, msg.joint_angles, msg.speed, bool(msg.relative),
            self._current_angles() if msg.relative else None))
        if cmd is not None:
            self._calls.safe(lambda: self.backend.set_angles(cmd.names, cmd.angles, cmd.speed, cmd.relative),
                             "joint_angles")

    def _on_trajectory(self, msg: JointAnglesTrajectory) -> None:
        cmd = self._calls.checked("joint_angles_trajectory", lambda: joint_trajectory(
            list(msg.joint_names), list(msg.joint_angles), list(msg.times), bool(msg.relative), self._current_angles()))
        duration = cmd and self._calls.safe(lambda: self.backend.trajectory(
            cmd.names, cmd.keyframes, cmd.times, msg.use_bezier), "joint_angles_trajectory")
        if duration is not None:
            self.debug(f"trajectory of {len(cmd.names)} joints, {duration:.2f} s, "
                       f"{'bezier' if msg.use_bezier else 'linear'}")

    def _on_cmd_vel(self, msg: Twist) -> None:
        values = (msg.linear.x, msg.linear.y, msg.angular.z)
        try:
            self._base.command(values)
        except CommandError as exc:
            self.get_logger().error(f"cmd_vel rejected: {exc}")
            return
        self._calls.safe(lambda: self.backend.move(*values), "cmd_vel")

    def _watchdog(self) -> None:
        if self._base.expired(self.params["cmd_vel_timeout"]):
            self.get_logger().warning(f"no cmd_vel for {self.params['cmd_vel_timeout']:.1f} s: stopping the base")
            self._calls.safe(lambda: self.backend.move(0.0, 0.0, 0.0), "stop the base")

    def _on_led_fade(self, msg: FadeRGB) -> None:
        """A fade nobody waits for (the eye cascade: one message per step, no goal); a refused one is logged."""
        duration = msg.fade_duration.sec + msg.fade_duration.nanosec * 1e-9
        mode = RunLed.Goal.MODE_RGB_FADE if duration > 0 else RunLed.Goal.MODE_RGB
        goal = RunLed.Goal(target=msg.led_name, mode=mode, color=msg.color, duration=float(duration))
        reason = led_goal_error(goal)
        if reason is not None:
            self.get_logger().warning(f"led_fade refused: {reason}", throttle_duration_sec=5.0)
            return
        rgb = (msg.color.r, msg.color.g, msg.color.b)
        self._calls.safe(lambda: self.backend.led(goal.target, goal.mode, rgb, 1.0, goal.duration), "led_fade")

    def _on_speech(self, msg: String) -> None:
        self._speech.put(msg.data)

    def _on_tour_event(self, msg: TourEvent) -> None:
        if msg.event == "robot_speech" and msg.message:
            self.backend.robot_said(msg.message)

    # ================================================================== publishers
    def _wanted(self, key: str) -> bool:
        """Whether the publisher of this key has a subscriber."""
        pub = self._pubs.get(key)
        return pub is not None and pub.get_subscription_count() > 0

    def _publish(self, messages: dict) -> None:
        """Each message on the publisher of its key (keys without a publisher are not wanted)."""
        for key, msg in messages.items():
            if key in self._pubs:
                self._pubs[key].publish(msg)

    # ================================================================== services
    def _load_audio(self, request: LoadAudioFile.Request, response: LoadAudioFile.Response):
        response.success, response.file_id, response.message = self._audio.load(bytes(request.audio_data))
        if response.success:
            self.debug(f"loaded {response.file_id}: {response.message}")
        return response

    def _unload_audio(self, request: UnloadAudioFile.Request, response: UnloadAudioFile.Response):
        response.success, response.message = self._audio.unload(request.file_id)
        return response

    def _send_audio(self, request: SendAudioBuffer.Request, response: SendAudioBuffer.Response):
        frames, response.message = stream_frames(request.audio_data)
        if frames is not None:
            response.success, response.message = backend_call(lambda: self.backend.stream(frames), response.message)
        return response

    def _reset_odometry(self, request: Trigger.Request, response: Trigger.Response):
        response.success, response.message = backend_call(self.backend.reset_odometry,
                                                          "odometry reset to the current pose")
        return response

    # ================================================================== actions
    def _play_audio(self, ctx):
        g = ctx.goal
        return self._audio.play(self.backend, g.file_id, g.volume, g.pan, g.loop, lambda: ctx.stop_requested,
                                lambda position: ctx.feedback(position_secs=position))

    def _speak_feedback(self, ctx):
        ctx.feedback(force=True, started=True)   # the goal is being spoken
        return speak(self.backend, ctx.goal, lambda: ctx.stop_requested,
                     lambda word, bookmark: ctx.feedback(force=True, started=True, current_word=word,
                                                         bookmark=bookmark))


def main(args: Optional[list[str]] = None) -> None:
    # robot calls block for up to call_timeout: enough threads that commands are never starved by sensors
    spin_node(NaoqiBridgeNode, args, threads=8)


if __name__ == "__main__":
    main()
