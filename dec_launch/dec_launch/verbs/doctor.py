"""dec doctor --robot IP: connect to a real Pepper (or the fake one) and print a checklist: NAOqi version,
services, each stream's format and rate, round-trip latency, LED groups, a tone played and heard, a small head
motion (only with --move), and for each failure the fix to try. Exit code 1 when a check failed."""
from __future__ import annotations

import argparse
import statistics
import threading
import time
from dataclasses import dataclass
from typing import Any, Callable

from ._common import EXIT_FAIL, EXIT_OK

HELP = "check a real Pepper: connection, streams, LEDs, audio"
USAGE = "dec doctor --robot IP [--move]"

#: LED groups the project's modules address (animate_behavior, the mission's eye cascades)
LED_GROUPS_USED = ("FaceLeds", "RightFaceLeds", "LeftFaceLeds", "ChestLeds", "EarLeds")
CONNECT_FIX = ("check the robot's address (press the chest button once: Pepper says it), that this computer is "
               "on the robot's network, and the port: NAOqi 2.5 is tcp on 9559; NAOqi 2.9 is "
               "--transport tcps --port 9503 --user nao --password <robot password>")


@dataclass
class Check:
    name: str
    status: str            # ok, warn or FAIL
    detail: str
    fix: str = ""

    def lines(self) -> list[str]:
        out = [f"[{self.status:^4}] {self.name}: {self.detail}"]
        if self.fix and self.status != "ok":
            out.append(f"       fix: {self.fix}")
        return out


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--robot", required=True, help="the robot's IP address or host name")
    parser.add_argument("--port", type=int, default=9559, help="NAOqi port (9559; NAOqi 2.9 tcps: 9503)")
    parser.add_argument("--transport", default="tcp", choices=("tcp", "tcps"), help="tcps for NAOqi 2.9")
    parser.add_argument("--user", default="", help="NAOqi 2.9 user (tcps)")
    parser.add_argument("--password", default="", help="NAOqi 2.9 password (tcps)")
    parser.add_argument("--move", action="store_true", help="also wake the robot up and turn its head a little")
    parser.add_argument("--timeout", type=float, default=15.0, help="longest wait for the connection (s)")
    parser.add_argument("--seconds", type=float, default=2.0, help="how long each stream is measured (s)")


def _rate(read: Callable[[], Any], seconds: float, period: float) -> tuple[int, float, Any]:
    """(readings, readings per second, last reading) of ``read`` polled every ``period`` for ``seconds``."""
    count, last, t0 = 0, None, time.monotonic()
    while time.monotonic() - t0 < seconds:
        value = read()
        if value is not None:
            count, last = count + 1, value
        time.sleep(period)
    return count, count / max(time.monotonic() - t0, 1e-6), last


def _streams(backend, seconds: float) -> list[Check]:
    import numpy as np
    checks = []
    count, rate, state = _rate(backend.joint_states, seconds, 0.02)
    checks.append(Check("joint states", "ok" if count else "FAIL",
                        f"{len(state[0]) if state else 0} joints, {rate:.0f} Hz readable",
                        "ALMotion.getAngles fails: restart NAOqi (chest button, or 'nao restart' over ssh)"))
    count, rate, frame = _rate(lambda: backend.camera("front"), seconds, 0.05)
    if frame is None:
        checks.append(Check("front camera", "FAIL", backend.disabled_streams.get("front", "no image"),
                            "another program may hold the camera: stop it, or reboot the robot"))
    else:
        h, w = frame.rgb.shape[:2]
        checks.append(Check("front camera", "ok", f"{w}x{h} rgb8, {rate:.1f} frames/s read"))
        if frame.depth_m is not None:
            dh, dw = frame.depth_m.shape
            valid = float(np.mean(frame.depth_m > 0)) * 100
            checks.append(Check("depth camera", "ok", f"{dw}x{dh} 16UC1 mm in {frame.depth_frame} "
                                                      f"({valid:.0f}% valid pixels), {backend.head} head"))
    if "depth" in backend.disabled_streams:
        checks.append(Check("depth camera", "warn", backend.disabled_streams["depth"],
                            "this head has no depth camera: run with publish_depth false, or add a RealSense "
                            "(camera_type realsense gives aligned depth)"))
    count, rate, ranges = _rate(backend.laser, seconds, 0.1)
    seen = int(np.isfinite(ranges).sum()) if ranges is not None else 0
    checks.append(Check("laser", "ok" if seen else "FAIL",
                        f"{seen} of {backend.laser_geometry().beams} beams with a return, {rate:.1f} scans/s read",
                        "the laser keys are missing in ALMemory: is the base's laser enabled (Settings)?"))
    try:
        accel = backend.imu("torso").linear_acceleration
        sonar = backend.sonars()
        checks.append(Check("IMU and sonars", "ok", f"gravity {accel[2]:.2f} m/s2, sonar front "
                                                    f"{sonar['front']:.2f} m, back {sonar['back']:.2f} m"))
    except Exception as exc:   # noqa: BLE001 (reported)
        checks.append(Check("IMU and sonars", "FAIL", str(exc), "ALMemory keys missing: update NAOqi"))
    return checks


