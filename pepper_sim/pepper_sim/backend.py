"""The simulated Pepper: joints, base, cameras, laser, microphones, speakers and LEDs (no rclpy)."""
from __future__ import annotations

import math
import os
import threading
import time
from pathlib import Path
from typing import Any, Optional

import numpy as np

from dec_common.audio import espeak
from dec_common.mic_array import render_in_room
from dec_common.occupancy_map import resolve_map_yaml
from dec_common.paths import resolve_config_path, workspace_root
from dec_common.pepper import PEPPER_LASER, REST_POSE, CameraModel, LaserGeometry, colour_camera
from dec_common.robot_backend import (
    BackendError,
    CameraFrame,
    Contact,
    GroundTruth,
    ImuReading,
    LaserReading,
    Log,
    Odometry,
    RobotBackend,
    VisitorTruth,
)
from dec_common.speech_words import WordProgress, spoken_text

from .audio import CHANNEL_MAP, MIC_RATE, MicrophoneSim, SpeakerSim
from .base import BaseSim
from .camera import Billboard, FaceTruth, Renderer, camera_pose, laser_scan, project_faces
from .joints import JointSim
from .leds import LedState
from .run_record import SimRecord
from .scenario import Scenario, ScenarioRunner, load_scenario, place_scenario, with_obstacles
from .scene import Scene, face_in_texture, load_scene, scene_from_environment, view_head_angles, visitor_texture

WHEEL_RADIUS = 0.07
#: seconds to wait for the robot's audio to start before a visitor takes an utterance as said
ROBOT_AUDIO_WAIT = 3.0
#: a pause this long in the robot's audio ends its turn (s): a visitor does not answer in the short gaps
#: between sentences or streamed buffers a loaded machine leaves, but once the robot has stopped speaking
ROBOT_TURN_PAUSE = 0.8
#: robot audio that began this long before the robot_speech event (a late event) is still that utterance's
AUDIO_LEAD = 0.3
GRAVITY = 9.80665
PEPPER_VOICE = "en-us+m3"
#: visitors are circles of this radius for the base's collisions and the laser (m)
VISITOR_RADIUS = 0.22
#: the run folder's list of the base's contacts, a line each
CONTACTS_FILE = "contacts.tsv"


