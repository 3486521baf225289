"""Benchmarks of the simulated Pepper: camera render time (colour and depth, with visitors)."""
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


def main():
    print(json.dumps(render_time()))


if __name__ == "__main__":
    main()
