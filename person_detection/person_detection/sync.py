"""Approximate stamp pairing of colour and depth frames (no rclpy).

Only the newest colour frame waits (older ones are dropped: the detector works on the latest image, so
latency does not build up behind a slow frame). It is paired with the depth frame nearest in stamp within
``max_interval``; it goes on alone when no depth stream is active (no depth for ``depth_timeout``), when
a depth frame newer than its partner could be has already arrived (a depth stream slower than the colour
one), or when no matching depth arrived within ``wait`` of the colour frame.
"""
from __future__ import annotations

import collections
import threading
from dataclasses import dataclass
from typing import Any, Optional

DEPTH_QUEUE = 10


@dataclass
class Frame:
    """A colour frame with its depth partner (None when there is none)."""
    stamp: float
    color: Any
    depth: Any = None
    arrived: float = 0.0


class StampPairer:
    """Thread-safe pairing of colour and depth messages by header stamp (seconds)."""

    def __init__(self, max_interval: float = 0.05, depth_timeout: float = 2.0, wait: float = 0.1):
        self.max_interval = max_interval
        self.depth_timeout = depth_timeout
        self.wait = wait
        self._depth: collections.deque = collections.deque(maxlen=DEPTH_QUEUE)
        self._pending: Optional[Frame] = None
        self._last_depth_arrival = -float("inf")
        self._lock = threading.Lock()
        self.dropped = 0

    def add_color(self, stamp: float, msg: Any, now: float) -> None:
        with self._lock:
            if self._pending is not None:
                self.dropped += 1
            self._pending = Frame(stamp, msg, arrived=now)

    def add_depth(self, stamp: float, msg: Any, now: float) -> None:
        with self._lock:
            self._depth.append((stamp, msg))
            self._last_depth_arrival = now

    def depth_active(self, now: float) -> bool:
        return now - self._last_depth_arrival <= self.depth_timeout

    def pop(self, now: float) -> Optional[Frame]:
        """The pending colour frame when it is ready (paired, or going on alone), else None."""
        with self._lock:
            frame = self._pending
            if frame is None:
                return None
            best = None
            if self._depth:
                best = min(range(len(self._depth)), key=lambda i: abs(self._depth[i][0] - frame.stamp))
                if abs(self._depth[best][0] - frame.stamp) > self.max_interval:
                    best = None
            if best is not None:
                frame.depth = self._depth[best][1]
                for _ in range(best + 1):          # this depth and older ones are used up
                    self._depth.popleft()
            elif (self.depth_active(now) and now - frame.arrived < self.wait
                  and not (self._depth and self._depth[-1][0] > frame.stamp + self.max_interval)):
                return None                         # its depth may still come (depth arrives in stamp order)
            self._pending = None
            return frame

    def clear(self) -> None:
        with self._lock:
            self._pending = None
            self._depth.clear()
            self._last_depth_arrival = -float("inf")
