"""face_detection (lifecycle node): faces, head pose and mutual gaze in the camera stream, tracked.

Every colour frame gives one ``faces`` message stamped with the image's stamp (empty when nobody is
seen). A worker thread processes the newest frame (older ones are dropped, so latency does not build
up), paired with the depth frame nearest in stamp. Debug images are drawn only in verbose mode or while
someone subscribes to them.
"""
from __future__ import annotations

import collections
import math
import threading
import time
from typing import Any, Optional

import numpy as np
from geometry_msgs.msg import Point
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from sensor_msgs.msg import CompressedImage, Image

from dec_common.images import compressed_depth_to_m, compressed_to_rgb, depth_to_m, image_to_rgb
from dec_common.lifecycle_node import DecLifecycleNode, spin_node
from dec_common.parameters import ParamSpec
from dec_common.tracking import tracker_parameters, tracker_settings
from dec_interfaces.msg import Face, FaceDetection, PersonDetection

from .headpose import GAZE_MODES, PITCH_BIAS_DEG
from .imaging import draw_depth, draw_faces
from .matching import PersonBox
from .pipeline import ALGORITHMS, FacePipeline, PipelineSettings

DEPTH_QUEUE = 10
#: how long a colour frame waits for its depth partner while the depth stream is alive (s)
DEPTH_WAIT = 0.1


def stamp_s(header) -> float:
    return header.stamp.sec + header.stamp.nanosec * 1e-9


def persons_from_msg(msg: PersonDetection) -> list[PersonBox]:
    """Person boxes (pixels) of a person_detection message."""
    out = []
    for p in msg.persons:
        cx, cy, w, h = p.centroid.x, p.centroid.y, p.width, p.height
        depth = p.centroid.z if math.isfinite(p.centroid.z) and p.centroid.z > 0 else math.nan
        out.append(PersonBox(p.label_id, np.array([cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2]), depth))
    return out


