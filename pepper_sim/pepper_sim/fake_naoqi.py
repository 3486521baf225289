"""A fake Pepper for testing the naoqi backend without a robot: Python objects registered as ALMotion,
ALTextToSpeech, ALAnimatedSpeech, ALAudioDevice, ALLeds, ALVideoDevice, ALMemory, ALRobotModel, ALSystem,
ALAutonomousLife and ALBasicAwareness on a standalone libqi session in its own process, so the real qi protocol
is exercised. Every call is recorded; ``FakeRecorder.getCalls()`` returns them.

It reproduces the robot's formats and refusals, so a client that only works against a lenient fake fails here:
- motion (setAngles, trajectories, move) is refused until ``ALMotion.wakeUp()``; ``getBodyNames("Body")``
  lists the 20 joints with the three wheels; setAngles / changeAngles move at their fraction of each joint's
  maximum speed (trajectories end at once);
- ``angleInterpolationBezier`` takes only Bezier keys ``[angle, [type, dTime, dAngle], [type, dTime, dAngle]]``
  with increasing times;
- ALLeds knows only the robot's LED and group names (``listGroups``, ``listLEDs``) and ``fade``/``fadeRGB``
  block for their duration;
- ALAudioDevice calls ``processRemote`` only on clients that listen (its callback reaches the client through
  the endpoints the client listens on); ``sendRemoteBufferToOutput(int nbOfFrames, ALValue buffer)`` (qi
  signature ``(im)``) takes a binary buffer of 16-bit stereo frames, sent as a qi string (Python bytes) or a
  qi::Buffer (C++) (its length must match nbOfFrames) and plays it at ``outputSampleRate``
  (16000 until set), which the microphones hear back (a 1 kHz tone sent at 48 kHz is heard at 333 Hz until
  the rate is set);
- ALVideoDevice returns the 12-field image with raw bytes, knows every resolution id, renames a subscriber
  whose name is taken (``name_0``), refuses more than 8 subscribers, and refuses depth (colour space 17) on
  a stereo head (``--head stereo``);
- ALMemory serves the laser segments, IMU, sonar, bumper, touch and joint current keys, and ALMotion's
  ``Motion/Velocity/Sensor/<joint>`` and ``Motion/Torque/Sensor/<joint>`` (naoqi_driver2's joint velocity and
  effort; ``--no-motion-keys`` leaves them out);
- ``--tcps USER PASSWORD`` makes it a NAOqi 2.9 robot: TLS on ``--port`` with a login (TlsLoginFront);
- the robot's clock is ``--clock-offset`` seconds ahead of the host's (image timestamps are robot time).

Run: python -m pepper_sim.fake_naoqi --port 9559   (a 2.9 robot: --port 9503 --tcps nao PASSWORD)
"""
from __future__ import annotations

import argparse
import json
import math
import signal
import socket
import struct
import sys
import threading
import time
from collections import deque

import numpy as np
import qi

from dec_common.pepper import JOINTS, REST_POSE

BODY = list(REST_POSE)   # 17 joints then WheelFL, WheelFR, WheelB, as NAOqi lists them
AUDIO_RATE = 48000
MAX_VIDEO_SUBSCRIBERS = 8
NAOQI_VERSION = "2.9.5.172"
#: ALVideoDevice resolution ids (kQQQQVGA=8, kQQQVGA=7, kQQVGA=0, kQVGA=1, kVGA=2, k4VGA=3, k16VGA=4)
RESOLUTIONS = {8: (40, 30), 7: (80, 60), 0: (160, 120), 1: (320, 240), 2: (640, 480), 3: (1280, 960),
               4: (2560, 1920)}
#: ALVideoDevice.getCameraModel ids of camera 2 by head: ASUS Xtion (depth) or the stereo head's camera
CAMERA_MODEL = {"xtion": 4, "stereo": 5}
LED_GROUPS = ("AllLeds", "AllLedsRed", "AllLedsGreen", "AllLedsBlue", "FaceLeds", "FaceLedsRed", "FaceLedsGreen",
              "FaceLedsBlue", "RightFaceLeds", "LeftFaceLeds", "ChestLeds", "EarLeds", "RightEarLeds",
              "LeftEarLeds")
LEDS = tuple(f"FaceLed{side}{i}" for side in ("Right", "Left") for i in range(8)) + \
    tuple(f"{side}EarLed{i}" for side in ("Right", "Left") for i in range(1, 11))
LASER_KEY = "Device/SubDeviceList/Platform/LaserSensor/{side}/Horizontal/Seg{seg:02d}/{axis}/Sensor/Value"
#: each laser's pose in base_footprint (x, y, yaw) and the bearings of its 15 segments in its own frame
LASER_MOUNTS = {"Right": (-0.018, -0.0899, -1.757), "Front": (0.0562, 0.0, 0.0), "Left": (-0.018, 0.0899, 1.757)}
ROOM_HALF_SIZE = 2.5   # the fake robot stands in the middle of a square room (m)


class Recorder:
    def __init__(self):
        self.calls: list = []
        self.lock = threading.Lock()

    def add(self, service: str, method: str, *args) -> None:
        with self.lock:
            self.calls.append([time.time(), service, method, json.loads(json.dumps(args, default=repr))])


