"""Make the int8 person model (models/ssdlite_mobilenet_v2_person_int8.onnx) from the float one.

1. The graph's preprocessing loop (a per-image resize to 300 x 300) is cut out: the node always feeds
   300 x 300, so the model takes exactly (1, 300, 300, 3) uint8 and goes straight to the 2/255 - 1 scaling.
   The outputs are bit-identical to the float graph's on 300 x 300 input.
2. onnxruntime.quantization, static, QDQ, per-tensor, uint8 activations / int8 weights, on Conv, Clip (ReLU6,
   which folds into the quantised convolution) and Add; the box decoding and NMS stay float. Calibration
   (min-max) on every second colour frame of rosbag2 bags (default: person_detection's committed sim bag)
   and on any images given; pass a robot's bag to calibrate on its camera instead.
3. The result is compared with the float model on all the frames and the test image (boxes matched by IoU).

    ./dec python person_detection/tools/quantize_ssdlite.py [--bag DIR ...] [--image JPG ...] [--out FILE]

Per-channel weights were tried: closer to the float scores but slower here (12.6 vs 8.2 ms per frame);
dynamic quantisation (ConvInteger) was three times slower than float.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import cv2
import numpy as np

HERE = Path(__file__).resolve().parents[1]
FLOAT_MODEL = HERE / "models" / "ssdlite_mobilenet_v2_person.onnx"
INT8_MODEL = HERE / "models" / "ssdlite_mobilenet_v2_person_int8.onnx"
DEFAULT_BAGS = [HERE / "test" / "data" / "sim_visitors_bag"]
HELD_OUT = HERE / "test" / "data" / "sim_two_visitors.jpg"   # compared, never calibrated on
SIZE = 300
INPUT = "image_tensor:0"
PREPROCESS_LOOP = "generic_loop_Loop__88"
QUANTISED_OPS = ["Conv", "Clip", "Add"]


def bag_frames(path: Path) -> list[np.ndarray]:
    """RGB frames of every sensor_msgs/CompressedImage colour topic in a rosbag2 bag."""
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore
    store = get_typestore(Stores.ROS2_JAZZY)
    frames = []
    with Reader(path) as reader:
        conns = [c for c in reader.connections if c.msgtype == "sensor_msgs/msg/CompressedImage"
                 and "depth" not in c.topic.lower()]
        for conn, _, raw in reader.messages(conns):
            msg = store.deserialize_cdr(raw, conn.msgtype)
            bgr = cv2.imdecode(np.frombuffer(bytes(msg.data), np.uint8), cv2.IMREAD_COLOR)
            if bgr is not None:
                frames.append(np.ascontiguousarray(bgr[:, :, ::-1]))
    return frames


def model_input(rgb: np.ndarray) -> np.ndarray:
    """What the node feeds the model: RGB resized to 300 x 300, (1, 300, 300, 3) uint8."""
    return cv2.resize(rgb, (SIZE, SIZE), interpolation=cv2.INTER_LINEAR)[None]


def cut_preprocessing(src: Path, dst: Path) -> None:
    """The float graph without its resize loop: input fixed to (1, 300, 300, 3) uint8."""
    import onnx
    from onnx import helper, numpy_helper
    model = onnx.load(str(src))
    graph = model.graph
    loop = next((n for n in graph.node if n.name == PREPROCESS_LOOP), None)
    if loop is None:
        raise SystemExit(f"{src}: no node {PREPROCESS_LOOP} (not the shipped SSDLite graph?)")
    resized, true_shape = loop.output[2], loop.output[3]
    graph.initializer.append(numpy_helper.from_array(np.array([[SIZE, SIZE, 3]], np.int32), "fixed_image_shape"))
    for node in graph.node:
        for i, name in enumerate(node.input):
            if name == resized:
                node.input[i] = "image_nchw"
            elif name == true_shape:
                node.input[i] = "fixed_image_shape"
    graph.node.remove(loop)
    # the loop produced NCHW float; the graph's first node casts the uint8 NHWC input to float
    graph.node.insert(1, helper.make_node("Transpose", ["ToFloat:0"], ["image_nchw"], name="ToNCHW",
                                          perm=[0, 3, 1, 2]))

    def references(g) -> set:
        out = set()
        for n in g.node:
            out |= set(n.input)
            for attr in n.attribute:
                if attr.type == onnx.AttributeProto.GRAPH:
                    out |= references(attr.g)
        return out

    while True:                       # drop what only the loop used
        used = references(graph) | {o.name for o in graph.output}
        dead = [n for n in graph.node if not any(o in used for o in n.output)]
        if not dead:
            break
        for node in dead:
            graph.node.remove(node)
    used = references(graph)
    for init in [i for i in graph.initializer if i.name not in used]:
        graph.initializer.remove(init)
    del graph.value_info[:]
    for dim, value in zip(graph.input[0].type.tensor_type.shape.dim, (1, SIZE, SIZE, 3)):
        dim.ClearField("dim_param")
        dim.dim_value = value
    onnx.checker.check_model(model)
    onnx.save(model, str(dst))


def detections(path: Path, inputs: list[np.ndarray], threshold: float = 0.6) -> list[tuple[np.ndarray, np.ndarray]]:
    import onnxruntime as ort
    opts = ort.SessionOptions()
    opts.intra_op_num_threads = 1
    session = ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])
    names = [o.name for o in session.get_outputs()]
    out = []
    for x in inputs:
        res = dict(zip(names, session.run(None, {INPUT: x})))
        n = int(res["num_detections:0"][0])
        scores, boxes = res["detection_scores:0"][0, :n], res["detection_boxes:0"][0, :n]
        out.append((scores[scores >= threshold], boxes[scores >= threshold]))
    return out


def _iou(a: np.ndarray, b: np.ndarray) -> float:
    inter = max(0.0, min(a[2], b[2]) - max(a[0], b[0])) * max(0.0, min(a[3], b[3]) - max(a[1], b[1]))
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return float(inter / union) if union > 0 else 0.0


def compare(reference: list, got: list) -> dict:
    """Float detections against int8 ones: missed and extra boxes, IoU and score changes of the matches."""
    missed = extra = 0
    ious, dscore = [], []
    for (rs, rb), (gs, gb) in zip(reference, got):
        extra += max(0, len(gs) - len(rs))
        for s, b in zip(rs, rb):
            best = max(((_iou(b, g), gsc) for g, gsc in zip(gb, gs)), default=(0.0, 0.0))
            if best[0] < 0.5:
                missed += 1
            else:
                ious.append(best[0])
                dscore.append(best[1] - s)
    return {"boxes": sum(len(r[0]) for r in reference), "missed": missed, "extra": extra,
            "min_iou": min(ious, default=float("nan")), "mean_iou": float(np.mean(ious)) if ious else float("nan"),
            "mean_score_change": float(np.mean(dscore)) if dscore else float("nan")}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bag", action="append", type=Path, help="calibration bag (repeatable)")
    parser.add_argument("--image", action="append", type=Path, help="calibration image (repeatable)")
    parser.add_argument("--every", type=int, default=2, help="calibrate on every n-th frame of the bags (the "
                        "others are compared with the float model)")
    parser.add_argument("--src", type=Path, default=FLOAT_MODEL)
    parser.add_argument("--out", type=Path, default=INT8_MODEL)
    args = parser.parse_args()
    from onnxruntime.quantization import CalibrationDataReader, QuantFormat, QuantType, quantize_static
    from onnxruntime.quantization.shape_inference import quant_pre_process

    frames = [f for bag in (args.bag or DEFAULT_BAGS) for f in bag_frames(bag)][::args.every]
    frames += [np.ascontiguousarray(cv2.imread(str(image))[:, :, ::-1]) for image in args.image or []]
    if not frames:
        print("no calibration frames", file=sys.stderr)
        return 1
    calibration = [model_input(f) for f in frames]
    held_out = [model_input(f) for bag in (args.bag or DEFAULT_BAGS) for f in bag_frames(bag)[1::args.every]]
    held_out.append(model_input(np.ascontiguousarray(cv2.imread(str(HELD_OUT))[:, :, ::-1])))

    class Frames(CalibrationDataReader):
        def __init__(self) -> None:
            self.items = iter(calibration)

        def get_next(self):
            x = next(self.items, None)
            return None if x is None else {INPUT: x}

    with tempfile.TemporaryDirectory() as tmp:
        cut, prepared = Path(tmp) / "cut.onnx", Path(tmp) / "prepared.onnx"
        cut_preprocessing(args.src, cut)
        quant_pre_process(str(cut), str(prepared), skip_symbolic_shape=True)
        quantize_static(str(prepared), str(args.out), Frames(), quant_format=QuantFormat.QDQ,
                        op_types_to_quantize=QUANTISED_OPS, per_channel=False,
                        activation_type=QuantType.QUInt8, weight_type=QuantType.QInt8)
    report = {name: compare(detections(args.src, x), detections(args.out, x))
              for name, x in (("calibration", calibration), ("held out", held_out))}
    print(f"wrote {args.out} ({args.out.stat().st_size / 1e6:.1f} MB), calibrated on {len(calibration)} "
          f"frames; against the float model: {report}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
