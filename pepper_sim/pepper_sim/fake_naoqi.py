"""A fake Pepper for testing the naoqi backend without a robot: Python objects registered as ALMotion,
ALTextToSpeech, ALAnimatedSpeech, ALAudioDevice, ALLeds and ALVideoDevice on a standalone libqi session,
so the real qi protocol is exercised. Every call is recorded; ``FakeRecorder.getCalls()`` returns them.

Run: python -m pepper_sim.fake_naoqi --port 9559
"""
from __future__ import annotations

import argparse
import json
import math
import signal
import sys
import threading
import time

import numpy as np
import qi

from dec_common.pepper import JOINTS, REST_POSE

BODY = [n for n in REST_POSE if not n.startswith("Wheel")]


class Recorder:
    def __init__(self):
        self.calls: list = []
        self.lock = threading.Lock()

    def add(self, service: str, method: str, *args) -> None:
        with self.lock:
            self.calls.append([time.time(), service, method, json.loads(json.dumps(args, default=repr))])


class FakeRecorder:
    """Lets a test read what the fake robot was asked to do."""

    def __init__(self, recorder: Recorder):
        self._r = recorder

    def getCalls(self):  # noqa: N802
        with self._r.lock:
            return json.dumps(self._r.calls)

    def clearCalls(self):  # noqa: N802
        with self._r.lock:
            self._r.calls.clear()


class FakeALMotion:
    def __init__(self, rec: Recorder):
        self.rec = rec
        self.angles = {n: REST_POSE[n] for n in BODY}
        self.pose = [0.0, 0.0, 0.0]
        self.velocity = [0.0, 0.0, 0.0]
        self._t = time.monotonic()

    def _integrate(self):
        now = time.monotonic()
        dt, self._t = now - self._t, now
        vx, vy, wz = self.velocity
        c, s = math.cos(self.pose[2]), math.sin(self.pose[2])
        self.pose = [self.pose[0] + (c * vx - s * vy) * dt, self.pose[1] + (s * vx + c * vy) * dt,
                     self.pose[2] + wz * dt]

    def getBodyNames(self, group):  # noqa: N802
        return list(BODY)

    def getAngles(self, names, use_sensors):  # noqa: N802
        if names == "Body":
            names = BODY
        return [float(self.angles[n]) for n in names]

    def setAngles(self, names, angles, speed):  # noqa: N802
        self.rec.add("ALMotion", "setAngles", list(names), list(angles), speed)
        for n, a in zip(names, angles):
            self.angles[n] = JOINTS[n].clamp(a)

    def changeAngles(self, names, angles, speed):  # noqa: N802
        self.rec.add("ALMotion", "changeAngles", list(names), list(angles), speed)
        for n, a in zip(names, angles):
            self.angles[n] = JOINTS[n].clamp(self.angles[n] + a)

    def angleInterpolationBezier(self, names, times, angles):  # noqa: N802
        self.rec.add("ALMotion", "angleInterpolationBezier", list(names), [list(t) for t in times],
                     [list(a) for a in angles])
        for n, a in zip(names, angles):
            self.angles[n] = a[-1]

    def angleInterpolation(self, names, angles, times, absolute):  # noqa: N802
        self.rec.add("ALMotion", "angleInterpolation", list(names), [list(a) for a in angles],
                     [list(t) for t in times], absolute)
        for n, a in zip(names, angles):
            self.angles[n] = a[-1]

    def move(self, vx, vy, wz):
        self._integrate()
        self.rec.add("ALMotion", "move", vx, vy, wz)
        self.velocity = [vx, vy, wz]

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

    def fadeRGB(self, name, r, g, b, duration):  # noqa: N802
        self.rec.add("ALLeds", "fadeRGB", name, r, g, b, duration)
        time.sleep(duration)

    def fade(self, name, intensity, duration):
        self.rec.add("ALLeds", "fade", name, intensity, duration)
        time.sleep(duration)

    def setIntensity(self, name, intensity):  # noqa: N802
        self.rec.add("ALLeds", "setIntensity", name, intensity)

    def on(self, name):
        self.rec.add("ALLeds", "on", name)

    def off(self, name):
        self.rec.add("ALLeds", "off", name)