class Sig:
    """A return signature the qi binding has no class for (a tuple with a raw buffer)."""

    def __init__(self, signature: str):
        self.signature = signature

    def __str__(self):
        return self.signature


class FakeRecorder:
    """Lets a test read what the fake robot was asked to do."""

    def __init__(self, recorder: Recorder, robot: "FakeRobot"):
        self._r, self._robot = recorder, robot

    def getCalls(self):  # noqa: N802
        with self._r.lock:
            return json.dumps(self._r.calls)

    def clearCalls(self):  # noqa: N802
        with self._r.lock:
            self._r.calls.clear()

    def state(self):
        """What a test checks: awake, output rate, video subscribers, autonomous life, basic awareness."""
        r = self._robot
        return json.dumps({"awake": r.motion.awake, "output_rate": r.audio.output_rate,
                           "video_subscribers": sorted(r.video.subs), "life": r.life.state,
                           "awareness": r.awareness.enabled, "audio_clients": sorted(r.audio.clients),
                           "unreachable_clients": sorted(r.audio.unreachable)})


class FakeALMotion:
    def __init__(self, rec: Recorder):
        self.rec = rec
        self.angles = {n: REST_POSE[n] for n in BODY}
        self.velocities = {n: 0.0 for n in BODY}
        self._targets: dict = {}   # joint -> (target angle, rad/s): setAngles moves at a fraction of the maximum
        self._moved_at = time.monotonic()
        self._lock = threading.RLock()
        self.stiff = False
        self.awake = False
        self.pose = [0.0, 0.0, 0.0]
        self.velocity = [0.0, 0.0, 0.0]
        self._t = time.monotonic()

    def _need_awake(self, method: str) -> None:
        if not self.awake:
            self.rec.add("ALMotion", "refused", method, "robot is not awake")
            raise RuntimeError(f"ALMotion.{method}: the robot is resting (call wakeUp first)")

    def _names(self, names) -> list:
        if isinstance(names, str):
            names = BODY if names == "Body" else [names]
        unknown = [n for n in names if n not in self.angles]
        if unknown:
            raise RuntimeError(f"ALMotion: unknown joint names {unknown}")
        return list(names)

    def _integrate(self):
        now = time.monotonic()
        dt, self._t = now - self._t, now
        vx, vy, wz = self.velocity
        c, s = math.cos(self.pose[2]), math.sin(self.pose[2])
        self.pose = [self.pose[0] + (c * vx - s * vy) * dt, self.pose[1] + (s * vx + c * vy) * dt,
                     self.pose[2] + wz * dt]

    def advance(self) -> None:
        """Move each joint with a setAngles target towards it (as the robot does, at the commanded speed)."""
        with self._lock:
            now = time.monotonic()
            dt, self._moved_at = now - self._moved_at, now
            for n in BODY:
                self.velocities[n] = 0.0
            for n, (target, rate) in list(self._targets.items()):
                delta = target - self.angles[n]
                step = rate * dt
                if abs(delta) <= step:
                    self.angles[n] = target
                    del self._targets[n]
                else:
                    self.angles[n] += math.copysign(step, delta)
                    self.velocities[n] = math.copysign(rate, delta)

    def place(self, name: str, angle: float) -> None:
        """Set a joint at once (trajectories, which the fake completes at once; basic awareness)."""
        with self._lock:
            self.advance()
            self._targets.pop(name, None)
            self.angles[name] = angle

    def wakeUp(self):  # noqa: N802
        self.rec.add("ALMotion", "wakeUp")
        self.awake = self.stiff = True

    def rest(self):
        self.rec.add("ALMotion", "rest")
        self.velocity = [0.0, 0.0, 0.0]
        self.awake = self.stiff = False

    def robotIsWakeUp(self):  # noqa: N802
        return self.awake

    def setStiffnesses(self, names, stiffness):  # noqa: N802
        self.rec.add("ALMotion", "setStiffnesses", names, stiffness)
        value = stiffness if isinstance(stiffness, (int, float)) else min(stiffness)
        self.stiff = value > 0.5

    def getBodyNames(self, group):  # noqa: N802
        return list(BODY)

    def getAngles(self, names, use_sensors):  # noqa: N802
        self.advance()
        return [float(self.angles[n]) for n in self._names(names)]

    def _move_to(self, names, angles, speed, relative: bool) -> None:
        with self._lock:
            self.advance()
            fraction = min(1.0, max(0.01, float(speed)))
            for n, a in zip(names, angles):
                start = self._targets.get(n, (self.angles[n], 0.0))[0] if relative else self.angles[n]
                target = JOINTS[n].clamp(start + a if relative else a)
                self._targets[n] = (target, fraction * JOINTS[n].max_velocity)

    def setAngles(self, names, angles, speed):  # noqa: N802
        self.rec.add("ALMotion", "setAngles", names, angles, speed)
        self._need_awake("setAngles")
        names = self._names(names)
        angles = angles if isinstance(angles, list) else [angles] * len(names)
        self._move_to(names, angles, speed, relative=False)

    def changeAngles(self, names, angles, speed):  # noqa: N802
        self.rec.add("ALMotion", "changeAngles", names, angles, speed)
        self._need_awake("changeAngles")
        names = self._names(names)
        angles = angles if isinstance(angles, list) else [angles] * len(names)
        self._move_to(names, angles, speed, relative=True)

    @staticmethod
    def _check_times(times, count, name):
        if len(times) != count:
            raise RuntimeError(f"{name}: {count} keys but {len(times)} times")
        if any(t <= 0 for t in times[:1]) or any(b <= a for a, b in zip(times, times[1:])):
            raise RuntimeError(f"{name}: times must be positive and increasing, got {list(times)}")

    def angleInterpolationBezier(self, names, times, keys):  # noqa: N802
        self.rec.add("ALMotion", "angleInterpolationBezier", names, times, keys)
        self._need_awake("angleInterpolationBezier")
        names = self._names(names)
        if len(times) != len(names) or len(keys) != len(names):
            raise RuntimeError("ALMotion.angleInterpolationBezier: one times and one keys list per joint")
        for name, ts, ks in zip(names, times, keys):
            self._check_times(ts, len(ks), f"ALMotion.angleInterpolationBezier({name})")
            for key in ks:
                if not (isinstance(key, (list, tuple)) and len(key) == 3 and isinstance(key[0], float)
                        and all(isinstance(h, (list, tuple)) and len(h) == 3 and h[0] in (1, 2, 3) for h in key[1:])):
                    raise RuntimeError(f"ALMotion.angleInterpolationBezier({name}): a key is "
                                       f"[angle, [type, dTime, dAngle], [type, dTime, dAngle]], got {key!r}")
        for n, ks in zip(names, keys):
            self.place(n, JOINTS[n].clamp(ks[-1][0]))

    def angleInterpolation(self, names, angles, times, absolute):  # noqa: N802
        self.rec.add("ALMotion", "angleInterpolation", names, angles, times, absolute)
        self._need_awake("angleInterpolation")
        names = self._names(names)
        if len(angles) != len(names) or len(times) != len(names):
            raise RuntimeError("ALMotion.angleInterpolation: one angle and one time list per joint")
        for name, a, ts in zip(names, angles, times):
            self._check_times(ts, len(a), f"ALMotion.angleInterpolation({name})")
        for n, a in zip(names, angles):
            self.place(n, JOINTS[n].clamp(a[-1] if absolute else self.angles[n] + sum(a)))

    def move(self, vx, vy, wz):
        self._integrate()
        self.rec.add("ALMotion", "move", vx, vy, wz)
        if vx or vy or wz:
            self._need_awake("move")
        self.velocity = [vx, vy, wz]

    def stopMove(self):  # noqa: N802
        self._integrate()
        self.velocity = [0.0, 0.0, 0.0]

    def getRobotPosition(self, use_sensors):  # noqa: N802
        self._integrate()
        return list(self.pose)

    def getRobotVelocity(self):  # noqa: N802
        return list(self.velocity)


