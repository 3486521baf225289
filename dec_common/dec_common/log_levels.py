"""Logging a message at a severity named by a string (ROS-free: any logger with debug/info/warning/error).

rclpy refuses a call site whose severity changes between calls, so each severity has its own call below
and callers never pick the logger method at one shared line."""
from __future__ import annotations

from typing import Any

LEVELS = ("debug", "info", "warn", "error")     # the levels of a TourEvent and of the mission log


def log_at(logger: Any, level: str, message: str) -> None:
    """``message`` at ``level`` (debug, info, warn or warning, error); anything else logs at info."""
    if level == "error":
        logger.error(message)
    elif level in ("warn", "warning"):
        logger.warning(message)
    elif level == "debug":
        logger.debug(message)
    else:
        logger.info(message)
