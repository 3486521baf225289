"""saliency_node (a plain node): Boolean Map Saliency of the camera stream, top-N peaks at process_hz; the
annotated map (a debug image) only for a subscriber or in verbose mode, which also logs the traffic."""
from __future__ import annotations

import math
import threading
from typing import Any, Optional

import cv2
import numpy as np
from sensor_msgs.msg import CompressedImage, Image

from dec_common import images
from dec_common.lifecycle_node import DecNode, spin_node
from dec_common.parameters import ParamSpec
from dec_interfaces.msg import SaliencyPeaks, SalientPoint

from . import bms
from .bms import depth_weights, find_peaks, saliency_map

MAP_SIZE = (160, 120)        # fixed, as in the DEC implementation
PEAK_SPACING_PX = 50.0       # fixed minimum distance between peaks in the full image
OVERLAY_ALPHA = 0.4


def image_msg_to_rgb(msg: Image | CompressedImage) -> np.ndarray:
    """RGB uint8 array of a raw or compressed colour message (dec_common.images; ValueError on bad input)."""
    if isinstance(msg, CompressedImage):
        return images.compressed_to_rgb(msg.data)
    return images.image_to_rgb(msg.encoding, msg.height, msg.width, msg.step, msg.data)


def depth_msg_to_m(msg: Image | CompressedImage) -> np.ndarray:
    """Depth in metres (0 where invalid) of a raw or compressedDepth message."""
    if isinstance(msg, CompressedImage):
        depth = images.compressed_depth_to_m(msg.format, msg.data)
    else:
        depth = images.depth_to_m(msg.encoding, msg.height, msg.width, msg.step, msg.data)
    return np.nan_to_num(depth, nan=0.0)


