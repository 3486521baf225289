"""Detection, tracking and depth of one frame, and the debug drawings (no rclpy)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Sequence

import cv2
import numpy as np

from dec_common.images import DepthImage
from dec_common.tracking import ByteTracker

from .imaging import CORE_FRACTION, back_project, box_depth


@dataclass
class TrackedPerson:
    """One confirmed track in one frame: the detection box that updated it, its depth and 3D position."""
    track_id: str
    class_name: str
    confidence: float
    box: np.ndarray                  # x1 y1 x2 y2, colour image pixels
    depth: float                     # metres, NaN when unknown
    position: tuple[float, float, float]   # camera optical frame, metres (NaNs when unknown)

    @property
    def centre(self) -> tuple[float, float]:
        return float(self.box[0] + self.box[2]) / 2, float(self.box[1] + self.box[3]) / 2


class PersonPipeline:
    """detector -> tracker -> box-core median depth -> back-projection with the camera intrinsics."""

    def __init__(self, detector, tracker: ByteTracker, core_fraction: float = CORE_FRACTION):
        self.detector = detector
        self.tracker = tracker
        self.core_fraction = core_fraction

    def process(self, rgb: np.ndarray, depth_m: Optional[np.ndarray | DepthImage] = None,
                intrinsics: Optional[tuple[float, float, float, float]] = None) -> list[TrackedPerson]:
        dets = self.detector.detect(rgb)
        tracks = self.tracker.update(dets.boxes, dets.scores, dets.class_ids)
        size = (rgb.shape[1], rgb.shape[0])
        out = []
        for t in tracks:
            box = dets.boxes[t.detection_index] if t.detection_index >= 0 else t.box
            score = float(dets.scores[t.detection_index]) if t.detection_index >= 0 else t.score
            z = box_depth(depth_m, box, size, self.core_fraction) if depth_m is not None else math.nan
            u, v = float(box[0] + box[2]) / 2, float(box[1] + box[3]) / 2
            out.append(TrackedPerson(t.track_id, self.detector.class_names[t.class_id], score,
                                     np.asarray(box, np.float32), z, back_project(u, v, z, intrinsics)))
        out.sort(key=lambda p: p.track_id)
        return out


def _colour_of(track_id: str) -> tuple[int, int, int]:
    h = sum(ord(c) * 37 for c in track_id) % 180
    hsv = np.uint8([[[h, 200, 255]]])
    return tuple(int(c) for c in cv2.cvtColor(hsv, cv2.COLOR_HSV2RGB)[0, 0])


def draw_persons(rgb: np.ndarray, persons: Sequence[TrackedPerson]) -> np.ndarray:
    """The colour image (RGB) with each track's box, id, confidence and depth."""
    img = np.ascontiguousarray(rgb).copy()
    for p in persons:
        x1, y1, x2, y2 = (int(round(v)) for v in p.box)
        colour = _colour_of(p.track_id)
        cv2.rectangle(img, (x1, y1), (x2, y2), colour, 2)
        depth = f" {p.depth:.2f}m" if math.isfinite(p.depth) else ""
        label = f"{p.track_id} {p.confidence:.2f}{depth}"
        (tw, th), _ = cv2.getTextSize(label, cv2.FONT_HERSHEY_SIMPLEX, 0.5, 1)
        cv2.rectangle(img, (x1, max(0, y1 - th - 6)), (x1 + tw + 4, max(th + 6, y1)), colour, -1)
        cv2.putText(img, label, (x1 + 2, max(th + 2, y1 - 4)), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 1)
    return img


def draw_depth(depth_m: np.ndarray, persons: Sequence[TrackedPerson], image_size: tuple[int, int],
               core_fraction: float = CORE_FRACTION, max_depth: float = 8.0) -> np.ndarray:
    """The depth image as colours (RGB, near = red) with each track's depth core drawn."""
    valid = np.isfinite(depth_m)
    scaled = np.zeros(depth_m.shape, np.uint8)
    scaled[valid] = (255 - np.clip(depth_m[valid] / max_depth, 0, 1) * 255).astype(np.uint8)
    img = cv2.applyColorMap(scaled, cv2.COLORMAP_JET)[:, :, ::-1].copy()
    img[~valid] = 0
    sx, sy = depth_m.shape[1] / image_size[0], depth_m.shape[0] / image_size[1]
    for p in persons:
        cx, cy = p.centre
        hw, hh = (p.box[2] - p.box[0]) * core_fraction / 2, (p.box[3] - p.box[1]) * core_fraction / 2
        cv2.rectangle(img, (int((cx - hw) * sx), int((cy - hh) * sy)), (int((cx + hw) * sx), int((cy + hh) * sy)),
                      (255, 255, 255), 1)
        if math.isfinite(p.depth):
            cv2.putText(img, f"{p.track_id} {p.depth:.2f}m", (int((cx - hw) * sx), max(12, int((cy - hh) * sy) - 4)),
                        cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 255), 1)
    return img
