"""Detectors: NMS, letterboxing, YOLO decoding through a tiny ONNX graph with known outputs, and the
shipped SSDLite person model on a simulator frame."""
from pathlib import Path

import cv2
import numpy as np
import pytest

from person_detection.detectors import (
    DetectorError,
    Letterbox,
    SsdLiteDetector,
    YoloDetector,
    batched_nms,
    letterbox,
    load_detector,
    nms,
)

DATA = Path(__file__).parent / "data"
MODELS = Path(__file__).resolve().parents[1] / "models"
SHIPPED = MODELS / "ssdlite_mobilenet_v2_person.onnx"
SHIPPED_INT8 = MODELS / "ssdlite_mobilenet_v2_person_int8.onnx"


def test_nms_keeps_the_best_of_overlapping_boxes():
    boxes = np.array([[0, 0, 100, 100], [5, 5, 105, 105], [200, 0, 300, 100], [0, 0, 100, 60]], np.float32)
    scores = np.array([0.8, 0.9, 0.7, 0.6])
    assert list(nms(boxes, scores, 0.5)) == [1, 2, 3]       # box 0 overlaps box 1 by 0.82, box 3 by 0.485
    assert list(nms(boxes, scores, 0.95)) == [1, 0, 2, 3]
    assert list(nms(np.zeros((0, 4)), np.zeros(0), 0.5)) == []


def test_nms_threshold_is_its_own_parameter():
    a, b = [0, 0, 100, 100], [20, 0, 120, 100]              # IoU 80 / 120 = 0.667
    boxes, scores = np.array([a, b], np.float32), np.array([0.9, 0.8])
    assert list(nms(boxes, scores, 0.6)) == [0]
    assert list(nms(boxes, scores, 0.7)) == [0, 1]


def test_batched_nms_never_suppresses_across_classes():
    boxes = np.array([[0, 0, 100, 100], [0, 0, 100, 100], [2, 2, 100, 100]], np.float32)
    scores = np.array([0.9, 0.8, 0.7], np.float32)
    keep = batched_nms(boxes, scores, np.array([0, 1, 0]), 0.5)
    assert list(keep) == [0, 1]


def test_letterbox_round_trip():
    rgb = np.zeros((480, 640, 3), np.uint8)
    img, lb = letterbox(rgb, 640, 640)
    assert img.shape == (640, 640, 3) and lb.scale == 1.0 and lb.pad_y == 80 and lb.pad_x == 0
    assert (img[:80] == 114).all() and (img[80:560] == 0).all()
    back = lb.to_image(np.array([[100, 180, 200, 380]], np.float32), 640, 480)
    assert back.tolist() == [[100, 100, 200, 300]]
    assert Letterbox(0.5, 0, 0).to_image(np.array([[10, 10, 20, 20]], np.float32), 640, 480).tolist() \
        == [[20, 20, 40, 40]]


# ---------------------------------------------------------------------- a tiny YOLO graph
def make_yolo_onnx(path: Path, rows: np.ndarray, names=None, size: int = 64) -> Path:
    """A YOLO-shaped ONNX graph: input images (1, 3, size, size), output = ``rows`` (1, 4 + C, N) plus
    0 * mean(images) (so the output depends on the input like a real export's)."""
    import onnx
    from onnx import TensorProto, helper, numpy_helper
    const = numpy_helper.from_array(rows.astype(np.float32), "rows")
    zero = numpy_helper.from_array(np.zeros(1, np.float32), "zero")
    nodes = [helper.make_node("ReduceMean", ["images"], ["m"], keepdims=0),
             helper.make_node("Mul", ["m", "zero"], ["z"]),
             helper.make_node("Add", ["rows", "z"], ["output0"])]
    graph = helper.make_graph(nodes, "tiny_yolo",
                              [helper.make_tensor_value_info("images", TensorProto.FLOAT, [1, 3, size, size])],
                              [helper.make_tensor_value_info("output0", TensorProto.FLOAT, list(rows.shape))],
                              initializer=[const, zero])
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 13)])
    model.ir_version = 8
    if names is not None:
        entry = model.metadata_props.add()
        entry.key, entry.value = "names", repr(dict(enumerate(names)))
    onnx.checker.check_model(model)
    onnx.save(model, str(path))
    return path


def yolo_rows(dets, n_classes: int, n_anchors: int = 16) -> np.ndarray:
    """(1, 4 + C, N) with the given (cx, cy, w, h, class, score) rows, the rest empty."""
    rows = np.zeros((4 + n_classes, n_anchors), np.float32)
    for i, (cx, cy, w, h, c, s) in enumerate(dets):
        rows[:4, i] = cx, cy, w, h
        rows[4 + c, i] = s
    return rows[None]