class FakeALTextToSpeech:
    def __init__(self, rec: Recorder):
        self.rec = rec
        self._stop = threading.Event()

    def say(self, text):
        self.rec.add("ALTextToSpeech", "say", text)
        self._stop.clear()
        self._stop.wait(min(5.0, len(text) / 15.0))

    def stopAll(self):  # noqa: N802
        self.rec.add("ALTextToSpeech", "stopAll")
        self._stop.set()


class FakeALAnimatedSpeech:
    def __init__(self, rec: Recorder):
        self.rec = rec

    def say(self, text, configuration):
        self.rec.add("ALAnimatedSpeech", "say", text, dict(configuration))
        time.sleep(min(5.0, len(text) / 15.0))


class FakeALLeds:
    def __init__(self, rec: Recorder):
        self.rec = rec

    def _check(self, method, name):
        if name not in LED_GROUPS and name not in LEDS:
            raise RuntimeError(f"ALLeds.{method}: '{name}' is neither an LED nor a group of this robot")

    def listGroups(self):  # noqa: N802
        return list(LED_GROUPS)

    def listLEDs(self):  # noqa: N802
        return list(LEDS)

    def fadeRGB(self, name, r, g, b, duration):  # noqa: N802
        self.rec.add("ALLeds", "fadeRGB", name, r, g, b, duration)
        self._check("fadeRGB", name)
        time.sleep(duration)   # the robot returns when the fade is over

    def fade(self, name, intensity, duration):
        self.rec.add("ALLeds", "fade", name, intensity, duration)
        self._check("fade", name)
        time.sleep(duration)

    def setIntensity(self, name, intensity):  # noqa: N802
        self.rec.add("ALLeds", "setIntensity", name, intensity)
        self._check("setIntensity", name)

    def on(self, name):
        self.rec.add("ALLeds", "on", name)
        self._check("on", name)

    def off(self, name):
        self.rec.add("ALLeds", "off", name)
        self._check("off", name)


