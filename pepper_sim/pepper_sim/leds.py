"""The simulated LEDs: every LED's colour, with fades (no rclpy)."""
from __future__ import annotations

import threading
import time

from dec_common.pepper import ALL_LEDS, resolve_leds


class LedState:
    """RGB (0..1) of every LED, with linear fades in wall time."""

    def __init__(self):
        self._lock = threading.Lock()
        self._fades: dict[str, tuple[tuple, tuple, float, float]] = {}
        self.colors: dict[str, tuple[float, float, float]] = {name: (0.0, 0.0, 0.0) for name in ALL_LEDS}

    def fade(self, target: str, rgb: tuple[float, float, float], duration: float) -> float:
        names = resolve_leds(target)
        rgb = tuple(min(1.0, max(0.0, float(c))) for c in rgb)
        now = time.monotonic()
        with self._lock:
            for name in names:
                if duration <= 0:
                    self.colors[name] = rgb
                    self._fades.pop(name, None)
                else:
                    self._fades[name] = (self.colors[name], rgb, now, duration)
        return max(0.0, duration)

    def intensity(self, target: str, value: float, duration: float = 0.0) -> float:
        return self.fade(target, (value, value, value), duration)

    def snapshot(self) -> dict[str, tuple[float, float, float]]:
        now = time.monotonic()
        with self._lock:
            for name, (start, end, t0, dur) in list(self._fades.items()):
                s = min(1.0, (now - t0) / dur)
                self.colors[name] = tuple(a + (b - a) * s for a, b in zip(start, end))
                if s >= 1.0:
                    del self._fades[name]
            return dict(self.colors)
