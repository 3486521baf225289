"""Person detectors on onnxruntime (no rclpy): the shipped SSDLite-MobileNetV2 person model and a
deployment's YOLOv8 / YOLO11 ONNX export behind one interface.

``load_detector`` tells the two apart by the model's input: the SSD graph takes uint8 NHWC images
(``image_tensor``) and does its own box decoding and NMS; a YOLO export takes float NCHW RGB/255 at a fixed
size (letterboxed here) and gives (1, 4 + classes, anchors) rows of cx, cy, w, h and class scores, which
are filtered by confidence and target class and thinned by per-class NMS with its own IoU threshold.
"""
from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path
from typing import Optional, Sequence

import cv2
import numpy as np

SSD_INPUT_SIZE = 300
SSD_CLASSES = ("person",)
LETTERBOX_FILL = 114

COCO_CLASSES = (
    "person", "bicycle", "car", "motorcycle", "airplane", "bus", "train", "truck", "boat", "traffic light",
    "fire hydrant", "stop sign", "parking meter", "bench", "bird", "cat", "dog", "horse", "sheep", "cow",
    "elephant", "bear", "zebra", "giraffe", "backpack", "umbrella", "handbag", "tie", "suitcase", "frisbee",
    "skis", "snowboard", "sports ball", "kite", "baseball bat", "baseball glove", "skateboard", "surfboard",
    "tennis racket", "bottle", "wine glass", "cup", "fork", "knife", "spoon", "bowl", "banana", "apple",
    "sandwich", "orange", "broccoli", "carrot", "hot dog", "pizza", "donut", "cake", "chair", "couch",
    "potted plant", "bed", "dining table", "toilet", "tv", "laptop", "mouse", "remote", "keyboard",
    "cell phone", "microwave", "oven", "toaster", "sink", "refrigerator", "book", "clock", "vase", "scissors",
    "teddy bear", "hair drier", "toothbrush")


class DetectorError(ValueError):
    """A model that cannot be loaded or used with the requested settings."""


@dataclass
class Detections:
    """Boxes (N x 4, x1 y1 x2 y2 in image pixels), scores (N) and class ids (N) of one image."""
    boxes: np.ndarray
    scores: np.ndarray
    class_ids: np.ndarray

    @classmethod
    def empty(cls) -> "Detections":
        return cls(np.zeros((0, 4), np.float32), np.zeros(0, np.float32), np.zeros(0, np.int64))

    def __len__(self) -> int:
        return len(self.scores)

    def select(self, keep: np.ndarray) -> "Detections":
        return Detections(self.boxes[keep], self.scores[keep], self.class_ids[keep])


# ---------------------------------------------------------------------- geometry
def nms(boxes: np.ndarray, scores: np.ndarray, iou_threshold: float) -> np.ndarray:
    """Indices of the boxes kept by greedy non-maximum suppression, best score first."""
    boxes = np.asarray(boxes, dtype=np.float32).reshape(-1, 4)
    order = np.argsort(-np.asarray(scores), kind="stable")
    areas = (boxes[:, 2] - boxes[:, 0]).clip(0) * (boxes[:, 3] - boxes[:, 1]).clip(0)
    keep = []
    while order.size:
        i = order[0]
        keep.append(i)
        rest = order[1:]
        xx1 = np.maximum(boxes[i, 0], boxes[rest, 0])
        yy1 = np.maximum(boxes[i, 1], boxes[rest, 1])
        xx2 = np.minimum(boxes[i, 2], boxes[rest, 2])
        yy2 = np.minimum(boxes[i, 3], boxes[rest, 3])
        inter = (xx2 - xx1).clip(0) * (yy2 - yy1).clip(0)
        iou = inter / np.maximum(areas[i] + areas[rest] - inter, 1e-9)
        order = rest[iou <= iou_threshold]
    return np.array(keep, dtype=np.int64)


def batched_nms(boxes: np.ndarray, scores: np.ndarray, class_ids: np.ndarray, iou_threshold: float) -> np.ndarray:
    """Per-class NMS: boxes of different classes never suppress each other. Kept indices, best first."""
    keep = [idx[nms(boxes[idx], scores[idx], iou_threshold)] for c in np.unique(class_ids)
            for idx in [np.flatnonzero(class_ids == c)]]
    if not keep:
        return np.zeros(0, np.int64)
    keep = np.concatenate(keep)
    return keep[np.argsort(-scores[keep], kind="stable")]