class SimBackend(RobotBackend):
    """A kinematic Pepper in the scenario's exhibition room, stepped by its own thread."""

    name = "sim"

    def __init__(self, scene: Scene, scenario: Scenario, run_dir: Optional[Path], camera_type: str = "pepper",
                 width: int = 640, height: int = 480, physics_rate: float = 100.0, odom_scale_error: float = 0.0,
                 odom_yaw_drift: float = 0.0, odom_noise: float = 0.0, mic_chunk_frames: int = 4096,
                 laser: LaserGeometry = PEPPER_LASER, visitor_gain: float = 0.6,
                 speaker_echo_gain: float = 0.0, render_scale: float = 0.5):
        scene = with_obstacles(scene, scenario.obstacles)
        self.scene = scene
        self.scenario = scenario
        self.runner = ScenarioRunner(scenario)
        self.joints = JointSim()
        self.base = BaseSim(room=scene.room, odom_scale_error=odom_scale_error, odom_yaw_drift=odom_yaw_drift,
                            odom_noise=odom_noise, seed=scenario.seed)
        self.base.place(*scenario.robot_start)
        self.camera_type = camera_type
        self.front_camera = colour_camera(camera_type, width, height)
        self.renderer = Renderer(scene, self.front_camera, background_scale=render_scale)
        self._last_render: Optional[tuple] = None   # (camera pose and billboards, (rgb, depth))
        self._heard: list[list] = []      # [text, when the robot began saying it] (monotonic s)
        self.mic = MicrophoneSim(noise_rms=scenario.room_noise, seed=scenario.seed, chunk_frames=mic_chunk_frames)
        self.speakers = SpeakerSim(Path(run_dir) / "robot_audio" if run_dir else None,
                                   on_sound=self._echo if speaker_echo_gain > 0 else None)
        self.speaker_echo_gain = speaker_echo_gain
        self.record = SimRecord(run_dir)       # true poses and visitors' audio for the tour report
        self.visitor_gain = visitor_gain
        self.run_dir = Path(run_dir) if run_dir else None
        self.led_state = LedState()
        self.physics_dt = 1.0 / physics_rate
        self.laser_shape = laser
        self.laser_angles = laser.angles()
        self.wheels = {"WheelFL": 0.0, "WheelFR": 0.0, "WheelB": 0.0}
        self._lock = threading.RLock()
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None
        self._mic_callback = None
        self._t_start = 0.0
        self.sim_time = 0.0
        # time.time() of the physics state: readings carry it, so that their stamps match the state they
        # describe however late a loaded machine gets round to publishing them
        self.state_stamp = time.time()
        self._wall_offset = time.time() - time.monotonic()
        self._base_accel = (0.0, 0.0)

    @classmethod
    def from_params(cls, params: dict[str, Any], log: Log) -> "SimBackend":
        """The scenario, its scene and the run folder from the bridge's parameters (pepper_sim.parameters)."""
        scenario = load_scenario(resolve_config_path(params["scenario"], "sim", (".yaml",)))
        if params["seed"] >= 0:
            scenario.seed = params["seed"]
        if bool(params["map_yaml"]) != bool(params["environment_knowledge_base"]):
            raise ValueError("the simulated world from a map needs both map_yaml and environment_knowledge_base "
                             f"(got map_yaml '{params['map_yaml']}', environment_knowledge_base "
                             f"'{params['environment_knowledge_base']}'; the tour profiles' --set map=... "
                             "--set environment=... set both)")
        if params["map_yaml"]:
            scene = scene_from_environment(
                resolve_map_yaml(params["map_yaml"]),
                resolve_config_path(params["environment_knowledge_base"], "tour", (".yaml",)))
            scenario.scene = f"{scene.room.source} + {scene.environment}"
        else:
            scene = load_scene(resolve_config_path(scenario.scene, "sim", (".yaml",))
                               if not Path(scenario.scene).is_absolute() else Path(scenario.scene))
        place_scenario(scenario, scene)
        out = params["output_dir"] or os.environ.get("DEC_RUN_DIR")
        if not out:
            out = str(workspace_root() / "runs" / (time.strftime("%Y%m%d-%H%M%S") + "-naoqi_bridge"))
        output_dir = Path(out)
        log("info", f"sim backend: scenario '{scenario.name}' ({len(scenario.visitors)} visitors), "
                    f"robot audio to {output_dir / 'robot_audio'}")
        return cls(scene, scenario, output_dir, camera_type=params["camera_type"],
                   width=params["camera_width"], height=params["camera_height"],
                   physics_rate=params["physics_rate"], odom_scale_error=params["odom_scale_error"],
                   odom_yaw_drift=params["odom_yaw_drift"], odom_noise=params["odom_noise"],
                   mic_chunk_frames=params["audio_chunk_frames"], visitor_gain=params["visitor_gain"],
                   speaker_echo_gain=params["speaker_echo_gain"], render_scale=params["render_scale"])

    # ------------------------------------------------------------------ lifecycle
    def start(self) -> None:
        self._stop.clear()
        self._t_start = time.monotonic()
        self.sim_time = 0.0
        self.record.world(self.scenario.name, self.scenario.scene, self.scene.room.source, self.scene.exhibits,
                          self.scenario.robot_start,
                          [dict(zip(("x_min", "y_min", "x_max", "y_max"), box)) for box in self.scenario.obstacles],
                          speakers_t0_wall=time.time() - (time.monotonic() - self.speakers._t0))
        threading.Thread(target=self._presynthesize, daemon=True).start()
        self._thread = threading.Thread(target=self._physics, name="sim-physics", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
            self._thread = None
        self.base.command(0.0, 0.0, 0.0)
        self.speakers.close()

    def _presynthesize(self) -> None:
        for v in self.scenario.visitors:
            for utt in v.says + v.answers:
                if self._stop.is_set():
                    return
                try:
                    self.mic.synthesize(utt.text, v.voice)
                except Exception:
                    pass  # synthesised again (and reported) when due

    def _physics(self) -> None:
        next_t = time.monotonic()
        mic_period = self.mic.chunk_frames / MIC_RATE
        next_mic = next_t + mic_period
        while not self._stop.is_set():
            now = time.monotonic()
            if now < next_t:
                self._stop.wait(next_t - now)   # one wake-up per step, not a 5 ms poll
                continue
            next_t += self.physics_dt
            if now - next_t > 0.5:  # far behind (suspended): skip instead of catching up
                next_t = now + self.physics_dt
            with self._lock:
                # the state after this step is that of the step's scheduled end (a late step catches up)
                self.state_stamp = next_t + self._wall_offset
                self.joints.step(self.physics_dt)
                before = (self.base.true.vx, self.base.true.vy)
                contacts = self.step_base(self.physics_dt, now - self._t_start)
                b = self.base.true
                # the base IMU: dv/dt + w x v in the base frame
                self._base_accel = ((b.vx - before[0]) / self.physics_dt - b.wz * b.vy,
                                    (b.vy - before[1]) / self.physics_dt + b.wz * b.vx)
                spin = b.vx / WHEEL_RADIUS * self.physics_dt
                for wheel in self.wheels:
                    self.wheels[wheel] += spin + b.wz * 0.17 / WHEEL_RADIUS * self.physics_dt
                self.sim_time = now - self._t_start
                self._hear_robot(now)
                speech = self.runner.step(self.sim_time, (b.x, b.y), self.physics_dt)
                self.record.pose(self.sim_time, (b.x, b.y, b.theta), self.runner.present())
            for visitor, text in speech:
                self._visitor_speaks(visitor, text)
            if contacts:
                self.write_contacts(contacts)
            while now >= next_mic:
                next_mic += mic_period
                block = self.mic.next_chunk()
                cb = self._mic_callback
                if cb is not None:
                    cb(block, MIC_RATE, CHANNEL_MAP)

    def step_base(self, dt: float, t_now: float) -> list[Contact]:
        """(Physics loop, lock held.) One base step among the present visitors; the contacts that began are
        returned, and appended to the run folder's contacts file by the caller outside the lock."""
        circles = [(f"visitor {v.id}", v.x, v.y, VISITOR_RADIUS) for v in self.runner.present()]
        return self.base.step(dt, circles, t_now)

    def write_contacts(self, contacts: list[Contact]) -> None:
        """One line per contact in the run folder (a header line first)."""
        if self.run_dir is None:
            return
        path = self.run_dir / CONTACTS_FILE
        try:
            self.run_dir.mkdir(parents=True, exist_ok=True)
            new = not path.exists()
            with path.open("a") as f:
                if new:
                    f.write("sim_time_s\tobject\tx_m\ty_m\tspeed_m_s\n")
                for c in contacts:
                    f.write(f"{c.t:.3f}\t{c.what}\t{c.x:.3f}\t{c.y:.3f}\t{c.speed:.3f}\n")
        except OSError:
            pass   # the contacts still go out on the simulator topic

    def _visitor_speaks(self, visitor, text: str) -> None:
        try:
            samples = self.mic.synthesize(text, visitor.voice)
        except Exception as exc:
            raise BackendError(f"cannot synthesise visitor speech: {exc}") from exc
        self.record.visitor_said(self.sim_time, visitor.id, text, samples, MIC_RATE)
        with self._lock:
            b = self.base.true
            yaw, pitch = self.joints.angles["HeadYaw"], self.joints.angles["HeadPitch"]
        # each microphone hears the mouth with its own delay and level (1/distance, the head's shadow)
        self.mic.speak(render_in_room(samples, MIC_RATE, (visitor.x, visitor.y, visitor.height - 0.1), b.x, b.y,
                                      b.theta, yaw, pitch, CHANNEL_MAP, gain=self.visitor_gain), 1.0)

    def _echo(self, samples: np.ndarray) -> None:
        mono = samples.mean(axis=1) if samples.ndim == 2 else samples
        self.mic.speak(mono.astype(np.float32), self.speaker_echo_gain)

    # ------------------------------------------------------------------ state
    def joint_states(self):
        with self._lock:
            names = list(REST_POSE)
            positions = [self.wheels[n] if n in self.wheels else self.joints.angles[n] for n in names]
            velocities = [0.0 if n in self.wheels else float(self.joints.velocities.get(n, 0.0)) for n in names]
        return names, positions, velocities

    def odometry(self) -> Odometry:
        with self._lock:
            o = self.base.odom
            return Odometry(o.x, o.y, o.theta, o.vx, o.vy, o.wz, stamp=self.state_stamp)

    def reset_odometry(self) -> None:
        with self._lock:
            self.base.reset_odometry()

    @property
    def has_ground_truth(self) -> bool:
        return True

    def ground_truth(self) -> GroundTruth:
        with self._lock:
            t = self.base.true
            visitors = [VisitorTruth(v.id, v.x, v.y, v.height, v.view, v.looks_at_robot)
                        for v in self.runner.present()]
            return GroundTruth((t.x, t.y, t.theta), visitors, self.led_state.snapshot(), self.base.blocked,
                               self.sim_time, list(self.base.contacts), stamp=self.state_stamp)

    # ------------------------------------------------------------------ commands
    def set_angles(self, names, angles, speed, relative) -> None:
        with self._lock:
            if relative:
                angles = [self.joints.angles[n] + a for n, a in zip(names, angles)]
            self.joints.set_angles(names, angles, speed)

    def trajectory(self, names, keyframes, times, bezier) -> float:
        with self._lock:
            return self.joints.set_trajectory(names, keyframes, times, bezier)

    def move(self, vx, vy, wz) -> None:
        with self._lock:
            self.base.command(vx, vy, wz)

    def say(self, text, animated=False, body_language="contextual", should_stop=lambda: False,
            on_word=None) -> float:
        spoken = spoken_text(text)
        samples, rate = espeak(spoken, voice=PEPPER_VOICE)
        progress = WordProgress(text, len(samples) / float(rate), on_word)   # word starts estimated from the audio
        self.robot_said(spoken)
        status, played = self.speakers.play(samples, rate, "speech", should_stop, on_progress=progress.update)
        return played

    def robot_said(self, text: str) -> None:
        """The robot began to say ``text``: the scripted visitors answer once its audio has ended (they do not
        talk over the robot), or ROBOT_AUDIO_WAIT s later when no robot audio plays (Pepper's own speech)."""
        with self._lock:
            self._heard.append([text, time.monotonic()])
            self.runner.robot_began(text, self.sim_time)

    def _hear_robot(self, now: float) -> None:
        """(Physics loop, lock held.) Hand the visitors what the robot has finished saying: its audio played
        and then paused ROBOT_TURN_PAUSE s (the answer's delay counts from the audio's end), or no audio came
        within ROBOT_AUDIO_WAIT s."""
        if not self._heard or self.speakers.playing:
            return
        audio_end = self.speakers.busy_until
        for item in list(self._heard):
            text, since = item
            if self.speakers.sound_started >= since - AUDIO_LEAD:
                if now - audio_end < ROBOT_TURN_PAUSE:
                    continue
                ended_at = self.sim_time - (now - audio_end)
            elif now - since > ROBOT_AUDIO_WAIT:
                ended_at = self.sim_time
            else:
                continue
            self._heard.remove(item)
            self.runner.robot_said(text, ended_at)

    def led(self, target, mode, rgb, intensity, duration) -> None:
        from naoqi_bridge_msgs.action import RunLed
        goal = RunLed.Goal
        if mode == goal.MODE_SET_INTENSITY:
            wait = self.led_state.intensity(target, intensity, 0.0)
        elif mode == goal.MODE_FADE_INTENSITY:
            wait = self.led_state.intensity(target, intensity, duration)
        elif mode == goal.MODE_RGB:
            wait = self.led_state.fade(target, rgb, 0.0)
        elif mode == goal.MODE_RGB_FADE:
            wait = self.led_state.fade(target, rgb, duration)
        elif mode == goal.MODE_ON:
            wait = self.led_state.intensity(target, 1.0, 0.0)
        elif mode == goal.MODE_OFF:
            wait = self.led_state.intensity(target, 0.0, 0.0)
        else:
            raise BackendError(f"unknown LED mode {mode}")
        if wait > 0:
            time.sleep(wait)

    def play(self, samples, rate, label, should_stop, on_progress=None):
        return self.speakers.play(samples, rate, label, should_stop, on_progress)

    def stream(self, pcm_stereo) -> None:
        self.speakers.stream(pcm_stereo)

    # ------------------------------------------------------------------ sensors
    def _billboards(self) -> list[Billboard]:
        out = []
        for v in self.runner.present():
            tex = visitor_texture(v.photo, v.view, tuple(v.shirt))
            out.append(Billboard(v.x, v.y, v.height, tex, tex.shape[1] / tex.shape[0] * v.height))
        return out

    def _face_truths(self, position: np.ndarray) -> list[FaceTruth]:
        """Each present visitor's face (not for those seen from behind), on the billboard as rendered."""
        out = []
        for v in self.runner.present():
            if v.view == "back":
                continue
            tex = visitor_texture(v.photo, v.view, tuple(v.shirt))
            width = tex.shape[1] / tex.shape[0] * v.height
            cu, cv, fw, fh = face_in_texture(v.photo)
            yaw = math.atan2(position[1] - v.y, position[0] - v.x)    # the billboard faces the camera
            along = np.array([-math.sin(yaw), math.cos(yaw), 0.0])    # texture u grows along this
            centre = np.array([v.x, v.y, v.height * (1.0 - cv)]) + along * (cu - 0.5) * width
            head_yaw = math.radians(view_head_angles(v.view)[0])        # as the texture draws the head
            out.append(FaceTruth(v.id, centre, fw * width, fh * v.height, v.looks_at_robot, head_yaw))
        return out

    def camera(self, which: str = "front") -> Optional[CameraFrame]:
        with self._lock:
            stamp = time.time()           # the capture instant: the pose the image is rendered from
            b = self.base.true
            angles = self.joints.angles
            billboards = self._billboards()
            position, rot = camera_pose(b.x, b.y, b.theta, angles["HeadYaw"], angles["HeadPitch"],
                                        legs={j: angles[j] for j in ("HipRoll", "HipPitch", "KneePitch")})
            faces = self._face_truths(position)
        key = (position.tobytes(), rot.tobytes(),
               tuple((b.x, b.y, b.height, b.width, id(b.texture)) for b in billboards))
        cached = self._last_render
        if cached is not None and cached[0] == key:
            rgb, depth = cached[1]     # nothing moved: the same picture (consumers only read it)
        else:
            rgb, depth = self.renderer.render(position, rot, billboards)
            self._last_render = (key, (rgb, depth))
        return CameraFrame(rgb=rgb, depth_m=depth, stamp=stamp,
                           faces=project_faces(self.front_camera, position, rot, depth, faces))

    def camera_model(self, which: str, width: int, height: int) -> CameraModel:
        """The depth image is rendered with the colour camera's model, so both share it."""
        return colour_camera(self.camera_type, width, height)

    def imu(self, which: str = "base") -> Optional[ImuReading]:
        """The base IMU: the base's true heading and turn rate, its acceleration plus gravity (the base
        stays level)."""
        if which != "base":
            return None
        with self._lock:
            b = self.base.true
            ax, ay = self._base_accel
        return ImuReading((0.0, 0.0, b.theta), (0.0, 0.0, b.wz), (ax, ay, GRAVITY))

    def laser_geometry(self) -> LaserGeometry:
        return self.laser_shape

    def laser(self) -> np.ndarray:
        return self.laser_reading().ranges

    def laser_reading(self) -> LaserReading:
        """The scan from the base's pose of one physics step, stamped with that step's time."""
        with self._lock:
            b = self.base.true
            x, y, theta, stamp = b.x, b.y, b.theta, self.state_stamp
            obstacles = [(v.x, v.y, VISITOR_RADIUS) for v in self.runner.present()]
        ranges = laser_scan(self.scene.room, x, y, theta, self.laser_angles, obstacles,
                            self.laser_shape.range_max, self.laser_shape.range_min)
        return LaserReading(ranges, stamp)
