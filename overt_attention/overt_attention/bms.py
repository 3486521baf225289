"""Boolean Map Saliency (Zhang and Sclaroff, ICCV 2013), vectorised with OpenCV (no rclpy).

Per colour channel (Lab by default), the image is thresholded at fixed steps; for each Boolean map and its
complement the regions not connected to the image border are "surrounded"; each surrounded map is
dilated and L2-normalised, and all of them are summed. The sum is normalised, dilated and blurred.
The border flood fill of every threshold is computed at once by grayscale reconstruction (the same
pixels are reached), and all Boolean maps of a channel are dilated together as one multi-channel image.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Callable, Optional

import cv2
import numpy as np

from .bms_kernels import KERNELS, hybrid, normalised_sum, range_maps


@dataclass
class BmsSettings:
    step: int = 8                  # threshold step (delta) on 0..255 channels
    dilation: int = 3              # omega_d1: dilation of each attention map (px at 160x120)
    post_dilation: int = 5         # omega_d2 scaled to 160x120
    blur_sigma: float = 4.0        # post-processing Gaussian (scaled to 160x120 from 20 at 400 px)
    colour_space: str = "lab"      # lab | rgb | luv
    whitening: bool = False


def _channels(rgb: np.ndarray, space: str) -> list[np.ndarray]:
    if space == "lab":
        img = cv2.cvtColor(rgb, cv2.COLOR_RGB2LAB)
    elif space == "luv":
        img = cv2.cvtColor(rgb, cv2.COLOR_RGB2LUV)
    else:
        img = rgb
    out = []
    for c in range(3):
        ch = img[:, :, c].astype(np.float32)
        lo, hi = float(ch.min()), float(ch.max())
        if hi - lo < 1e-6:
            continue    # a flat channel holds no Boolean maps
        ch = ((ch - lo) * (255.0 / (hi - lo))).astype(np.uint8)
        out.append(cv2.medianBlur(ch, 3))
    return out


def _reconstruct_hybrid(seed: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Grayscale reconstruction by dilation (8-connected) with Vincent's hybrid algorithm (a raster
    scan, an anti-raster scan, then a FIFO propagation): O(pixels) instead of one dilation per pixel of
    geodesic distance (``bms_kernels.hybrid``, compiled). If its queue ever overflowed, the iterative reconstruction
    finishes from where it got (any marker between seed and result converges to the same result)."""
    mask = np.ascontiguousarray(mask, dtype=np.uint8)
    j, complete = _hybrid(np.minimum(seed, mask).astype(np.uint8), mask)
    return j if complete else _reconstruct(j, mask, dilate=True)


def _normalised_sum_numpy(flat: np.ndarray) -> np.ndarray:
    values = flat.astype(np.float32)
    counts = np.ones(values.shape[0], np.float32) @ values
    weights = np.where(counts > 0, 1.0 / np.sqrt(np.maximum(counts, 1.0)), 0.0).astype(np.float32)
    return values @ weights


def _compiled_kernels() -> tuple[str, Optional[Callable], Callable, Optional[Callable]]:
    """The kernels compiled ahead of time (no numba in this process), else numba's JIT, else numpy."""
    from dec_common import aot
    module = aot.load(KERNELS)
    if module is not None:
        return "ahead of time", module.hybrid, module.normalised_sum, module.range_maps
    try:
        from numba import njit
    except ImportError:            # the slower, equally exact numpy paths below are used instead
        return "numpy", None, _normalised_sum_numpy, None
    return ("numba JIT", njit(cache=True, nogil=True)(hybrid), njit(cache=True, nogil=True, fastmath=True)(
        normalised_sum), njit(cache=True, nogil=True)(range_maps))


#: how the kernels were compiled: "ahead of time" (dec_common.aot), "numba JIT" or "numpy" (none)
KERNEL_SOURCE, _hybrid, _normalised_sum, _range_maps = _compiled_kernels()
HAVE_COMPILED = _hybrid is not None