def binary_argument(value, method: str) -> tuple[bytes, str]:
    """The bytes of an ALValue binary argument and how they travelled: "string" (a qi string, what the Python
    binding makes of bytes) or "raw" (a qi::Buffer). A Python service receives a string inside a dynamic as
    str when it is valid UTF-8 and as the text of the bytes' repr otherwise (the binding's conversion), so
    both are turned back into the bytes that were sent."""
    if isinstance(value, bytearray):
        return bytes(value), "raw"
    if isinstance(value, bytes):
        return value, "string"
    if isinstance(value, str):
        if value.startswith(("b'", 'b"')):
            import ast
            try:
                literal = ast.literal_eval(value)
            except (ValueError, SyntaxError):
                literal = None
            if isinstance(literal, bytes):
                return literal, "string"
        return value.encode("utf-8", "surrogateescape"), "string"
    raise RuntimeError(f"{method}: the buffer must be binary (bytes), got {type(value).__name__}")


def _listens(endpoints) -> bool:
    """Whether the robot, another machine, can reach one of a client's endpoints. libqi gives a client that
    registers a service without listen() a listener on its loopback only: unreachable from a robot. A loopback
    endpoint counts only when its socket also takes connections from another address (127.0.0.2 stands for
    the network), as a client listening on its network interfaces does."""
    for url in endpoints:
        if not url.startswith("tcp://"):
            continue
        host, _, port = url[len("tcp://"):].rpartition(":")
        if host.startswith("127.") or host == "localhost":
            host = "127.0.0.2"
        try:
            with socket.create_connection((host, int(port)), timeout=1.0):
                return True
        except OSError:
            continue
    return False


class FakeALAudioDevice:
    """Speakers play at outputSampleRate into a loopback the microphones hear, with a little noise."""

    def __init__(self, rec: Recorder, session, mic_config: int):
        self.rec = rec
        self.session = session
        self.mic_config = mic_config
        self.output_rate = 16000
        self.frames_received = 0
        self.clients: dict = {}
        self.unreachable: set = set()
        self._loopback: deque = deque()
        self._lock = threading.Lock()

    # NAOqi's signature is (im): an ALValue holding a binary. The Python binding sends bytes as a qi string (a
    # binary-safe 's' inside the dynamic), naoqi_driver2 (C++) a qi::Buffer ('r'); both are accepted, nothing else
    @qi.bind(qi.Bool, [qi.Int32, qi.Dynamic])
    def sendRemoteBufferToOutput(self, nb_frames, buffer):  # noqa: N802
        buffer, kind = binary_argument(buffer, "ALAudioDevice.sendRemoteBufferToOutput")
        if len(buffer) != 4 * int(nb_frames):
            raise RuntimeError(f"ALAudioDevice.sendRemoteBufferToOutput: {nb_frames} stereo frames are "
                               f"{4 * nb_frames} bytes, got {len(buffer)}")
        self.frames_received += int(nb_frames)
        self.rec.add("ALAudioDevice", "sendRemoteBufferToOutput", int(nb_frames), len(buffer), kind)
        mono = np.frombuffer(bytes(buffer), dtype="<i2").reshape(-1, 2).mean(axis=1)
        # played at output_rate, heard at 48 kHz: the sound is stretched by 48000 / output_rate
        n_out = int(round(len(mono) * AUDIO_RATE / self.output_rate))
        heard = np.interp(np.arange(n_out) * self.output_rate / AUDIO_RATE, np.arange(len(mono)), mono)
        with self._lock:
            self._loopback.extend(heard.astype(np.float32))
        time.sleep(nb_frames / self.output_rate * 0.5)
        return True

    def setParameter(self, name, value):  # noqa: N802
        self.rec.add("ALAudioDevice", "setParameter", name, value)
        if name != "outputSampleRate" or value not in (16000, 22050, 44100, 48000):
            raise RuntimeError(f"ALAudioDevice.setParameter: unsupported {name}={value}")
        self.output_rate = int(value)

    def getParameter(self, name):  # noqa: N802
        if name != "outputSampleRate":
            raise RuntimeError(f"ALAudioDevice.getParameter: unknown parameter {name}")
        return self.output_rate

    def setClientPreferences(self, name, rate, channels, deinterleaved):  # noqa: N802
        self.rec.add("ALAudioDevice", "setClientPreferences", name, rate, channels, deinterleaved)

    def subscribe(self, name):
        self.rec.add("ALAudioDevice", "subscribe", name)
        stop = threading.Event()
        self.clients[name] = stop
        threading.Thread(target=self._feed, args=(name, stop), daemon=True).start()

    def unsubscribe(self, name):
        self.rec.add("ALAudioDevice", "unsubscribe", name)
        stop = self.clients.pop(name, None)
        if stop is not None:
            stop.set()

    def _feed(self, name, stop):
        try:
            info = self.session.service("ServiceDirectory").service(name)
            if not _listens(info["endpoints"]):
                # on a robot ALAudioDevice connects to the client's endpoints: a client that does not
                # listen cannot be reached
                self.unreachable.add(name)
                self.rec.add("ALAudioDevice", "unreachable", name)
                return
            client = self.session.service(name)
        except RuntimeError:
            return
        n, rng = 4096, np.random.default_rng(0)
        order = [3, 5, 0, 2] if self.mic_config else [5, 3, 0, 2]
        while not stop.wait(n / AUDIO_RATE):
            with self._lock:
                k = min(n, len(self._loopback))
                sound = np.zeros(n, np.float32)
                sound[:k] = [self._loopback.popleft() for _ in range(k)]
            block = (sound + rng.normal(0, 30, n)).clip(-32768, 32767).astype("<i2")
            frames = np.repeat(block[:, None], 4, axis=1)
            frames[:, order.index(0)] //= 2   # the channels differ a little (front left is quieter)
            try:
                client.processRemote(4, n, [int(time.time()), 0], frames.tobytes())
            except RuntimeError:
                return