@dataclass(frozen=True)
class Letterbox:
    """How an image was scaled and padded into a model input (to map boxes back)."""
    scale: float
    pad_x: float
    pad_y: float

    def to_image(self, boxes: np.ndarray, width: int, height: int) -> np.ndarray:
        out = boxes.astype(np.float32).copy()
        out[:, [0, 2]] = ((out[:, [0, 2]] - self.pad_x) / self.scale).clip(0, width)
        out[:, [1, 3]] = ((out[:, [1, 3]] - self.pad_y) / self.scale).clip(0, height)
        return out


def letterbox(rgb: np.ndarray, width: int, height: int) -> tuple[np.ndarray, Letterbox]:
    """Scale ``rgb`` to fit width x height keeping its aspect ratio, centred on grey padding."""
    h, w = rgb.shape[:2]
    scale = min(width / w, height / h)
    nw, nh = int(round(w * scale)), int(round(h * scale))
    pad_x, pad_y = (width - nw) // 2, (height - nh) // 2
    out = np.full((height, width, 3), LETTERBOX_FILL, np.uint8)
    out[pad_y:pad_y + nh, pad_x:pad_x + nw] = cv2.resize(rgb, (nw, nh), interpolation=cv2.INTER_LINEAR)
    return out, Letterbox(scale, float(pad_x), float(pad_y))


# ---------------------------------------------------------------------- sessions
def make_session(path: str | Path, threads: int = 1):
    """An onnxruntime CPU session that does not spin (several models share 2 cores): all graph
    optimisations (the int8 model's QDQ pairs fold into quantised convolutions), sequential execution."""
    import onnxruntime as ort
    path = Path(path)
    if not path.is_file():
        raise DetectorError(f"model file {path} does not exist")
    opts = ort.SessionOptions()
    opts.intra_op_num_threads = threads
    opts.inter_op_num_threads = 1
    opts.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
    opts.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL
    opts.add_session_config_entry("session.intra_op.allow_spinning", "0")
    opts.add_session_config_entry("session.inter_op.allow_spinning", "0")
    try:
        return ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])
    except Exception as exc:
        raise DetectorError(f"cannot load ONNX model {path}: {exc}") from None


class SsdLiteDetector:
    """The single-class SSDLite-MobileNetV2 person graph (TF Object Detection API, converted to ONNX):
    uint8 RGB 300x300 NHWC in; boxes normalised [ymin, xmin, ymax, xmax], scores and classes out."""

    kind = "ssdlite"

    def __init__(self, session, confidence_threshold: float, target_classes: Sequence[str] = ("person",)):
        self.session = session
        self.class_names = SSD_CLASSES
        unknown = [c for c in target_classes if c not in SSD_CLASSES]
        if unknown or not target_classes:
            raise DetectorError(f"target_classes {list(target_classes)}: the SSDLite person model knows only "
                                f"'person'; load a YOLO model through model_path for other classes")
        self.confidence_threshold = confidence_threshold
        self.input_name = session.get_inputs()[0].name
        self.outputs = [o.name for o in session.get_outputs()]

    def detect(self, rgb: np.ndarray) -> Detections:
        h, w = rgb.shape[:2]
        inp = cv2.resize(rgb, (SSD_INPUT_SIZE, SSD_INPUT_SIZE), interpolation=cv2.INTER_LINEAR)[None]
        out = dict(zip(self.outputs, self.session.run(None, {self.input_name: inp})))
        n = int(out["num_detections:0"][0])
        scores = out["detection_scores:0"][0, :n].astype(np.float32)
        keep = scores >= self.confidence_threshold
        yx = out["detection_boxes:0"][0, :n][keep]
        boxes = np.stack([yx[:, 1] * w, yx[:, 0] * h, yx[:, 3] * w, yx[:, 2] * h], axis=1).astype(np.float32)
        return Detections(boxes.clip(0, [w, h, w, h]), scores[keep], np.zeros(int(keep.sum()), np.int64))


