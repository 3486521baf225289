"""person_detection (lifecycle): people in the camera image, tracked with stable ids and metric depth.

Colour and aligned depth (raw, or JPEG and compressedDepth with ``use_compressed``) are paired by stamp
(the callbacks only store: frames replaced before the worker takes them are never decoded); a worker thread
decodes the newest pair (the depth read in place, only the box cores converted to metres), runs
detector -> ByteTrack -> depth on it and publishes
``person_detection/data`` with the image's stamp for every processed frame (an empty list when nobody is
seen). Debug images are drawn only in verbose mode or while someone subscribes.
"""
from __future__ import annotations

import math
import threading
import time
from typing import Any, Optional

import numpy as np
from geometry_msgs.msg import Point
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from sensor_msgs.msg import CameraInfo, CompressedImage, Image

from dec_common.images import ImageError, compressed_depth, compressed_to_rgb, image_to_rgb, raw_depth
from dec_common.lifecycle_node import DecLifecycleNode, spin_node
from dec_common.parameters import ParamSpec
from dec_common.paths import package_data_file
from dec_common.tracking import ByteTracker, tracker_parameters, tracker_settings
from dec_interfaces.msg import Person, PersonDetection

from .detectors import load_detector
from .pipeline import PersonPipeline, TrackedPerson, draw_depth, draw_persons
from .sync import StampPairer

#: the shipped SSDLite person models by ``model_precision`` (tools/quantize_ssdlite.py makes the int8 one)
SHIPPED_MODELS = {"int8": "models/ssdlite_mobilenet_v2_person_int8.onnx",
                  "float": "models/ssdlite_mobilenet_v2_person.onnx"}
#: s: how long a colour frame waits for its depth partner while a depth stream is active
DEPTH_WAIT = 0.25
WORKER_POLL = 0.05          # s: how often the idle worker looks for an expired frame or a camera timeout


def _seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