class FakeALVideoDevice:
    def __init__(self, rec: Recorder, head: str, clock_offset: float):
        self.rec = rec
        self.head = head
        self.clock_offset = clock_offset
        self.subs: dict = {}

    def getCameraModel(self, camera):  # noqa: N802
        return CAMERA_MODEL[self.head] if camera == 2 else 2

    def subscribeCamera(self, name, camera, resolution, colorspace, fps):  # noqa: N802
        self.rec.add("ALVideoDevice", "subscribeCamera", name, camera, resolution, colorspace, fps)
        if len(self.subs) >= MAX_VIDEO_SUBSCRIBERS:
            raise RuntimeError(f"ALVideoDevice.subscribeCamera: too many subscribers ({MAX_VIDEO_SUBSCRIBERS})")
        if resolution not in RESOLUTIONS or camera not in (0, 1, 2):
            raise RuntimeError(f"ALVideoDevice.subscribeCamera: bad camera {camera} or resolution {resolution}")
        if camera == 2 and colorspace == 17 and self.head != "xtion":
            raise RuntimeError("ALVideoDevice.subscribeCamera: colour space 17 (depth) needs a depth camera")
        if camera == 2 and colorspace == 17 and resolution not in (0, 1, 7, 8):
            raise RuntimeError(f"ALVideoDevice.subscribeCamera: depth resolution {resolution} is not supported")
        handle, i = name, 0
        while handle in self.subs:   # NAOqi renames a subscriber whose name is taken
            handle, i = f"{name}_{i}", i + 1
        self.subs[handle] = (RESOLUTIONS[resolution], camera, colorspace)
        return handle

    def unsubscribe(self, handle):
        self.rec.add("ALVideoDevice", "unsubscribe", handle)
        return self.subs.pop(handle, None) is not None

    @qi.bind(Sig("(iiiiiiriffff)"))
    def getImageRemote(self, handle):  # noqa: N802
        if handle not in self.subs:
            raise RuntimeError(f"ALVideoDevice.getImageRemote: no subscriber {handle}")
        (w, h), camera, colorspace = self.subs[handle]
        now = time.time() + self.clock_offset    # the robot's clock
        if colorspace == 17:
            data, layers = np.full((h, w), 1500, dtype="<u2").tobytes(), 2
            hfov, vfov = math.radians(58.0), math.radians(45.0)
        else:
            img = np.zeros((h, w, 3), np.uint8)
            img[..., 0] = np.linspace(0, 255, w, dtype=np.uint8)[None, :]
            img[..., 2] = 128
            data, layers = img.tobytes(), 3
            hfov, vfov = math.radians(55.2), math.radians(44.3)
        return (w, h, layers, colorspace, int(now), int((now % 1) * 1e6), bytearray(data), camera,
                -hfov / 2, -vfov / 2, hfov / 2, vfov / 2)


def laser_points(side: str) -> list[tuple[float, float]]:
    """The 15 (x, y) points of one laser in its own frame, on the walls of the square room."""
    mx, my, yaw = LASER_MOUNTS[side]
    points = []
    for seg in range(15):
        bearing = math.radians(30.0) - seg * math.radians(60.0) / 14   # +30 deg .. -30 deg
        world = yaw + bearing
        c, s = math.cos(world), math.sin(world)
        t = min((ROOM_HALF_SIZE - (mx if c > 0 else -mx)) / abs(c) if abs(c) > 1e-9 else math.inf,
                (ROOM_HALF_SIZE - (my if s > 0 else -my)) / abs(s) if abs(s) > 1e-9 else math.inf)
        points.append((t * math.cos(bearing), t * math.sin(bearing)))
    return points


