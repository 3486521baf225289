"""The real robot through libqi (the `qi` wheel): ALMotion, ALTextToSpeech, ALAnimatedSpeech, ALAudioDevice,
ALLeds, ALVideoDevice, ALMemory (laser, IMU, sonar, bumpers, touch), ALRobotModel, ALAutonomousLife and
ALBasicAwareness. A lost connection is reported and retried with back-off; the ROS side stays up.

What the real API requires, and this backend does (each checked against pepper_sim's faithful fake_naoqi):
- the session listens (``listen``) so ALAudioDevice can call back ``processRemote`` on the microphone client;
- Bezier keys are ``[angle, [type, dTime, dAngle], [type, dTime, dAngle]]``; trajectory refusals are reported;
- LED fades block for their duration, so their wait is the duration plus ``call_timeout``; LED names are
  checked against the robot's ALLeds groups and LEDs (older names are translated); ALLeds takes one name
  per call, so a comma-separated list of LEDs is one call per name, sent together;
- the depth camera (ASUS Xtion heads only, colour space 17) is its own sensor: 320x240, its own optical frame
  and field of view, not registered to the top camera;
- every topic is stamped with the host's reception time (as naoqi_driver2), not the robot's clock;
- ``outputSampleRate`` is set to 48000 before streaming to the speakers;
- a reconnection unsubscribes the previous video subscribers first; a stream whose subscription fails is
  disabled alone;
- the microphone channel map follows the head (``ALRobotModel._getMicrophoneConfig``);
- NAOqi 2.9 is ``tcps://ip:9503`` with a user and password (libqi's client authenticator: ``user`` and
  ``token``); a refused login is reported as such;
- ``sendRemoteBufferToOutput`` takes an ALValue (qi signature ``(im)``): the Python binding sends bytes as a
  binary-safe qi string inside it (naoqi_driver2, in C++, sends a qi::Buffer);
- joint velocities and efforts are ALMotion's ``Motion/Velocity/Sensor/<joint>`` and
  ``Motion/Torque/Sensor/<joint>`` ALMemory keys (as naoqi_driver2); without them the velocities are
  low-passed differences of the positions (VelocityEstimate) and the efforts the motor currents;
- a link that goes silent (no reply for ``link_timeout``) counts as lost at once: commands are refused with
  the reason while it is down (nothing is queued to be replayed when it returns) and the bridge reconnects;
- the robot is woken up (stiff) on activation (``activate(True)``, again after a reconnection while active) and
  put to rest on cleanup; autonomous life and basic awareness are set by parameters on connection."""
from __future__ import annotations

import math
import threading
import time
from typing import Any, Callable, Optional

import numpy as np

from dec_common.audio import resample, to_int16
from dec_common.pepper import LED_LIST_SEPARATOR, PEPPER_FRONT_FOV, CameraModel, LaserGeometry
from dec_common.robot_backend import BackendError, CameraFrame, ImuReading, Log, Odometry, RobotBackend

AUDIO_RATE = 48000
MAX_BUFFER_FRAMES = 16384
CAMERA_TOP, CAMERA_DEPTH = 0, 2
#: ALVideoDevice resolution ids by image size
RESOLUTIONS = {(40, 30): 8, (80, 60): 7, (160, 120): 0, (320, 240): 1, (640, 480): 2, (1280, 960): 3,
               (2560, 1920): 4}
COLORSPACE_RGB, COLORSPACE_DEPTH = 11, 17
VIDEO_NAMES = ("pepper_tour_front", "pepper_tour_depth")   # this bridge's ALVideoDevice subscriber names
#: ALVideoDevice.getCameraModel of camera 2 on a head with the ASUS Xtion depth camera (a stereo head differs)
CAMERA_MODEL_XTION = 4
DEPTH_SIZE = (320, 240)
DEPTH_FOV = (58.0, 45.0)                      # ASUS Xtion depth camera, degrees (not the top camera's)
DEPTH_OPTICAL_FRAME = "CameraDepth_optical_frame"
#: microphone channel order by ALRobotModel._getMicrophoneConfig (naoqi_driver2's map)
MIC_CHANNEL_MAPS = {1: [3, 5, 0, 2], 0: [5, 3, 0, 2]}
#: names older code used that are not ALLeds names
LED_ALIASES = {"FaceLedsRight": "RightFaceLeds", "FaceLedsLeft": "LeftFaceLeds", "ChestLed": "ChestLeds",
               "ChestLedRed": "ChestLeds", "ChestLedGreen": "ChestLeds", "ChestLedBlue": "ChestLeds"}
VELOCITY_KEY, TORQUE_KEY = "Motion/Velocity/Sensor/{}", "Motion/Torque/Sensor/{}"
CURRENT_KEY = "Device/SubDeviceList/{}/ElectricCurrent/Sensor/Value"
LASER_KEY = "Device/SubDeviceList/Platform/LaserSensor/{side}/Horizontal/Seg{seg:02d}/{axis}/Sensor/Value"
#: each laser's pose in base_footprint (x, y, yaw), as naoqi_driver2 places them
LASER_MOUNTS = {"Right": (-0.018, -0.0899, -1.757), "Front": (0.0562, 0.0, 0.0), "Left": (-0.018, 0.0899, 1.757)}
LASER_KEYS = [LASER_KEY.format(side=side, seg=seg, axis=axis)
              for side in LASER_MOUNTS for seg in range(1, 16) for axis in "XY"]
