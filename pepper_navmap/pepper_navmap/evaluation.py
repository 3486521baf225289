"""Comparing an estimate with ground truth by time (no rclpy): tests and benchmarks in the simulator."""
from __future__ import annotations

import bisect
import math
import threading
from typing import Optional

import numpy as np

from dec_common.geometry import wrap_angle


class PoseTrack:
    """Timed planar poses (e.g. the simulator's true pose at 10 Hz), interpolated at any stamp between."""

    def __init__(self, keep: int = 2000):
        self.keep = keep
        self.times: list[float] = []
        self.poses: list[tuple[float, float, float]] = []
        self._lock = threading.Lock()

    def add(self, stamp: float, x: float, y: float, theta: float) -> None:
        with self._lock:
            if self.times and stamp <= self.times[-1]:
                return
            self.times.append(stamp)
            self.poses.append((x, y, theta))
            if len(self.times) > self.keep:
                del self.times[: len(self.times) - self.keep]
                del self.poses[: len(self.poses) - self.keep]

    def at(self, stamp: float) -> Optional[tuple[float, float, float]]:
        """The pose at ``stamp``, or None outside the stored times."""
        with self._lock:
            i = bisect.bisect_left(self.times, stamp)
            if i == 0 or i >= len(self.times):
                return None
            t0, t1 = self.times[i - 1], self.times[i]
            (x0, y0, a0), (x1, y1, a1) = self.poses[i - 1], self.poses[i]
        f = (stamp - t0) / (t1 - t0)
        return x0 + f * (x1 - x0), y0 + f * (y1 - y0), wrap_angle(a0 + f * wrap_angle(a1 - a0))


def pose_error(a: tuple[float, float, float], b: tuple[float, float, float]) -> tuple[float, float]:
    """(distance m, absolute heading difference rad) between two planar poses."""
    return math.hypot(a[0] - b[0], a[1] - b[1]), abs(wrap_angle(a[2] - b[2]))


def free_points(planner, rng: np.random.Generator, n: int) -> list[tuple[float, float]]:
    """``n`` random cells (centres, map frame) of the largest region the planner's robot may enter
    (4-connected, as the planner moves); ``planner`` is a pepper_navmap.planner.GlobalPlanner."""
    from scipy import ndimage
    labels, count = ndimage.label(~planner.blocked)
    largest = np.argmax(np.bincount(labels.ravel())[1:]) + 1 if count else 0
    rows, cols = np.nonzero(labels == largest)
    pick = rng.integers(0, len(rows), n)
    x, y = planner.costmap.cell_to_world(rows[pick], cols[pick])
    return list(zip(x.tolist(), y.tolist()))


def random_goals(planner, n: int, seed: int = 11) -> list[tuple[float, float, float]]:
    """The benchmarks' goal sequence: ``n`` reachable random poses (x, y, theta in [-pi, pi)), the same
    for the same planner costmap and seed (bench_navmap.py over ROS and offline_sim.py share it)."""
    rng = np.random.default_rng(seed)
    goals = []
    for _ in range(n):
        x, y = free_points(planner, rng, 1)[0]
        goals.append((x, y, float(rng.uniform(-math.pi, math.pi))))
    return goals
