"""Benchmarks of the simulated Pepper: camera render time (colour and depth, with visitors), laser scan time."""
import json
import time

import numpy as np

from dec_common.paths import config_dir
from pepper_sim.backend import SimBackend
from pepper_sim.scenario import load_scenario
from pepper_sim.scene import load_scene


def render_time() -> list:
    scenario = load_scenario(config_dir() / "sim" / "tour_default.yaml")
    scene = load_scene(config_dir() / "sim" / "dec_exhibition_scene.yaml")
    backend = SimBackend(scene, scenario, None)
    for v in scenario.visitors:
        v.present = True
    times = []
    for i in range(60):
        backend.joints.angles["HeadYaw"] = 0.6 * np.sin(i / 10.0)
        t0 = time.perf_counter()
        backend.camera("front")
        times.append((time.perf_counter() - t0) * 1000.0)
    med, p95 = float(np.median(times[5:])), float(np.percentile(times[5:], 95))
    return [
        {"name": "camera render 640x480 + depth, 2 visitors (median)", "value": med, "unit": "ms",
         "target": "< 20", "ok": bool(med < 20)},
        {"name": "camera render 640x480 + depth, 2 visitors (p95)", "value": p95, "unit": "ms", "target": "-",
         "ok": True},
    ]


def laser_time() -> list:
    """One scan of Pepper's laser (exact cell-boundary casting, two visitors) at the exhibition's start."""
    scenario = load_scenario(config_dir() / "sim" / "tour_default.yaml")
    scene = load_scene(config_dir() / "sim" / "dec_exhibition_scene.yaml")
    backend = SimBackend(scene, scenario, None)
    for v in scenario.visitors:
        v.present = True
    times = []
    for i in range(200):
        backend.base.place(1.5 + 0.02 * i, 4.5, 0.03 * i)
        t0 = time.perf_counter()
        backend.laser()
        times.append((time.perf_counter() - t0) * 1000.0)
    med = float(np.median(times[10:]))
    return [{"name": "laser scan 121 beams, 2 visitors (median)", "value": med, "unit": "ms", "target": "< 5",
             "ok": bool(med < 5)}]


def main():
    print(json.dumps(render_time() + laser_time()))


if __name__ == "__main__":
    main()
