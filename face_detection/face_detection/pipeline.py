"""One camera frame to tracked faces with head pose, gaze and depth (no rclpy).

``FacePipeline.process(rgb, depth_m, persons)``: detect faces, estimate each head pose, decide mutual
gaze, give each face its id (its person's, or a face track's) and its depth.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Optional, Sequence

import numpy as np

from dec_common.tracking import TrackerSettings, iou_matrix

from .headpose import GAZE_MODES, PITCH_BIAS_DEG, HeadPose, head_pose_from_landmarks, mutual_gaze
from .matching import FaceTracker, PersonBox, person_face_ids

ALGORITHMS = ("mediapipe", "sixdrep")


@dataclass
class PipelineSettings:
    """The node's algorithm parameters (see the node's PARAMETERS for their meaning)."""
    algorithm: str = "mediapipe"
    min_confidence: float = 0.5
    headpose_angle: float = 10.0
    gaze_mode: str = "pose_and_iris"
    iris_tolerance: float = 0.1
    tile_every: int = 6
    detect_every: int = 3
    pitch_bias_deg: float = PITCH_BIAS_DEG
    crop_scale: float = 1.5
    require_person_detection: bool = True
    prioritize_face_depth: bool = True
    depth_min_m: float = 0.2
    depth_max_m: float = 10.0
    sixdrep_model: str = ""
    face_detector_model: str = ""
    onnx_threads: int = 1
    tracker: TrackerSettings = field(default_factory=TrackerSettings)

    def __post_init__(self) -> None:
        if self.algorithm not in ALGORITHMS:
            raise ValueError(f"algorithm must be one of {', '.join(ALGORITHMS)}, not '{self.algorithm}'")
        if self.gaze_mode not in GAZE_MODES:
            raise ValueError(f"gaze_mode must be one of {', '.join(GAZE_MODES)}, not '{self.gaze_mode}'")
        if self.algorithm == "sixdrep" and not (self.sixdrep_model and self.face_detector_model):
            raise ValueError("algorithm 'sixdrep' needs sixdrep_model and face_detector_model (ONNX files "
                             "of the deployment; none ship with the workspace)")


@dataclass
class FaceResult:
    """One face of a frame."""
    label_id: str
    box: np.ndarray
    confidence: float
    pose: Optional[HeadPose]
    mutual_gaze: bool
    depth: float
    landmarks: Optional[np.ndarray] = None

    @property
    def centre(self) -> tuple[float, float]:
        return float(self.box[0] + self.box[2]) / 2, float(self.box[1] + self.box[3]) / 2


#: the upper tiles (``tile_every``): (x0, x1, y1) as fractions of the image width and height
TILES = ((0.0, 0.625, 0.625), (0.375, 1.0, 0.625))
#: detections of the full image and the tiles overlapping more than this are one face
MERGE_IOU = 0.3
#: between tile passes a tile-only face is searched in a crop this many times its size, and kept when the
#: face found there overlaps its last box by more than FOLLOW_IOU
FOLLOW_CROP = 4.0
FOLLOW_IOU = 0.2


def detect_tiled(detector, rgb: np.ndarray, tiled: bool) -> list:
    """Faces of the whole image and, when ``tiled``, of two overlapping upper tiles (left and right, the
    upper 5/8 of the image): the detector sees each tile larger, which finds faces of distant visitors
    that the whole image shows too small for it. Overlapping detections are merged (highest score wins);
    faces no whole-image detection overlaps are marked ``tile_only``."""
    faces = list(detector.detect(rgb))
    if not tiled:
        return faces
    whole = np.array([f.box for f in faces]).reshape(-1, 4)
    h, w = rgb.shape[:2]
    for fx0, fx1, fy1 in TILES:
        x0, x1, y1 = int(fx0 * w), int(fx1 * w), int(fy1 * h)
        for f in detector.detect(np.ascontiguousarray(rgb[:y1, x0:x1])):
            f.box = f.box + np.array([x0, 0, x0, 0], dtype=np.float64)
            if len(f.keypoints):
                f.keypoints = f.keypoints + np.array([x0, 0])
            faces.append(f)
    faces.sort(key=lambda f: -f.score)
    kept: list = []
    for f in faces:
        if not kept or iou_matrix(f.box[None], np.array([k.box for k in kept])).max() <= MERGE_IOU:
            f.tile_only = not len(whole) or iou_matrix(f.box[None], whole).max() <= MERGE_IOU
            kept.append(f)
    return kept




def region_depth(depth_m: Optional[np.ndarray], box: np.ndarray, image_shape: tuple[int, int],
                 near: float, far: float) -> float:
    """Median depth (m) of the inner half of a box (image pixels; the depth image may have another size),
    NaN without valid values in [near, far]."""
    if depth_m is None:
        return math.nan
    h, w = image_shape
    dh, dw = depth_m.shape[:2]
    sx, sy = dw / w, dh / h
    x1, y1, x2, y2 = [float(v) for v in box]
    cx, cy, hw, hh = (x1 + x2) / 2, (y1 + y2) / 2, (x2 - x1) / 4, (y2 - y1) / 4
    u0, u1 = int(max(0, (cx - hw) * sx)), int(min(dw, math.ceil((cx + hw) * sx)))
    v0, v1 = int(max(0, (cy - hh) * sy)), int(min(dh, math.ceil((cy + hh) * sy)))
    if u1 <= u0 or v1 <= v0:
        return math.nan
    region = np.asarray(depth_m[v0:v1, u0:u1], dtype=np.float64)
    valid = region[np.isfinite(region) & (region >= near) & (region <= far)]
    return float(np.median(valid)) if valid.size else math.nan


class FacePipeline:
    """Faces of one camera stream; not thread-safe (one frame at a time)."""

    def __init__(self, settings: PipelineSettings):
        self.s = settings
        self.tracker = FaceTracker(settings.tracker)
        self._frame = 0
        self._previous: list = []        # the previous frame's faces (followed between detector passes)
        self._mp = self._detector = self._sixdrep = None
        if settings.algorithm == "mediapipe":
            from .mediapipe_backend import MediaPipeFaces
            self._mp = MediaPipeFaces(settings.min_confidence, settings.crop_scale)
            self._detector = self._mp
        else:
            from .sixdrep_backend import OnnxFaceDetector, SixDRepHeadPose
            self._detector = OnnxFaceDetector(settings.face_detector_model, settings.min_confidence,
                                              threads=settings.onnx_threads)
            self._sixdrep = SixDRepHeadPose(settings.sixdrep_model, threads=settings.onnx_threads)

    def head_pose(self, rgb: np.ndarray, face) -> tuple[Optional[HeadPose], Optional[np.ndarray]]:
        """(pose, landmarks) of one detected face; pose None when FaceMesh sees no face there."""
        if self._sixdrep is not None:
            return self._sixdrep.pose(rgb, face.box), None
        points = face.points if face.points is not None else self._mp.landmarks(rgb, face)
        if points is None:
            return None, None
        face.points = points
        return head_pose_from_landmarks(points, self.s.pitch_bias_deg), points

    def gaze(self, pose: Optional[HeadPose]) -> bool:
        """The mutual-gaze decision for one face (False without a head pose)."""
        if pose is None:
            return False
        return mutual_gaze(pose, self.s.headpose_angle, self.s.gaze_mode, self.s.iris_tolerance)

    def process(self, rgb: np.ndarray, depth_m: Optional[np.ndarray] = None,
                persons: Optional[Sequence[PersonBox]] = None) -> list[FaceResult]:
        """Faces of one RGB frame. ``persons``: fresh person boxes, or None when person detection is not
        required; with ``require_person_detection`` and ``persons`` None or empty, no face is reported."""
        faces = self.find_faces(rgb)
        boxes = [f.box for f in faces]
        if self.s.require_person_detection:
            matched = person_face_ids(boxes, persons or [])
            ids = [m[0] if m else None for m in matched]
            owners = [persons[m[1]] if m else None for m in matched]
        else:
            ids = self.tracker.update(boxes, [f.score for f in faces])
            owners = [None] * len(faces)
        out = []
        for face, fid, owner in zip(faces, ids, owners):
            if fid is None:
                continue
            pose, points = self.head_pose(rgb, face)
            depth = self.face_depth(depth_m, face.box, rgb.shape[:2], owner)
            out.append(FaceResult(fid, face.box, face.score, pose, self.gaze(pose), depth, points))
        return out

    def find_faces(self, rgb: np.ndarray) -> list:
        """The frame's faces. The detector runs on the whole image every ``detect_every`` frames, on the
        two upper tiles too every ``tile_every`` frames; in between (mediapipe) each face of the previous
        frame is followed by its FaceMesh landmarks, which its head pose needs anyway, and dropped when
        FaceMesh loses it. On a detector pass without tiles a face only the tiles found is followed the same
        way (sixdrep: searched again by the detector in a crop around its last box)."""
        tile_every, detect_every = self.s.tile_every, max(1, self.s.detect_every)
        frame = self._frame
        self._frame += 1
        tile_pass = tile_every > 0 and frame % tile_every == 0
        if self._mp is not None and not tile_pass and frame % detect_every and self._previous:
            faces = self._dedupe([f for f in (self._mp.follow(rgb, p) for p in self._previous) if f is not None])
        elif tile_pass or tile_every == 0:
            faces = detect_tiled(self._detector, rgb, tile_pass)
        else:
            faces = list(self._detector.detect(rgb))
            whole = np.array([f.box for f in faces]).reshape(-1, 4)
            for f in self._previous:
                if not f.tile_only or (len(whole) and iou_matrix(f.box[None], whole).max() > MERGE_IOU):
                    continue                   # the whole image finds it now
                again = self._mp.follow(rgb, f) if self._mp is not None else self._detect_near(rgb, f.box)
                if again is not None:
                    faces.append(again)
        self._previous = faces
        return faces

    @staticmethod
    def _dedupe(faces: list) -> list:
        """Followed faces that converged on one face: the highest score is kept."""
        kept: list = []
        for f in sorted(faces, key=lambda f: -f.score):
            if not kept or iou_matrix(f.box[None], np.array([k.box for k in kept])).max() <= MERGE_IOU:
                kept.append(f)
        return kept

    def _detect_near(self, rgb: np.ndarray, box: np.ndarray):
        """The face overlapping ``box`` found in a square crop of FOLLOW_CROP times its size, or None."""
        h, w = rgb.shape[:2]
        cx, cy = (box[0] + box[2]) / 2, (box[1] + box[3]) / 2
        half = FOLLOW_CROP * max(box[2] - box[0], box[3] - box[1]) / 2
        x0, y0 = int(max(0, cx - half)), int(max(0, cy - half))
        x1, y1 = int(min(w, cx + half)), int(min(h, cy + half))
        if x1 - x0 < 8 or y1 - y0 < 8:
            return None
        best, best_iou = None, FOLLOW_IOU
        for f in self._detector.detect(np.ascontiguousarray(rgb[y0:y1, x0:x1])):
            f.box = f.box + np.array([x0, y0, x0, y0], dtype=np.float64)
            if len(f.keypoints):
                f.keypoints = f.keypoints + np.array([x0, y0])
            overlap = float(iou_matrix(f.box[None], box[None])[0, 0])
            if overlap > best_iou:
                best, best_iou = f, overlap
        if best is not None:
            best.tile_only = True
        return best

    def face_depth(self, depth_m: Optional[np.ndarray], box: np.ndarray, shape: tuple[int, int],
                   owner: Optional[PersonBox]) -> float:
        """The face region's median depth, or its person's depth (``prioritize_face_depth`` picks which
        comes first; the other is the fallback)."""
        own = region_depth(depth_m, box, shape, self.s.depth_min_m, self.s.depth_max_m)
        person = owner.depth if owner is not None else math.nan
        first, second = (own, person) if self.s.prioritize_face_depth else (person, own)
        return first if math.isfinite(first) else second

    def reset(self) -> None:
        """Forget the face tracks (ids keep counting)."""
        self.tracker.reset()
        self._previous = []
        self._frame = 0

    def close(self) -> None:
        if self._mp is not None:
            self._mp.close()
