"""Turning gestures into timed joint trajectories: duration scaling, return to rest, sampling the
smooth curve and checking every sample against the limits before anything moves (no rclpy)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dec_common.curves import KeyframeCurve
from dec_common.pepper import JOINTS, REST_POSE

INTERPOLATIONS = ("bezier", "linear", "minimum_jerk")
MIN_JERK_RATE = 20.0   # keyframes per second of a minimum-jerk trajectory (sent as linear segments)


class TrajectoryError(ValueError):
    """A trajectory that would leave a joint's limits."""


@dataclass
class JointTrajectory:
    joints: list[str]
    keyframes: list[list[float]]   # per joint, after the start
    times: list[list[float]]       # per joint, seconds from the start

    @property
    def duration(self) -> float:
        return max(t[-1] for t in self.times)

    def flattened(self) -> tuple[list[float], list[float]]:
        """joint_angles and times of a JointAnglesTrajectory (joint-major)."""
        angles = [float(a) for row in self.keyframes for a in row]
        times = [float(t) for row in self.times for t in row]
        return angles, times


def plan(joints, keyframes, times, current: dict[str, float], duration: float | None = None,
         return_to_rest: float = 1.0, rest: dict[str, float] | None = None) -> JointTrajectory:
    """Scale a keyframed motion to ``duration`` (s, None = as defined) and add the return to rest."""
    rest = rest or REST_POSE
    natural = max(t[-1] for t in times)
    scale = (duration / natural) if duration else 1.0
    out_k, out_t = [], []
    for joint, keys, ts in zip(joints, keyframes, times):
        ks = list(keys)
        tt = [t * scale for t in ts]
        if return_to_rest > 0:
            ks.append(rest[joint])
            tt.append(max(tt[-1], natural * scale) + return_to_rest)
        out_k.append(ks)
        out_t.append(tt)
    return JointTrajectory(list(joints), out_k, out_t)


def minimum_jerk(trajectory: JointTrajectory, current: dict[str, float],
                 rate: float = MIN_JERK_RATE) -> JointTrajectory:
    """The same keyframes joined by minimum-jerk segments (10 s^3 - 15 s^4 + 6 s^5: at rest at every
    keyframe, never beyond it), as dense keyframes for linear interpolation on the robot."""
    out_k, out_t = [], []
    for joint, keys, times in zip(trajectory.joints, trajectory.keyframes, trajectory.times):
        ts = [0.0] + list(times)
        vs = [current.get(joint, REST_POSE[joint])] + list(keys)
        dense_k, dense_t = [], []
        for (t0, v0), (t1, v1) in zip(zip(ts, vs), zip(ts[1:], vs[1:])):
            n = max(1, int(np.ceil((t1 - t0) * rate)))
            for i in range(1, n + 1):
                u = i / n
                dense_t.append(t0 + (t1 - t0) * u)
                dense_k.append(v0 + (v1 - v0) * (10 * u ** 3 - 15 * u ** 4 + 6 * u ** 5))
        out_k.append(dense_k)
        out_t.append(dense_t)
    return JointTrajectory(list(trajectory.joints), out_k, out_t)


def shaped(trajectory: JointTrajectory, current: dict[str, float], interpolation: str) -> tuple[JointTrajectory, bool]:
    """(the trajectory to send, whether the robot interpolates it with Bezier timing) for an interpolation
    of INTERPOLATIONS."""
    if interpolation == "bezier":
        return trajectory, True
    if interpolation == "linear":
        return trajectory, False
    if interpolation == "minimum_jerk":
        return minimum_jerk(trajectory, current), False
    raise ValueError(f"interpolation '{interpolation}' is not one of {', '.join(INTERPOLATIONS)}")


def sample(trajectory: JointTrajectory, current: dict[str, float], rate: float = 50.0,
           bezier: bool = True) -> dict[str, np.ndarray]:
    """The curve every joint will follow, from where it is now (Bezier timing or linear, as sent),
    sampled at ``rate`` Hz."""
    end = trajectory.duration
    ts = np.arange(0.0, end + 1e-9, 1.0 / rate)
    out = {}
    for joint, keys, times in zip(trajectory.joints, trajectory.keyframes, trajectory.times):
        curve = KeyframeCurve([0.0] + list(times), [current.get(joint, REST_POSE[joint])] + list(keys),
                              smooth=bezier)
        out[joint] = curve(ts)
    out["__time__"] = ts
    return out


def validate(samples: dict[str, np.ndarray]) -> None:
    """Raise TrajectoryError naming the first joint and time where a sample leaves the limits."""
    ts = samples["__time__"]
    for joint, values in samples.items():
        if joint == "__time__":
            continue
        j = JOINTS[joint]
        bad = np.nonzero((values < j.lower - 1e-6) | (values > j.upper + 1e-6) | ~np.isfinite(values))[0]
        if len(bad):
            k = int(bad[0])
            raise TrajectoryError(f"{joint} would reach {values[k]:.4f} at {ts[k]:.2f} s, outside "
                                  f"[{j.lower:.4f}, {j.upper:.4f}]")