def _audio(backend, mics: dict) -> list[Check]:
    import numpy as np
    checks = []
    if not mics["blocks"]:
        return [Check("microphones", "FAIL", "no microphone buffer arrived (ALAudioDevice could not call back)",
                      "the robot must reach this computer: no firewall for incoming TCP, same network; "
                      "check the address this computer has on the robot's network")]
    block = mics["blocks"][-1]
    checks.append(Check("microphones", "ok", f"{mics['rate']} Hz, 4 channels, map {mics['map']}"))
    with mics["lock"]:
        mics["blocks"].clear()
    t = np.arange(int(0.8 * 48000)) / 48000.0
    tone = (np.sin(2 * np.pi * 1000.0 * t) * 10000).astype(np.int16)
    try:
        backend.stream(np.stack([tone, tone], axis=1))
    except Exception as exc:   # noqa: BLE001 (reported)
        return checks + [Check("speakers", "FAIL", str(exc), "ALAudioDevice refused the buffer: update NAOqi")]
    time.sleep(1.5)
    with mics["lock"]:
        blocks = list(mics["blocks"])
    heard = np.concatenate(blocks).reshape(-1, 4)[:, 1].astype(np.float64) if blocks else block[:0]
    if len(heard) < 4800:
        return checks + [Check("speakers", "FAIL", "no sound came back", "raise the volume (ALAudioDevice."
                               "setOutputVolume) and check that nothing covers the microphones")]
    spectrum = np.abs(np.fft.rfft(heard * np.hanning(len(heard))))
    freqs = np.fft.rfftfreq(len(heard), 1 / 48000.0)
    peak = float(freqs[int(np.argmax(spectrum[1:])) + 1])
    ok = abs(peak - 1000.0) < 30.0
    checks.append(Check("speakers", "ok" if ok else "FAIL", f"a 1000 Hz tone played, heard at {peak:.0f} Hz",
                        "the output rate is wrong: ALAudioDevice.setParameter('outputSampleRate', 48000); "
                        "if nothing is heard, raise the volume"))
    return checks


def _autonomy(backend, moved: bool) -> Check:
    """Autonomous life and basic awareness, which move the robot on their own."""
    try:
        life = backend._call("ALAutonomousLife", "getState")
        aware = bool(backend._call("ALBasicAwareness", "isEnabled"))
    except Exception as exc:   # noqa: BLE001 (reported)
        return Check("autonomy", "warn", f"cannot read autonomous life or basic awareness: {exc}")
    detail = f"autonomous life {life}, basic awareness {'on' if aware else 'off'}" + \
        (" (turned off for the head test)" if moved else "")
    return Check("autonomy", "warn" if aware else "ok", detail,
                 "basic awareness turns the head towards people and sounds, against overt_attention: "
                 "naoqi_bridge turns it off (parameter basic_awareness: off)")


def _move(backend) -> Check:
    names, positions, _ = backend.joint_states()
    start = positions[names.index("HeadYaw")]
    target = start + (0.2 if start < 0.5 else -0.2)
    try:
        backend.set_angles(["HeadYaw"], [target], 0.1, False)
        time.sleep(2.0)
        names, positions, _ = backend.joint_states()
        reached = positions[names.index("HeadYaw")]
        backend.set_angles(["HeadYaw"], [start], 0.1, False)
    except Exception as exc:   # noqa: BLE001 (reported)
        return Check("head motion", "FAIL", str(exc), "wake the robot up (chest button twice) and take it out of "
                                                      "rest; check that the emergency button is released")
    ok = abs(reached - target) < 0.05
    return Check("head motion", "ok" if ok else "FAIL", f"HeadYaw {start:+.2f} -> {reached:+.2f} rad "
                                                        f"(asked {target:+.2f})",
                 "the head did not follow: autonomous life or basic awareness may be moving it "
                 "(naoqi_bridge parameters autonomous_life, basic_awareness)")


