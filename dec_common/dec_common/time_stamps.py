"""Header stamps <-> seconds: builtin_interfaces/Time from float seconds or integer nanoseconds, and back
(message types only, no node)."""
from __future__ import annotations

import time
from typing import Any

from builtin_interfaces.msg import Time

NS_PER_S = 1_000_000_000


def to_stamp(seconds: float) -> Time:
    """The Time of ``seconds`` (float, e.g. time.time()); sub-nanosecond digits are truncated."""
    return Time(sec=int(seconds), nanosec=int((seconds % 1.0) * 1e9))


def stamp_from_ns(ns: int) -> Time:
    """The Time of an integer count of nanoseconds (exact)."""
    return Time(sec=ns // NS_PER_S, nanosec=ns % NS_PER_S)


def now_stamp() -> Time:
    """The wall-clock time now (time.time_ns()) as a Time."""
    return stamp_from_ns(time.time_ns())


def stamp_seconds(stamp: Any) -> float:
    """Float seconds of anything with sec and nanosec fields (builtin_interfaces/Time)."""
    return stamp.sec + stamp.nanosec * 1e-9


def stamp_ns(stamp: Any) -> int:
    """Integer nanoseconds of a Time (exact)."""
    return stamp.sec * NS_PER_S + stamp.nanosec