class FaceDetectionNode(DecLifecycleNode):
    PARAMETERS = (
        ParamSpec("camera_type", "pepper", "Camera topics of the interface registry.",
                  choices=("pepper", "realsense")),
        ParamSpec("use_compressed", False, "Subscribe to the JPEG colour and compressedDepth streams."),
        ParamSpec("use_depth", True, "Use the aligned depth image (off: depth only from the person)."),
        ParamSpec("algorithm", "mediapipe", "mediapipe (shipped) or sixdrep (a deployment's ONNX files).",
                  choices=ALGORITHMS),
        ParamSpec("min_confidence", 0.5, "Least face detector confidence.", minimum=0.05, maximum=1.0),
        ParamSpec("headpose_angle", 10.0, "Mutual gaze needs |yaw| and |pitch| below this (degrees).",
                  minimum=1.0, maximum=90.0),
        ParamSpec("gaze_mode", "pose_and_iris", "pose_and_iris: head pose and centred irises; pose: head "
                  "pose only.", choices=GAZE_MODES),
        ParamSpec("iris_tolerance", 0.1, "Largest distance of the mean iris position from the eye centre "
                  "(fraction of the eye width).", minimum=0.01, maximum=0.5),
        ParamSpec("tile_every", 6, "Search two overlapping upper tiles of the image every this many frames "
                  "(smaller, more distant faces; between, faces found only there are followed; 0: never).",
                  minimum=0, maximum=30),
        ParamSpec("detect_every", 3, "Run the face detector on the whole image every this many frames; between, "
                  "each face is followed by its FaceMesh landmarks (mediapipe; 1: detect every frame).",
                  minimum=1, maximum=30),
        ParamSpec("pitch_bias", PITCH_BIAS_DEG, "Constant raw pitch of a frontal face, subtracted (degrees; "
                  "FaceMesh 9.5, SixDRepNet 0).", minimum=-30.0, maximum=30.0),
        ParamSpec("crop_scale", 1.5, "FaceMesh's face rectangle side over the detector box's larger side.",
                  minimum=1.0, maximum=3.0),
        ParamSpec("require_person_detection", True, "Report only faces on fresh person boxes, with the "
                  "person's id; off: faces tracked on their own (face_<n> ids)."),
        ParamSpec("person_detection_timeout", 0.5, "Person boxes older than this (stamp difference to the "
                  "image) are not used (s).", minimum=0.05, maximum=5.0),
        ParamSpec("prioritize_face_depth", True, "Depth from the face region first, the person's depth as "
                  "fallback (off: the other way round)."),
        ParamSpec("depth_min_m", 0.2, "Nearest valid depth (m).", minimum=0.0, maximum=5.0),
        ParamSpec("depth_max_m", 10.0, "Farthest valid depth (m).", minimum=0.5, maximum=50.0),
        ParamSpec("sync_max_interval", 0.05, "Largest stamp difference of a colour-depth pair (s).",
                  minimum=0.0, maximum=1.0),
        ParamSpec("sixdrep_model", "", "SixDRepNet360 ONNX file (algorithm sixdrep)."),
        ParamSpec("face_detector_model", "", "Face detector ONNX file (algorithm sixdrep; see README)."),
        ParamSpec("onnx_threads", 1, "onnxruntime threads per model (no spinning).", minimum=1, maximum=4),
        *tracker_parameters(frame_rate=15.0, what="face track (without person detection)"),
    )

    def __init__(self, **kwargs: Any):
        super().__init__("face_detection", **kwargs)
        self.pipeline: Optional[FacePipeline] = None
        self.faces_pub = self.debug_pub = self.depth_debug_pub = None
        self._subs: list = []
        self._lock = threading.Condition()
        self._pending = None                 # (stamp, colour message, arrival time)
        self._depth: collections.deque = collections.deque(maxlen=DEPTH_QUEUE)
        self._depth_arrival = -math.inf
        self._persons: Optional[PersonDetection] = None
        self._worker: Optional[threading.Thread] = None
        self._running = False
        self.frames = 0

    # ------------------------------------------------------------------ lifecycle
    def acquire(self, params: dict[str, Any]) -> None:
        p = params
        settings = PipelineSettings(
            algorithm=p["algorithm"], min_confidence=p["min_confidence"], headpose_angle=p["headpose_angle"],
            gaze_mode=p["gaze_mode"], iris_tolerance=p["iris_tolerance"], tile_every=p["tile_every"],
            detect_every=p["detect_every"],
            pitch_bias_deg=p["pitch_bias"], crop_scale=p["crop_scale"],
            require_person_detection=p["require_person_detection"],
            prioritize_face_depth=p["prioritize_face_depth"], depth_min_m=p["depth_min_m"],
            depth_max_m=p["depth_max_m"], sixdrep_model=p["sixdrep_model"],
            face_detector_model=p["face_detector_model"], onnx_threads=p["onnx_threads"],
            tracker=tracker_settings(p))
        self.pipeline = FacePipeline(settings)
        pub = self.create_lifecycle_publisher
        self.faces_pub = pub(FaceDetection, self.interface("faces"), self.interface_qos("faces"))
        self.debug_pub = pub(Image, self.interface("face_debug"), self.interface_qos("face_debug"))
        self.depth_debug_pub = pub(Image, self.interface("face_depth_debug"), self.interface_qos("face_depth_debug"))
        self.debug(f"{p['algorithm']} faces of {self.interface('color_image', p['use_compressed'])}")

    def start(self) -> None:
        p = self.params
        group = MutuallyExclusiveCallbackGroup()
        compressed = p["use_compressed"]
        self._subs.append(self.create_subscription(
            CompressedImage if compressed else Image, self.interface("color_image", compressed), self._on_color,
            self.interface_qos("color_image"), callback_group=group))
        if p["use_depth"]:
            self._subs.append(self.create_subscription(
                CompressedImage if compressed else Image, self.interface("depth_image", compressed),
                self._on_depth, self.interface_qos("depth_image"), callback_group=group))
        if p["require_person_detection"]:
            self._subs.append(self.create_subscription(
                PersonDetection, self.interface("persons"), self._on_persons, self.interface_qos("persons"),
                callback_group=group))
        self._running = True
        self._worker = threading.Thread(target=self._work, name="face_detection", daemon=True)
        self._worker.start()

    def stop(self) -> None:
        with self._lock:
            self._running = False
            self._lock.notify_all()
        if self._worker is not None:
            self._worker.join(timeout=5.0)
            self._worker = None
        for sub in self._subs:
            self.destroy_subscription(sub)
        self._subs = []
        with self._lock:
            self._pending, self._persons = None, None
            self._depth.clear()
        if self.pipeline is not None:
            self.pipeline.reset()

    def release(self) -> None:
        if self.pipeline is not None:
            self.pipeline.close()
            self.pipeline = None
        for name in ("faces_pub", "debug_pub", "depth_debug_pub"):
            if getattr(self, name, None) is not None:
                self.destroy_publisher(getattr(self, name))
                setattr(self, name, None)

    # ------------------------------------------------------------------ inputs
    def _on_color(self, msg) -> None:
        with self._lock:
            self._pending = (stamp_s(msg.header), msg, time.monotonic())
            self._lock.notify_all()

    def _on_depth(self, msg) -> None:
        with self._lock:
            self._depth.append((stamp_s(msg.header), msg))
            self._depth_arrival = time.monotonic()
            self._lock.notify_all()

    def _on_persons(self, msg: PersonDetection) -> None:
        with self._lock:
            self._persons = msg

    def _take_frame(self):
        """(colour message, depth message or None, persons message or None) once a frame is ready."""
        with self._lock:
            while self._running:
                if self._pending is not None:
                    stamp, color, arrived = self._pending
                    now = time.monotonic()
                    best = None
                    if self._depth:
                        best = min(range(len(self._depth)), key=lambda i: abs(self._depth[i][0] - stamp))
                        if abs(self._depth[best][0] - stamp) > self.params["sync_max_interval"]:
                            best = None
                    depth_alive = now - self._depth_arrival < 2.0
                    if best is not None or not depth_alive or now - arrived >= DEPTH_WAIT:
                        depth = self._depth[best][1] if best is not None else None
                        self._pending = None
                        return color, depth, self._persons
                    self._lock.wait(timeout=0.01)
                else:
                    self._lock.wait(timeout=0.5)
        return None

    def _work(self) -> None:
        while True:
            frame = self._take_frame()
            if frame is None:
                return
            try:
                self.process(*frame)
            except Exception as exc:  # a bad frame never stops the node
                self.get_logger().error(f"frame skipped: {type(exc).__name__}: {exc}", throttle_duration_sec=5.0)

    # ------------------------------------------------------------------ processing
    def _decode(self, color, depth) -> tuple[np.ndarray, Optional[np.ndarray]]:
        if isinstance(color, CompressedImage):
            rgb = compressed_to_rgb(color.data)
        else:
            rgb = image_to_rgb(color.encoding, color.height, color.width, color.step, color.data)
        depth_m = None
        if depth is not None:
            try:
                if isinstance(depth, CompressedImage):
                    depth_m = compressed_depth_to_m(depth.format, depth.data)
                else:
                    depth_m = depth_to_m(depth.encoding, depth.height, depth.width, depth.step, depth.data)
            except ValueError as exc:
                self.get_logger().warning(f"depth ignored: {exc}", throttle_duration_sec=5.0)
        return rgb, depth_m

    def fresh_persons(self, persons: Optional[PersonDetection], image_stamp: float) -> Optional[list[PersonBox]]:
        """Person boxes not older than person_detection_timeout relative to the image, else None."""
        if persons is None:
            return None
        if abs(image_stamp - stamp_s(persons.header)) > self.params["person_detection_timeout"]:
            return None
        return persons_from_msg(persons)

    def process(self, color, depth, persons) -> FaceDetection:
        """Faces of one frame, published (and returned)."""
        try:
            rgb, depth_m = self._decode(color, depth)
        except ValueError as exc:
            self.get_logger().error(f"image skipped: {exc}", throttle_duration_sec=5.0)
            return FaceDetection(header=color.header)
        boxes = self.fresh_persons(persons, stamp_s(color.header)) \
            if self.params["require_person_detection"] else None
        faces = self.pipeline.process(rgb, depth_m, boxes)
        msg = FaceDetection(header=color.header)
        for f in faces:
            cx, cy = f.centre
            msg.faces.append(Face(
                label_id=f.label_id, centroid=Point(x=cx, y=cy, z=float(f.depth)),
                width=float(f.box[2] - f.box[0]), height=float(f.box[3] - f.box[1]),
                confidence=float(f.confidence), mutual_gaze=bool(f.mutual_gaze),
                head_yaw=float(f.pose.yaw) if f.pose is not None else math.nan,
                head_pitch=float(f.pose.pitch) if f.pose is not None else math.nan))
        if self.faces_pub is not None:
            self.faces_pub.publish(msg)
        self.frames += 1
        self._publish_debug(color.header, rgb, depth_m, faces)
        return msg

    def _publish_debug(self, header, rgb: np.ndarray, depth_m: Optional[np.ndarray], faces) -> None:
        if self.debug_pub is not None and (self.verbose or self.debug_pub.get_subscription_count() > 0):
            bgr = draw_faces(rgb, faces)
            self.debug_pub.publish(Image(header=header, height=bgr.shape[0], width=bgr.shape[1], encoding="bgr8",
                                         step=bgr.shape[1] * 3, data=bgr.tobytes()))
        if depth_m is not None and self.depth_debug_pub is not None and \
                (self.verbose or self.depth_debug_pub.get_subscription_count() > 0):
            bgr = draw_depth(depth_m, faces, rgb.shape[:2], self.params["depth_max_m"])
            self.depth_debug_pub.publish(Image(header=header, height=bgr.shape[0], width=bgr.shape[1],
                                               encoding="bgr8", step=bgr.shape[1] * 3, data=bgr.tobytes()))


def main(args: Optional[list[str]] = None) -> None:
    spin_node(FaceDetectionNode, args)


if __name__ == "__main__":
    main()
