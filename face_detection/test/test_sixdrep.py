"""The sixdrep algorithm's loading, preprocessing and decoding on tiny ONNX graphs built here (no weights
ship: a deployment brings SixDRepNet360 and a face detector)."""
import math

import numpy as np
import onnx
import pytest
from onnx import TensorProto, helper

from face_detection.headpose import rotation_from_euler, rotation_to_6d
from face_detection.pipeline import FacePipeline, PipelineSettings
from face_detection.sixdrep_backend import (
    IMAGENET_MEAN,
    IMAGENET_STD,
    OnnxFaceDetector,
    SixDRepHeadPose,
    letterbox,
    sixdrep_input,
)


def save(graph, path):
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 13)])
    model.ir_version = 8
    onnx.checker.check_model(model)
    onnx.save(model, str(path))
    return path


def const(name, values, shape):
    return helper.make_node("Constant", [], [name], value=helper.make_tensor(name + "_t", TensorProto.FLOAT, shape,
                                                                             np.asarray(values, np.float32).ravel()))


def detector_graph(path, size=64):
    """boxes: two fixed normalised boxes; scores: the mean of the input (a white 4:3 image letterboxed into
    a square gives 0.75) and 0.2."""
    nodes = [
        const("boxes", [[0.25, 0.25, 0.5, 0.5], [0.6, 0.6, 0.7, 0.7]], [1, 2, 4]),
        helper.make_node("ReduceMean", ["images"], ["mean"], keepdims=1),
        helper.make_node("Constant", [], ["shape11"], value=helper.make_tensor("s", TensorProto.INT64, [2], [1, 1])),
        helper.make_node("Reshape", ["mean", "shape11"], ["mean11"]),
        const("low", [[0.2]], [1, 1]),
        helper.make_node("Concat", ["mean11", "low"], ["scores"], axis=1),
    ]
    graph = helper.make_graph(nodes, "tiny_face_detector",
                              [helper.make_tensor_value_info("images", TensorProto.FLOAT, [1, 3, size, size])],
                              [helper.make_tensor_value_info("boxes", TensorProto.FLOAT, [1, 2, 4]),
                               helper.make_tensor_value_info("scores", TensorProto.FLOAT, [1, 2])])
    return save(graph, path)


def sixdrep_means_graph(path):
    """6D output: the per-channel means of the input, then (0, 1, 0)."""
    nodes = [
        helper.make_node("ReduceMean", ["input"], ["means"], axes=[2, 3], keepdims=0),
        const("y", [[0.0, 1.0, 0.0]], [1, 3]),
        helper.make_node("Concat", ["means", "y"], ["six"], axis=1),
    ]
    graph = helper.make_graph(nodes, "tiny_sixdrep_means",
                              [helper.make_tensor_value_info("input", TensorProto.FLOAT, [1, 3, 224, 224])],
                              [helper.make_tensor_value_info("six", TensorProto.FLOAT, [1, 6])])
    return save(graph, path)


def sixdrep_constant_graph(path, six, input_size=224):
    """6D output: a fixed rotation (the input only feeds a zero term)."""
    nodes = [
        helper.make_node("ReduceMean", ["input"], ["m"], axes=[1, 2, 3], keepdims=0),
        const("zero", [0.0], [1]),
        helper.make_node("Mul", ["m", "zero"], ["z"]),
        const("six_c", [six], [1, 6]),
        helper.make_node("Add", ["six_c", "z"], ["six"]),
    ]
    graph = helper.make_graph(nodes, "tiny_sixdrep_constant",
                              [helper.make_tensor_value_info("input", TensorProto.FLOAT,
                                                             [1, 3, input_size, input_size])],
                              [helper.make_tensor_value_info("six", TensorProto.FLOAT, [1, 6])])
    return save(graph, path)


