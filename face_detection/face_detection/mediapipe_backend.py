"""mediapipe 0.10.21: the full-range face detector on the whole image, then FaceMesh with refined irises
on an upscaled square crop of each face (its own detector is short-range: distant visitors are found by
the full-range one and enlarged for it).

mediapipe is installed without its declared dependencies into ``<venv>/share/pepper-tour/no-deps`` (see
requirements/no-deps.txt); ``import_mediapipe`` puts that folder on sys.path. With protobuf 7
``FieldDescriptor.label`` is gone, which ``mp.solutions.FaceMesh`` needs for its calculator options: the
FaceMesh graph is therefore built here from its graph file with the graph's default thresholds, and the
detection threshold is applied to the full-range detector's output instead.
"""
from __future__ import annotations

import importlib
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

    @property
    def width(self) -> float:
        return float(self.box[2] - self.box[0])

    @property
    def height(self) -> float:
        return float(self.box[3] - self.box[1])

    @property
    def centre(self) -> tuple[float, float]:
        return float(self.box[0] + self.box[2]) / 2, float(self.box[1] + self.box[3]) / 2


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


class MediaPipeFaces:
    """Face boxes and FaceMesh landmarks with mediapipe (one instance per thread)."""

    def __init__(self, min_confidence: float = 0.5, crop_scale: float = 1.6, crop_size: int = 256):
        mp = import_mediapipe()
        from mediapipe.python.solution_base import SolutionBase
        from mediapipe.python.solutions import face_mesh

        self.min_confidence = float(min_confidence)
        self.crop_scale = float(crop_scale)
        self.crop_size = int(crop_size)
        # the detector's own threshold goes in through graph options, which protobuf 7 still handles
        self._detector = mp.solutions.face_detection.FaceDetection(model_selection=1,
                                                                   min_detection_confidence=self.min_confidence)
        self._mesh = SolutionBase(binary_graph_path=face_mesh._BINARYPB_FILE_PATH,
                                  side_inputs={"num_faces": 1, "with_attention": True,
                                               "use_prev_landmarks": False},
                                  outputs=["multi_face_landmarks"])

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
            kps = np.array([[k.x * w, k.y * h] for k in det.location_data.relative_keypoints])
            out.append(FaceBox(box, score, kps))
        return out

    def landmarks(self, rgb: np.ndarray, box: np.ndarray) -> Optional[np.ndarray]:
        """478 FaceMesh landmarks (x, y, z in image pixels; z in the x scale) of the face in ``box``, or
        None when FaceMesh finds no face in the crop."""
        crop, x0, y0, k = square_crop(rgb, box, self.crop_scale, self.crop_size)
        result = self._mesh.process(input_data={"image": crop})
        faces = result.multi_face_landmarks
        if not faces:
            return None
        pts = np.array([(p.x, p.y, p.z) for p in faces[0].landmark], dtype=np.float64) * self.crop_size
        pts[:, 0] = pts[:, 0] * k + x0
        pts[:, 1] = pts[:, 1] * k + y0
        pts[:, 2] *= k
        return pts

    def close(self) -> None:
        for graph in (self._detector, self._mesh):
            try:
                graph.close()
            except Exception:   # already closed
                pass
