"""A fixed-rate loop in its own thread, for publishers whose rate matters (joint states, control loops).

rclpy timers share the executor's threads and drop ticks when a long callback (a camera frame) holds them;
this loop keeps an absolute schedule instead: a late tick runs at once and the next one stays on time.
"""
from __future__ import annotations

import threading
import time
from typing import Callable, Optional


class PeriodicThread:
    """Call ``callback()`` at ``rate`` Hz until stopped; exceptions go to ``on_error`` and the loop goes on."""

    def __init__(self, rate: float, callback: Callable[[], None], name: str = "periodic",
                 on_error: Optional[Callable[[BaseException], None]] = None):
        if rate <= 0:
            raise ValueError("rate must be > 0")
        self.period = 1.0 / rate
        self.callback = callback
        self.name = name
        self.on_error = on_error
        self.ticks = 0
        self.overruns = 0
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None

    def start(self) -> "PeriodicThread":
        self._stop.clear()
        self._thread = threading.Thread(target=self._run, name=self.name, daemon=True)
        self._thread.start()
        return self

    def stop(self, timeout: float = 2.0) -> None:
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout)
        self._thread = None

    @property
    def running(self) -> bool:
        return self._thread is not None and self._thread.is_alive()

    def _run(self) -> None:
        next_t = time.monotonic()
        while not self._stop.is_set():
            try:
                self.callback()
            except Exception as exc:  # the loop outlives a bad tick
                if self.on_error is not None:
                    self.on_error(exc)
            self.ticks += 1
            next_t += self.period
            delay = next_t - time.monotonic()
            if delay < -self.period:      # more than a whole period behind: re-anchor, count it
                self.overruns += 1
                next_t = time.monotonic()
                continue
            if delay > 0:
                self._stop.wait(delay)
