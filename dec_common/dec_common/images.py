"""Camera image payloads to arrays and depth to metres (numpy + OpenCV, no rclpy; messages are read by
their fields only). Person and face detection decode their inputs here.

Depth encodings: 16UC1 is millimetres, 32FC1 metres; 0, NaN and inf are invalid (NaN in the result).
``compressedDepth`` (image_transport's depth plugin) is a 12-byte header (int32 format, float32 depthQuantA,
depthQuantB) followed by a PNG: 16UC1 PNGs hold millimetres, 32FC1 ones quantised inverse depth
(depth = depthQuantA / (value - depthQuantB), 0 invalid).
"""
from __future__ import annotations

import struct
from typing import Callable

import cv2
import numpy as np

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
COMPRESSED_DEPTH_HEADER = 12


_TO_RGB = {"bgr8": cv2.COLOR_BGR2RGB, "bgra8": cv2.COLOR_BGRA2RGB, "rgba8": cv2.COLOR_RGBA2RGB,
           "mono8": cv2.COLOR_GRAY2RGB}


class ImageError(ValueError):
    """An image or depth message that cannot be decoded; names the encoding or format."""


def image_to_rgb(encoding: str, height: int, width: int, step: int, data) -> np.ndarray:
    """RGB uint8 array of raw image fields (rgb8, bgr8, rgba8, bgra8, mono8)."""
    buf = np.frombuffer(data, np.uint8)
    channels = {"rgb8": 3, "bgr8": 3, "rgba8": 4, "bgra8": 4, "mono8": 1}.get(encoding)
    if channels is None:
        raise ImageError(f"unsupported image encoding '{encoding}' (rgb8, bgr8, rgba8, bgra8, mono8)")
    if buf.size < height * step or step < width * channels:
        raise ImageError(f"{encoding} image {width}x{height}: {buf.size} bytes with step {step} is too short")
    img = buf[:height * step].reshape(height, step)[:, :width * channels].reshape(height, width, channels)
    if encoding == "rgb8":
        return np.ascontiguousarray(img)         # the message's own memory when its rows are not padded
    # one OpenCV pass (a numpy channel reversal is a strided copy, about 20 times slower)
    return cv2.cvtColor(img[:, :, 0] if channels == 1 else img, _TO_RGB[encoding])


def compressed_to_rgb(data) -> np.ndarray:
    """RGB uint8 array of a JPEG or PNG (sensor_msgs/CompressedImage data), decoded straight to RGB."""
    rgb = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_COLOR_RGB)
    if rgb is None:
        raise ImageError("compressed colour image could not be decoded")
    return rgb


class DepthImage:
    """A depth image kept as it came (the message's own memory where it can be: no copy, no conversion);
    indexing a region gives that region in metres (float32, NaN where invalid), the values
    :func:`depth_to_m` gives there. Detectors that read only a few boxes convert only those."""

    def __init__(self, raw: np.ndarray, to_m: Callable[[np.ndarray], np.ndarray]):
        self.raw = raw
        self._to_m = to_m

    @property
    def shape(self) -> tuple[int, int]:
        return self.raw.shape

    def __getitem__(self, key) -> np.ndarray:
        depth = self._to_m(self.raw[key])
        depth[~np.isfinite(depth) | (depth <= 0)] = np.nan
        return depth

    def metres(self) -> np.ndarray:
        """The whole image in metres."""
        return self[:, :]


def _mm_to_m(raw: np.ndarray) -> np.ndarray:
    return raw.astype(np.float32) / 1000.0


def _float_m(raw: np.ndarray) -> np.ndarray:
    return raw.astype(np.float32)


def raw_depth(encoding: str, height: int, width: int, step: int, data) -> DepthImage:
    """The depth image of raw depth image fields, read in place."""
    dtype = {"16UC1": "<u2", "mono16": "<u2", "32FC1": "<f4"}.get(encoding)
    if dtype is None:
        raise ImageError(f"unsupported depth encoding '{encoding}' (16UC1 millimetres, 32FC1 metres)")
    size = np.dtype(dtype).itemsize
    buf = np.frombuffer(data, np.uint8)
    if buf.size < height * step or step < width * size:
        raise ImageError(f"{encoding} depth {width}x{height}: {buf.size} bytes with step {step} is too short")
    rows = buf[:height * step].reshape(height, step)[:, :width * size]
    try:
        raw = rows.view(dtype)
    except ValueError:           # rows a view cannot reinterpret: copied once
        raw = rows.copy().view(dtype)
    return DepthImage(raw.reshape(height, width), _mm_to_m if size == 2 else _float_m)


def depth_to_m(encoding: str, height: int, width: int, step: int, data) -> np.ndarray:
    """Depth in metres (float32, NaN where invalid) of raw depth image fields."""
    return raw_depth(encoding, height, width, step, data).metres()


def compressed_depth(fmt: str, data) -> DepthImage:
    """The depth image of a compressedDepth message (format e.g. '16UC1; compressedDepth png'): the PNG
    decoded, the conversion to metres left to the regions read."""
    raw = np.frombuffer(data, np.uint8)
    if raw[:8].tobytes() == PNG_SIGNATURE:      # some publishers leave the header out
        quant_a, quant_b, payload = 0.0, 0.0, raw
    elif raw.size <= COMPRESSED_DEPTH_HEADER:
        raise ImageError(f"compressedDepth message of {raw.size} bytes has no image after its 12-byte header")
    else:
        _, quant_a, quant_b = struct.unpack("<iff", raw[:COMPRESSED_DEPTH_HEADER].tobytes())
        payload = raw[COMPRESSED_DEPTH_HEADER:]
    img = cv2.imdecode(payload, cv2.IMREAD_UNCHANGED)
    if img is None or img.dtype != np.uint16 or img.ndim != 2:
        raise ImageError(f"compressedDepth '{fmt}': the payload is not a 16-bit single-channel PNG")
    encoding = fmt.split(";")[0].strip()
    if encoding in ("16UC1", "mono16"):
        return DepthImage(img, _mm_to_m)
    if encoding == "32FC1":
        def inverse_depth(raw_values: np.ndarray) -> np.ndarray:
            values = raw_values.astype(np.float32)
            with np.errstate(divide="ignore", invalid="ignore"):
                return np.where(values > 0, quant_a / (values - quant_b), np.nan).astype(np.float32)
        return DepthImage(img, inverse_depth)
    raise ImageError(f"compressedDepth format '{fmt}': unsupported encoding '{encoding}' (16UC1, 32FC1)")


def compressed_depth_to_m(fmt: str, data) -> np.ndarray:
    """Depth in metres of a compressedDepth message (format e.g. '16UC1; compressedDepth png')."""
    return compressed_depth(fmt, data).metres()


def encode_compressed_depth(depth_mm: np.ndarray, level: int = 3) -> bytes:
    """A 16UC1 compressedDepth payload (header + PNG at zlib ``level``) of a uint16 millimetre image."""
    ok, png = cv2.imencode(".png", np.ascontiguousarray(depth_mm, dtype=np.uint16),
                           [cv2.IMWRITE_PNG_COMPRESSION, level])
    if not ok:
        raise ImageError("PNG encoding of the depth image failed")
    return struct.pack("<iff", 0, 0.0, 0.0) + png.tobytes()