#: one scan over the three lasers, the blind sectors between them NaN
NAOQI_LASER = LaserGeometry(-2.0944, 2.0944, 61, 0.1, 5.0)
IMU_PREFIX = {"torso": "Device/SubDeviceList/InertialSensor", "base": "Device/SubDeviceList/InertialSensorBase"}
SONAR_KEYS = {"front": "Device/SubDeviceList/Platform/Front/Sonar/Sensor/Value",
              "back": "Device/SubDeviceList/Platform/Back/Sonar/Sensor/Value"}
#: contact sensors: event name -> ALMemory key (1.0 while pressed)
CONTACT_KEYS = {
    "bumper_front_right": "Device/SubDeviceList/Platform/FrontRight/Bumper/Sensor/Value",
    "bumper_front_left": "Device/SubDeviceList/Platform/FrontLeft/Bumper/Sensor/Value",
    "bumper_back": "Device/SubDeviceList/Platform/Back/Bumper/Sensor/Value",
    "head_front": "Device/SubDeviceList/Head/Touch/Front/Sensor/Value",
    "head_middle": "Device/SubDeviceList/Head/Touch/Middle/Sensor/Value",
    "head_rear": "Device/SubDeviceList/Head/Touch/Rear/Sensor/Value",
    "hand_left": "Device/SubDeviceList/LHand/Touch/Back/Sensor/Value",
    "hand_right": "Device/SubDeviceList/RHand/Touch/Back/Sensor/Value",
}


def naoqi_url(transport: str, ip: str, port: int) -> str:
    """The NAOqi URL; NAOqi 2.9's TLS endpoint is port 9503 (9559 there is closed to tcps)."""
    if transport == "tcps" and port == 9559:
        port = 9503
    return f"{transport}://{ip}:{port}"


def bezier_keys(angles: list[float], times: list[float]) -> list:
    """NAOqi Bezier keys ``[angle, [3, dTime, dAngle], [3, dTime, dAngle]]`` with flat handles a third of the
    way to the neighbouring keys (as Choregraphe exports them)."""
    keys = []
    for i, (a, t) in enumerate(zip(angles, times)):
        before = (t - (times[i - 1] if i else 0.0)) / 3.0
        after = ((times[i + 1] - t) / 3.0) if i + 1 < len(times) else before
        keys.append([float(a), [3, -float(before), 0.0], [3, float(after), 0.0]])
    return keys


def laser_ranges(values: list[float], geometry: LaserGeometry = NAOQI_LASER) -> np.ndarray:
    """The 3 x 15 laser points (x, y per segment, each laser in its own frame, keys in LASER_KEYS order) as
    ranges from base_footprint's origin over ``geometry``; beams no laser sees are NaN."""
    ranges = np.full(geometry.beams, np.nan, dtype=np.float32)
    points = np.asarray(values, dtype=np.float64).reshape(len(LASER_MOUNTS), 15, 2)
    for (mx, my, yaw), pts in zip(LASER_MOUNTS.values(), points):
        c, s = math.cos(yaw), math.sin(yaw)
        bx, by = mx + c * pts[:, 0] - s * pts[:, 1], my + s * pts[:, 0] + c * pts[:, 1]
        index = np.rint((np.arctan2(by, bx) - geometry.angle_min) / geometry.increment).astype(int)
        ok = (index >= 0) & (index < geometry.beams)
        r = np.hypot(bx, by)
        r = np.where((r >= geometry.range_min) & (r <= geometry.range_max), r, np.inf)
        ranges[index[ok]] = r[ok]
    return ranges


class _Authenticator:
    """NAOqi 2.9 TLS login (user + password)."""

    def __init__(self, user: str, password: str):
        self.user, self.password = user, password

    def initialAuthData(self):  # noqa: N802 (libqi's name)
        return {"user": self.user, "token": self.password}

    def _processChallenge(self, challenge):  # noqa: N802 (libqi's name; NAOqi 2.9 sends none after the token)
        return {}


class _AuthenticatorFactory:
    def __init__(self, user: str, password: str):
        self.user, self.password = user, password

    def newAuthenticator(self):  # noqa: N802 (libqi's name)
        return _Authenticator(self.user, self.password)


def buffer_bytes(value) -> bytes:
    """Bytes of a qi buffer argument, whatever the binding delivered it as."""
    if isinstance(value, (bytes, bytearray, memoryview)):
        return bytes(value)
    if isinstance(value, str):
        if value.startswith(("b'", 'b"')):   # bytes that went through an untyped (dynamic) signature
            import ast
            return ast.literal_eval(value)
        return value.encode("utf-8", "surrogateescape")   # the binding decodes a valid UTF-8 string to str
    return bytes(value)


