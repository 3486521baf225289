"""Header-stamp conversions (message types only, no node)."""
import time
from types import SimpleNamespace

import pytest
from builtin_interfaces.msg import Time

from dec_common.time_stamps import now_stamp, stamp_from_ns, stamp_ns, stamp_seconds, to_stamp


def test_to_stamp_splits_seconds_and_nanoseconds():
    stamp = to_stamp(1700000000.25)
    assert isinstance(stamp, Time)
    assert (stamp.sec, stamp.nanosec) == (1700000000, 250000000)
    assert to_stamp(0.0) == Time(sec=0, nanosec=0)
    assert to_stamp(3.0).nanosec == 0


def test_to_stamp_nanoseconds_stay_below_one_second():
    for t in (0.9999999999, 12.999999999999, 1e9 + 0.5):
        stamp = to_stamp(t)
        assert 0 <= stamp.nanosec < 1_000_000_000
        assert stamp_seconds(stamp) == pytest.approx(t, abs=2e-6)


def test_seconds_round_trip_within_a_microsecond():
    for t in (0.001, 1.5, 123.456789, time.time()):
        assert stamp_seconds(to_stamp(t)) == pytest.approx(t, abs=1e-6)


def test_nanoseconds_round_trip_exactly():
    ns = 1_700_000_000_123_456_789
    stamp = stamp_from_ns(ns)
    assert (stamp.sec, stamp.nanosec) == (1_700_000_000, 123_456_789)
    assert stamp_ns(stamp) == ns
    assert stamp_from_ns(0) == Time(sec=0, nanosec=0)


def test_stamp_seconds_reads_any_sec_nanosec_object():
    assert stamp_seconds(SimpleNamespace(sec=2, nanosec=500_000_000)) == pytest.approx(2.5)


def test_now_stamp_is_the_wall_clock():
    before = time.time()
    stamp = now_stamp()
    after = time.time()
    assert before - 1e-3 <= stamp_seconds(stamp) <= after + 1e-3
