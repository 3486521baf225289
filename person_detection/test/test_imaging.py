"""Image and depth decoding, box-core median depth, back-projection and stamp pairing."""
import math
import struct

import cv2
import numpy as np
import pytest

from dec_common.images import (
    ImageError,
    compressed_depth,
    compressed_depth_to_m,
    compressed_to_rgb,
    depth_to_m,
    encode_compressed_depth,
    image_to_rgb,
    raw_depth,
)
from person_detection.imaging import back_project, box_depth
from person_detection.sync import StampPairer


def test_colour_encodings():
    rgb = np.random.default_rng(0).integers(0, 255, (4, 5, 3), dtype=np.uint8)
    assert (image_to_rgb("rgb8", 4, 5, 15, rgb.tobytes()) == rgb).all()
    assert (image_to_rgb("bgr8", 4, 5, 15, rgb[:, :, ::-1].tobytes()) == rgb).all()
    padded = np.zeros((4, 16), np.uint8)                     # a step with one byte of row padding
    padded[:, :15] = rgb.reshape(4, 15)
    assert (image_to_rgb("rgb8", 4, 5, 16, padded.tobytes()) == rgb).all()
    bgra = np.dstack([rgb[:, :, ::-1], np.full((4, 5), 255, np.uint8)])
    assert (image_to_rgb("bgra8", 4, 5, 20, bgra.tobytes()) == rgb).all()
    mono = image_to_rgb("mono8", 4, 5, 5, rgb[:, :, 0].tobytes())
    assert mono.shape == (4, 5, 3) and (mono[:, :, 2] == rgb[:, :, 0]).all()
    with pytest.raises(ImageError, match="unsupported image encoding 'yuv422'"):
        image_to_rgb("yuv422", 4, 5, 10, bytes(40))
    with pytest.raises(ImageError, match="too short"):
        image_to_rgb("rgb8", 4, 5, 15, bytes(10))


def test_jpeg_decoding():
    rgb = np.zeros((32, 48, 3), np.uint8)
    rgb[:, :, 0] = 200
    ok, jpeg = cv2.imencode(".jpg", rgb[:, :, ::-1])
    out = compressed_to_rgb(jpeg.tobytes())
    assert out.shape == (32, 48, 3) and abs(int(out[5, 5, 0]) - 200) < 5 and out[5, 5, 2] < 10
    with pytest.raises(ImageError, match="could not be decoded"):
        compressed_to_rgb(b"garbage")


def test_depth_units():
    mm = np.array([[0, 1500], [2000, 65535]], np.uint16)
    m = depth_to_m("16UC1", 2, 2, 4, mm.tobytes())
    assert math.isnan(m[0, 0]) and m[0, 1] == pytest.approx(1.5) and m[1, 0] == pytest.approx(2.0)
    f = np.array([[0.0, 1.5], [np.nan, np.inf]], np.float32)
    m = depth_to_m("32FC1", 2, 2, 8, f.tobytes())
    assert m[0, 1] == pytest.approx(1.5) and np.isnan(m[0, 0]) and np.isnan(m[1, 0]) and np.isnan(m[1, 1])
    with pytest.raises(ImageError, match="16UC1 millimetres, 32FC1 metres"):
        depth_to_m("8UC1", 2, 2, 2, bytes(4))


def test_compressed_depth_16uc1_round_trip():
    mm = np.zeros((48, 64), np.uint16)
    mm[10:30, 20:40] = 1830
    payload = encode_compressed_depth(mm)
    assert struct.unpack("<iff", payload[:12]) == (0, 0.0, 0.0) and payload[12:16] == b"\x89PNG"
    m = compressed_depth_to_m("16UC1; compressedDepth png", payload)
    assert m[15, 25] == pytest.approx(1.83) and np.isnan(m[0, 0])


def test_compressed_depth_32fc1_inverse_quantisation():
    # image_transport: value = depthQuantA / depth + depthQuantB
    quant_a, quant_b = 100.0, -10.0
    depth = np.array([[1.0, 2.0], [4.0, 0.0]], np.float32)
    with np.errstate(divide="ignore"):
        values = np.where(depth > 0, quant_a / depth + quant_b, 0).astype(np.uint16)
    ok, png = cv2.imencode(".png", values)
    payload = struct.pack("<iff", 0, quant_a, quant_b) + png.tobytes()
    m = compressed_depth_to_m("32FC1; compressedDepth png", payload)
    assert m[0, 0] == pytest.approx(1.0) and m[0, 1] == pytest.approx(2.0) and m[1, 0] == pytest.approx(4.0)
    assert np.isnan(m[1, 1])
    with pytest.raises(ImageError, match="no image after its 12-byte header"):
        compressed_depth_to_m("16UC1; compressedDepth png", b"\0" * 12)
    with pytest.raises(ImageError, match="not a 16-bit"):
        compressed_depth_to_m("16UC1; compressedDepth png", b"\0" * 12 + b"junk")


def test_box_depth_is_the_median_of_the_core_not_the_mean():
    depth = np.full((480, 640), 6.0, np.float32)              # the wall behind
    depth[100:400, 200:300] = 2.0                             # the person
    depth[240:260, 240:246] = np.nan                          # holes
    depth[200:215, 245:255] = 0.4                             # a hand in front, inside the core
    box = np.array([200, 100, 300, 400])
    assert box_depth(depth, box, (640, 480)) == pytest.approx(2.0)
    # a loose box (three times the person's width): all of it is mostly wall, its core mostly person
    wide = np.array([100, 100, 400, 400])
    assert box_depth(depth, wide, (640, 480), core=1.0) == pytest.approx(6.0)
    assert box_depth(depth, wide, (640, 480), core=0.4) == pytest.approx(2.0)
    assert math.isnan(box_depth(np.full((10, 10), np.nan, np.float32), box, (640, 480)))


