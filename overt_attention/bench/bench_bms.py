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
    saliency_map(img)
    t0 = time.perf_counter()
    for _ in range(repeats):
        saliency_map(img)
    return (time.perf_counter() - t0) / repeats * 1000.0


def main():
    photo = data.coffee()
    small = timed(cv2.resize(photo, (160, 120), interpolation=cv2.INTER_AREA), 20)
    large = timed(cv2.resize(photo, (640, 480), interpolation=cv2.INTER_AREA), 3)
    print(json.dumps([
        {"name": "BMS 160x120 per frame, one core", "value": small, "unit": "ms", "target": "< 10",
         "ok": bool(small < 10)},
        {"name": "BMS 640x480 per frame, one core", "value": large, "unit": "ms", "target": "-", "ok": True},
    ]))


if __name__ == "__main__":
    main()
