"""attention_visualization (a plain node): the camera image with the saliency map blended in and faces,
saliency peaks, inhibited places and the current target drawn, on /overt_attention/visualization (a debug
image: drawn only for a subscriber or in verbose mode, which also logs the traffic)."""
from __future__ import annotations

import math
from typing import Any, Optional

import cv2
import numpy as np
from sensor_msgs.msg import CameraInfo, CompressedImage, Image

from dec_common.lifecycle_node import DecNode, spin_node
from dec_common.parameters import ParamSpec
from dec_interfaces.msg import AttentionState, FaceDetection, SaliencyPeaks

from .saliency_node import image_msg_to_rgb


def draw_overlay(rgb: np.ndarray, faces: Optional[FaceDetection], peaks: Optional[SaliencyPeaks],
                 state: Optional[AttentionState], intrinsics, head: tuple[float, float], show_ids: bool = True,
                 show_depth: bool = True, saliency: Optional[np.ndarray] = None,
                 saliency_alpha: float = 0.4) -> np.ndarray:
    """BGR overlay image (no ROS needed to test it); ``saliency`` (any size, grey or BGR) is blended in
    as a heat map with weight ``saliency_alpha``."""
    img = np.ascontiguousarray(rgb[:, :, ::-1])
    if saliency is not None and saliency_alpha > 0:
        grey = saliency if saliency.ndim == 2 else cv2.cvtColor(saliency, cv2.COLOR_BGR2GRAY)
        grey = cv2.resize(grey.astype(np.uint8), (img.shape[1], img.shape[0]), interpolation=cv2.INTER_LINEAR)
        img = cv2.addWeighted(img, 1.0 - saliency_alpha, cv2.applyColorMap(grey, cv2.COLORMAP_JET),
                              saliency_alpha, 0.0)
    for f in (faces.faces if faces else []):
        x0, y0 = int(f.centroid.x - f.width / 2), int(f.centroid.y - f.height / 2)
        color = (0, 255, 0) if f.mutual_gaze else (0, 200, 255)
        cv2.rectangle(img, (x0, y0), (int(x0 + f.width), int(y0 + f.height)), color, 2)
        label = []
        if show_ids:
            label.append(f"id {f.label_id}")
        if show_depth and math.isfinite(f.centroid.z):
            label.append(f"{f.centroid.z:.1f} m")
        label.append("gaze" if f.mutual_gaze else "no gaze")
        cv2.putText(img, " ".join(label), (x0, max(12, y0 - 4)), cv2.FONT_HERSHEY_SIMPLEX, 0.45, color, 1)
    for _i, p in enumerate(peaks.peaks if peaks else []):
        cv2.drawMarker(img, (int(p.x), int(p.y)), (255, 0, 255), cv2.MARKER_CROSS, 16, 2)
        cv2.putText(img, f"{p.score:.2f}", (int(p.x) + 8, int(p.y) - 8), cv2.FONT_HERSHEY_SIMPLEX, 0.4,
                    (255, 0, 255), 1)
    if state is not None and intrinsics is not None:
        fx, fy, cx, cy = intrinsics

        def to_pixel(yaw, pitch):   # inverse of pixel_to_head for the current head angles
            return int(cx - fx * math.tan(yaw - head[0])), int(cy + fy * math.tan(pitch - head[1]))

        for spot in state.inhibited:
            u, v = to_pixel(spot.x, spot.y)
            cv2.circle(img, (u, v), int(20 + 30 * spot.score), (128, 128, 128), 1)
        if state.target_kind != "none":
            u, v = to_pixel(state.yaw, state.pitch)
            cv2.circle(img, (u, v), 14, (0, 0, 255), 2)
            cv2.line(img, (u - 20, v), (u + 20, v), (0, 0, 255), 1)
            cv2.line(img, (u, v - 20), (u, v + 20), (0, 0, 255), 1)
        cv2.putText(img, f"mode {state.mode}  target {state.target_kind} {state.target_id}", (8, 18),
                    cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1)
    return img


class AttentionVisualization(DecNode):
    PARAMETERS = (
        ParamSpec("use_compressed", False, "Shared key (the overlay uses the raw image)."),
        ParamSpec("camera_type", "pepper", "Camera topics of the topic map.", choices=("pepper", "realsense")),
        ParamSpec("show_face_ids", True, "Draw each face's track id."),
        ParamSpec("show_depth", True, "Draw each face's depth."),
        ParamSpec("saliency_alpha", 0.4, "Weight of the blended saliency map (0: not drawn).", minimum=0.0,
                  maximum=1.0),
    )

    def __init__(self, **kwargs: Any):
        super().__init__("attention_visualization", **kwargs)
        names = self.interfaces
        self.faces = self.peaks = self.state = self.info = None
        self.saliency: Optional[np.ndarray] = None
        self.head = (0.0, -0.2)
        for kind, logical, callback in (
                (FaceDetection, "faces", lambda m: setattr(self, "faces", m)),
                (SaliencyPeaks, "saliency_peaks", lambda m: setattr(self, "peaks", m)),
                (AttentionState, "attention_state", self._on_state),
                (CameraInfo, "color_info", lambda m: setattr(self, "info", m)),
                (CompressedImage, "saliency_map", self._on_saliency),
                (Image, "color_image", self._on_image)):
            self.create_subscription(kind, names.name(logical), callback, names.qos(logical))
        self.pub = self.create_publisher(Image, names.name("attention_overlay"), names.qos("attention_overlay"))

    def _on_state(self, msg: AttentionState) -> None:
        self.state = msg

    def _on_saliency(self, msg: CompressedImage) -> None:
        grey = cv2.imdecode(np.frombuffer(bytes(msg.data), np.uint8), cv2.IMREAD_GRAYSCALE)
        if grey is None:
            self.get_logger().error("saliency map: not a decodable image", throttle_duration_sec=5.0)
            return
        self.saliency = grey

    def _on_image(self, msg: Image) -> None:
        # the overlay is a debug image: drawn only for a subscriber or in verbose mode
        if not self.verbose and self.pub.get_subscription_count() == 0:
            return
        try:
            rgb = image_msg_to_rgb(msg)
        except ValueError as exc:
            self.get_logger().error(str(exc), throttle_duration_sec=5.0)
            return
        intr = None
        if self.info is not None and self.info.k[0] > 0:
            k = self.info.k
            intr = (k[0], k[4], k[2], k[5])
        head = (self.state.yaw, self.state.pitch) if self.state is not None else self.head
        bgr = draw_overlay(rgb, self.faces, self.peaks, self.state, intr, head, self.params["show_face_ids"],
                           self.params["show_depth"], self.saliency, self.params["saliency_alpha"])
        self.pub.publish(Image(header=msg.header, height=bgr.shape[0], width=bgr.shape[1], encoding="bgr8",
                               step=bgr.shape[1] * 3, data=bgr.tobytes()))


def main(args: Optional[list[str]] = None) -> None:
    spin_node(AttentionVisualization, args)


if __name__ == "__main__":
    main()
