"""A gate for executor callbacks that use resources a lifecycle transition releases.

Destroying a timer does not stop a callback that is already running in another executor thread; if
``on_cleanup`` then drops the publishers, that callback fails half-way (and the exception ends the
executor's spin). Callbacks pass through the gate; ``close()`` stops new ones and waits for the running
ones to leave before the transition goes on.
"""
from __future__ import annotations

import threading
from typing import Any, Callable, Optional


class CallbackGate:
    """Lets callbacks run while open; ``close()`` waits (bounded) until none is running."""

    def __init__(self) -> None:
        self._cond = threading.Condition()
        self._open = False
        self._running = 0
        self._depth = threading.local()   # gated calls on this thread (a callback that closes the gate)

    @property
    def is_open(self) -> bool:
        return self._open

    def open(self) -> None:
        with self._cond:
            self._open = True

    def close(self, timeout: float = 5.0) -> bool:
        """Refuse new callbacks and wait for the running ones; False if some still run after ``timeout``.
        A callback that closes the gate itself is not waited for."""
        with self._cond:
            self._open = False
            own = getattr(self._depth, "value", 0)
            return self._cond.wait_for(lambda: self._running <= own, timeout)

    def run(self, callback: Callable[..., Any], *args: Any) -> Optional[Any]:
        """Call ``callback(*args)`` if the gate is open; None (nothing called) when closed."""
        with self._cond:
            if not self._open:
                return None
            self._running += 1
        self._depth.value = getattr(self._depth, "value", 0) + 1
        try:
            return callback(*args)
        finally:
            self._depth.value -= 1
            with self._cond:
                self._running -= 1
                self._cond.notify_all()

    def wrap(self, callback: Callable[..., Any]) -> Callable[..., Any]:
        """``callback`` as a function that runs through the gate (for create_timer / create_subscription)."""
        def gated(*args: Any) -> Optional[Any]:
            return self.run(callback, *args)
        return gated