def test_yolo_decoding_letterbox_nms_and_target_classes(tmp_path):
    # input 64 x 64; a 128 x 96 image is scaled by 0.5 and padded 8 px top and bottom
    dets = [(20, 30, 10, 20, 0, 0.9),     # person
            (21, 30, 10, 20, 0, 0.7),     # the same person again (IoU 0.82): suppressed
            (21, 30, 10, 20, 2, 0.95),    # a car on the same spot: another class, not a target
            (50, 40, 8, 16, 0, 0.65),     # a second person
            (40, 20, 8, 8, 0, 0.5)]       # below the confidence threshold
    path = make_yolo_onnx(tmp_path / "tiny.onnx", yolo_rows(dets, 3), names=["person", "bicycle", "car"])
    det = load_detector(path, confidence_threshold=0.6, nms_iou_threshold=0.5, target_classes=["person"])
    assert isinstance(det, YoloDetector) and det.class_names == ("person", "bicycle", "car")
    out = det.detect(np.zeros((96, 128, 3), np.uint8))
    assert out.scores.tolist() == pytest.approx([0.9, 0.65])
    assert out.class_ids.tolist() == [0, 0]
    # (cx 20, cy 30, 10 x 20) at scale 0.5 with 8 px padding -> x 30..50, y 24..64 in the image
    assert out.boxes[0].tolist() == pytest.approx([30, 24, 50, 64])
    assert out.boxes[1].tolist() == pytest.approx([92, 48, 108, 80])


def test_yolo_nms_is_per_class(tmp_path):
    dets = [(20, 30, 10, 20, 0, 0.9), (21, 30, 10, 20, 2, 0.8)]
    path = make_yolo_onnx(tmp_path / "tiny.onnx", yolo_rows(dets, 3), names=["person", "bicycle", "car"])
    det = load_detector(path, 0.6, 0.5, ["person", "car"])
    out = det.detect(np.zeros((64, 64, 3), np.uint8))
    assert sorted(out.class_ids.tolist()) == [0, 2]


def test_yolo_iou_threshold_is_not_the_confidence_threshold(tmp_path):
    # two people side by side overlap with IoU 0.667: with the confidence 0.6 as IoU threshold (DEC's
    # fault) the second would be suppressed; with nms_iou_threshold 0.7 both stay
    dets = [(20, 30, 10, 20, 0, 0.9), (22, 30, 10, 20, 0, 0.85)]
    path = make_yolo_onnx(tmp_path / "tiny.onnx", yolo_rows(dets, 1), names=["person"])
    assert len(load_detector(path, 0.6, 0.7).detect(np.zeros((64, 64, 3), np.uint8))) == 2
    assert len(load_detector(path, 0.6, 0.6).detect(np.zeros((64, 64, 3), np.uint8))) == 1


def test_yolo_without_metadata_uses_coco_names(tmp_path):
    path = make_yolo_onnx(tmp_path / "coco.onnx", yolo_rows([(32, 32, 10, 20, 0, 0.9)], 80))
    det = load_detector(path, 0.6, 0.5, ["person", "chair"])
    assert det.class_names[56] == "chair" and len(det.detect(np.zeros((64, 64, 3), np.uint8))) == 1


def test_bad_models_and_classes_are_refused(tmp_path):
    path = make_yolo_onnx(tmp_path / "tiny.onnx", yolo_rows([], 2), names=["person", "dog"])
    with pytest.raises(DetectorError, match="unknown to this model"):
        load_detector(path, 0.6, 0.5, ["cat"])
    with pytest.raises(DetectorError, match="does not exist"):
        load_detector(tmp_path / "missing.onnx", 0.6, 0.5)
    (tmp_path / "junk.onnx").write_bytes(b"not a model")
    with pytest.raises(DetectorError, match="cannot load"):
        load_detector(tmp_path / "junk.onnx", 0.6, 0.5)


# ---------------------------------------------------------------------- the shipped model
@pytest.mark.parametrize("model", [SHIPPED, SHIPPED_INT8], ids=["float", "int8"])
def test_shipped_ssdlite_finds_both_visitors_of_a_simulator_frame(model):
    det = load_detector(model, 0.6, 0.45)
    assert isinstance(det, SsdLiteDetector)
    rgb = cv2.imread(str(DATA / "sim_two_visitors.jpg"))[:, :, ::-1]
    out = det.detect(np.ascontiguousarray(rgb))
    assert len(out) == 2 and (out.scores > 0.9).all()
    centres = sorted(((b[0] + b[2]) / 2) for b in out.boxes)
    assert 120 < centres[0] < 220 and 400 < centres[1] < 500      # amina left, grace right
    assert not len(det.detect(np.full((480, 640, 3), 128, np.uint8)))
    with pytest.raises(DetectorError, match="only 'person'"):
        load_detector(model, 0.6, 0.45, ["car"])


def test_int8_model_boxes_match_the_float_model():
    """The quantised model (tools/quantize_ssdlite.py) gives the float model's boxes on a frame it was
    not calibrated on, and takes any image size (the node resizes to its fixed 300 x 300 input)."""
    rgb = np.ascontiguousarray(cv2.imread(str(DATA / "sim_two_visitors.jpg"))[:, :, ::-1])
    small = cv2.resize(rgb, (320, 240))
    ref, got = load_detector(SHIPPED, 0.6, 0.45).detect(rgb), load_detector(SHIPPED_INT8, 0.6, 0.45)
    assert got.session.get_inputs()[0].shape == [1, 300, 300, 3]
    for image, scale in ((rgb, 1.0), (small, 2.0)):
        out = got.detect(image)
        assert len(out) == len(ref) == 2
        for box in ref.boxes:
            best = max(_iou(box, b * scale) for b in out.boxes)
            assert best > 0.85, best


def _iou(a, b) -> float:
    inter = max(0.0, min(a[2], b[2]) - max(a[0], b[0])) * max(0.0, min(a[3], b[3]) - max(a[1], b[1]))
    return inter / ((a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter)
