"""Severity dispatch of dec_common.log_levels (no node)."""
from rclpy.logging import get_logger

from dec_common.log_levels import LEVELS, log_at


class FakeLogger:
    def __init__(self):
        self.lines = []

    def debug(self, m):
        self.lines.append(("debug", m))

    def info(self, m):
        self.lines.append(("info", m))

    def warning(self, m):
        self.lines.append(("warning", m))

    def error(self, m):
        self.lines.append(("error", m))


def test_each_level_reaches_its_logger_method():
    log = FakeLogger()
    for level in ("debug", "info", "warn", "warning", "error"):
        log_at(log, level, f"at {level}")
    assert log.lines == [("debug", "at debug"), ("info", "at info"), ("warning", "at warn"),
                         ("warning", "at warning"), ("error", "at error")]


def test_unknown_levels_log_at_info():
    log = FakeLogger()
    log_at(log, "fatal-ish", "x")
    log_at(log, "", "y")
    assert log.lines == [("info", "x"), ("info", "y")]


def test_levels_lists_the_tour_event_levels():
    assert LEVELS == ("debug", "info", "warn", "error")


def test_an_rclpy_logger_accepts_changing_severities_through_the_helper():
    # rclpy raises ValueError when one call site changes severity; the helper has one site per severity
    logger = get_logger("test_log_levels")
    for level in ("info", "warn", "error", "debug", "info", "error"):
        log_at(logger, level, f"severity {level}")
