"""The real robot through libqi (the `qi` wheel): ALMotion, ALTextToSpeech, ALAnimatedSpeech, ALAudioDevice,
ALLeds, ALVideoDevice. A lost connection is reported and retried with back-off; the ROS side stays up."""
from __future__ import annotations

import math
import threading
import time
from typing import Any, Callable, Optional

import numpy as np

from dec_common.audio import resample, to_int16
from dec_common.pepper import PEPPER_FRONT_FOV, CameraModel
from dec_common.robot_backend import BackendError, CameraFrame, ImuReading, Log, Odometry, RobotBackend

AUDIO_RATE = 48000
MAX_BUFFER_FRAMES = 16384
CAMERA_TOP, CAMERA_DEPTH = 0, 2
RESOLUTIONS = {(160, 120): 0, (320, 240): 1, (640, 480): 2, (1280, 960): 3}
COLORSPACE_RGB, COLORSPACE_DEPTH = 11, 17
#: ALMemory keys of the base inertial unit: angles (rad), gyroscope (rad/s), accelerometer (m/s^2)
IMU_BASE_KEYS = tuple(f"Device/SubDeviceList/InertialSensorBase/{quantity}{axis}/Sensor/Value"
                      for quantity in ("Angle", "Gyroscope", "Accelerometer") for axis in "XYZ")


class _Authenticator:
    """NAOqi 2.9 TLS login (user + password)."""

    def __init__(self, user: str, password: str):
        self.user, self.password = user, password

    def initialAuthData(self):  # noqa: N802 (libqi's name)
        return {"user": self.user, "token": self.password}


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
        return value.encode("latin-1")
    return bytes(value)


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
                cb(samples, AUDIO_RATE, [3, 5, 0, 2][:nbOfChannels])

    return AudioClient()


