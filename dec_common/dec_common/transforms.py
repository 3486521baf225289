"""A small transform buffer (tf2 is not on PyPI): store, chain and look up frames by time (no rclpy).

Transforms are rigid 3-D motions (translation + unit quaternion x, y, z, w). ``TransformBuffer`` keeps a
bounded history per parent -> child edge (static edges keep one value for all times), finds the path
between two frames through the tree and interpolates each edge at the asked time (linear translation,
slerp rotation). ``lookup(target, source, t)`` gives target_T_source: it maps points given in ``source``
into ``target``, like tf2's lookupTransform(target, source, time).
"""
from __future__ import annotations

import bisect
import math
import threading
from collections import deque
from dataclasses import dataclass
from typing import Iterable, Optional

import numpy as np


class TransformError(LookupError):
    """A lookup that cannot be answered; the message names the frames and the reason."""


def _qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return np.array([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz])


def _qrotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    u = q[:3]
    w = q[3]
    return v + 2.0 * np.cross(u, np.cross(u, v) + w * v)


def _slerp(a: np.ndarray, b: np.ndarray, f: float) -> np.ndarray:
    dot = float(np.dot(a, b))
    if dot < 0.0:
        b, dot = -b, -dot
    if dot > 0.9995:
        q = a + f * (b - a)
        return q / np.linalg.norm(q)
    theta = math.acos(dot)
    q = (math.sin((1 - f) * theta) * a + math.sin(f * theta) * b) / math.sin(theta)
    return q / np.linalg.norm(q)


@dataclass(frozen=True)
class Transform:
    """A rigid transform: ``apply(p) = R(rotation) p + translation``."""
    translation: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rotation: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)

    @staticmethod
    def planar(x: float, y: float, yaw: float) -> "Transform":
        """A transform in the plane: position (m) and heading (rad)."""
        return Transform((float(x), float(y), 0.0), (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0)))

    @property
    def yaw(self) -> float:
        x, y, z, w = self.rotation
        return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))

    @property
    def xy_yaw(self) -> tuple[float, float, float]:
        """(x, y, yaw) of the planar part."""
        return self.translation[0], self.translation[1], self.yaw

    def __mul__(self, other: "Transform") -> "Transform":
        q1 = np.asarray(self.rotation, dtype=float)
        t = np.asarray(self.translation, dtype=float) + _qrotate(q1, np.asarray(other.translation, dtype=float))
        q = _qmul(q1, np.asarray(other.rotation, dtype=float))
        q /= np.linalg.norm(q)
        return Transform(tuple(float(v) for v in t), tuple(float(v) for v in q))

    def inverse(self) -> "Transform":
        q = np.asarray(self.rotation, dtype=float)
        qi = np.array([-q[0], -q[1], -q[2], q[3]])
        t = -_qrotate(qi, np.asarray(self.translation, dtype=float))
        return Transform(tuple(float(v) for v in t), tuple(float(v) for v in qi))

    def apply(self, points) -> np.ndarray:
        """Points (N x 3, or N x 2 in the plane) mapped through the transform."""
        pts = np.atleast_2d(np.asarray(points, dtype=float))
        planar = pts.shape[1] == 2
        if planar:
            pts = np.column_stack([pts, np.zeros(len(pts))])
        q = np.asarray(self.rotation, dtype=float)
        u, w = q[:3], q[3]
        cross1 = np.cross(u, pts) + w * pts
        out = pts + 2.0 * np.cross(u, cross1) + np.asarray(self.translation)
        return out[:, :2] if planar else out

    def interpolate(self, other: "Transform", f: float) -> "Transform":
        """The transform a fraction ``f`` of the way from this one to ``other``."""
        t = (1 - f) * np.asarray(self.translation) + f * np.asarray(other.translation)
        q = _slerp(np.asarray(self.rotation, dtype=float), np.asarray(other.rotation, dtype=float), f)
        return Transform(tuple(float(v) for v in t), tuple(float(v) for v in q))


class _Edge:
    def __init__(self, static: bool, max_age: float):
        self.static = static
        self.max_age = max_age
        self.times: deque[float] = deque()
        self.values: deque[Transform] = deque()

    def add(self, stamp: float, value: Transform) -> None:
        if self.static:
            self.times.clear()
            self.values.clear()
        elif self.times and stamp < self.times[-1]:
            # out of order: insert in place (rare; keeps lookups correct)
            times, values = list(self.times), list(self.values)
            i = bisect.bisect_right(times, stamp)
            times.insert(i, stamp)
            values.insert(i, value)
            self.times, self.values = deque(times), deque(values)
            return
        self.times.append(stamp)
        self.values.append(value)
        while len(self.times) > 2 and self.times[-1] - self.times[0] > self.max_age:
            self.times.popleft()
            self.values.popleft()

    def at(self, stamp: Optional[float], tolerance: float) -> Transform:
        if self.static or stamp is None:
            return self.values[-1]
        times = self.times
        if stamp >= times[-1]:
            if stamp - times[-1] > tolerance:
                raise TransformError(f"would extrapolate {stamp - times[-1]:.3f} s into the future")
            return self.values[-1]
        if stamp <= times[0]:
            if times[0] - stamp > tolerance:
                raise TransformError(f"{times[0] - stamp:.3f} s older than the oldest data")
            return self.values[0]
        i = bisect.bisect_right(list(times), stamp)
        t0, t1 = times[i - 1], times[i]
        f = (stamp - t0) / (t1 - t0) if t1 > t0 else 0.0
        return self.values[i - 1].interpolate(self.values[i], f)