def run_checks(args: argparse.Namespace, out: Callable[[str], None] = print) -> list[Check]:
    """Every check, each printed as soon as it is known."""
    from naoqi_bridge.naoqi_backend import NaoqiBackend, naoqi_url

    checks: list[Check] = []

    def add(check: Check) -> None:
        checks.append(check)
        for line in check.lines():
            out(line)

    url = naoqi_url(args.transport, args.robot, args.port)
    logs: list[str] = []
    mics: dict = {"blocks": [], "lock": threading.Lock(), "rate": 0, "map": []}

    def on_mics(samples, rate, channel_map):
        with mics["lock"]:
            mics["blocks"].append(samples.copy())
            mics["rate"], mics["map"] = rate, list(channel_map)

    backend = NaoqiBackend(url, args.user, args.password, log=lambda level, text: logs.append(f"{level}: {text}"),
                           camera_size=(320, 240), camera_fps=10, wake_up=args.move, rest_on_cleanup=False,
                           autonomous_life="keep", reconnect_max_delay=2.0,
                           # as the bridge does by default: basic awareness would turn the head away
                           basic_awareness="off" if args.move else "keep")
    backend.set_microphone_callback(on_mics)
    t0 = time.monotonic()
    backend.start()
    try:
        if not backend.wait_connected(args.timeout):
            last = next((line for line in reversed(logs) if "cannot connect" in line), "no answer")
            add(Check("connection", "FAIL", f"{url}: {last}", CONNECT_FIX))
            return checks
        add(Check("connection", "ok", f"{url} in {time.monotonic() - t0:.1f} s"))
        add(Check("NAOqi version", "ok" if backend.naoqi_version else "warn", backend.naoqi_version or "unknown",
                  "ALSystem is missing: is this a Pepper?"))
        missing = [name for name in NaoqiBackend.SERVICES if name not in backend._services]
        add(Check("services", "warn" if missing else "ok",
                  f"missing: {', '.join(missing)}" if missing else f"all {len(NaoqiBackend.SERVICES)} present",
                  "features of the missing services are off; restart NAOqi or update the robot"))
        rtts = []
        for _ in range(20):
            s = time.monotonic()
            backend._call("ALMotion", "getAngles", "HeadYaw", True)
            rtts.append((time.monotonic() - s) * 1000.0)
        median = statistics.median(rtts)
        add(Check("round trip", "ok" if median < 30 else "warn",
                  f"median {median:.1f} ms, worst {max(rtts):.1f} ms (20 calls)",
                  "slow link: use the robot's wired Ethernet or a 5 GHz network for the bridge"))
        missing_leds = [g for g in LED_GROUPS_USED if g not in backend.led_names]
        add(Check("LED groups", "FAIL" if missing_leds else "ok",
                  f"missing: {', '.join(missing_leds)}" if missing_leds
                  else f"{len(backend.led_names)} LEDs and groups, with {', '.join(LED_GROUPS_USED)}",
                  "the robot's ALLeds has other names: map them in naoqi_backend.LED_ALIASES"))
        add(_autonomy(backend, args.move))
        for check in _streams(backend, args.seconds):
            add(check)
        for check in _audio(backend, mics):
            add(check)
        if args.move:
            backend.activate(True)   # wakes the robot up
            add(_move(backend))
        for line in logs:
            if line.startswith(("warn", "error")):
                out(f"       note: {line}")
        return checks
    finally:
        backend.stop()


def main(args: argparse.Namespace) -> int:
    print(f"dec doctor: checking the robot at {args.robot}" + ("" if args.move else " (no motion; --move to test "
                                                                                  "the head)"))
    checks = run_checks(args)
    failed = [c.name for c in checks if c.status == "FAIL"]
    print(f"{len(checks) - len(failed)} of {len(checks)} checks passed" +
          (f"; failed: {', '.join(failed)}" if failed else ""))
    return EXIT_FAIL if failed else EXIT_OK

