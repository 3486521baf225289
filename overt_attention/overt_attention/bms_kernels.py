"""The compiled kernels of Boolean Map Saliency (no rclpy, no numba import): plain Python in numba's
subset, compiled ahead of time by ``dec_common.aot`` (the workspace's set-up) or by numba's JIT
(``bms._compiled_kernels``)."""
from __future__ import annotations

import numpy as np

from dec_common.aot import KernelSet


def hybrid(j: np.ndarray, mask: np.ndarray):
    """The hybrid reconstruction of ``j`` (seed, modified in place) under ``mask``: (result, complete)."""
    h, w = j.shape
    for y in range(h):
        for x in range(w):
            m = j[y, x]
            for dy, dx in ((-1, -1), (-1, 0), (-1, 1), (0, -1)):
                yy, xx = y + dy, x + dx
                if 0 <= yy < h and 0 <= xx < w and j[yy, xx] > m:
                    m = j[yy, xx]
            j[y, x] = min(m, mask[y, x])
    capacity = h * w * 4
    queue_y = np.empty(capacity, np.int32)
    queue_x = np.empty(capacity, np.int32)
    head = 0
    count = 0
    complete = True
    for y in range(h - 1, -1, -1):
        for x in range(w - 1, -1, -1):
            m = j[y, x]
            for dy, dx in ((1, 1), (1, 0), (1, -1), (0, 1)):
                yy, xx = y + dy, x + dx
                if 0 <= yy < h and 0 <= xx < w and j[yy, xx] > m:
                    m = j[yy, xx]
            j[y, x] = min(m, mask[y, x])
            for dy, dx in ((1, 1), (1, 0), (1, -1), (0, 1)):
                yy, xx = y + dy, x + dx
                if 0 <= yy < h and 0 <= xx < w and j[yy, xx] < j[y, x] and j[yy, xx] < mask[yy, xx]:
                    if count < capacity:
                        i = (head + count) % capacity
                        queue_y[i], queue_x[i] = y, x
                        count += 1
                    else:
                        complete = False
                    break
    while count > 0:
        y, x = queue_y[head], queue_x[head]
        head = (head + 1) % capacity
        count -= 1
        for dy in (-1, 0, 1):
            for dx in (-1, 0, 1):
                yy, xx = y + dy, x + dx
                if (dy != 0 or dx != 0) and 0 <= yy < h and 0 <= xx < w and j[yy, xx] < j[y, x] \
                        and j[yy, xx] != mask[yy, xx]:
                    j[yy, xx] = min(j[y, x], mask[yy, xx])
                    if count < capacity:
                        i = (head + count) % capacity
                        queue_y[i], queue_x[i] = yy, xx
                        count += 1
                    else:
                        complete = False
    return j, complete


def normalised_sum(flat: np.ndarray) -> np.ndarray:
    """For binary maps as the columns of ``flat`` (pixels x maps, uint8 0/1): the sum of the maps, each
    divided by its L2 norm (the square root of its count); empty maps add nothing."""
    n, c = flat.shape
    counts = np.zeros(c, np.int64)
    for i in range(n):
        for k in range(c):
            counts[k] += flat[i, k]
    weights = np.zeros(c, np.float32)
    for k in range(c):
        if counts[k] > 0:
            weights[k] = 1.0 / np.sqrt(np.float32(counts[k]))
    out = np.zeros(n, np.float32)
    for i in range(n):
        acc = np.float32(0.0)
        for k in range(c):
            acc += weights[k] * flat[i, k]      # branch-free, so the compiler vectorises it
        out[i] = acc
    return out


def range_maps(k_above: np.ndarray, k_ch: np.ndarray, k_below: np.ndarray, n: int) -> np.ndarray:
    """The 2n surrounded maps per pixel from the three threshold indices (see ``_boolean_maps``)."""
    size = k_ch.shape[0]
    out = np.zeros((size, 2 * n), np.uint8)
    for i in range(size):
        a, c, b = k_above[i], k_ch[i], k_below[i]
        for k in range(a, c):
            out[i, k] = 1
        for k in range(c, b):
            out[i, n + k] = 1
    return out


KERNELS = KernelSet("bms_kernels", {
    "hybrid": (hybrid, "Tuple((u1[:, ::1], b1))(u1[:, ::1], u1[:, ::1])"),
    "normalised_sum": (normalised_sum, "f4[::1](u1[:, ::1])"),
    "range_maps": (range_maps, "u1[:, ::1](intp[::1], intp[::1], intp[::1], intp)"),
}, fastmath=True)   # fastmath lets the compiler vectorise normalised_sum's float sum (as the JIT's njit)
