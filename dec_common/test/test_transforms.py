"""The transform buffer: chaining, inverse, interpolation by time, static edges, errors."""
import math

import numpy as np
import pytest

from dec_common.transforms import Transform, TransformBuffer, TransformError, add_tf_message


def test_compose_inverse_and_apply():
    a = Transform.planar(1.0, 2.0, math.pi / 2)
    b = Transform.planar(0.5, 0.0, 0.0)
    ab = a * b
    assert ab.xy_yaw == pytest.approx((1.0, 2.5, math.pi / 2))
    assert (a * a.inverse()).xy_yaw == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)
    assert a.apply([[1.0, 0.0]])[0] == pytest.approx([1.0, 3.0])
    tilted = Transform((0.0, 0.0, 1.0), (math.sin(0.25), 0.0, 0.0, math.cos(0.25)))   # roll 0.5 rad
    assert (tilted.inverse() * tilted).translation == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)


def test_chain_lookup_through_the_tree():
    buf = TransformBuffer()
    buf.set_transform("map", "odom", Transform.planar(1.0, 0.0, 0.0), 0.0, static=True)
    buf.set_transform("odom", "base_footprint", Transform.planar(2.0, 0.0, math.pi / 2), 10.0)
    buf.set_transform("base_footprint", "laser", Transform.planar(0.1, 0.0, 0.0), 0.0, static=True)
    assert buf.lookup("map", "laser", 10.0).xy_yaw == pytest.approx((3.0, 0.1, math.pi / 2))
    # the other way round and between siblings
    assert buf.lookup("laser", "map", 10.0).apply([[3.0, 0.1]])[0] == pytest.approx([0.0, 0.0], abs=1e-9)
    assert buf.lookup("odom", "laser", None).xy_yaw == pytest.approx((2.0, 0.1, math.pi / 2))
    assert set(buf.frames()) == {"map", "odom", "base_footprint", "laser"}


def test_interpolation_and_time_limits():
    buf = TransformBuffer(cache_time=5.0, tolerance=0.1)
    buf.set_transform("odom", "base", Transform.planar(0.0, 0.0, 0.0), 1.0)
    buf.set_transform("odom", "base", Transform.planar(1.0, 0.0, 1.0), 2.0)
    assert buf.lookup("odom", "base", 1.5).xy_yaw == pytest.approx((0.5, 0.0, 0.5))
    assert buf.lookup("odom", "base", 2.05).xy_yaw == pytest.approx((1.0, 0.0, 1.0))
    with pytest.raises(TransformError, match="extrapolate"):
        buf.lookup("odom", "base", 3.0)
    with pytest.raises(TransformError, match="older"):
        buf.lookup("odom", "base", 0.0)
    for t in np.arange(3.0, 12.0, 1.0):
        buf.set_transform("odom", "base", Transform.planar(t, 0.0, 0.0), t)
    with pytest.raises(TransformError):   # history beyond cache_time dropped
        buf.lookup("odom", "base", 2.0)
    assert buf.latest_time("base") == 11.0


def test_unknown_frames_are_named():
    buf = TransformBuffer()
    buf.set_transform("odom", "base", Transform(), 0.0)
    with pytest.raises(TransformError, match="no connection between 'map' and 'base'"):
        buf.lookup("map", "base")
    with pytest.raises(TransformError):
        buf.set_transform("a", "a", Transform(), 0.0)


def test_tf_messages_with_bad_transforms_are_skipped():
    from types import SimpleNamespace as NS

    def ts(parent, child, x=1.0, q=(0.0, 0.0, 0.0, 2.0)):
        return NS(header=NS(frame_id=parent, stamp=NS(sec=5, nanosec=0)), child_frame_id=child,
                  transform=NS(translation=NS(x=x, y=0.0, z=0.0), rotation=NS(x=q[0], y=q[1], z=q[2], w=q[3])))
    buffer = TransformBuffer()
    bad = [ts("", "a"), ts("a", "/a"), ts("a", "b", x=float("nan")), ts("a", "b", q=(0.0, 0.0, 0.0, 0.0))]
    assert add_tf_message(buffer, [ts("odom", "base"), *bad]) == 4
    assert buffer.frames() == ["base", "odom"]
    assert buffer.lookup("odom", "base").rotation == (0.0, 0.0, 0.0, 1.0)     # the quaternion normalised
