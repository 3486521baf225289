"""The debug drawings of faces on the colour and depth images (numpy + OpenCV, no rclpy)."""
from __future__ import annotations

import math
from typing import Sequence

import cv2
import numpy as np


def draw_faces(rgb: np.ndarray, faces: Sequence) -> np.ndarray:
    """BGR debug image: box (green with mutual gaze, orange without), id, yaw/pitch and head axes."""
    img = np.ascontiguousarray(rgb[:, :, ::-1]).copy()
    for f in faces:
        x1, y1, x2, y2 = [int(round(v)) for v in f.box]
        color = (0, 220, 0) if f.mutual_gaze else (0, 160, 255)
        cv2.rectangle(img, (x1, y1), (x2, y2), color, 2)
        label = f"{f.label_id} {'gaze' if f.mutual_gaze else 'no gaze'}"
        if f.pose is not None:
            label += f" y{math.degrees(f.pose.yaw):+.0f} p{math.degrees(f.pose.pitch):+.0f}"
            cx, cy = (x1 + x2) // 2, (y1 + y2) // 2
            length = 0.6 * max(x2 - x1, 1)
            dx, dy = -math.sin(f.pose.yaw) * length, -math.sin(f.pose.pitch) * length
            cv2.arrowedLine(img, (cx, cy), (int(cx + dx), int(cy + dy)), (255, 0, 0), 2, tipLength=0.2)
        if math.isfinite(f.depth):
            label += f" {f.depth:.2f}m"
        cv2.putText(img, label, (x1, max(12, y1 - 4)), cv2.FONT_HERSHEY_SIMPLEX, 0.45, color, 1)
    return img


def draw_depth(depth_m: np.ndarray, faces: Sequence, image_shape: tuple[int, int], far: float = 6.0) -> np.ndarray:
    """BGR colour-mapped depth with the face boxes (scaled to the depth image)."""
    d = np.nan_to_num(np.asarray(depth_m, dtype=np.float32), nan=0.0)
    img = cv2.applyColorMap((np.clip(d / far, 0, 1) * 255).astype(np.uint8), cv2.COLORMAP_JET)
    sx, sy = d.shape[1] / image_shape[1], d.shape[0] / image_shape[0]
    for f in faces:
        x1, y1, x2, y2 = f.box
        cv2.rectangle(img, (int(x1 * sx), int(y1 * sy)), (int(x2 * sx), int(y2 * sy)), (255, 255, 255), 2)
        cv2.putText(img, f.label_id, (int(x1 * sx), max(12, int(y1 * sy) - 4)), cv2.FONT_HERSHEY_SIMPLEX, 0.45,
                    (255, 255, 255), 1)
    return img
