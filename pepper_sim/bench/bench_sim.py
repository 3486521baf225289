"""Benchmarks of the simulated Pepper: camera render time (colour and depth, with visitors), laser scan time, and
the CPU the bridge's sensor work costs per frame and per second at its configured rates (no middleware).

CPU figures are process CPU seconds (``time.process_time``), which a loaded machine inflates far less than
wall-clock time: a frame that waits for a core costs no CPU while it waits.
"""
import json
import time

import numpy as np
import yaml

from dec_common.paths import config_dir, workspace_root
from naoqi_bridge.streams import SensorStreams
from pepper_sim.backend import SimBackend
from pepper_sim.scenario import load_scenario
from pepper_sim.scene import load_scene

#: the bridge's own budget with the camera at 15 fps and depth on (the system budget's target)
BRIDGE_TARGET_CORES = 0.30


def sim_backend(visitors: bool = True) -> SimBackend:
    scenario = load_scenario(config_dir() / "sim" / "tour_default.yaml")
    scene = load_scene(config_dir() / "sim" / "dec_exhibition_scene.yaml")
    backend = SimBackend(scene, scenario, None)
    for v in scenario.visitors:
        v.present = visitors
    return backend


def wall_ms(pose, call, n: int) -> list[float]:
    """Wall-clock milliseconds of each of ``n`` calls of ``call()``, ``pose(i)`` setting the scene before each."""
    times = []
    for i in range(n):
        pose(i)
        t0 = time.perf_counter()
        call()
        times.append((time.perf_counter() - t0) * 1000.0)
    return times


def render_time() -> list:
    backend = sim_backend()

    def turn_head(i):
        backend.joints.angles["HeadYaw"] = 0.6 * np.sin(i / 10.0)
    times = wall_ms(turn_head, lambda: backend.camera("front"), 60)
    med, p95 = float(np.median(times[5:])), float(np.percentile(times[5:], 95))
    return [
        {"name": "camera render 640x480 + depth, 2 visitors (median)", "value": med, "unit": "ms",
         "target": "< 20", "ok": bool(med < 20)},
        {"name": "camera render 640x480 + depth, 2 visitors (p95)", "value": p95, "unit": "ms", "target": "-",
         "ok": True},
    ]


def laser_time() -> list:
    """One scan of Pepper's laser (exact cell-boundary casting, two visitors) at the exhibition's start."""
    backend = sim_backend()
    times = wall_ms(lambda i: backend.base.place(1.5 + 0.02 * i, 4.5, 0.03 * i), backend.laser, 200)
    med = float(np.median(times[10:]))
    return [{"name": "laser scan 121 beams, 2 visitors (median)", "value": med, "unit": "ms", "target": "< 5",
             "ok": bool(med < 5)}]


def bridge_params() -> dict:
    path = workspace_root() / "naoqi_bridge" / "config" / "naoqi_bridge_configuration.yaml"
    params = yaml.safe_load(path.read_text())["naoqi_bridge"]["ros__parameters"]
    params["publish_compressed"] = False          # as tour_sim: nothing in the tour reads the JPEG stream
    return params


def cpu_ms(call, n: int) -> float:
    """CPU milliseconds per call of ``call(i)`` (after one warm-up call)."""
    call(0)
    t0 = time.process_time()
    for i in range(1, n + 1):
        call(i)
    return (time.process_time() - t0) / n * 1000.0


def bridge_cpu() -> list:
    """The bridge's sensor streams over the simulator, messages built but not published: CPU per camera frame
    (the head turning: a new view each frame; the robot still while a visitor walks: the room reused; nothing
    moving: the frame and its payloads reused), per laser scan, and their sum with every other stream at the
    configured rates (joint states, odometry and tf, joint frames, IMU, ground truth, microphones, physics)."""
    backend = sim_backend()
    params = bridge_params()
    streams = SensorStreams(backend, lambda call, what: call(), lambda messages: None, params)
    visitor = backend.scenario.visitors[0]

    def head_turning(i):
        backend.joints.angles["HeadYaw"] = 0.3 * np.sin(i / 10.0)
        streams.camera()

    def visitor_walking(i):
        visitor.x = 3.1 + 0.01 * (i % 50)
        streams.camera()

    def laser(i):
        backend.base.place(1.5 + 0.01 * (i % 100), 4.5, 0.03 * i)
        streams.laser()

    def physics(i):
        with backend._lock:
            backend.joints.step(backend.physics_dt)
            backend.step_base(backend.physics_dt, 0.0)
            b = backend.base.true
            backend.runner.step(backend.sim_time, (b.x, b.y), backend.physics_dt)

    frame = {"head turning": cpu_ms(head_turning, 40), "visitor walking": cpu_ms(visitor_walking, 40),
             "nothing moving": cpu_ms(lambda i: streams.camera(), 60)}
    mic_rate = 48000.0 / params["audio_chunk_frames"]
    others = {  # stream: (CPU ms per call, calls per second)
        "laser": (cpu_ms(laser, 100), params["laser_rate"]),
        "joint_states": (cpu_ms(lambda i: streams.joint_states(), 200), params["joint_states_rate"]),
        "odometry": (cpu_ms(lambda i: streams.odometry(), 200), params["odom_rate"]),
        "joint frames": (cpu_ms(lambda i: streams.joint_frames(), 200), params["tf_rate"]),
        "imu": (cpu_ms(lambda i: streams.robot_sensors(), 200), params["imu_rate"]),
        "ground truth": (cpu_ms(lambda i: streams.ground_truth(), 200), 10.0),
        "microphones": (cpu_ms(lambda i: streams.microphones(backend.mic.next_chunk(), 48000, [3, 5, 0, 2]), 50),
                        mic_rate),
        "physics": (cpu_ms(physics, 500), params["physics_rate"]),
    }
    rest = sum(ms * rate for ms, rate in others.values()) / 1000.0
    worst = frame["head turning"] * params["camera_fps"] / 1000.0 + rest
    rows = [{"name": f"bridge camera frame CPU, 640x480 + depth messages, 2 visitors, {what}", "value": ms,
             "unit": "ms", "target": "-", "ok": True} for what, ms in frame.items()]
    rows.append({"name": "bridge laser scan CPU (message built)", "value": others["laser"][0], "unit": "ms",
                 "target": "-", "ok": True})
    rows.append({"name": "bridge streams CPU at their rates, the head turning every frame (no middleware)",
                 "value": worst, "unit": "cores", "target": f"< {BRIDGE_TARGET_CORES}",
                 "ok": bool(worst < BRIDGE_TARGET_CORES)})
    rows.append({"name": "bridge streams CPU at their rates besides the camera (no middleware)", "value": rest,
                 "unit": "cores", "target": "-", "ok": True})
    return rows


def main():
    print(json.dumps(render_time() + laser_time() + bridge_cpu()))


if __name__ == "__main__":
    main()