class YoloDetector:
    """A YOLOv8 / YOLO11 detection export: input (1, 3, H, W) float RGB/255, output (1, 4 + C, N)."""

    kind = "yolo"

    def __init__(self, session, confidence_threshold: float, nms_iou_threshold: float,
                 target_classes: Sequence[str] = ("person",), class_names: Optional[Sequence[str]] = None):
        self.session = session
        inp = session.get_inputs()[0]
        self.input_name = inp.name
        shape = inp.shape
        if len(shape) != 4 or shape[1] != 3:
            raise DetectorError(f"YOLO input must be (1, 3, H, W), the model's is {shape}")
        self.height = shape[2] if isinstance(shape[2], int) else 640
        self.width = shape[3] if isinstance(shape[3], int) else 640
        out_shape = session.get_outputs()[0].shape
        n_classes = out_shape[1] - 4 if len(out_shape) == 3 and isinstance(out_shape[1], int) else None
        names = list(class_names) if class_names else _metadata_names(session)
        if not names:
            names = list(COCO_CLASSES) if n_classes in (None, 80) else [f"class_{i}" for i in range(n_classes)]
        if n_classes is not None and len(names) != n_classes:
            raise DetectorError(f"the model has {n_classes} classes but {len(names)} class names")
        self.class_names = tuple(names)
        unknown = [c for c in target_classes if c not in self.class_names]
        if unknown or not target_classes:
            raise DetectorError(f"target_classes {list(target_classes)}: unknown to this model "
                                f"{sorted(unknown)} (it has {len(self.class_names)} classes, "
                                f"e.g. {', '.join(self.class_names[:5])})")
        self.target_ids = np.array([self.class_names.index(c) for c in target_classes], np.int64)
        self.confidence_threshold = confidence_threshold
        self.nms_iou_threshold = nms_iou_threshold

    def detect(self, rgb: np.ndarray) -> Detections:
        h, w = rgb.shape[:2]
        img, lb = letterbox(rgb, self.width, self.height)
        blob = np.ascontiguousarray(img.transpose(2, 0, 1)[None], dtype=np.float32) / 255.0
        raw = self.session.run(None, {self.input_name: blob})[0]
        return self.decode(raw, lb, w, h)

    def decode(self, raw: np.ndarray, lb: Letterbox, width: int, height: int) -> Detections:
        """Rows (1, 4 + C, N) -> detections in image pixels: target classes, confidence, per-class NMS."""
        if raw.ndim != 3 or raw.shape[0] != 1 or raw.shape[1] != 4 + len(self.class_names):
            raise DetectorError(f"YOLO output must be (1, {4 + len(self.class_names)}, N), got {raw.shape}")
        rows = raw[0].T                                         # N x (4 + C)
        cls_scores = rows[:, 4:][:, self.target_ids]            # only the target classes compete
        best = cls_scores.argmax(axis=1)
        scores = cls_scores[np.arange(len(rows)), best]
        keep = scores >= self.confidence_threshold
        if not keep.any():
            return Detections.empty()
        cx, cy, bw, bh = rows[keep, :4].T
        boxes = lb.to_image(np.stack([cx - bw / 2, cy - bh / 2, cx + bw / 2, cy + bh / 2], axis=1), width, height)
        classes = self.target_ids[best[keep]]
        scores = scores[keep].astype(np.float32)
        order = batched_nms(boxes, scores, classes, self.nms_iou_threshold)
        return Detections(boxes[order], scores[order], classes[order])


def _metadata_names(session) -> list[str]:
    """Class names from an Ultralytics export's metadata ("{0: 'person', 1: ...}"), if present."""
    try:
        text = session.get_modelmeta().custom_metadata_map.get("names")
        names = ast.literal_eval(text) if text else None
    except (ValueError, SyntaxError):
        return []
    if isinstance(names, dict):
        return [str(names[k]) for k in sorted(names)]
    return [str(n) for n in names] if isinstance(names, (list, tuple)) else []


def load_detector(path: str | Path, confidence_threshold: float, nms_iou_threshold: float,
                  target_classes: Sequence[str] = ("person",), threads: int = 1):
    """The detector for an ONNX file: SSDLite (uint8 NHWC input) or YOLO (float NCHW input)."""
    session = make_session(path, threads)
    inp = session.get_inputs()[0]
    if inp.type == "tensor(uint8)" and len(inp.shape) == 4:
        return SsdLiteDetector(session, confidence_threshold, target_classes)
    if inp.type == "tensor(float)" and len(inp.shape) == 4:
        return YoloDetector(session, confidence_threshold, nms_iou_threshold, target_classes)
    raise DetectorError(f"{path}: input {inp.name} {inp.type} {inp.shape} is neither an SSD (uint8 NHWC) "
                        f"nor a YOLO (float NCHW) detector")