def _border_levels(ch: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For every pixel, the best threshold at which it is still connected to the border (8-connected):
    ``above[p]``: the largest t such that a path of pixels > t joins p to the border is ... the bottleneck
    (max over border paths of the path minimum); ``below[p]``: the min over paths of the path maximum.
    Pixel p is surrounded in {ch > t} iff ch[p] > t >= above[p], and in {ch <= t} iff ch[p] <= t < below[p].
    This is the reference's flood fill from the border, done once for all thresholds by grayscale
    reconstruction."""
    seed = np.zeros_like(ch)
    seed[0], seed[-1], seed[:, 0], seed[:, -1] = ch[0], ch[-1], ch[:, 0], ch[:, -1]
    if HAVE_COMPILED:
        above = _reconstruct_hybrid(seed, ch)
        inverse = 255 - ch                      # reconstruction by erosion = dilation of the complement
        seed = np.zeros_like(inverse)
        seed[0], seed[-1], seed[:, 0], seed[:, -1] = inverse[0], inverse[-1], inverse[:, 0], inverse[:, -1]
        below = 255 - _reconstruct_hybrid(seed, inverse)
        return above, below
    above = _reconstruct(seed, ch, dilate=True)
    seed = np.full_like(ch, 255)
    seed[0], seed[-1], seed[:, 0], seed[:, -1] = ch[0], ch[-1], ch[:, 0], ch[:, -1]
    below = _reconstruct(seed, ch, dilate=False)
    return above, below


_CROSS8 = np.ones((3, 3), np.uint8)


def _reconstruct(seed: np.ndarray, mask: np.ndarray, dilate: bool, check_every: int = 8) -> np.ndarray:
    """Grayscale geodesic reconstruction (8-connected) by repeated dilation (erosion) clipped by the mask:
    OpenCV's 3x3 morphology is a few microseconds at 160x120, so iterating to convergence is cheap."""
    current = seed.copy()
    for _i in range(10_000):
        for _ in range(check_every):
            if dilate:
                current = np.minimum(cv2.dilate(current, _CROSS8), mask)
            else:
                current = np.maximum(cv2.erode(current, _CROSS8), mask)
        step = np.minimum(cv2.dilate(current, _CROSS8), mask) if dilate else \
            np.maximum(cv2.erode(current, _CROSS8), mask)
        if np.array_equal(step, current):
            return current
        current = step
    return current


@lru_cache(maxsize=64)
def _range_table(n: int) -> np.ndarray:
    """Row i * (n + 1) + j holds the n Boolean-map bits of a pixel surrounded for thresholds k in [i, j),
    as one n-byte item (so a pixel's maps are gathered in one copy)."""
    k, i = np.arange(n), np.arange(n + 1)
    bits = (k[None, None, :] >= i[:, None, None]) & (k[None, None, :] < i[None, :, None])
    return np.ascontiguousarray(bits.astype(np.uint8).reshape(-1, n)).view(np.dtype((np.void, n))).ravel()


def _boolean_maps(ch: np.ndarray, above: np.ndarray, below: np.ndarray, t0: int, step: int, n: int) -> np.ndarray:
    """The 2n surrounded maps (H x W x 2n uint8 0/1) of thresholds t_k = t0 + step * k: pixel p is
    surrounded in B_k = {ch > t_k} iff above[p] <= t_k < ch[p], i.e. k in [k(above), k(ch)) with
    k(x) = ceil((x - t0) / step), and in not-B_k iff ch[p] <= t_k < below[p], k in [k(ch), k(below))."""
    k_ch, k_above, k_below = (np.clip(np.ceil((x.astype(np.float32) - t0) / step), 0, n).astype(np.intp).ravel()
                              for x in (ch, above, below))
    if HAVE_COMPILED:
        return _range_maps(k_above, k_ch, k_below, n).reshape(ch.shape + (2 * n,))
    table = _range_table(n)
    out = np.empty((ch.size, 2), table.dtype)
    out[:, 0] = table[k_above * (n + 1) + k_ch]
    out[:, 1] = table[k_ch * (n + 1) + k_below]
    return out.view(np.uint8).reshape(ch.shape + (2 * n,))


def saliency_map(rgb: np.ndarray, settings: Optional[BmsSettings] = None) -> np.ndarray:
    """Saliency of an RGB uint8 image, float32 in 0..1, same size as the input."""
    s = settings or BmsSettings()
    h, w = rgb.shape[:2]
    total = np.zeros((h, w), np.float32)
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * s.dilation + 1, 2 * s.dilation + 1)) \
        if s.dilation > 0 else None
    for ch in _channels(rgb, s.colour_space):
        above, below = _border_levels(ch)
        t0, t1 = int(ch.min()), int(ch.max())
        n = len(range(t0, t1, s.step))
        if not n:
            continue
        maps = _boolean_maps(ch, above, below, t0, s.step, n)
        for start in range(0, maps.shape[2], 256):     # OpenCV handles up to 512 channels at once
            chunk = np.ascontiguousarray(maps[:, :, start:start + 256])
            if kernel is not None:
                chunk = cv2.dilate(chunk, kernel)
                if chunk.ndim == 2:
                    chunk = chunk[..., None]
            # binary maps: the L2 norm is the square root of the count
            total += _normalised_sum(np.ascontiguousarray(chunk.reshape(-1, chunk.shape[2]))).reshape(h, w)
    if total.max() <= 0:
        return total
    total /= total.max()
    if s.post_dilation > 0:
        total = cv2.dilate(total, cv2.getStructuringElement(cv2.MORPH_ELLIPSE,
                                                            (2 * s.post_dilation + 1, 2 * s.post_dilation + 1)))
    if s.blur_sigma > 0:
        total = cv2.GaussianBlur(total, (0, 0), s.blur_sigma)
    peak = total.max()
    return total / peak if peak > 0 else total


def depth_weights(depth_m: np.ndarray, near: float, far: float, minimum: float) -> np.ndarray:
    """1 inside [near, far] metres, ``minimum`` outside or where depth is unknown (0 or NaN)."""
    valid = np.isfinite(depth_m) & (depth_m > 0)
    inside = valid & (depth_m >= near) & (depth_m <= far)
    return np.where(inside, 1.0, minimum).astype(np.float32)


def find_peaks(sal: np.ndarray, num_peaks: int, min_score: float, min_distance_px: float,
               scale: float = 1.0) -> list[tuple[float, float, float]]:
    """Up to ``num_peaks`` (x, y, score) maxima above ``min_score``, at least ``min_distance_px`` apart in
    the full image (``scale`` = full-image pixels per map pixel)."""
    work = sal.copy()
    radius = max(1, int(round(min_distance_px / scale)))
    peaks = []
    for _ in range(num_peaks):
        idx = int(np.argmax(work))
        y, x = divmod(idx, work.shape[1])
        score = float(work[y, x])
        if score < min_score:
            break
        peaks.append(((x + 0.5) * scale - 0.5, (y + 0.5) * scale - 0.5, score))
        cv2.circle(work, (x, y), radius, 0.0, -1)
    return peaks