class VelocityEstimate:
    """Joint velocities from successive positions, for a robot whose ALMemory has no velocity keys: each
    reading is stamped at the middle of its call (half the round trip is on each side), the difference over
    the time between two readings is low-passed with time constant ``tau`` (a 50 Hz difference of sensor
    angles is noisy), and a gap longer than ``max_gap`` (the link was lost) restarts the estimate at zero."""

    def __init__(self, tau: float = 0.05, max_gap: float = 0.5):
        self.tau, self.max_gap = tau, max_gap
        self._angles: dict[str, float] = {}
        self._velocities: dict[str, float] = {}
        self._stamp: Optional[float] = None

    def update(self, names: list[str], angles: list[float], stamp: float) -> list[float]:
        """The velocities (rad/s) at ``stamp`` (s, monotonic) of the joints read at that time."""
        dt = None if self._stamp is None else stamp - self._stamp
        if dt is None or dt <= 0 or dt > self.max_gap:
            if dt is None or dt > self.max_gap or dt < 0:
                self._velocities = {}
                self._angles, self._stamp = dict(zip(names, angles)), stamp
            return [self._velocities.get(n, 0.0) for n in names]
        alpha = 1.0 - math.exp(-dt / self.tau)
        for n, a in zip(names, angles):
            raw = (a - self._angles.get(n, a)) / dt
            self._velocities[n] = self._velocities.get(n, 0.0) + alpha * (raw - self._velocities.get(n, 0.0))
        self._angles, self._stamp = dict(zip(names, angles)), stamp
        return [self._velocities[n] for n in names]


def _make_audio_client(backend: "NaoqiBackend"):
    """The service ALAudioDevice calls with microphone buffers. Its signature is declared so libqi passes
    the samples as a raw buffer (an untyped Python method would receive a stringified copy)."""
    import qi

    class AudioClient:
        @qi.bind(qi.Void, [qi.Int32, qi.Int32, qi.Dynamic, qi.Buffer])
        def processRemote(self, nbOfChannels, nbOfSamplesByChannel, timeStamp, inputBuffer):  # noqa: N802,N803
            cb = backend._mic_callback
            if cb is not None:
                samples = np.frombuffer(buffer_bytes(inputBuffer), dtype="<i2")
                cb(samples, AUDIO_RATE, backend.channel_map[:nbOfChannels])

    return AudioClient()