class NaoqiBackend(RobotBackend):
    """Pepper over NAOqi. ``url`` is tcp://ip:9559, or tcps://ip:9503 with user and password (2.9)."""

    name = "naoqi"
    SERVICES = ("ALMotion", "ALTextToSpeech", "ALAnimatedSpeech", "ALAudioDevice", "ALLeds", "ALVideoDevice",
                "ALMemory")
    AUDIO_CLIENT = "PepperTourAudioClient"

    def __init__(self, url: str, user: str = "", password: str = "", log: Callable[[str, str], None] = None,
                 reconnect_max_delay: float = 10.0, camera_size: tuple[int, int] = (640, 480), camera_fps: int = 15,
                 microphones: bool = True, cameras: bool = True, call_timeout: float = 2.0):
        self.url = url
        self.user, self.password = user, password
        self.log = log or (lambda level, text: None)
        self.reconnect_max_delay = reconnect_max_delay
        self.camera_size = camera_size
        self.camera_fps = camera_fps
        self.want_microphones = microphones
        self.want_cameras = cameras
        self.call_timeout = call_timeout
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
        self._last_angles: dict[str, float] = {}
        self._last_angles_t = 0.0
        self.connect_count = 0

    @classmethod
    def from_params(cls, params: dict[str, Any], log: Log) -> "NaoqiBackend":
        url = f"{params['transport']}://{params['robot_ip']}:{params['port']}"
        log("info", f"naoqi backend: robot at {url}" + (f" as {params['user']}" if params["user"] else ""))
        return cls(url, params["user"], params["password"], log=log,
                   reconnect_max_delay=params["reconnect_max_delay"],
                   camera_size=(params["camera_width"], params["camera_height"]),
                   camera_fps=int(params["camera_fps"] or 1), cameras=params["camera_fps"] > 0,
                   call_timeout=params["call_timeout"])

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
                self._stop.wait(0.2)
                continue
            self._close_session()
            try:
                self._connect()
                delay = 0.5
            except Exception as exc:
                self.log("warn", f"cannot connect to NAOqi at {self.url}: {exc}; retrying in {delay:.1f} s")
                self._close_session()
                self._stop.wait(delay)
                delay = min(self.reconnect_max_delay, delay * 2)

    def _connect(self) -> None:
        import qi
        session = qi.Session()
        if self.user:
            session.setClientAuthenticatorFactory(_AuthenticatorFactory(self.user, self.password))
        session.connect(self.url)
        services = {}
        for name in self.SERVICES:
            try:
                services[name] = session.service(name)
            except RuntimeError:
                if name in ("ALMotion",):
                    raise
                self.log("warn", f"NAOqi service {name} is not available; its features are off")
        with self._lock:
            self._session, self._services = session, services
        session.disconnected.connect(lambda reason, s=session: self._on_disconnected(reason, s))
        self._body_names = list(services["ALMotion"].getBodyNames("Body"))
        if self.want_microphones and "ALAudioDevice" in services:
            session.registerService(self.AUDIO_CLIENT, _make_audio_client(self))
            audio = services["ALAudioDevice"]
            audio.setClientPreferences(self.AUDIO_CLIENT, AUDIO_RATE, 0, 0)  # all channels, not deinterleaved
            audio.subscribe(self.AUDIO_CLIENT)
        if self.want_cameras and "ALVideoDevice" in services:
            video = services["ALVideoDevice"]
            res = RESOLUTIONS.get(tuple(self.camera_size), 2)
            self._camera_handles = {
                "front": video.subscribeCamera("pepper_tour_front", CAMERA_TOP, res, COLORSPACE_RGB, self.camera_fps),
                "depth": video.subscribeCamera("pepper_tour_depth", CAMERA_DEPTH, 1, COLORSPACE_DEPTH,
                                               self.camera_fps)}
        self.connect_count += 1
        self._connected.set()
        self.log("info", f"connected to NAOqi at {self.url} ({len(services)} services)")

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
                session.close()
            except Exception:
                pass

    def stop(self) -> None:
        self._stop.set()
        if self._connected.is_set():
            try:
                audio = self._services.get("ALAudioDevice")
                if audio is not None and self.want_microphones:
                    audio.unsubscribe(self.AUDIO_CLIENT)
                video = self._services.get("ALVideoDevice")
                for handle in self._camera_handles.values():
                    video.unsubscribe(handle)
                self._services["ALMotion"].move(0.0, 0.0, 0.0)
            except Exception:
                pass
        self._connected.clear()
        self._close_session()
        if self._thread is not None:
            self._thread.join(timeout=3.0)

    def _service(self, name: str):
        if not self._connected.is_set():
            raise BackendError(f"not connected to NAOqi at {self.url}")
        svc = self._services.get(name)
        if svc is None:
            raise BackendError(f"NAOqi service {name} is not available on this robot")
        return svc

    def _call(self, service: str, method: str, *args, _async: bool = False, timeout: Optional[float] = None):
        """Call a NAOqi method; waits at most ``timeout`` (default call_timeout) unless _async."""
        svc = self._service(service)
        try:
            future = getattr(svc, method)(*args, _async=True)
            if _async:
                return future
            return future.value(int(1000 * (timeout or self.call_timeout)))
        except RuntimeError as exc:
            text = str(exc)
            if "connect" in text.lower() or "socket" in text.lower():
                self._on_disconnected(text, self._session)
            raise BackendError(f"{service}.{method} failed: {text}") from exc

    # ------------------------------------------------------------------ state
    def joint_states(self):
        angles = list(self._call("ALMotion", "getAngles", "Body", True))
        names = self._body_names[:len(angles)]
        now = time.monotonic()
        dt = now - self._last_angles_t
        velocities = [(a - self._last_angles.get(n, a)) / dt if 0 < dt < 1.0 else 0.0 for n, a in zip(names, angles)]
        self._last_angles, self._last_angles_t = dict(zip(names, angles)), now
        return names, angles, velocities

    def odometry(self) -> Odometry:
        x, y, theta = self._call("ALMotion", "getRobotPosition", True)[:3]
        vel = self._call("ALMotion", "getRobotVelocity")
        ox, oy, oth = self._odom_origin
        c, s = math.cos(-oth), math.sin(-oth)
        dx, dy = x - ox, y - oy
        return Odometry(c * dx - s * dy, s * dx + c * dy, math.atan2(math.sin(theta - oth), math.cos(theta - oth)),
                        *(list(vel)[:3] if vel else [0.0, 0.0, 0.0]))

    def imu(self, which: str = "base") -> Optional[ImuReading]:
        """The base inertial unit from ALMemory (None without ALMemory or for another unit)."""
        if which != "base" or "ALMemory" not in self._services:
            return None
        values = [float(v) for v in self._call("ALMemory", "getListData", list(IMU_BASE_KEYS))]
        return ImuReading(tuple(values[0:3]), tuple(values[3:6]), tuple(values[6:9]))

    def reset_odometry(self) -> None:
        self._odom_origin = tuple(self._call("ALMotion", "getRobotPosition", True)[:3])

    # ------------------------------------------------------------------ commands
    def set_angles(self, names, angles, speed, relative) -> None:
        method = "changeAngles" if relative else "setAngles"
        self._call("ALMotion", method, list(names), [float(a) for a in angles], float(speed))

    def trajectory(self, names, keyframes, times, bezier) -> float:
        names = list(names)
        keyframes = [[float(a) for a in k] for k in keyframes]
        times = [[float(t) for t in ts] for ts in times]
        if bezier:
            self._call("ALMotion", "angleInterpolationBezier", names, times, keyframes, _async=True)
        else:
            self._call("ALMotion", "angleInterpolation", names, keyframes, times, True, _async=True)
        return max((ts[-1] for ts in times if ts), default=0.0)

    def move(self, vx, vy, wz) -> None:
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

    def led(self, target, mode, rgb, intensity, duration) -> None:
        from naoqi_bridge_msgs.action import RunLed
        goal = RunLed.Goal
        r, g, b = (float(c) for c in rgb)
        if mode == goal.MODE_SET_INTENSITY:
            self._call("ALLeds", "setIntensity", target, float(intensity))
        elif mode == goal.MODE_FADE_INTENSITY:
            self._call("ALLeds", "fade", target, float(intensity), float(duration))
        elif mode == goal.MODE_RGB:
            self._call("ALLeds", "fadeRGB", target, r, g, b, 0.0)
        elif mode == goal.MODE_RGB_FADE:
            self._call("ALLeds", "fadeRGB", target, r, g, b, float(duration))
        elif mode == goal.MODE_ON:
            self._call("ALLeds", "on", target)
        elif mode == goal.MODE_OFF:
            self._call("ALLeds", "off", target)
        else:
            raise BackendError(f"unknown LED mode {mode}")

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
        for start in range(0, len(pcm), MAX_BUFFER_FRAMES):
            part = pcm[start:start + MAX_BUFFER_FRAMES]
            self._call("ALAudioDevice", "sendRemoteBufferToOutput", int(len(part)), part.tobytes())

    # ------------------------------------------------------------------ sensors
    def camera(self, which="front") -> Optional[CameraFrame]:
        handle = self._camera_handles.get(which)
        if handle is None or not self._connected.is_set():
            return None
        image = self._call("ALVideoDevice", "getImageRemote", handle)
        if not image:
            return None
        width, height, layers = int(image[0]), int(image[1]), int(image[2])
        data = np.frombuffer(buffer_bytes(image[6]), dtype=np.uint8)
        rgb = data.reshape(height, width, layers)[:, :, :3].copy()
        depth = None
        depth_handle = self._camera_handles.get("depth")
        if which == "front" and depth_handle is not None:
            raw = self._call("ALVideoDevice", "getImageRemote", depth_handle)
            if raw:
                mm = np.frombuffer(buffer_bytes(raw[6]), dtype="<u2").reshape(int(raw[1]), int(raw[0]))
                depth = mm.astype(np.float32) / 1000.0
        stamp = float(image[4]) + float(image[5]) * 1e-6
        return CameraFrame(rgb=rgb, depth_m=depth, stamp=stamp)

    def camera_model(self, which: str, width: int, height: int) -> CameraModel:
        """Both images from the top camera's field of view (the depth camera's own is not modelled)."""
        return CameraModel(width, height, *PEPPER_FRONT_FOV)