class FakeALAudioDevice:
    """Speakers record what they get; microphones send a 440 Hz tone to the subscribed client."""

    def __init__(self, rec: Recorder, session):
        self.rec = rec
        self.session = session
        self.frames_received = 0
        self._clients: dict = {}
        self._stop = threading.Event()

    @qi.bind(qi.Bool, [qi.Int32, qi.Buffer])   # NAOqi's (int, buffer) signature
    def sendRemoteBufferToOutput(self, nb_frames, buffer):  # noqa: N802
        self.frames_received += int(nb_frames)
        self.rec.add("ALAudioDevice", "sendRemoteBufferToOutput", int(nb_frames), len(bytes(buffer)))
        time.sleep(nb_frames / 48000.0 * 0.5)
        return True

    def setClientPreferences(self, name, rate, channels, deinterleaved):  # noqa: N802
        self.rec.add("ALAudioDevice", "setClientPreferences", name, rate, channels, deinterleaved)

    def subscribe(self, name):
        self.rec.add("ALAudioDevice", "subscribe", name)
        stop = threading.Event()
        self._clients[name] = stop
        threading.Thread(target=self._feed, args=(name, stop), daemon=True).start()

    def unsubscribe(self, name):
        self.rec.add("ALAudioDevice", "unsubscribe", name)
        stop = self._clients.pop(name, None)
        if stop is not None:
            stop.set()

    def _feed(self, name, stop):
        try:
            client = self.session.service(name)
        except RuntimeError:
            return
        n, t = 4096, 0
        while not stop.wait(n / 48000.0):
            tone = (np.sin(2 * np.pi * 440 * (np.arange(n) + t) / 48000) * 8000).astype("<i2")
            t += n
            try:
                client.processRemote(4, n, [int(time.time()), 0], np.repeat(tone, 4).tobytes())
            except RuntimeError:
                return


class FakeALVideoDevice:
    def __init__(self, rec: Recorder):
        self.rec = rec
        self._subs = {}

    def subscribeCamera(self, name, camera, resolution, colorspace, fps):  # noqa: N802
        self.rec.add("ALVideoDevice", "subscribeCamera", name, camera, resolution, colorspace, fps)
        size = {0: (160, 120), 1: (320, 240), 2: (640, 480)}.get(resolution, (320, 240))
        self._subs[name] = (size, colorspace)
        return name

    def unsubscribe(self, handle):
        self._subs.pop(handle, None)
        return True

    def getImageRemote(self, handle):  # noqa: N802
        (w, h), colorspace = self._subs[handle]
        now = time.time()
        if colorspace == 17:
            data = np.full((h, w), 1500, dtype="<u2").tobytes()
            layers = 2
        else:
            img = np.zeros((h, w, 3), np.uint8)
            img[..., 0] = np.linspace(0, 255, w, dtype=np.uint8)[None, :]
            img[..., 2] = 128
            data, layers = img.tobytes(), 3
        # an untyped Python return value cannot carry a raw buffer (libqi would stringify bytes), so the
        # pixels travel as a latin-1 string; the bridge's buffer_bytes() takes either
        return [w, h, layers, colorspace, int(now), int((now % 1) * 1e6), data.decode("latin-1"), 0]


def serve(port: int):
    """Start the fake robot; returns (session, endpoint, objects)."""
    session = qi.Session()
    session.listenStandalone(f"tcp://127.0.0.1:{port}")
    rec = Recorder()
    objects = {
        "ALMotion": FakeALMotion(rec), "ALTextToSpeech": FakeALTextToSpeech(rec),
        "ALAnimatedSpeech": FakeALAnimatedSpeech(rec), "ALLeds": FakeALLeds(rec),
        "ALAudioDevice": FakeALAudioDevice(rec, session), "ALVideoDevice": FakeALVideoDevice(rec),
        "FakeRecorder": FakeRecorder(rec),
    }
    for name, obj in objects.items():
        session.registerService(name, obj)
    return session, session.endpoints()[0], objects


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--port", type=int, default=9559)
    args = parser.parse_args(argv)
    session, endpoint, _ = serve(args.port)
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