class TransformBuffer:
    """Frames of a tree with timed edges; thread-safe.

    ``cache_time``: seconds of history kept per moving edge; ``tolerance``: how far outside the stored
    times a lookup may reach (the nearest value is used), e.g. for the newest scan before the newest odom.
    """

    def __init__(self, cache_time: float = 10.0, tolerance: float = 0.2):
        self.cache_time = cache_time
        self.tolerance = tolerance
        self._edges: dict[str, tuple[str, _Edge]] = {}     # child -> (parent, edge)
        self._lock = threading.Lock()

    def set_transform(self, parent: str, child: str, value: Transform, stamp: float,
                      static: bool = False) -> None:
        """Store parent_T_child at ``stamp`` (s). A frame has one parent; a new parent replaces the old."""
        parent, child = parent.lstrip("/"), child.lstrip("/")
        if parent == child:
            raise TransformError(f"a transform from '{parent}' to itself")
        with self._lock:
            current = self._edges.get(child)
            if current is None or current[0] != parent or current[1].static != static:
                current = (parent, _Edge(static, self.cache_time))
                self._edges[child] = current
            current[1].add(float(stamp), value)

    def frames(self) -> list[str]:
        with self._lock:
            return sorted(set(self._edges) | {p for p, _ in self._edges.values()})

    def _chain_to_root(self, frame: str) -> list[str]:
        chain = [frame]
        while chain[-1] in self._edges:
            chain.append(self._edges[chain[-1]][0])
            if len(chain) > 100:
                raise TransformError(f"a loop in the frames above '{frame}'")
        return chain

    def lookup(self, target: str, source: str, stamp: Optional[float] = None) -> Transform:
        """target_T_source at ``stamp`` (None: the newest of each edge); TransformError when not known."""
        target, source = target.lstrip("/"), source.lstrip("/")
        if target == source:
            return Transform()
        with self._lock:
            up_source = self._chain_to_root(source)
            up_target = self._chain_to_root(target)
            common = next((f for f in up_source if f in set(up_target)), None)
            if common is None:
                known = sorted(set(self._edges) | {p for p, _ in self._edges.values()})
                raise TransformError(f"no connection between '{target}' and '{source}' (known frames: "
                                     f"{', '.join(known) or 'none'})")
            try:
                common_T_source = Transform()
                for frame in up_source[:up_source.index(common)]:
                    parent, edge = self._edges[frame]
                    common_T_source = edge.at(stamp, self.tolerance) * common_T_source
                common_T_target = Transform()
                for frame in up_target[:up_target.index(common)]:
                    parent, edge = self._edges[frame]
                    common_T_target = edge.at(stamp, self.tolerance) * common_T_target
            except TransformError as exc:
                raise TransformError(f"'{target}' -> '{source}' at {stamp}: {exc}") from None
        return common_T_target.inverse() * common_T_source

    def can_transform(self, target: str, source: str, stamp: Optional[float] = None) -> bool:
        try:
            self.lookup(target, source, stamp)
            return True
        except TransformError:
            return False

    def latest_time(self, child: str) -> Optional[float]:
        """Newest stamp stored for the edge above ``child`` (None for unknown or static edges)."""
        with self._lock:
            entry = self._edges.get(child.lstrip("/"))
            if entry is None or entry[1].static or not entry[1].times:
                return None
            return entry[1].times[-1]


def transform_from_msg(msg) -> Transform:
    """A Transform from anything shaped like geometry_msgs/Transform (translation, rotation)."""
    t, q = msg.translation, msg.rotation
    return Transform((t.x, t.y, t.z), (q.x, q.y, q.z, q.w))


def stamp_seconds(stamp) -> float:
    """builtin_interfaces/Time as float seconds."""
    return stamp.sec + stamp.nanosec * 1e-9


def add_tf_message(buffer: TransformBuffer, transforms: Iterable, static: bool = False) -> int:
    """Store every geometry_msgs/TransformStamped of a tf2_msgs/TFMessage's ``transforms``; one without
    both frame names, from a frame to itself, or with a non-finite value or a zero quaternion is skipped.
    Returns how many were skipped."""
    skipped = 0
    for ts in transforms:
        t, q = ts.transform.translation, ts.transform.rotation
        values = (t.x, t.y, t.z, q.x, q.y, q.z, q.w)
        parent, child = ts.header.frame_id.strip().lstrip("/"), ts.child_frame_id.strip().lstrip("/")
        norm = math.sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w) if all(map(math.isfinite, values)) else 0.0
        if not parent or not child or parent == child or norm < 1e-9:
            skipped += 1
            continue
        value = Transform((t.x, t.y, t.z), (q.x / norm, q.y / norm, q.z / norm, q.w / norm))
        buffer.set_transform(parent, child, value, stamp_seconds(ts.header.stamp), static=static)
    return skipped