def test_detector_letterboxes_scales_back_and_applies_the_threshold(tmp_path):
    det = OnnxFaceDetector(detector_graph(tmp_path / "det.onnx"), min_confidence=0.5)
    faces = det.detect(np.full((480, 640, 3), 255, np.uint8))
    assert len(faces) == 1
    assert faces[0].score == pytest.approx(0.75, abs=1e-3)        # 48 of 64 rows are image, 16 padding
    assert faces[0].box == pytest.approx([160, 160, 320, 320], abs=1e-3)
    assert det.detect(np.zeros((480, 640, 3), np.uint8)) == []


def test_letterbox_layout():
    x, s = letterbox(np.full((240, 320, 3), 255, np.uint8), 64, 64)
    assert x.shape == (1, 3, 64, 64) and s == pytest.approx(0.2)
    assert x[0, :, :48].min() == 1.0 and x[0, :, 48:].max() == 0.0


def test_sixdrep_input_is_rgb_imagenet_normalised_nchw(tmp_path):
    rgb = np.zeros((480, 640, 3), np.uint8)
    rgb[:] = (200, 50, 10)
    x = sixdrep_input(rgb, np.array([250, 150, 350, 250]))
    expected = (np.array([200, 50, 10]) / 255.0 - IMAGENET_MEAN) / IMAGENET_STD
    assert x.shape == (1, 3, 224, 224) and x.dtype == np.float32
    assert x[0].mean(axis=(1, 2)) == pytest.approx(expected, abs=1e-4)
    # through a graph that returns the channel means as the first 6D column
    model = SixDRepHeadPose(sixdrep_means_graph(tmp_path / "means.onnx"))
    pose = model.pose(rgb, np.array([250, 150, 350, 250]))
    col = expected / np.linalg.norm(expected)
    sy = math.hypot(col[0], col[1])
    assert pose.yaw == pytest.approx(math.atan2(-col[2], sy), abs=1e-4)


@pytest.mark.parametrize("pitch, yaw, roll", [(0.05, -0.5, 0.1), (0.0, 0.02, 0.0)])
def test_sixdrep_output_decodes_to_its_angles(tmp_path, pitch, yaw, roll):
    six = rotation_to_6d(rotation_from_euler(pitch, yaw, roll))
    model = SixDRepHeadPose(sixdrep_constant_graph(tmp_path / "c.onnx", six))
    pose = model.pose(np.zeros((480, 640, 3), np.uint8), np.array([10, 10, 60, 60]))
    assert (pose.pitch, pose.yaw, pose.roll) == pytest.approx((pitch, yaw, roll), abs=1e-5)


def test_sixdrep_pipeline_end_to_end(tmp_path):
    det = detector_graph(tmp_path / "det.onnx")
    frontal = sixdrep_constant_graph(tmp_path / "front.onnx", rotation_to_6d(rotation_from_euler(0.02, 0.03, 0)))
    turned = sixdrep_constant_graph(tmp_path / "turned.onnx", rotation_to_6d(rotation_from_euler(0, 0.6, 0)))
    white = np.full((480, 640, 3), 255, np.uint8)
    for model, gaze in ((frontal, True), (turned, False)):
        pipe = FacePipeline(PipelineSettings(algorithm="sixdrep", sixdrep_model=str(model),
                                             face_detector_model=str(det), require_person_detection=False,
                                             tile_every=0, pitch_bias_deg=0.0))
        faces = pipe.process(white)
        assert [f.label_id for f in faces] == ["face_1"]
        assert faces[0].mutual_gaze is gaze
        assert math.isnan(faces[0].depth)


def test_bad_models_are_refused_clearly(tmp_path):
    with pytest.raises(FileNotFoundError, match="ONNX model not found"):
        SixDRepHeadPose(tmp_path / "missing.onnx")
    with pytest.raises(ValueError, match="224 x 224"):
        SixDRepHeadPose(sixdrep_constant_graph(tmp_path / "small.onnx", [1, 0, 0, 0, 1, 0], input_size=112))
    with pytest.raises(ValueError, match="sixdrep_model and face_detector_model"):
        PipelineSettings(algorithm="sixdrep")
    with pytest.raises(ValueError, match="algorithm"):
        PipelineSettings(algorithm="dlib")
