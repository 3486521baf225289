"""Benchmarks of gesture_execution: trajectory build + validation, IK solve time, pointing error."""
import json
import math
import time
from pathlib import Path

import numpy as np

from dec_common.pepper import REST_POSE
from gesture_execution.gestures import load_gestures
from gesture_execution.kinematics import arms, world_to_torso
from gesture_execution.trajectory import plan, sample, validate


def main():
    gestures, _ = load_gestures(Path(__file__).resolve().parents[1] / "data" / "gesture.yaml")
    build = []
    for _ in range(20):
        for g in gestures.values():
            t0 = time.perf_counter()
            validate(sample(plan(g.joints, g.keyframes, g.times, REST_POSE), REST_POSE))
            build.append((time.perf_counter() - t0) * 1000.0)
    model = arms()
    solve, errors = [], []
    for azimuth in np.radians([-75, -60, -45, -30, -20, -10, 10, 20, 30, 45, 60, 75]):
        for height in (0.0, 0.5, 1.0, 1.5, 2.2):
            for distance in (1.0, 2.0, 3.5):
                target = world_to_torso((distance * math.cos(azimuth), distance * math.sin(azimuth), height), 0, 0, 0)
                t0 = time.perf_counter()
                solution = model.solve_pointing(target)
                solve.append((time.perf_counter() - t0) * 1000.0)
                errors.append(solution.error_deg)
    results = [
        {"name": "gesture trajectory build + validation (median over shipped gestures)",
         "value": float(np.median(build)), "unit": "ms", "target": "-", "ok": True},
        {"name": "pointing IK solve (median over the grid)", "value": float(np.median(solve)), "unit": "ms",
         "target": "< 2", "ok": bool(np.median(solve) < 2)},
        {"name": "pointing error, worst of 180 reachable targets", "value": float(np.max(errors)), "unit": "deg",
         "target": "< 2", "ok": bool(np.max(errors) < 2)},
    ]
    print(json.dumps(results))


if __name__ == "__main__":
    main()