class SaliencyNode(DecNode):
    PARAMETERS = (
        ParamSpec("use_compressed", False, "Subscribe to the compressed colour stream."),
        ParamSpec("camera_type", "pepper", "Camera topics of the topic map.", choices=("pepper", "realsense")),
        ParamSpec("publish_map", True, "Publish the annotated saliency map (JPEG)."),
        ParamSpec("use_depth_weighting", True, "Weight saliency by the aligned depth image."),
        ParamSpec("depth_min_m", 0.3, "Nearer than this gets depth_weight_min (m).", minimum=0.0, maximum=20.0),
        ParamSpec("depth_max_m", 10.0, "Farther than this gets depth_weight_min (m).", minimum=0.1, maximum=50.0),
        ParamSpec("depth_weight_min", 0.2, "Weight outside the depth range.", minimum=0.0, maximum=1.0),
        ParamSpec("min_peak", 0.5, "Smallest reported peak score.", minimum=0.0, maximum=1.0),
        ParamSpec("num_peaks", 5, "Most peaks per frame.", minimum=1, maximum=50),
        ParamSpec("process_hz", 1.0, "Saliency computations per second.", minimum=0.1, maximum=30.0),
    )

    def __init__(self, **kwargs: Any):
        super().__init__("saliency_node", **kwargs)
        p = self.params
        # load the compiled kernels (numba's JIT compiles or loads its cache here) before the first frame
        saliency_map(np.random.default_rng(0).integers(0, 255, (12, 16, 3), dtype=np.uint8))
        if bms.KERNEL_SOURCE == "ahead of time":
            self.get_logger().info("BMS kernels compiled ahead of time (no numba in this process)")
        else:
            self.get_logger().warning(
                f"BMS kernels: {bms.KERNEL_SOURCE}, not compiled ahead of time ({bms.KERNELS.path()} is missing; "
                "build it with 'python -m dec_common.aot build' to save about 150 MB of numba and LLVM)")
        names = self.interfaces
        color = names.name("color_image", compressed=p["use_compressed"])
        self._latest: dict[str, Any] = {}
        self._lock = threading.Lock()
        if p["use_compressed"]:
            self.create_subscription(CompressedImage, color, lambda m: self._store("color", m),
                                     names.qos("color_image"))
        else:
            self.create_subscription(Image, color, lambda m: self._store("color", m), names.qos("color_image"))
        if p["use_depth_weighting"]:   # compressed input: the compressedDepth stream beside the depth image
            self.create_subscription(CompressedImage if p["use_compressed"] else Image,
                                     names.name("depth_image", compressed=p["use_compressed"]),
                                     lambda m: self._store("depth", m), names.qos("depth_image"))
        self.peaks_pub = self.create_publisher(SaliencyPeaks, names.name("saliency_peaks"), names.qos("saliency_peaks"))
        self.map_pub = self.create_publisher(CompressedImage, names.name("saliency_map"), names.qos("saliency_map")) \
            if p["publish_map"] else None
        self.create_timer(1.0 / p["process_hz"], self._process)
        self.get_logger().info(f"saliency of {color} at {p['process_hz']} Hz")

    def _store(self, key: str, msg) -> None:
        with self._lock:
            self._latest[key] = msg

    def _process(self) -> None:
        with self._lock:
            color, depth = self._latest.pop("color", None), self._latest.get("depth")
        if color is None:
            return
        try:
            rgb = image_msg_to_rgb(color)
        except ValueError as exc:
            self.get_logger().error(f"saliency: {exc}", throttle_duration_sec=5.0)
            return
        peaks, sal = self.compute(rgb, depth)
        msg = SaliencyPeaks(header=color.header)
        msg.peaks = [SalientPoint(x=float(x), y=float(y), score=float(s), depth=float(d)) for x, y, s, d in peaks]
        self.peaks_pub.publish(msg)
        # the annotated map is a debug image: drawn only for a subscriber or in verbose mode
        if self.map_pub is not None and (self.verbose or self.map_pub.get_subscription_count() > 0):
            self.map_pub.publish(self._overlay(rgb, sal, peaks, color.header))

    def compute(self, rgb: np.ndarray, depth_msg: Optional[Image | CompressedImage]) -> tuple[list, np.ndarray]:
        """(peaks as (x, y, score, depth) in full-image pixels, saliency map at 160x120)."""
        h, w = rgb.shape[:2]
        small = cv2.resize(np.ascontiguousarray(rgb), MAP_SIZE, interpolation=cv2.INTER_AREA)
        sal = saliency_map(small)
        depth_full = None
        if depth_msg is not None and self.params["use_depth_weighting"]:
            try:
                depth_full = depth_msg_to_m(depth_msg)
                depth_small = cv2.resize(depth_full, MAP_SIZE, interpolation=cv2.INTER_NEAREST)
                sal = sal * depth_weights(depth_small, self.params["depth_min_m"], self.params["depth_max_m"],
                                          self.params["depth_weight_min"])
            except ValueError as exc:
                self.get_logger().warning(f"depth ignored: {exc}", throttle_duration_sec=5.0)
                depth_full = None
        found = find_peaks(sal, self.params["num_peaks"], self.params["min_peak"], PEAK_SPACING_PX,
                           scale=w / MAP_SIZE[0])
        out = []
        for x, y, score in found:
            d = math.nan
            if depth_full is not None:
                dy = min(depth_full.shape[0] - 1, int(y * depth_full.shape[0] / h))
                dx = min(depth_full.shape[1] - 1, int(x * depth_full.shape[1] / w))
                d = float(depth_full[dy, dx]) or math.nan
            out.append((x, y, score, d))
        return out, sal

    @staticmethod
    def _overlay(rgb: np.ndarray, sal: np.ndarray, peaks: list, header) -> CompressedImage:
        heat = cv2.applyColorMap((cv2.resize(sal, (rgb.shape[1], rgb.shape[0])) * 255).astype(np.uint8),
                                 cv2.COLORMAP_JET)
        img = cv2.addWeighted(rgb[:, :, ::-1].copy(), 1.0 - OVERLAY_ALPHA, heat, OVERLAY_ALPHA, 0)
        for i, (x, y, score, _) in enumerate(peaks):
            cv2.circle(img, (int(x), int(y)), 10, (255, 255, 255), 2)
            cv2.putText(img, f"{i}:{score:.2f}", (int(x) + 12, int(y)), cv2.FONT_HERSHEY_SIMPLEX, 0.5,
                        (255, 255, 255), 1)
        ok, jpeg = cv2.imencode(".jpg", img)
        return CompressedImage(header=header, format="jpeg", data=jpeg.tobytes())


def main(args: Optional[list[str]] = None) -> None:
    spin_node(SaliencyNode, args)


if __name__ == "__main__":
    main()