def test_box_depth_on_a_smaller_depth_image():
    depth = np.full((240, 320), 5.0, np.float32)
    depth[50:200, 100:150] = 1.7                               # the person in half-resolution pixels
    assert box_depth(depth, np.array([200, 100, 300, 400]), (640, 480)) == pytest.approx(1.7)


def test_depth_read_in_place_gives_the_converted_values_of_each_region():
    rng = np.random.default_rng(3)
    mm = rng.integers(0, 9000, (48, 64)).astype(np.uint16)
    mm[::7, ::5] = 0                                           # holes
    padded = np.zeros((48, 70 * 2), np.uint8)                 # rows with a 12-byte pad
    padded[:, :128] = mm.view(np.uint8)
    metres = np.where(mm > 0, mm.astype(np.float32) / 1000.0, np.nan)
    f = metres.astype(np.float32)
    f[3, 4] = np.inf
    payload = encode_compressed_depth(mm)
    for image, whole in ((raw_depth("16UC1", 48, 64, 140, bytearray(padded.tobytes())), metres),
                         (raw_depth("32FC1", 48, 64, 256, f.tobytes()), np.where(np.isfinite(f), f, np.nan)),
                         (compressed_depth("16UC1; compressedDepth png", payload), metres)):
        assert image.shape == (48, 64)
        np.testing.assert_array_equal(image.metres(), whole)
        np.testing.assert_array_equal(image[10:30, 5:40], whole[10:30, 5:40])
    np.testing.assert_array_equal(raw_depth("16UC1", 48, 64, 140, padded.tobytes()).metres(),
                                  depth_to_m("16UC1", 48, 64, 140, padded.tobytes()))
    with pytest.raises(ImageError, match="too short"):
        raw_depth("16UC1", 48, 64, 128, bytes(100))


def test_box_depth_of_a_depth_image_read_in_place_equals_the_converted_arrays():
    mm = np.full((480, 640), 6000, np.uint16)
    mm[100:400, 200:300] = 2000
    mm[240:260, 240:246] = 0
    mm[200:215, 245:255] = 400
    data = mm.tobytes()
    for box in (np.array([200, 100, 300, 400]), np.array([100, 100, 400, 400]), np.array([600.5, 0, 640, 3.2])):
        for core in (0.4, 1.0):
            assert box_depth(raw_depth("16UC1", 480, 640, 1280, data), box, (640, 480), core) == \
                box_depth(depth_to_m("16UC1", 480, 640, 1280, data), box, (640, 480), core)


def test_back_projection():
    k = (500.0, 500.0, 320.0, 240.0)
    assert back_project(320, 240, 2.0, k) == (0.0, 0.0, 2.0)
    x, y, z = back_project(570, 115, 2.0, k)
    assert (x, y, z) == pytest.approx((1.0, -0.5, 2.0))
    assert all(math.isnan(v) for v in back_project(320, 240, math.nan, k))
    assert all(math.isnan(v) for v in back_project(320, 240, 2.0, None))


def test_pairing_by_nearest_stamp_within_the_interval():
    p = StampPairer(max_interval=0.05, depth_timeout=2.0, wait=0.1)
    p.add_depth(10.00, "d0", now=0.0)
    p.add_depth(10.07, "d1", now=0.0)
    p.add_color(10.06, "c", now=0.0)
    f = p.pop(now=0.0)
    assert (f.color, f.depth) == ("c", "d1")
    p.add_color(10.20, "c2", now=0.1)                        # its depth has not arrived yet: it waits
    assert p.pop(now=0.12) is None
    p.add_depth(10.21, "d2", now=0.13)
    assert p.pop(now=0.13).depth == "d2"


def test_pairing_drops_old_colour_and_goes_on_alone():
    p = StampPairer(max_interval=0.05, depth_timeout=2.0, wait=0.1)
    p.add_color(1.0, "c0", now=0.0)                          # no depth stream seen: colour alone at once
    assert p.pop(now=0.0).depth is None
    p.add_depth(2.0, "d", now=1.0)
    p.add_color(3.0, "c1", now=1.0)
    p.add_color(3.1, "c2", now=1.01)                         # c1 was never processed: dropped
    assert p.dropped == 1
    assert p.pop(now=1.05) is None                           # depth active: wait for a partner
    f = p.pop(now=1.2)                                       # waited long enough: alone
    assert (f.color, f.depth) == ("c2", None)
    p.add_color(9.0, "c3", now=5.0)                          # the depth stream stopped 4 s ago
    assert p.pop(now=5.0).color == "c3"


def test_a_slower_depth_stream_does_not_hold_colour_frames_back():
    p = StampPairer(max_interval=0.02, depth_timeout=2.0, wait=0.25)
    p.add_depth(1.00, "d0", now=0.0)
    p.add_color(1.00, "c0", now=0.0)
    assert p.pop(now=0.0).depth == "d0"
    p.add_color(1.066, "c1", now=0.07)
    assert p.pop(now=0.07) is None                           # a depth frame for 1.066 may still come
    p.add_depth(1.133, "d1", now=0.14)                       # depth at half the rate: it never will
    f = p.pop(now=0.14)
    assert (f.color, f.depth) == ("c1", None)
