"""What the bag recording tools share (tools/record_robot_bag.py, record_sim_bag.py, record_face_bag.py):
the NAOqi bridge on the simulator brought up for a recording, and the raw depth republished as
image_transport compressedDepth at Pepper's depth camera resolution (the bridge publishes raw depth only).

Run the recording tools in their own network namespace so no other ROS system is recorded:
``unshare -n bash -c 'ip link set lo up && ./dec python tools/record_robot_bag.py'``.
"""
from __future__ import annotations

import shutil
from pathlib import Path
from typing import Iterable, Optional, Sequence

COLOR = "/naoqi_driver/camera/front/image_raw"
DEPTH = "/naoqi_driver/camera/depth/image_raw"
COLOR_INFO = "/naoqi_driver/camera/front/camera_info"


class RecordingError(RuntimeError):
    """The bridge did not come up, or a wanted topic never appeared."""


def compressed_depth(msg, level: int = 9):
    """image_transport compressedDepth (12-byte header + 16-bit PNG at zlib ``level``) of a 16UC1 image at
    half resolution: Pepper's depth camera gives 320 x 240, and it keeps a bag small."""
    import numpy as np
    from sensor_msgs.msg import CompressedImage

    from dec_common.images import encode_compressed_depth
    mm = np.frombuffer(bytes(msg.data), "<u2").reshape(msg.height, msg.step // 2)[::2, :msg.width:2]
    return CompressedImage(header=msg.header, format="16UC1; compressedDepth png",
                           data=encode_compressed_depth(mm, level=level))


def bag_size_mb(folder: Path) -> float:
    return sum(f.stat().st_size for f in Path(folder).rglob("*") if f.is_file()) / 1e6


class SimRecording:
    """The bridge (sim backend) playing ``scenario`` with a compressed colour stream at ``fps``, a node that
    republishes its depth as compressedDepth, and a BagRecorder of ``topics`` into ``out`` (replaced; mcap,
    zstd-compressed with ``compress``).

    ``with SimRecording(...) as rec:`` configures the bridge, starts recording, activates the bridge and
    waits (bounded) until a colour frame came and every topic in ``needed`` (default: all) has a publisher;
    ``rec.activated`` is when the simulator's scenario clock started (time.time(), within ~0.1 s).
    ``rec.stop()`` finishes the bag (messages per topic) and deactivates the bridge.
    """

    def __init__(self, out: Path, topics: Sequence[str], scenario: str, fps: float, jpeg_quality: int = 75,
                 bridge_params: Iterable[str] = (), needed: Optional[Iterable[str]] = None,
                 node_name: str = "sim_bag_recorder", timeout: float = 30.0, compress: bool = False):
        self.out, self.topics = Path(out), list(topics)
        self.needed = set(self.topics if needed is None else needed)
        self.node_name, self.timeout, self.compress = node_name, timeout, compress
        params = ["backend:=sim", f"scenario:={scenario}", f"camera_fps:={fps}", "publish_compressed:=true",
                  f"jpeg_quality:={jpeg_quality}", *bridge_params]
        self.ros_args = [a for p in params for a in ("-p", p)]
        self.frames: list = []
        self.activated = 0.0
        self.recorder = self.client = self.node = None
        self._bridge = self._harness = None

    def __enter__(self) -> "SimRecording":
        try:
            self._start()
        except BaseException:
            self.__exit__(None, None, None)
            raise
        return self

    def _start(self) -> None:
        import time

        from sensor_msgs.msg import CompressedImage, Image

        from dec_common.lifecycle_client import LifecycleClient
        from dec_common.qos import SENSOR_QOS
        from dec_common.testing import NodeProcess, RosHarness, wait_for
        from dec_launch.bag import BagRecorder

        if self.out.exists():
            shutil.rmtree(self.out)
        self._bridge = NodeProcess.module("naoqi_bridge.naoqi_bridge_node", ros_args=self.ros_args)
        self._harness = RosHarness()
        self.node = self._harness.make_node(self.node_name)
        depth_pub = self.node.create_publisher(CompressedImage, DEPTH + "/compressedDepth", SENSOR_QOS)
        self.node.create_subscription(Image, DEPTH, lambda m: depth_pub.publish(compressed_depth(m)), SENSOR_QOS)
        self.node.create_subscription(CompressedImage, COLOR + "/compressed", self.frames.append, SENSOR_QOS)
        self.client = LifecycleClient(self.node, "/naoqi_bridge")
        if not self.client.wait_for_services(self.timeout) or \
                not self.client.change_state("configure", timeout=self.timeout):
            raise RecordingError(f"the bridge did not configure:\n{self.bridge_log()}")
        self.recorder = BagRecorder(self.node, self.out, self.topics, compress=self.compress)
        if not self.client.change_state("activate", timeout=self.timeout):
            raise RecordingError(f"the bridge did not activate:\n{self.bridge_log()}")
        self.activated = time.time()
        if not wait_for(lambda: bool(self.frames) and not self.needed & set(self.recorder.missing()), self.timeout):
            raise RecordingError(f"topics missing: {sorted(self.needed & set(self.recorder.missing()))}")

    def bridge_log(self, chars: int = 2000) -> str:
        return self._bridge.output()[-chars:] if self._bridge is not None else ""

    def stop(self) -> dict[str, int]:
        """Finish the bag (messages per topic) and deactivate the bridge."""
        counts = self.recorder.close()
        self.recorder = None
        self.client.change_state("deactivate", timeout=10.0)
        return counts

    def __exit__(self, *exc) -> None:
        if self.recorder is not None:
            self.recorder.close()
            self.recorder = None
        if self._harness is not None:
            self._harness.close()
        if self._bridge is not None:
            self._bridge.stop()
            self._bridge.cleanup_log()
