"""Backend calls made from the bridge's callbacks: a failure is logged (throttled) and never raised into
the callback; a refused command is logged with what was clamped before it was refused."""
from __future__ import annotations

import time
from typing import Any, Callable, Optional

from dec_common.log_levels import log_at
from dec_common.robot_backend import BackendError, RobotBackend

from .commands import CommandError


class GuardedCalls:
    """``logger``: the node's rclpy logger; ``backend()``: the backend now (None while unconfigured)."""

    THROTTLE = 5.0   # s between two log lines of the same kind of call

    def __init__(self, logger, backend: Callable[[], Optional[RobotBackend]]):
        self.logger, self._backend = logger, backend
        self._logged: dict[str, float] = {}

    def log(self, level: str, text: str) -> None:
        """The backends' log callback."""
        log_at(self.logger, "info" if level == "debug" else level, text)

    def safe(self, call: Callable[[], Any], what: str) -> Any:
        """Run a backend call; None when it failed."""
        try:
            return call()
        except BackendError as exc:
            if self._due(what):
                self.logger.warning(f"{what}: {exc}")
        except Exception as exc:  # a robot that answers nonsense must not take the node down
            if self._due(what):
                self.logger.error(f"{what}: {type(exc).__name__}: {exc}")
        return None

    def _due(self, what: str) -> bool:
        """Whether a failure of ``what`` is logged now: throttled per kind of call (one throttle for all
        would let a failing sensor read hide a refused command)."""
        now = time.monotonic()
        if now - self._logged.get(what, -self.THROTTLE) < self.THROTTLE:
            return False
        self._logged[what] = now
        return True

    def poll(self, call: Callable[[], Any], what: str) -> Any:
        """A periodic read: skipped quietly while the robot is not connected (the connection logs that)."""
        backend = self._backend()
        if backend is None or not backend.connected:
            return None
        return self.safe(call, what)

    def checked(self, what: str, build: Callable[[], Any]) -> Any:
        """The checked command ``build()`` makes (its ``clamped`` notes warned about), or None when refused."""
        try:
            cmd = build()
        except CommandError as exc:
            for note in exc.clamped:
                self.logger.warning(f"{what} clamped to the joint limits: {note}")
            self.logger.error(f"{what} rejected: {exc}")
            return None
        for note in cmd.clamped:
            self.logger.warning(f"{what} clamped to the joint limits: {note}")
        return cmd
