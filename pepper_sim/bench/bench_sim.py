"""Benchmarks of the simulated Pepper: camera render time (colour and depth, with visitors), laser scan time."""
import json
import time
from typing import Callable

import numpy as np

from dec_common.paths import config_dir
from pepper_sim.backend import SimBackend
from pepper_sim.scenario import load_scenario
from pepper_sim.scene import load_scene


def _backend() -> SimBackend:
    """The simulated robot at the exhibition's start, both visitors of the default tour present."""
    scenario = load_scenario(config_dir() / "sim" / "tour_default.yaml")
    scene = load_scene(config_dir() / "sim" / "dec_exhibition_scene.yaml")
    backend = SimBackend(scene, scenario, None)
    for v in scenario.visitors:
        v.present = True
    return backend


def _timed_ms(runs: int, prepare: Callable[[int], None], measured: Callable[[], object]) -> list[float]:
    """Milliseconds of each of ``runs`` calls of ``measured``, after ``prepare(i)`` (not timed)."""
    times = []
    for i in range(runs):
        prepare(i)
        t0 = time.perf_counter()
        measured()
        times.append((time.perf_counter() - t0) * 1000.0)
    return times


def render_time() -> list:
    backend = _backend()

    def turn_head(i: int) -> None:
        backend.joints.angles["HeadYaw"] = 0.6 * np.sin(i / 10.0)
    times = _timed_ms(60, turn_head, lambda: backend.camera("front"))
    med, p95 = float(np.median(times[5:])), float(np.percentile(times[5:], 95))
    return [
        {"name": "camera render 640x480 + depth, 2 visitors (median)", "value": med, "unit": "ms",
         "target": "< 20", "ok": bool(med < 20)},
        {"name": "camera render 640x480 + depth, 2 visitors (p95)", "value": p95, "unit": "ms", "target": "-",
         "ok": True},
    ]


def laser_time() -> list:
    """One scan of Pepper's laser (exact cell-boundary casting, two visitors) at the exhibition's start."""
    backend = _backend()
    times = _timed_ms(200, lambda i: backend.base.place(1.5 + 0.02 * i, 4.5, 0.03 * i), backend.laser)
    med = float(np.median(times[10:]))
    return [{"name": "laser scan 121 beams, 2 visitors (median)", "value": med, "unit": "ms", "target": "< 5",
             "ok": bool(med < 5)}]


def main():
    print(json.dumps(render_time() + laser_time()))


if __name__ == "__main__":
    main()