class FakeALMemory:
    def __init__(self, rec: Recorder, motion: FakeALMotion, motion_keys: bool = True):
        self.rec = rec
        self.motion = motion
        self.motion_keys = motion_keys   # ALMotion's Motion/Velocity/Sensor and Motion/Torque/Sensor keys
        self.values: dict = {}
        for side in LASER_MOUNTS:
            for seg, (x, y) in enumerate(laser_points(side), start=1):
                self.values[LASER_KEY.format(side=side, seg=seg, axis="X")] = x
                self.values[LASER_KEY.format(side=side, seg=seg, axis="Y")] = y
        for prefix in ("InertialSensor", "InertialSensorBase"):
            for axis in "XYZ":
                self.values[f"Device/SubDeviceList/{prefix}/Gyroscope{axis}/Sensor/Value"] = 0.0
                self.values[f"Device/SubDeviceList/{prefix}/Accelerometer{axis}/Sensor/Value"] = \
                    -9.81 if axis == "Z" else 0.0
                self.values[f"Device/SubDeviceList/{prefix}/Angle{axis}/Sensor/Value"] = 0.0
        self.values["Device/SubDeviceList/Platform/Front/Sonar/Sensor/Value"] = ROOM_HALF_SIZE - 0.07
        self.values["Device/SubDeviceList/Platform/Back/Sonar/Sensor/Value"] = ROOM_HALF_SIZE - 0.07
        for key in ("Platform/FrontRight/Bumper", "Platform/FrontLeft/Bumper", "Platform/Back/Bumper",
                    "Head/Touch/Front", "Head/Touch/Middle", "Head/Touch/Rear", "LHand/Touch/Back",
                    "RHand/Touch/Back"):
            self.values[f"Device/SubDeviceList/{key}/Sensor/Value"] = 0.0

    def _value(self, key):
        if self.motion_keys and key.startswith(("Motion/Velocity/Sensor/", "Motion/Torque/Sensor/")):
            joint = key.rsplit("/", 1)[1]
            if joint in self.motion.angles:
                if key.startswith("Motion/Velocity/"):
                    self.motion.advance()
                    return float(self.motion.velocities[joint])
                return 0.12 if self.motion.stiff else 0.0   # N.m: holding the joint against gravity
        if key.endswith("/ElectricCurrent/Sensor/Value"):
            joint = key.split("/")[2]
            if joint in self.motion.angles:
                return 0.3 if self.motion.stiff else 0.0
        if key not in self.values:
            raise RuntimeError(f"ALMemory.getData: key '{key}' does not exist")
        return self.values[key]

    def getData(self, key):  # noqa: N802
        return self._value(key)

    def getListData(self, keys):  # noqa: N802
        return [self._value(k) for k in keys]

    def insertData(self, key, value):  # noqa: N802
        self.rec.add("ALMemory", "insertData", key, value)
        self.values[key] = value


class FakeALRobotModel:
    def __init__(self, mic_config: int):
        self.mic_config = mic_config

    def _getMicrophoneConfig(self):  # noqa: N802
        return self.mic_config

    def getRobotType(self):  # noqa: N802
        return "Juliette"


class FakeALSystem:
    def systemVersion(self):  # noqa: N802
        return NAOQI_VERSION

    def robotName(self):  # noqa: N802
        return "fake-pepper"


class FakeALAutonomousLife:
    def __init__(self, rec: Recorder, motion: FakeALMotion):
        self.rec, self.motion = rec, motion
        self.state = "solitary"
        self.abilities = {"BasicAwareness": True}

    def getState(self):  # noqa: N802
        return self.state

    def setState(self, state):  # noqa: N802
        self.rec.add("ALAutonomousLife", "setState", state)
        if state not in ("disabled", "solitary", "interactive", "safeguard"):
            raise RuntimeError(f"ALAutonomousLife.setState: unknown state {state}")
        self.state = state
        if state == "disabled":
            self.motion.rest()   # as on the robot: disabling autonomous life puts Pepper to rest

    def setAutonomousAbilityEnabled(self, ability, enabled):  # noqa: N802
        self.rec.add("ALAutonomousLife", "setAutonomousAbilityEnabled", ability, enabled)
        self.abilities[ability] = bool(enabled)


class FakeALBasicAwareness:
    """While enabled (and the robot awake) it turns the head now and then, as the robot's does."""

    def __init__(self, rec: Recorder, motion: FakeALMotion):
        self.rec, self.motion = rec, motion
        self.enabled = True
        threading.Thread(target=self._look_around, daemon=True).start()

    def setEnabled(self, enabled):  # noqa: N802
        self.rec.add("ALBasicAwareness", "setEnabled", enabled)
        self.enabled = bool(enabled)

    def isEnabled(self):  # noqa: N802
        return self.enabled

    def _look_around(self):
        sign = 1.0
        while True:
            time.sleep(1.0)
            if self.enabled and self.motion.awake:
                self.motion.place("HeadYaw", 0.5 * sign)
                sign = -sign

QI_MAGIC = 0x42ADDE42   # 0x42dead42 on the wire
QI_HEADER = struct.Struct("<IIIHBBIII")   # magic, id, size, version, type, flags, service, object, action
TYPE_CALL, TYPE_ERROR, SERVICE_SERVER, ACTION_AUTHENTICATE = 1, 3, 0, 8


def _qi_value(data: bytes, pos: int, signature: str) -> tuple[object, int]:
    """One value of a (simple) qi signature from a binary message payload: (value, next position)."""
    fixed = {"b": "<?", "c": "<b", "C": "<B", "w": "<h", "W": "<H", "i": "<i", "I": "<I", "l": "<q", "L": "<Q",
             "f": "<f", "d": "<d"}
    if signature in fixed:
        fmt = struct.Struct(fixed[signature])
        return fmt.unpack_from(data, pos)[0], pos + fmt.size
    if signature in ("s", "r"):
        (size,) = struct.unpack_from("<I", data, pos)
        return data[pos + 4:pos + 4 + size], pos + 4 + size
    if signature == "m":
        inner, pos = _qi_value(data, pos, "s")
        return _qi_value(data, pos, inner.decode())
    raise ValueError(f"unsupported signature {signature!r} in the authentication data")


def capability_map(payload: bytes) -> dict:
    """A qi CapabilityMap ({sm}) from a message payload; strings as bytes."""
    (count,) = struct.unpack_from("<I", payload, 0)
    pos, result = 4, {}
    for _ in range(count):
        key, pos = _qi_value(payload, pos, "s")
        result[key.decode()], pos = _qi_value(payload, pos, "m")
    return result


