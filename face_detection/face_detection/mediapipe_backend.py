"""mediapipe 0.10.21: the full-range face detector on the whole image, then FaceMesh's landmark model with
refined irises on each face's rectangle (the graph crops, levels and upscales the face to the model's
192x192 input; FaceMesh's own detector is short-range and is not used: distant visitors are found by the
full-range one).

mediapipe is installed without its declared dependencies into ``<venv>/share/pepper-tour/no-deps`` (see
requirements/no-deps.txt); ``import_mediapipe`` puts that folder on sys.path. With protobuf 7
``FieldDescriptor.label`` is gone, which ``mp.solutions.FaceMesh`` needs for its calculator options; the
landmark graph built here has none to set.
"""
from __future__ import annotations

import importlib
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

import cv2
import numpy as np

NO_DEPS_DIR = Path(sys.prefix) / "share" / "pepper-tour" / "no-deps"


def import_mediapipe():
    """The mediapipe module, from site-packages or the workspace's no-deps folder; ImportError says how to
    install it."""
    try:
        return importlib.import_module("mediapipe")
    except ImportError:
        pass
    if NO_DEPS_DIR.is_dir() and str(NO_DEPS_DIR) not in sys.path:
        sys.path.append(str(NO_DEPS_DIR))
    try:
        return importlib.import_module("mediapipe")
    except ImportError as exc:
        raise ImportError(f"mediapipe 0.10.21 is not installed (expected in {NO_DEPS_DIR}; run tools/setup.sh, "
                          f"which installs requirements/no-deps.txt): {exc}") from exc


@dataclass
class FaceBox:
    """One detected face: box x1 y1 x2 y2 in image pixels and the detector's score."""
    box: np.ndarray
    score: float
    keypoints: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    #: FaceMesh landmarks once computed for this frame (pixels), and whether only an image tile found it
    points: Optional[np.ndarray] = None
    tile_only: bool = False

    @property
    def width(self) -> float:
        return float(self.box[2] - self.box[0])

    @property
    def height(self) -> float:
        return float(self.box[3] - self.box[1])

    @property
    def centre(self) -> tuple[float, float]:
        return float(self.box[0] + self.box[2]) / 2, float(self.box[1] + self.box[3]) / 2


#: FaceMesh's landmark model input side; a face crop larger than it is scaled down to it first
LANDMARK_SIZE = 192
#: the landmark crop's side over the (turned) face rectangle's
CROP_MARGIN = 1.1


def square_crop(rgb: np.ndarray, box: np.ndarray, scale: float, size: int) -> tuple[np.ndarray, float, float, float]:
    """A ``size`` x ``size`` crop of the square ``scale`` times the box's larger side around its centre
    (outside the image padded black): (crop, x0, y0, pixels of the image per crop pixel)."""
    x1, y1, x2, y2 = [float(v) for v in box]
    side = max(x2 - x1, y2 - y1) * scale
    cx, cy = (x1 + x2) / 2, (y1 + y2) / 2
    x0, y0 = cx - side / 2, cy - side / 2
    k = side / size
    m = np.array([[1 / k, 0, -x0 / k], [0, 1 / k, -y0 / k]], dtype=np.float64)
    crop = cv2.warpAffine(rgb, m, (size, size), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT)
    return crop, x0, y0, k


#: FaceMesh's landmark model (with the attention mesh: refined irises) on a given face rectangle
LANDMARK_GRAPH = """
input_stream: "image"
input_stream: "roi"
input_side_packet: "with_attention"
output_stream: "face_landmarks"
node {
  calculator: "FaceLandmarkCpu"
  input_stream: "IMAGE:image"
  input_stream: "ROI:roi"
  input_side_packet: "WITH_ATTENTION:with_attention"
  output_stream: "LANDMARKS:face_landmarks"
}
"""


def face_rect(box: np.ndarray, keypoints: np.ndarray, width: int, height: int, scale: float) -> dict:
    """FaceMesh's region of interest for a detected face, as mediapipe's face_landmark_front graph makes it:
    a square ``scale`` times the box's larger side around its centre, turned so that the eyes (detector
    keypoints 0 and 1) are level; normalised to the image."""
    x1, y1, x2, y2 = [float(v) for v in box]
    rotation = 0.0
    if len(keypoints) >= 2:
        (ax, ay), (bx, by) = keypoints[0], keypoints[1]
        rotation = -math.atan2(-(by - ay), bx - ax)
    side = max(x2 - x1, y2 - y1) * scale
    return dict(x_center=(x1 + x2) / 2 / width, y_center=(y1 + y2) / 2 / height, width=side / width,
                height=side / height, rotation=rotation)