class NaoqiBackend(RobotBackend):
    """Pepper over NAOqi. ``url`` is tcp://ip:9559, or tcps://ip:9503 with user and password (2.9).
    ``autonomous_life``: keep, disabled, solitary or safeguard; ``basic_awareness``: keep, on or off."""

    name = "naoqi"
    SERVICES = ("ALMotion", "ALTextToSpeech", "ALAnimatedSpeech", "ALAudioDevice", "ALLeds", "ALVideoDevice",
                "ALMemory", "ALRobotModel", "ALSystem", "ALAutonomousLife", "ALBasicAwareness")
    AUDIO_CLIENT = "PepperTourAudioClient"
    LISTEN_URL = "tcp://0.0.0.0:0"   # where ALAudioDevice reaches the microphone client

    def __init__(self, url: str, user: str = "", password: str = "", log: Callable[[str, str], None] = None,
                 reconnect_max_delay: float = 10.0, camera_size: tuple[int, int] = (640, 480), camera_fps: int = 15,
                 microphones: bool = True, cameras: bool = True, call_timeout: float = 2.0, depth: bool = True,
                 wake_up: bool = True, rest_on_cleanup: bool = True, autonomous_life: str = "keep",
                 basic_awareness: str = "keep", link_timeout: Optional[float] = None):
        self.url = url
        self.user, self.password = user, password
        self.log = log or (lambda level, text: None)
        self.reconnect_max_delay = reconnect_max_delay
        self.camera_size = camera_size
        self.camera_fps = camera_fps
        self.want_microphones = microphones
        self.want_cameras = cameras
        self.call_timeout = call_timeout
        # a link with no reply for this long is lost (long enough for a loaded computer's slow replies)
        self.link_timeout = link_timeout or max(3.0, 1.5 * call_timeout)
        self.want_depth = depth
        self.wake_up, self.rest_on_cleanup = wake_up, rest_on_cleanup
        self.autonomous_life, self.basic_awareness = autonomous_life, basic_awareness
        self.channel_map = list(MIC_CHANNEL_MAPS[1])
        self.led_names: set[str] = set()
        self.naoqi_version = ""
        self.head = "unknown"
        self.disabled_streams: dict[str, str] = {}
        self._active = False
        self._session = None
        self._services: dict = {}
        self._connected = threading.Event()
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None
        self._lock = threading.RLock()
        self._odom_origin = (0.0, 0.0, 0.0)
        self._body_names: list[str] = []
        self._camera_handles: dict[str, str] = {}
        self._mic_callback = None
        self._velocity_keys: list[str] = []
        self._effort_keys: list[str] = []
        self.effort_source = "none"
        self._estimate = VelocityEstimate()
        self._last_reply = 0.0   # time.monotonic() of the last reply from the robot
        self.connect_count = 0

    @classmethod
    def from_params(cls, params: dict[str, Any], log: Log) -> "NaoqiBackend":
        url = naoqi_url(params["transport"], params["robot_ip"], params["port"])
        log("info", f"naoqi backend: robot at {url}" + (f" as {params['user']}" if params["user"] else ""))
        if params["transport"] == "tcps" and not params["user"]:
            log("warn", "tcps (NAOqi 2.9) needs a user and password; the robot will refuse the connection")
        return cls(url, params["user"], params["password"], log=log,
                   reconnect_max_delay=params["reconnect_max_delay"],
                   camera_size=(params["camera_width"], params["camera_height"]),
                   camera_fps=int(params["camera_fps"] or 1), cameras=params["camera_fps"] > 0,
                   call_timeout=params["call_timeout"], depth=params["publish_depth"],
                   wake_up=params.get("wake_up", True), rest_on_cleanup=params.get("rest_on_cleanup", True),
                   autonomous_life=params.get("autonomous_life", "keep"),
                   basic_awareness=params.get("basic_awareness", "off"))

    # ------------------------------------------------------------------ connection
    @property
    def connected(self) -> bool:
        return self._connected.is_set()

    def start(self) -> None:
        self._stop.clear()
        self._thread = threading.Thread(target=self._supervise, name="naoqi-connection", daemon=True)
        self._thread.start()

    def wait_connected(self, timeout: float) -> bool:
        return self._connected.wait(timeout)

    def _supervise(self) -> None:
        delay = 0.5
        while not self._stop.is_set():
            if self._connected.is_set():
                self._watch_link()
                self._stop.wait(0.1)
                continue
            self._close_session()
            try:
                self._connect()
                delay = 0.5
            except Exception as exc:
                self.log("warn", f"cannot connect to NAOqi at {self.url}: {str(exc).rstrip('.')}; "
                                 f"retrying in {delay:.1f} s")
                self._close_session()
                self._stop.wait(delay)
                delay = min(self.reconnect_max_delay, delay * 2)

    def _watch_link(self) -> None:
        """Ask the robot when nothing came back for a while; a link silent for ``link_timeout`` is lost (a
        network cut leaves the socket open: libqi would notice only much later)."""
        silent = time.monotonic() - self._last_reply
        if silent < self.link_timeout / 3:
            return
        try:
            self._call("ALMotion", "robotIsWakeUp", timeout=self.link_timeout)
        except BackendError:
            pass
        silent = time.monotonic() - self._last_reply
        if silent >= self.link_timeout and self._connected.is_set():
            self.log("warn", f"the NAOqi link is silent (no reply for {silent:.1f} s): lost; commands are refused "
                             "until it is back, reconnecting")
            self._connected.clear()

    def _sync(self, call: Callable, *args, timeout: Optional[float] = None):
        """A setup call on a proxy, waited at most ``timeout`` (a robot that stops answering cannot hang it)."""
        return call(*args, _async=True).value(int(1000 * (timeout or max(self.call_timeout, 5.0))))

    def _connect(self) -> None:
        import qi
        session = qi.Session()
        with self._lock:
            self._session = session   # closed by _close_session if the connection fails
        if self.user:
            session.setClientAuthenticatorFactory(_AuthenticatorFactory(self.user, self.password))
        try:
            self._sync(session.connect, self.url)
        except RuntimeError as exc:
            if self.url.startswith("tcps") and ("uthenticat" in str(exc) or str(exc).strip() == "disconnected"):
                # libqi's client reports a refused login as "disconnected" (the server's reason is not passed on)
                raise BackendError(f"NAOqi refused the login of user '{self.user or '(none)'}' (it closed the "
                                   f"connection at the login: {exc}): check naoqi_bridge's user and password "
                                   "(NAOqi 2.9 robots need both)") from exc
            raise
        services = {}
        for name in self.SERVICES:
            try:
                services[name] = self._sync(session.service, name)
            except RuntimeError:
                if name in ("ALMotion",):
                    raise
                self.log("warn", f"NAOqi service {name} is not available; its features are off")
        with self._lock:
            self._session, self._services = session, services
        session.disconnected.connect(lambda reason, s=session: self._on_disconnected(reason, s))
        self._describe_robot(services)
        self._set_robot_state(services)
        if "ALAudioDevice" in services:
            # before any buffer is streamed: the output rate may be left at 16 kHz by another application
            self._try(lambda: self._sync(services["ALAudioDevice"].setParameter, "outputSampleRate", AUDIO_RATE),
                      "set the speakers' outputSampleRate to 48000")
        if self.want_microphones and "ALAudioDevice" in services:
            self._sync(session.listen, self.LISTEN_URL)   # NAOqi calls processRemote back through this endpoint
            self._sync(session.registerService, self.AUDIO_CLIENT, _make_audio_client(self))
            audio = services["ALAudioDevice"]
            self._sync(audio.setClientPreferences, self.AUDIO_CLIENT, AUDIO_RATE, 0, 0)  # all channels, interleaved
            self._sync(audio.subscribe, self.AUDIO_CLIENT)
        if self.want_cameras and "ALVideoDevice" in services:
            self._subscribe_cameras(services["ALVideoDevice"])
        self.connect_count += 1
        self._estimate = VelocityEstimate()
        self._last_reply = time.monotonic()
        self._connected.set()
        # after the connected flag: an activation during the connection either sees it or is seen here (a
        # robot that rebooted while the bridge was active wakes up again); a second wakeUp does nothing
        if self.wake_up and self._active:
            self._try(lambda: self._sync(services["ALMotion"].wakeUp, timeout=20.0),
                      "wake the robot up (motion is refused while it rests)")
        self.log("info", f"connected to NAOqi at {self.url} (NAOqi {self.naoqi_version or '?'}, "
                         f"{len(services)} services, {self.head} head)")

    def _try(self, call: Callable[[], Any], what: str) -> Any:
        """A setup call whose failure is reported and does not abort the connection."""
        try:
            return call()
        except RuntimeError as exc:
            self.log("warn", f"could not {what}: {exc}")
            return None

    def _describe_robot(self, services: dict) -> None:
        """Body names, version, LED names, head type and microphone map of the robot just connected."""
        self._body_names = list(self._sync(services["ALMotion"].getBodyNames, "Body"))
        if "ALSystem" in services:
            self.naoqi_version = str(self._try(lambda: self._sync(services["ALSystem"].systemVersion),
                                               "read the NAOqi version") or "")
        if "ALLeds" in services:
            groups = self._try(lambda: self._sync(services["ALLeds"].listGroups), "list the LED groups") or []
            leds = self._try(lambda: self._sync(services["ALLeds"].listLEDs), "list the LEDs") or []
            self.led_names = set(groups) | set(leds)
        if "ALRobotModel" in services:
            config = self._try(lambda: self._sync(services["ALRobotModel"]._getMicrophoneConfig),
                               "read the microphone configuration")
            self.channel_map = list(MIC_CHANNEL_MAPS.get(int(config) if config is not None else 1,
                                                         MIC_CHANNEL_MAPS[1]))
        if "ALVideoDevice" in services:
            model = self._try(lambda: self._sync(services["ALVideoDevice"].getCameraModel, CAMERA_DEPTH),
                              "read the head type")
            self.head = "xtion" if model == CAMERA_MODEL_XTION else "stereo" if model is not None else "unknown"
        if "ALMemory" in services:
            memory = services["ALMemory"]
            self._velocity_keys = self._present(memory, [VELOCITY_KEY.format(n) for n in self._body_names])
            self._effort_keys = self._present(memory, [TORQUE_KEY.format(n) for n in self._body_names])
            self.effort_source = "torque" if self._effort_keys else "none"
            if not self._effort_keys:
                self._effort_keys = self._present(memory, [CURRENT_KEY.format(n) for n in self._body_names])
                self.effort_source = "current" if self._effort_keys else "none"
            if not self._velocity_keys:
                self.log("info", "no Motion/Velocity/Sensor keys in ALMemory: joint velocities are estimated "
                                 "from the positions")

    def _present(self, memory, keys: list[str]) -> list[str]:
        """``keys`` when ALMemory has every one of them, else []."""
        try:
            self._sync(memory.getListData, keys)
            return keys
        except RuntimeError:
            return []

    def _set_robot_state(self, services: dict) -> None:
        """Autonomous life and basic awareness as the parameters say (the wake-up follows activation)."""
        life = services.get("ALAutonomousLife")
        if life is not None and self.autonomous_life != "keep":
            if self._try(lambda: self._sync(life.getState), "read the autonomous life state") != self.autonomous_life:
                self._try(lambda: self._sync(life.setState, self.autonomous_life, timeout=20.0),
                          f"set autonomous life to {self.autonomous_life}")
        awareness = services.get("ALBasicAwareness")
        if awareness is not None and self.basic_awareness != "keep":
            # basic awareness turns the head towards people and sounds, against overt_attention
            self._try(lambda: self._sync(awareness.setEnabled, self.basic_awareness == "on"),
                      f"turn basic awareness {self.basic_awareness}")


    def _subscribe_cameras(self, video) -> None:
        """Subscribe each stream on its own, after removing the previous connection's subscribers (NAOqi keeps
        them and refuses new ones past its limit); a stream the robot refuses is disabled alone."""
        # this backend's previous handles, and those a bridge that crashed left (NAOqi renamed them name_N)
        stale = set(self._camera_handles.values()) | {f"{name}{suffix}" for name in VIDEO_NAMES
                                                      for suffix in ("", *(f"_{i}" for i in range(8)))}
        for handle in sorted(stale):
            self._try(lambda h=handle: self._sync(video.unsubscribe, h),
                      f"unsubscribe the old video subscriber {handle}")
        self._camera_handles, self.disabled_streams = {}, {}
        res = RESOLUTIONS.get(tuple(self.camera_size), 2)
        streams = {"front": ("pepper_tour_front", CAMERA_TOP, res, COLORSPACE_RGB)}
        if self.want_depth and self.head == "xtion":
            streams["depth"] = ("pepper_tour_depth", CAMERA_DEPTH, RESOLUTIONS[DEPTH_SIZE], COLORSPACE_DEPTH)
        elif self.want_depth:
            self.disabled_streams["depth"] = f"no depth camera on this {self.head} head"
            self.log("warn", f"depth stream off: {self.disabled_streams['depth']}")
        for which, (name, camera, resolution, colorspace) in streams.items():
            try:
                self._camera_handles[which] = self._sync(video.subscribeCamera, name, camera, resolution,
                                                         colorspace, self.camera_fps)
            except RuntimeError as exc:
                self.disabled_streams[which] = str(exc)
                self.log("warn", f"{which} camera stream off: ALVideoDevice refused it: {exc}")

    def activate(self, active: bool) -> None:
        """The bridge was activated (wake the robot up, with ``wake_up``) or deactivated (it stays awake until
        cleanup puts it to rest, with ``rest_on_cleanup``)."""
        self._active = active
        if active and self.wake_up and self._connected.is_set():
            self._call("ALMotion", "wakeUp", timeout=max(self.call_timeout, 20.0))   # wakeUp takes seconds

    def _on_disconnected(self, reason, session=None) -> None:
        if session is not None and session is not self._session:
            return  # a late signal from a session already replaced
        if self._connected.is_set():
            self.log("warn", f"lost the NAOqi connection ({reason}); reconnecting")
        self._connected.clear()

    def _close_session(self) -> None:
        with self._lock:
            session, self._session, self._services = self._session, None, {}
        if session is not None:
            try:
                session.close(_async=True)   # a robot that stopped answering must not hold the reconnection up
            except Exception:
                pass

    def stop(self) -> None:
        self._stop.set()
        if self._connected.is_set():
            audio = self._services.get("ALAudioDevice")
            wait = self.call_timeout
            if audio is not None and self.want_microphones:
                self._try(lambda: self._sync(audio.unsubscribe, self.AUDIO_CLIENT, timeout=wait),
                          "unsubscribe the microphones")
            video = self._services.get("ALVideoDevice")
            for handle in self._camera_handles.values():
                self._try(lambda h=handle: self._sync(video.unsubscribe, h, timeout=wait), f"unsubscribe {handle}")
            self._camera_handles = {}
            motion = self._services.get("ALMotion")
            if motion is not None:
                self._try(lambda: self._sync(motion.move, 0.0, 0.0, 0.0, timeout=wait), "stop the base")
                if self.rest_on_cleanup:
                    self._try(lambda: self._sync(motion.rest, timeout=10.0), "put the robot to rest")
        self._connected.clear()
        self._close_session()
        if self._thread is not None:
            self._thread.join(timeout=3.0)

    def _service(self, name: str):
        if not self._connected.is_set():
            raise BackendError(f"not connected to NAOqi at {self.url} (nothing is queued for later)")
        svc = self._services.get(name)
        if svc is None:
            raise BackendError(f"NAOqi service {name} is not available on this robot")
        return svc

    def _command_link(self, what: str) -> None:
        """Refuse a command at once while the link is down or silent: a command sent into a silent link would
        reach the robot whenever the link came back, stale (TCP keeps what it could not deliver)."""
        if not self._connected.is_set():
            raise BackendError(f"{what} refused: not connected to NAOqi at {self.url} (the link is down; "
                               "nothing is queued for later)")
        silent = time.monotonic() - self._last_reply
        if silent > self.link_timeout:
            raise BackendError(f"{what} refused: the NAOqi link has been silent for {silent:.1f} s (nothing is "
                               "queued for later)")

    def _call(self, service: str, method: str, *args, _async: bool = False, timeout: Optional[float] = None):
        """Call a NAOqi method; waits at most ``timeout`` (default call_timeout) unless _async."""
        svc = self._service(service)
        try:
            future = getattr(svc, method)(*args, _async=True)
            if _async:
                return future
            value = future.value(int(1000 * (timeout or self.call_timeout)))
            self._last_reply = time.monotonic()
            return value
        except RuntimeError as exc:
            text = str(exc)
            if "connect" in text.lower() or "socket" in text.lower():
                self._on_disconnected(text, self._session)
            raise BackendError(f"{service}.{method} failed: {text}") from exc

    # ------------------------------------------------------------------ state
    def joint_states(self):
        """Positions (getAngles with sensors), velocities from ALMotion's velocity keys where the robot has
        them (naoqi_driver2's source), else estimated from the positions."""
        t0 = time.monotonic()
        angles = [float(a) for a in self._call("ALMotion", "getAngles", "Body", True)]
        stamp = (t0 + time.monotonic()) / 2.0
        names = self._body_names[:len(angles)]
        keys = self._velocity_keys
        if keys and len(keys) >= len(names):
            return names, angles, [float(v) for v in self._memory(keys[:len(names)])]
        return names, angles, self._estimate.update(names, angles, stamp)

    def odometry(self) -> Odometry:
        x, y, theta = self._call("ALMotion", "getRobotPosition", True)[:3]
        vel = self._call("ALMotion", "getRobotVelocity")
        ox, oy, oth = self._odom_origin
        c, s = math.cos(-oth), math.sin(-oth)
        dx, dy = x - ox, y - oy
        return Odometry(c * dx - s * dy, s * dx + c * dy, math.atan2(math.sin(theta - oth), math.cos(theta - oth)),
                        *(list(vel)[:3] if vel else [0.0, 0.0, 0.0]))

    def reset_odometry(self) -> None:
        self._odom_origin = tuple(self._call("ALMotion", "getRobotPosition", True)[:3])

    # ------------------------------------------------------------------ commands
    def set_angles(self, names, angles, speed, relative) -> None:
        method = "changeAngles" if relative else "setAngles"
        self._command_link("joint command")
        self._call("ALMotion", method, list(names), [float(a) for a in angles], float(speed))

    def trajectory(self, names, keyframes, times, bezier) -> float:
        self._command_link("trajectory")
        names = list(names)
        keyframes = [[float(a) for a in k] for k in keyframes]
        times = [[float(t) for t in ts] for ts in times]
        if bezier:
            future = self._call("ALMotion", "angleInterpolationBezier", names, times,
                                [bezier_keys(k, ts) for k, ts in zip(keyframes, times)], _async=True)
        else:
            future = self._call("ALMotion", "angleInterpolation", names, keyframes, times, True, _async=True)
        duration = max((ts[-1] for ts in times if ts), default=0.0)
        self._check_motion(future, "angleInterpolationBezier" if bezier else "angleInterpolation", duration)
        return duration

    def _check_motion(self, future, method: str, duration: float) -> None:
        """A refusal comes back at once (raised); one later in the motion is logged when the call ends."""
        try:
            future.wait(int(1000 * min(self.call_timeout, 0.5, duration)))
        except RuntimeError:
            pass
        if future.isFinished():
            if future.hasError():
                raise BackendError(f"ALMotion.{method} refused: {future.error()}")
            return

        def report(f):
            if f.hasError():
                self.log("error", f"ALMotion.{method} failed: {f.error()}")
        future.addCallback(report)

    def move(self, vx, vy, wz) -> None:
        if vx or vy or wz:
            self._command_link("base velocity")
        self._call("ALMotion", "move", float(vx), float(vy), float(wz))

    def _tts_progress(self) -> Optional[tuple[str, str]]:
        """(current word, last bookmark) from ALTextToSpeech's ALMemory events; None without ALMemory."""
        if "ALMemory" not in self._services:
            return None
        try:
            word = self._call("ALMemory", "getData", "ALTextToSpeech/CurrentWord")
            mark = self._call("ALMemory", "getData", "ALTextToSpeech/CurrentBookMark")
        except BackendError:
            return None
        return str(word or ""), ("" if mark in (None, "", -1) else str(mark))

    def say(self, text, animated=False, body_language="contextual", should_stop=lambda: False,
            on_word=None) -> float:
        self._command_link("speech")
        t0 = time.monotonic()
        last = self._tts_progress() if on_word is not None else None   # what the previous utterance left
        if animated:
            future = self._call("ALAnimatedSpeech", "say", text, {"bodyLanguageMode": body_language or "contextual"},
                                _async=True)
        else:
            future = self._call("ALTextToSpeech", "say", text, _async=True)
        while not future.isFinished():
            if should_stop():
                try:
                    self._call("ALTextToSpeech", "stopAll")
                except BackendError:
                    pass
                break
            if not self._connected.is_set():
                raise BackendError("connection lost while speaking")
            if last is not None:
                now = self._tts_progress()
                if now is not None and now != last and now[0]:
                    on_word(*now)
                last = now or last
            time.sleep(0.02)
        if future.hasError():
            raise BackendError(f"speech failed: {future.error()}")
        return time.monotonic() - t0

    def led_name(self, target: str) -> str:
        """The robot's ALLeds name for ``target`` (older names translated); BackendError if it has none."""
        name = LED_ALIASES.get(target, target)
        if self.led_names and name not in self.led_names:
            groups = sorted(n for n in self.led_names if n.endswith("Leds") or n.startswith("AllLeds"))
            raise BackendError(f"'{target}' is not an LED or LED group of this robot (groups: {', '.join(groups)})")
        return name

    def led_targets(self, target: str) -> list[str]:
        """The ALLeds names of a target: one LED or group, or each of a comma-separated list (each once)."""
        return list(dict.fromkeys(self.led_name(part.strip()) for part in target.split(LED_LIST_SEPARATOR)))

    def led(self, target, mode, rgb, intensity, duration) -> None:
        """One ALLeds call per name; a list's calls go out together and the command ends with the last."""
        from naoqi_bridge_msgs.action import RunLed
        goal = RunLed.Goal
        r, g, b = (float(c) for c in rgb)
        names = self.led_targets(target)
        self._command_link("LED command")
        fade_wait = float(duration) + self.call_timeout   # ALLeds returns when the fade is over
        calls = {goal.MODE_SET_INTENSITY: ("setIntensity", (float(intensity),), None),
                 goal.MODE_FADE_INTENSITY: ("fade", (float(intensity), float(duration)), fade_wait),
                 goal.MODE_RGB: ("fadeRGB", (r, g, b, 0.0), None),
                 goal.MODE_RGB_FADE: ("fadeRGB", (r, g, b, float(duration)), fade_wait),
                 goal.MODE_ON: ("on", (), None), goal.MODE_OFF: ("off", (), None)}
        if mode not in calls:
            raise BackendError(f"unknown LED mode {mode}")
        method, args, timeout = calls[mode]
        if len(names) == 1:
            self._call("ALLeds", method, names[0], *args, timeout=timeout)
            return
        futures = [(name, self._call("ALLeds", method, name, *args, _async=True)) for name in names]
        for name, future in futures:   # each waited for as long as one call (the robot may run them in turn)
            try:
                future.value(int(1000 * (timeout or self.call_timeout)))
            except RuntimeError as exc:
                raise BackendError(f"ALLeds.{method} of {name} failed: {exc}") from exc
        self._last_reply = time.monotonic()

    def play(self, samples, rate, label, should_stop, on_progress=None):
        """Loaded files are streamed through ALAudioDevice (no file transfer to the robot needed)."""
        stereo = samples if samples.ndim == 2 and samples.shape[1] == 2 else \
            np.repeat((samples.mean(axis=1) if samples.ndim == 2 else samples)[:, None], 2, axis=1)
        stereo = resample(stereo.astype(np.float32), rate, AUDIO_RATE)
        pcm = to_int16(stereo)
        t0 = time.monotonic()
        sent = 0
        while sent < len(pcm):
            if should_stop():
                return "cancelled", time.monotonic() - t0
            chunk = pcm[sent:sent + 4800]   # 0.1 s
            self.stream(chunk)
            sent += len(chunk)
            if on_progress is not None:
                on_progress(sent / AUDIO_RATE)
        remaining = len(pcm) / AUDIO_RATE - (time.monotonic() - t0)
        if remaining > 0:
            time.sleep(remaining)
        return "completed", len(pcm) / AUDIO_RATE

    def stream(self, pcm_stereo) -> None:
        pcm = np.ascontiguousarray(pcm_stereo, dtype="<i2")
        self._command_link("audio")
        for start in range(0, len(pcm), MAX_BUFFER_FRAMES):
            part = pcm[start:start + MAX_BUFFER_FRAMES]
            # bytes: the binding sends them as a binary-safe qi string inside the ALValue
            self._call("ALAudioDevice", "sendRemoteBufferToOutput", int(len(part)), part.tobytes())

    # ------------------------------------------------------------------ sensors
    def camera(self, which="front") -> Optional[CameraFrame]:
        handle = self._camera_handles.get(which)
        if handle is None or not self._connected.is_set():
            return None
        image = self._call("ALVideoDevice", "getImageRemote", handle)
        stamp = time.time()   # host reception time, as every other topic (the robot's clock is not the host's)
        if not image:
            return None
        width, height, layers = int(image[0]), int(image[1]), int(image[2])
        data = np.frombuffer(buffer_bytes(image[6]), dtype=np.uint8)
        rgb = data.reshape(height, width, layers)[:, :, :3].copy()
        depth = None
        depth_handle = self._camera_handles.get("depth")
        if which == "front" and depth_handle is not None:
            try:
                raw = self._call("ALVideoDevice", "getImageRemote", depth_handle)
            except BackendError as exc:   # the colour frame still goes out
                self.log("warn", f"depth image: {exc}")
                raw = None
            if raw:
                mm = np.frombuffer(buffer_bytes(raw[6]), dtype="<u2").reshape(int(raw[1]), int(raw[0]))
                depth = mm.astype(np.float32) / 1000.0
        return CameraFrame(rgb=rgb, depth_m=depth, stamp=stamp, depth_frame=DEPTH_OPTICAL_FRAME)

    def camera_model(self, which: str, width: int, height: int) -> CameraModel:
        """The top camera's intrinsics, or the depth camera's own (a separate sensor, not aligned)."""
        return CameraModel(width, height, *(DEPTH_FOV if which == "depth" else PEPPER_FRONT_FOV))

    # ------------------------------------------------------------------ ALMemory sensors
    def _memory(self, keys: list[str]) -> list:
        return list(self._call("ALMemory", "getListData", keys))

    def laser(self) -> Optional[np.ndarray]:
        if "ALMemory" not in self._services:
            return None
        return laser_ranges(self._memory(LASER_KEYS))

    def laser_geometry(self) -> LaserGeometry:
        return NAOQI_LASER

    def imu(self, which: str = "base") -> Optional[ImuReading]:
        """The 'torso' or 'base' inertial unit from ALMemory (the base one estimates no orientation)."""
        prefix = IMU_PREFIX.get(which)
        if prefix is None:
            return None
        keys = [f"{prefix}/{kind}{axis}/Sensor/Value" for kind in ("Gyroscope", "Accelerometer") for axis in "XYZ"]
        if which == "torso":
            keys += [f"{prefix}/Angle{axis}/Sensor/Value" for axis in "XYZ"]
        values = [float(v) for v in self._memory(keys)]
        return ImuReading(tuple(values[6:9]) if which == "torso" else None, tuple(values[0:3]), tuple(values[3:6]))

    def sonars(self) -> dict[str, float]:
        """Range (m) of the front and back sonars."""
        return dict(zip(SONAR_KEYS, (float(v) for v in self._memory(list(SONAR_KEYS.values())))))

    def contacts(self) -> dict[str, bool]:
        """Whether each bumper and touch sensor is pressed now (CONTACT_KEYS' names)."""
        return {name: float(v) > 0.5 for name, v in zip(CONTACT_KEYS, self._memory(list(CONTACT_KEYS.values())))}

    def joint_efforts(self) -> dict[str, float]:
        """Each joint's torque (N.m) from ALMotion's Motion/Torque/Sensor keys (naoqi_driver2's effort), or
        on a robot without them its motor current (A; ``effort_source`` says which); {} with neither."""
        if not self._effort_keys:
            return {}
        return dict(zip(self._body_names, (float(v) for v in self._memory(self._effort_keys))))