class TlsLoginFront:
    """NAOqi 2.9's ``tcps`` endpoint with a login, in front of the fake's services: the Python binding cannot
    serve TLS (its sessions have no certificate: listening on tcps fails with "SSL certificates/key missing") nor
    check a login (no server-side authentication provider), so this front does both as the robot does. It
    terminates TLS with a self-signed certificate made by ``openssl`` (a robot's is self-signed too; libqi does
    not verify it), then reads the client's first message, which must be libqi's authentication call (service
    0, action 8, a capability map with ``auth_user`` and ``auth_token``, which the client authenticator's
    ``user`` and ``token`` become). A wrong or missing login gets the error reply libqi's server sends
    ("Authentication failed: ...") and the connection is closed; a right one is passed on and from then on
    the bytes flow both ways. The services' endpoints are relative (``qi:ALMotion``), so every call goes
    through this connection."""

    def __init__(self, port: int, inner_port: int, user: str, password: str, rec: Recorder):
        import shutil
        import ssl
        import tempfile
        if shutil.which("openssl") is None:
            raise RuntimeError("the fake robot's tcps endpoint needs the openssl command for its certificate")
        self.inner_port, self.user, self.password, self.rec = inner_port, user, password, rec
        folder = tempfile.mkdtemp(prefix="fake_naoqi_tls_")
        cert, key = f"{folder}/cert.pem", f"{folder}/key.pem"
        import subprocess
        subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "2", "-subj",
                        "/CN=fake-pepper", "-keyout", key, "-out", cert], check=True, capture_output=True)
        self.context = ssl.SSLContext(ssl.PROTOCOL_TLS_SERVER)
        self.context.load_cert_chain(cert, key)
        shutil.rmtree(folder, ignore_errors=True)
        self.listener = socket.create_server(("127.0.0.1", port))
        threading.Thread(target=self._accept, name="tls-front", daemon=True).start()

    def _accept(self) -> None:
        while True:
            try:
                raw, _ = self.listener.accept()
            except OSError:
                return
            threading.Thread(target=self._serve, args=(raw,), daemon=True).start()

    @staticmethod
    def _read(conn, size: int) -> bytes:
        data = b""
        while len(data) < size:
            chunk = conn.recv(size - len(data))
            if not chunk:
                raise ConnectionError("closed during the authentication")
            data += chunk
        return data

    def _login_error(self, header: tuple, payload: bytes) -> str | None:
        """Why the first message does not log in, or None."""
        _, _, _, _, kind, _, service, _, action = header
        if (kind, service, action) != (TYPE_CALL, SERVICE_SERVER, ACTION_AUTHENTICATE):
            return (f"Expected authentication (service #{SERVICE_SERVER}, type #{TYPE_CALL}, action "
                    f"#{ACTION_AUTHENTICATE}), received service #{service}, type #{kind}, action #{action}")
        try:
            caps = capability_map(payload)
        except (ValueError, struct.error) as exc:
            return f"Authentication failed: unreadable authentication data ({exc})"
        user, token = caps.get("auth_user"), caps.get("auth_token")
        if user is None or token is None:
            return "Authentication failed: no user and token (this robot needs a login)"
        if user != self.user.encode() or token != self.password.encode():
            return "Authentication failed: wrong user or password"
        return None

    def _serve(self, raw) -> None:
        import select
        conn = inner = None
        try:
            raw.settimeout(10.0)
            conn = self.context.wrap_socket(raw, server_side=True)
            head = self._read(conn, QI_HEADER.size)
            header = QI_HEADER.unpack(head)
            if header[0] != QI_MAGIC:
                return
            payload = self._read(conn, header[2])
            error = self._login_error(header, payload)
            if error is not None:
                self.rec.add("TlsLoginFront", "refused", error)
                text = error.encode()
                body = struct.pack("<I", 1) + b"s" + struct.pack("<I", len(text)) + text   # a dynamic string
                magic, mid, _, version, _, flags, service, obj, action = header
                conn.sendall(QI_HEADER.pack(magic, mid, len(body), version, TYPE_ERROR, 0, service, obj, action)
                             + body)
                conn.settimeout(2.0)   # as libqi's server: the client reads the error, then the socket closes
                while conn.recv(4096):
                    pass
                return
            self.rec.add("TlsLoginFront", "login", header[1])
            conn.settimeout(None)
            inner = socket.create_connection(("127.0.0.1", self.inner_port))
            inner.sendall(head + payload)
            while True:   # one thread per connection: an SSL socket is not shared between threads
                readable = [conn] if conn.pending() else select.select([conn, inner], [], [], 1.0)[0]
                if conn in readable:
                    data = conn.recv(65536)
                    if not data:
                        return
                    inner.sendall(data)
                if inner in readable:
                    data = inner.recv(65536)
                    if not data:
                        return
                    conn.sendall(data)
        except (OSError, ConnectionError, ValueError):
            return
        finally:
            for sock in (inner, conn or raw):
                if sock is not None:
                    try:
                        sock.close()
                    except OSError:
                        pass