class MediaPipeFaces:
    """Face boxes and FaceMesh landmarks with mediapipe (one instance per thread)."""

    def __init__(self, min_confidence: float = 0.5, crop_scale: float = 1.5):
        mp = import_mediapipe()
        from google.protobuf import text_format
        from mediapipe.framework import calculator_pb2
        from mediapipe.framework.formats import rect_pb2
        from mediapipe.python.solution_base import SolutionBase

        self.min_confidence = float(min_confidence)
        self.crop_scale = float(crop_scale)
        self._rect = rect_pb2.NormalizedRect
        # the detector's own threshold goes in through graph options, which protobuf 7 still handles
        self._detector = mp.solutions.face_detection.FaceDetection(model_selection=1,
                                                                   min_detection_confidence=self.min_confidence)
        # FaceMesh's landmark subgraph on the detector's rectangle: the graph crops, turns and scales the
        # face to the model's input itself, and FaceMesh's short-range detector is not run again
        config = text_format.Parse(LANDMARK_GRAPH, calculator_pb2.CalculatorGraphConfig())
        self._mesh = SolutionBase(graph_config=config, side_inputs={"with_attention": True},
                                  outputs=["face_landmarks"])

    def detect(self, rgb: np.ndarray) -> list[FaceBox]:
        """Faces in an RGB uint8 image, boxes clipped to the image."""
        h, w = rgb.shape[:2]
        result = self._detector.process(np.ascontiguousarray(rgb))
        out = []
        for det in result.detections or []:
            score = float(det.score[0]) if det.score else 0.0
            if score < self.min_confidence:
                continue
            rb = det.location_data.relative_bounding_box
            box = np.array([rb.xmin * w, rb.ymin * h, (rb.xmin + rb.width) * w, (rb.ymin + rb.height) * h])
            box = np.clip(box, 0, [w, h, w, h])
            if box[2] - box[0] < 2 or box[3] - box[1] < 2:
                continue
            kps = np.array([[k.x * w, k.y * h] for k in det.location_data.relative_keypoints]).reshape(-1, 2)
            out.append(FaceBox(box, score, kps))
        return out

    def landmarks(self, rgb: np.ndarray, face: FaceBox) -> Optional[np.ndarray]:
        """478 FaceMesh landmarks (x, y, z in image pixels; z in the x scale) of a detected face, or None
        when the landmark model does not see a face there. The graph gets a square crop around the face's
        rectangle (scaled down to the model's input when larger), not the whole frame."""
        h, w = rgb.shape[:2]
        rect = face_rect(face.box, face.keypoints, w, h, self.crop_scale)
        side = rect["width"] * w
        turn = abs(math.sin(rect["rotation"])) + abs(math.cos(rect["rotation"]))
        crop_side = side * turn * CROP_MARGIN        # holds the turned rectangle
        k = min(1.0, LANDMARK_SIZE * turn * CROP_MARGIN / crop_side)
        n = max(8, int(math.ceil(crop_side * k)))
        x0, y0 = rect["x_center"] * w - n / k / 2, rect["y_center"] * h - n / k / 2
        m = np.array([[k, 0.0, -x0 * k], [0.0, k, -y0 * k]])
        crop = cv2.warpAffine(rgb, m, (n, n), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT)
        roi = self._rect(x_center=0.5, y_center=0.5, width=side * k / n, height=side * k / n,
                         rotation=rect["rotation"])
        result = self._mesh.process(input_data={"image": crop, "roi": roi})
        found = result.face_landmarks
        if found is None or not found.landmark:
            return None
        pts = np.array([(p.x, p.y, p.z) for p in found.landmark], dtype=np.float64) * (n / k)
        pts[:, 0] += x0
        pts[:, 1] += y0
        return pts

    def follow(self, rgb: np.ndarray, face: FaceBox) -> Optional[FaceBox]:
        """The face of the previous frame ``face`` found again in ``rgb`` by its landmarks alone (no
        detector run): the box moves and scales with the landmarks (by the previous frame's landmarks when
        it has them), the eye keypoints come from the landmarks; None when FaceMesh loses the face."""
        pts = self.landmarks(rgb, face)
        if pts is None:
            return None
        centre, spread = pts[:, :2].mean(axis=0), pts[:, :2].std(axis=0).mean()
        box = face.box.astype(np.float64)
        if face.points is not None:
            old_centre, old_spread = face.points[:, :2].mean(axis=0), face.points[:, :2].std(axis=0).mean()
            scale = spread / max(old_spread, 1e-6)
            mid = (box[:2] + box[2:]) / 2
            half = (box[2:] - box[:2]) / 2 * scale
            mid = mid + centre - old_centre
            box = np.concatenate([mid - half, mid + half])
        h, w = rgb.shape[:2]
        box = np.clip(box, 0, [w, h, w, h])
        if box[2] - box[0] < 2 or box[3] - box[1] < 2:
            return None
        eyes = np.array([pts[[33, 133], :2].mean(axis=0), pts[[362, 263], :2].mean(axis=0)])
        return FaceBox(box, face.score, eyes, points=pts, tile_only=face.tile_only)

    def close(self) -> None:
        for graph in (self._detector, self._mesh):
            try:
                graph.close()
            except Exception:   # already closed
                pass
