"""Image message payloads to arrays and the debug drawings (numpy + OpenCV, no rclpy)."""
from __future__ import annotations

import math
from typing import Sequence

import cv2
import numpy as np

COMPRESSED_DEPTH_HEADER = 12   # image_transport compressedDepth: int32 format + 2 float32 before the PNG


def image_to_rgb(encoding: str, height: int, width: int, step: int, data) -> np.ndarray:
    """RGB uint8 array of a raw image (rgb8, bgr8, mono8); ValueError naming other encodings."""
    buf = np.frombuffer(bytes(data), np.uint8)
    if encoding in ("rgb8", "bgr8"):
        if buf.size < height * step or step < width * 3:
            raise ValueError(f"image data of {buf.size} bytes does not fit {width}x{height} step {step}")
        img = buf[:height * step].reshape(height, step)[:, :width * 3].reshape(height, width, 3)
        return img if encoding == "rgb8" else np.ascontiguousarray(img[:, :, ::-1])
    if encoding == "mono8":
        img = buf[:height * step].reshape(height, step)[:, :width]
        return np.repeat(img[:, :, None], 3, axis=2)
    raise ValueError(f"unsupported image encoding '{encoding}' (rgb8, bgr8, mono8)")


def compressed_to_rgb(data) -> np.ndarray:
    """RGB array of a JPEG or PNG CompressedImage payload."""
    bgr = cv2.imdecode(np.frombuffer(bytes(data), np.uint8), cv2.IMREAD_COLOR)
    if bgr is None:
        raise ValueError("compressed image could not be decoded")
    return np.ascontiguousarray(bgr[:, :, ::-1])


def depth_to_m(encoding: str, height: int, width: int, step: int, data) -> np.ndarray:
    """Depth in metres (float32) of a 16UC1 (mm) or 32FC1 (m) image."""
    if encoding in ("16UC1", "mono16"):
        row = np.frombuffer(bytes(data), "<u2")[: height * step // 2].reshape(height, step // 2)
        return row[:, :width].astype(np.float32) / 1000.0
    if encoding == "32FC1":
        row = np.frombuffer(bytes(data), "<f4")[: height * step // 4].reshape(height, step // 4)
        return np.ascontiguousarray(row[:, :width])
    raise ValueError(f"unsupported depth encoding '{encoding}' (16UC1 mm, 32FC1 m)")


def compressed_depth_to_m(fmt: str, data) -> np.ndarray:
    """Depth in metres of an image_transport compressedDepth payload (16UC1 PNG after a 12-byte header)."""
    raw = bytes(data)
    if "16UC1" not in fmt and "mono16" not in fmt:
        raise ValueError(f"unsupported compressedDepth format '{fmt}' (16UC1 PNG)")
    png = raw[COMPRESSED_DEPTH_HEADER:] if raw[:8] != b"\x89PNG\r\n\x1a\n" else raw
    mm = cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_UNCHANGED)
    if mm is None or mm.dtype != np.uint16:
        raise ValueError("compressedDepth payload is not a 16-bit PNG")
    return mm.astype(np.float32) / 1000.0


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