class FakeRobot:
    """Every fake service, built on one session."""

    def __init__(self, session, head: str = "xtion", mic_config: int = 1, clock_offset: float = 1000.0,
                 motion_keys: bool = True):
        self.rec = Recorder()
        self.motion = FakeALMotion(self.rec)
        self.audio = FakeALAudioDevice(self.rec, session, mic_config)
        self.video = FakeALVideoDevice(self.rec, head, clock_offset)
        self.life = FakeALAutonomousLife(self.rec, self.motion)
        self.awareness = FakeALBasicAwareness(self.rec, self.motion)
        self.services = {
            "ALMotion": self.motion, "ALTextToSpeech": FakeALTextToSpeech(self.rec),
            "ALAnimatedSpeech": FakeALAnimatedSpeech(self.rec), "ALLeds": FakeALLeds(self.rec),
            "ALAudioDevice": self.audio, "ALVideoDevice": self.video,
            "ALMemory": FakeALMemory(self.rec, self.motion, motion_keys), "ALRobotModel": FakeALRobotModel(mic_config),
            "ALSystem": FakeALSystem(), "ALAutonomousLife": self.life, "ALBasicAwareness": self.awareness,
            "FakeRecorder": FakeRecorder(self.rec, self),
        }


def serve(port: int, head: str = "xtion", mic_config: int = 1, clock_offset: float = 1000.0,
          motion_keys: bool = True, login: tuple[str, str] | None = None):
    """Start the fake robot; returns (session, endpoint, robot). With ``login`` (user, password) it is a NAOqi
    2.9 robot: ``tcps`` on ``port`` with that login (TlsLoginFront), its services on a loopback tcp port."""
    session = qi.Session()
    session.listenStandalone(f"tcp://127.0.0.1:{0 if login else port}")
    robot = FakeRobot(session, head, mic_config, clock_offset, motion_keys)
    for name, obj in robot.services.items():
        session.registerService(name, obj)
    endpoint = next(e for e in session.endpoints() if e.startswith("tcp://127.0.0.1:"))
    if login:
        robot.front = TlsLoginFront(port, int(endpoint.rsplit(":", 1)[1]), *login, robot.rec)
        endpoint = f"tcps://127.0.0.1:{port}"
    return session, endpoint, robot


def spawn(port: int, *options: str, timeout: float = 20.0):
    """The fake robot in its own process (``options`` as on the command line), once it listens; stop() it."""
    from dec_common.testing import NodeProcess, wait_for
    fake = NodeProcess([sys.executable, "-m", "pepper_sim.fake_naoqi", "--port", str(port), *options])
    if not wait_for(lambda: "fake Pepper listening" in fake.output() or not fake.alive(), timeout) \
            or not fake.alive():
        out = fake.output()
        fake.stop()
        raise RuntimeError(f"the fake Pepper did not start: {out[-2000:]}")
    return fake


class _Login:
    """libqi's client authenticator (and its factory): the login a NAOqi 2.9 robot asks for."""

    def __init__(self, user: str, password: str):
        self.user, self.password = user, password

    def newAuthenticator(self):  # noqa: N802 (libqi's name)
        return self

    def initialAuthData(self):  # noqa: N802 (libqi's name)
        return {"user": self.user, "token": self.password}


class FakeClient:
    """A test's view of the fake robot, over qi: its call log and state (``login``: through its tcps front)."""

    def __init__(self, port: int, login: tuple[str, str] | None = None):
        self.session = qi.Session()
        if login:
            self.session.setClientAuthenticatorFactory(_Login(*login))
        self.session.connect(f"{'tcps' if login else 'tcp'}://127.0.0.1:{port}")
        self.recorder = self.session.service("FakeRecorder")

    def calls(self, method=None) -> list:
        return [c for c in json.loads(self.recorder.getCalls()) if method is None or c[2] == method]

    def state(self) -> dict:
        return json.loads(self.recorder.state())

    def close(self) -> None:
        self.session.close()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--port", type=int, default=9559)
    parser.add_argument("--head", default="xtion", choices=sorted(CAMERA_MODEL),
                        help="xtion: a depth camera (colour space 17); stereo: a stereo head without one")
    parser.add_argument("--mic-config", type=int, default=1, choices=(0, 1),
                        help="ALRobotModel._getMicrophoneConfig: 1 recent heads (channels 3 5 0 2), 0 older")
    parser.add_argument("--clock-offset", type=float, default=1000.0, help="robot clock minus host clock (s)")
    parser.add_argument("--tcps", nargs=2, metavar=("USER", "PASSWORD"),
                        help="a NAOqi 2.9 robot: tcps on --port (9503 on a robot) with this login")
    parser.add_argument("--no-motion-keys", action="store_true",
                        help="ALMemory without ALMotion's Motion/Velocity/Sensor and Motion/Torque/Sensor keys")
    args = parser.parse_args(argv)
    session, endpoint, _ = serve(args.port, args.head, args.mic_config, args.clock_offset,
                                 not args.no_motion_keys, tuple(args.tcps) if args.tcps else None)
    print(f"fake Pepper listening on {endpoint}", flush=True)
    stop = threading.Event()
    signal.signal(signal.SIGINT, lambda *_: stop.set())
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    while not stop.wait(0.2):
        pass
    session.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
