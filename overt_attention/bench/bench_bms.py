"""Benchmark: Boolean Map Saliency time per frame on one core at 160x120 and 640x480."""
import json
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import cv2  # noqa: E402
import numpy as np  # noqa: E402
from skimage import data  # noqa: E402

from overt_attention.bms import saliency_map  # noqa: E402

cv2.setNumThreads(1)


def timed(img, repeats):
    """Median milliseconds per frame (the median resists the host's scheduling stalls)."""
    saliency_map(img)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        saliency_map(img)
        times.append((time.perf_counter() - t0) * 1000.0)
    return float(np.median(times))


def main():
    photo = data.coffee()
    small = timed(cv2.resize(photo, (160, 120), interpolation=cv2.INTER_AREA), 60)
    large = timed(cv2.resize(photo, (640, 480), interpolation=cv2.INTER_AREA), 5)
    print(json.dumps([
        {"name": "BMS 160x120 per frame, one core", "value": small, "unit": "ms", "target": "< 10",
         "ok": bool(small < 10)},
        {"name": "BMS 640x480 per frame, one core", "value": large, "unit": "ms", "target": "-", "ok": True},
    ]))


if __name__ == "__main__":
    main()
