"""The ``sixdrep`` algorithm: a deployment's face detector ONNX and SixDRepNet360 ONNX on onnxruntime.

No weights ship with the workspace (the ``sixdrepnet`` package downloads them); a deployment gives the two
file paths. The formats read here:

* face detector: one input, 1 x 3 x H x W float RGB in 0..1 (H, W from the model; a dynamic size takes
  ``detector_input_size``), the image letterboxed (scaled to fit, padded at the right and bottom with 0);
  outputs ``boxes`` (1 x N x 4, x1 y1 x2 y2 normalised to the network input) and ``scores`` (1 x N), the
  first two outputs by position when they are not named so;
* SixDRepNet360: input 1 x 3 x 224 x 224 float, RGB/255 normalised with the ImageNet mean and standard
  deviation, the face cropped square around its box (``crop_scale``); output 1 x 6 (the first two columns
  of the rotation, see headpose.rotation_from_6d) or 1 x 3 x 3 (the rotation itself).
"""
from __future__ import annotations

import math
from pathlib import Path

import cv2
import numpy as np

from .headpose import HeadPose, euler_from_rotation, head_pose_from_6d
from .mediapipe_backend import FaceBox, square_crop

IMAGENET_MEAN = np.array([0.485, 0.456, 0.406], dtype=np.float32)
IMAGENET_STD = np.array([0.229, 0.224, 0.225], dtype=np.float32)
SIXDREP_SIZE = 224


def make_session(path: str | Path, threads: int = 1):
    """An onnxruntime CPU session that does not spin (several models share two cores)."""
    import onnxruntime as ort
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"ONNX model not found: {path}")
    options = ort.SessionOptions()
    options.intra_op_num_threads = max(1, int(threads))
    options.inter_op_num_threads = 1
    options.add_session_config_entry("session.intra_op.allow_spinning", "0")
    options.add_session_config_entry("session.inter_op.allow_spinning", "0")
    try:
        return ort.InferenceSession(str(path), sess_options=options, providers=["CPUExecutionProvider"])
    except Exception as exc:
        raise ValueError(f"cannot load ONNX model {path}: {exc}") from exc


def sixdrep_input(rgb: np.ndarray, box: np.ndarray, crop_scale: float = 1.2) -> np.ndarray:
    """SixDRepNet's input tensor (1 x 3 x 224 x 224 float32) for the face in ``box``."""
    crop, _, _, _ = square_crop(rgb, box, crop_scale, SIXDREP_SIZE)
    x = (crop.astype(np.float32) / 255.0 - IMAGENET_MEAN) / IMAGENET_STD
    return np.ascontiguousarray(x.transpose(2, 0, 1)[None])


def letterbox(rgb: np.ndarray, width: int, height: int) -> tuple[np.ndarray, float]:
    """The detector's input (1 x 3 x height x width float RGB 0..1, padded right/bottom) and the scale
    from image pixels to network pixels."""
    h, w = rgb.shape[:2]
    s = min(width / w, height / h)
    nw, nh = max(1, int(round(w * s))), max(1, int(round(h * s)))
    canvas = np.zeros((height, width, 3), np.float32)
    canvas[:nh, :nw] = cv2.resize(rgb, (nw, nh), interpolation=cv2.INTER_LINEAR).astype(np.float32) / 255.0
    return np.ascontiguousarray(canvas.transpose(2, 0, 1)[None]), s


class OnnxFaceDetector:
    """Face boxes from a detector ONNX in the format above."""

    def __init__(self, path: str | Path, min_confidence: float = 0.5, input_size: tuple[int, int] = (640, 480),
                 threads: int = 1):
        self.session = make_session(path, threads)
        self.min_confidence = float(min_confidence)
        inp = self.session.get_inputs()[0]
        self.input_name = inp.name
        shape = list(inp.shape)
        if len(shape) != 4:
            raise ValueError(f"{path}: the detector input must be 1 x 3 x H x W, got {shape}")
        h, w = shape[2], shape[3]
        self.height = h if isinstance(h, int) and h > 0 else int(input_size[1])
        self.width = w if isinstance(w, int) and w > 0 else int(input_size[0])
        names = [o.name for o in self.session.get_outputs()]
        if len(names) < 2:
            raise ValueError(f"{path}: the detector needs two outputs (boxes, scores), got {names}")
        self.outputs = ["boxes", "scores"] if {"boxes", "scores"} <= set(names) else names[:2]

    def detect(self, rgb: np.ndarray) -> list[FaceBox]:
        h, w = rgb.shape[:2]
        x, s = letterbox(rgb, self.width, self.height)
        boxes, scores = self.session.run(self.outputs, {self.input_name: x})
        boxes = np.asarray(boxes, dtype=np.float64).reshape(-1, 4)
        scores = np.asarray(scores, dtype=np.float64).reshape(-1)
        if len(boxes) != len(scores):
            raise ValueError(f"face detector gave {len(boxes)} boxes and {len(scores)} scores")
        out = []
        for b, sc in zip(boxes, scores):
            if sc < self.min_confidence:
                continue
            px = b * np.array([self.width, self.height, self.width, self.height]) / s
            px = np.clip(px, 0, [w, h, w, h])
            if px[2] - px[0] >= 2 and px[3] - px[1] >= 2:
                out.append(FaceBox(px, float(sc)))
        return out


class SixDRepHeadPose:
    """Head pose from SixDRepNet360."""

    def __init__(self, path: str | Path, crop_scale: float = 1.2, threads: int = 1,
                 pitch_bias_deg: float = 0.0):
        self.session = make_session(path, threads)
        inp = self.session.get_inputs()[0]
        self.input_name = inp.name
        shape = list(inp.shape)
        if len(shape) != 4 or shape[1] not in (3, "3") or any(isinstance(d, int) and d != SIXDREP_SIZE
                                                               for d in shape[2:]):
            raise ValueError(f"{path}: SixDRepNet input must be 1 x 3 x 224 x 224, got {shape}")
        self.crop_scale = float(crop_scale)
        self.pitch_bias_deg = float(pitch_bias_deg)

    def pose(self, rgb: np.ndarray, box: np.ndarray) -> HeadPose:
        (out,) = self.session.run(None, {self.input_name: sixdrep_input(rgb, box, self.crop_scale)})[:1]
        out = np.asarray(out, dtype=np.float64)
        if out.size == 6:
            return head_pose_from_6d(out, self.pitch_bias_deg)
        if out.size == 9:
            pitch, yaw, roll = euler_from_rotation(out.reshape(3, 3))
            return HeadPose(yaw, pitch - math.radians(self.pitch_bias_deg), roll)
        raise ValueError(f"SixDRepNet output must have 6 or 9 numbers, got shape {out.shape}")

