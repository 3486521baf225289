"""Verbose mode's traffic log: what a node receives and publishes, one line per topic at most every
``period`` seconds, summarised (images by size and encoding, other messages by their first fields)."""
from __future__ import annotations

import time
from typing import Any, Callable

#: seconds between two lines about the same topic and direction
PERIOD = 2.0
MAX_LINE = 160


def summary(msg: Any) -> str:
    """A short description of a message: images by size and encoding, others by their fields."""
    if hasattr(msg, "encoding") and hasattr(msg, "width") and hasattr(msg, "height"):
        return f"{msg.width}x{msg.height} {msg.encoding}"
    if hasattr(msg, "format") and hasattr(msg, "data") and not hasattr(msg, "encoding"):
        return f"{msg.format}, {len(msg.data)} bytes"
    from .messages import message_to_dict
    try:
        text = str(message_to_dict(msg))
    except Exception:
        text = repr(msg)
    return text if len(text) <= MAX_LINE else text[:MAX_LINE - 3] + "..."


class TrafficLog:
    """Throttled lines through ``log(text)``; the message is summarised only when a line is due."""

    def __init__(self, log: Callable[[str], None], period: float = PERIOD, clock: Callable[[], float] = time.monotonic):
        self.log, self.period, self.clock = log, period, clock
        self._last: dict[tuple[str, str], float] = {}

    def note(self, direction: str, topic: str, msg: Any) -> None:
        now = self.clock()
        key = (direction, topic)
        if now - self._last.get(key, -1e9) < self.period:
            return
        self._last[key] = now
        self.log(f"{direction} {topic}: {summary(msg)}")

    def wrap_callback(self, topic: str, callback: Callable[[Any], None]) -> Callable[[Any], None]:
        def logged(msg: Any) -> None:
            self.note("received", topic, msg)
            callback(msg)
        return logged

    def wrap_publisher(self, publisher: Any) -> Any:
        publish, topic = publisher.publish, publisher.topic_name

        def logged(msg: Any) -> None:
            self.note("published", topic, msg)
            publish(msg)
        publisher.publish = logged
        return publisher
