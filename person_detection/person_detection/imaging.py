"""A person's depth and 3D position from a depth image in metres (no rclpy; images are decoded by
dec_common.images: an array in metres, or a DepthImage that converts only the box cores read)."""
from __future__ import annotations

import math
from typing import Optional

import numpy as np

from dec_common.images import DepthImage

#: the central fraction of a box (in width and height) whose depth is the person's depth
CORE_FRACTION = 0.4


def box_depth(depth_m: np.ndarray | DepthImage, box: np.ndarray, image_size: tuple[int, int],
              core: float = CORE_FRACTION) -> float:
    """Median of the valid depth pixels in the central ``core`` of ``box`` (x1 y1 x2 y2 in colour image
    pixels; ``image_size`` = colour (width, height), the depth image may be smaller). NaN when none."""
    dh, dw = depth_m.shape
    sx, sy = dw / image_size[0], dh / image_size[1]
    x1, y1, x2, y2 = (float(v) for v in box)
    cx, cy, hw, hh = (x1 + x2) / 2, (y1 + y2) / 2, (x2 - x1) * core / 2, (y2 - y1) * core / 2
    u0, u1 = int(math.floor((cx - hw) * sx)), int(math.ceil((cx + hw) * sx))
    v0, v1 = int(math.floor((cy - hh) * sy)), int(math.ceil((cy + hh) * sy))
    u0, v0 = max(0, u0), max(0, v0)
    u1, v1 = min(dw, max(u1, u0 + 1)), min(dh, max(v1, v0 + 1))
    patch = depth_m[v0:v1, u0:u1]
    valid = patch[np.isfinite(patch)]
    return float(np.median(valid)) if valid.size else math.nan


def back_project(u: float, v: float, z: float, k: Optional[tuple[float, float, float, float]]
                 ) -> tuple[float, float, float]:
    """Camera optical-frame point (x right, y down, z forward; metres) of pixel (u, v) at depth z, with
    intrinsics k = (fx, fy, cx, cy); NaNs when the depth or the intrinsics are unknown."""
    if k is None or not (math.isfinite(z) and z > 0):
        return math.nan, math.nan, math.nan
    fx, fy, cx, cy = k
    return (u - cx) * z / fx, (v - cy) * z / fy, z
