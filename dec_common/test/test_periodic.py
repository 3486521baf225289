"""PeriodicThread keeps its rate and survives a failing tick (no ROS)."""
import time

from dec_common.periodic import PeriodicThread


def test_rate_and_errors():
    calls, errors = [], []

    def tick():
        calls.append(time.monotonic())
        if len(calls) == 3:
            raise RuntimeError("bad tick")

    loop = PeriodicThread(100.0, tick, on_error=errors.append).start()
    time.sleep(0.5)
    loop.stop()
    assert 35 <= len(calls) <= 55, len(calls)
    assert len(errors) == 1 and not loop.running