class PersonDetectionNode(DecLifecycleNode):
    PARAMETERS = (
        ParamSpec("camera_type", "pepper", "Camera topics of the topic map.", choices=("pepper", "realsense")),
        ParamSpec("use_compressed", False, "Subscribe to the JPEG colour and compressedDepth streams."),
        ParamSpec("use_depth", True, "Use the aligned depth image (off: colour only, depth 0)."),
        ParamSpec("model_path", "", "Detector ONNX file: the shipped SSDLite person model when empty, or a "
                  "YOLOv8/YOLO11 export."),
        ParamSpec("model_precision", "int8", "Shipped SSDLite model when model_path is empty: int8 (statically "
                  "quantised, about half the CPU) or float.", choices=("int8", "float")),
        ParamSpec("confidence_threshold", 0.6, "Least detector confidence.", minimum=0.01, maximum=1.0),
        ParamSpec("nms_iou_threshold", 0.45, "IoU above which NMS drops the weaker box (YOLO models).",
                  minimum=0.05, maximum=1.0),
        ParamSpec("target_classes", ["person"], "Detector classes to report.", list_of=str),
        ParamSpec("num_threads", 1, "onnxruntime threads (no spinning).", minimum=1, maximum=4),
        ParamSpec("max_rate", 0.0, "Most frames processed per second (0: every frame; newer frames replace "
                  "waiting ones).", minimum=0.0, maximum=120.0),
        ParamSpec("image_timeout", 2.0, "No image for this long: warn; no depth for this long: colour only (s).",
                  minimum=0.1, maximum=60.0),
        ParamSpec("sync_max_interval", 0.05, "Largest stamp difference of a colour-depth pair (s).",
                  minimum=0.0, maximum=1.0),
        ParamSpec("depth_core_fraction", 0.4, "Central fraction of a box whose median depth is used.",
                  minimum=0.05, maximum=1.0),
        *tracker_parameters(frame_rate=30.0, what="track"),
    )

    def __init__(self, **kwargs: Any):
        super().__init__("person_detection", **kwargs)
        self.pubs: dict[str, Any] = {}
        self.subs: list = []
        self.pipeline: Optional[PersonPipeline] = None
        self.pairer: Optional[StampPairer] = None
        self.intrinsics: Optional[tuple[float, float, float, float, int, int]] = None
        self._wake = threading.Condition()
        self._stop = threading.Event()
        self._worker: Optional[threading.Thread] = None
        self._last_color = 0.0
        self.frames = 0
        self.skipped = 0

    # ------------------------------------------------------------------ lifecycle
    def acquire(self, params: dict[str, Any]) -> None:
        compressed = params["use_compressed"]
        self.topics = {"color": self.interface("color_image", compressed), "color_info": self.interface("color_info"),
                       "depth": self.interface("depth_image", compressed)}
        model = params["model_path"] or str(package_data_file(
            "person_detection", SHIPPED_MODELS[params["model_precision"]], __file__))
        detector = load_detector(model, params["confidence_threshold"], params["nms_iou_threshold"],
                                 params["target_classes"], params["num_threads"])
        settings = tracker_settings(params)
        detector.detect(np.zeros((480, 640, 3), np.uint8))     # the first run allocates: not on a live frame
        self.pipeline = PersonPipeline(detector, ByteTracker(settings), params["depth_core_fraction"])
        self.pairer = StampPairer(params["sync_max_interval"], params["image_timeout"],
                                  wait=max(DEPTH_WAIT, 2 * params["sync_max_interval"]))
        self.pubs = {key: self.create_lifecycle_publisher(kind, self.interface(logical), self.interface_qos(logical))
                     for key, kind, logical in (("data", PersonDetection, "persons"), ("debug", Image, "person_debug"),
                                                ("depth_debug", Image, "person_depth_debug"))}
        self.get_logger().info(f"{detector.kind} detector {model}, classes {list(params['target_classes'])}; "
                               f"colour {self.topics['color']}"
                               + (f", depth {self.topics['depth']}" if params["use_depth"] else ", no depth"))

    def start(self) -> None:
        # the callbacks only store (the worker decodes): run inline in the spinning thread (DecExecutor), in a
        # group of their own so a lifecycle transition in the default group does not hold them up
        group = MutuallyExclusiveCallbackGroup()
        color_type = CompressedImage if self.params["use_compressed"] else Image
        self.subs = [self.create_subscription(color_type, self.topics["color"], self._on_color,
                                              self.interface_qos("color_image"), callback_group=group),
                     self.create_subscription(CameraInfo, self.topics["color_info"], self._on_info,
                                              self.interface_qos("color_info"), callback_group=group)]
        if self.params["use_depth"]:
            self.subs.append(self.create_subscription(color_type, self.topics["depth"], self._on_depth,
                                                      self.interface_qos("depth_image"), callback_group=group))
        self.pairer.clear()
        self.pipeline.tracker.reset()
        self._last_color = time.monotonic()
        self._stop.clear()
        self._worker = threading.Thread(target=self._work, name="person_detection", daemon=True)
        self._worker.start()

    def stop(self) -> None:
        self._stop_worker()
        for sub in self.subs:
            self.destroy_subscription(sub)
        self.subs = []

    def _stop_worker(self) -> None:
        self._stop.set()
        with self._wake:
            self._wake.notify_all()
        if self._worker is not None:
            self._worker.join(5.0)
            self._worker = None

    def destroy_node(self) -> None:
        """Also when destroyed while active (no deactivate): the worker must not publish on a dead node."""
        self._stop_worker()
        super().destroy_node()

    def release(self) -> None:
        for pub in self.pubs.values():
            self.destroy_lifecycle_publisher(pub)
        self.pubs, self.pipeline = {}, None

    # ------------------------------------------------------------------ inputs
    def _on_color(self, msg) -> None:
        now = time.monotonic()
        self._last_color = now
        self.pairer.add_color(_seconds(msg.header.stamp), msg, now)
        with self._wake:
            self._wake.notify()

    def _on_depth(self, msg) -> None:
        self.pairer.add_depth(_seconds(msg.header.stamp), msg, time.monotonic())
        with self._wake:
            self._wake.notify()

    def _on_info(self, msg: CameraInfo) -> None:
        if msg.k[0] > 0 and msg.k[4] > 0:
            self.intrinsics = (msg.k[0], msg.k[4], msg.k[2], msg.k[5], msg.width, msg.height)

    # ------------------------------------------------------------------ work
    def _work(self) -> None:
        while not self._stop.is_set():
            frame = self.pairer.pop(time.monotonic())
            if frame is None:
                with self._wake:
                    self._wake.wait(WORKER_POLL)
                self._check_timeout()
                continue
            started = time.monotonic()
            try:
                self._process(frame.color, frame.depth)
            except ImageError as exc:
                self.skipped += 1
                self.get_logger().error(f"frame skipped: {exc}", throttle_duration_sec=5.0)
            except Exception as exc:   # one bad frame must not end the worker
                self.get_logger().error(f"frame failed: {type(exc).__name__}: {exc}", throttle_duration_sec=5.0)
            if self.params["max_rate"] > 0:
                self._stop.wait(max(0.0, started + 1.0 / self.params["max_rate"] - time.monotonic()))

    def _check_timeout(self) -> None:
        idle = time.monotonic() - self._last_color
        if idle > self.params["image_timeout"]:
            self.get_logger().warning(f"no image on {self.topics['color']} for {idle:.1f} s",
                                      throttle_duration_sec=10.0)
            if self.pipeline.tracker.tracks:     # what the tracks predict is stale: people seen later are new
                self.pipeline.tracker.reset()

    def _intrinsics_for(self, width: int, height: int) -> Optional[tuple[float, float, float, float]]:
        if self.intrinsics is None:
            return None
        fx, fy, cx, cy, w, h = self.intrinsics
        sx, sy = (width / w, height / h) if w and h else (1.0, 1.0)
        return fx * sx, fy * sy, cx * sx, cy * sy

    def _process(self, color, depth_msg) -> None:
        if isinstance(color, CompressedImage):
            rgb = compressed_to_rgb(color.data)
        else:
            rgb = image_to_rgb(color.encoding, color.height, color.width, color.step, color.data)
        depth = None
        if depth_msg is not None:
            try:       # read in place: only the box cores are converted to metres
                depth = (compressed_depth(depth_msg.format, depth_msg.data)
                         if isinstance(depth_msg, CompressedImage) else
                         raw_depth(depth_msg.encoding, depth_msg.height, depth_msg.width, depth_msg.step,
                                   depth_msg.data))
            except ImageError as exc:
                self.get_logger().warning(f"depth ignored: {exc}", throttle_duration_sec=5.0)
        h, w = rgb.shape[:2]
        persons = self.pipeline.process(rgb, depth, self._intrinsics_for(w, h))
        self.pubs["data"].publish(self._message(color.header, persons))
        self.frames += 1
        if self.verbose or self.pubs["debug"].get_subscription_count() > 0:
            self.pubs["debug"].publish(_image_msg(color.header, draw_persons(rgb, persons)))
        if depth is not None and (self.verbose or self.pubs["depth_debug"].get_subscription_count() > 0):
            self.pubs["depth_debug"].publish(_image_msg(color.header, draw_depth(
                depth.metres(), persons, (w, h), self.params["depth_core_fraction"])))
        if self.verbose:
            self.debug(f"frame {self.frames}: " + ", ".join(
                f"{p.track_id} {p.confidence:.2f} {p.depth:.2f} m" for p in persons))

    @staticmethod
    def _message(header, persons: list[TrackedPerson]) -> PersonDetection:
        msg = PersonDetection(header=header)
        for p in persons:
            u, v = p.centre
            x, y, z = p.position
            msg.persons.append(Person(
                label_id=p.track_id, class_name=p.class_name, confidence=float(p.confidence),
                # z = 0 when the depth is unknown (no depth stream, or no valid pixel in the box core)
                centroid=Point(x=u, y=v, z=float(p.depth) if math.isfinite(p.depth) else 0.0),
                width=float(p.box[2] - p.box[0]), height=float(p.box[3] - p.box[1]),
                position=Point(x=float(x), y=float(y), z=float(z))))
        return msg


def _image_msg(header, rgb: np.ndarray) -> Image:
    h, w = rgb.shape[:2]
    return Image(header=header, height=h, width=w, encoding="rgb8", step=w * 3, data=rgb.tobytes())


def main(args: Optional[list[str]] = None) -> None:
    spin_node(PersonDetectionNode, args)


if __name__ == "__main__":
    main()
