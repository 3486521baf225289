"""Benchmark: the model's floor (CPU per frame of onnxruntime alone, float and int8), person detection +
tracking time per 640x480 frame (1 and 2 onnxruntime threads), and the node in its own process fed at
15 fps: latency from image stamp to published message, and its CPU (also per frame, beside the model floor)
beside its middleware floor: an empty lifecycle twin (dec_common.floor_node) with the node's subscriptions,
fed the same colour, depth and camera info messages in the same window, whose CPU is what rclpy and the DDS
alone cost to receive them."""
import json
import os
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import cv2  # noqa: E402
import numpy as np  # noqa: E402

from dec_common.paths import package_data_file  # noqa: E402
from dec_common.tracking import ByteTracker  # noqa: E402
from person_detection.detectors import load_detector  # noqa: E402
from person_detection.pipeline import PersonPipeline  # noqa: E402

cv2.setNumThreads(1)
HERE = Path(__file__).resolve().parents[1]
FRAME = HERE / "test" / "data" / "sim_two_visitors.jpg"
MODELS = {precision: package_data_file("person_detection", name, str(HERE / "x" / "y"))
          for precision, name in (("float", "models/ssdlite_mobilenet_v2_person.onnx"),
                                  ("int8", "models/ssdlite_mobilenet_v2_person_int8.onnx"))}
PRECISION = "int8"          # the node's default model_precision
FPS = 15.0
SECONDS = 20.0


def scene():
    rgb = np.ascontiguousarray(cv2.imread(str(FRAME))[:, :, ::-1])
    depth = np.full((480, 640), 6.0, np.float32)
    depth[210:450, 80:250], depth[275:478, 385:505] = 1.8, 3.0
    return rgb, depth


def model_floor(precision: str, repeats: int = 60) -> float:
    """Mean CPU ms of one onnxruntime run of the model on its prepared 300 x 300 input (1 thread): what no
    node around it can go below."""
    rgb, _ = scene()
    detector = load_detector(MODELS[precision], 0.6, 0.45, ["person"], 1)
    x = cv2.resize(rgb, (300, 300), interpolation=cv2.INTER_LINEAR)[None]
    for _ in range(5):
        detector.session.run(None, {detector.input_name: x})
    cpu0 = time.process_time()
    for _ in range(repeats):
        detector.session.run(None, {detector.input_name: x})
    return (time.process_time() - cpu0) * 1000.0 / repeats


def frame_time(threads: int, precision: str = PRECISION, repeats: int = 60) -> tuple[float, float]:
    """(median wall ms, mean CPU ms) of detect + track + depth for one frame (the median resists the
    host's stalls; the CPU time shows the cost without the other processes' share of the cores)."""
    rgb, depth = scene()
    pipeline = PersonPipeline(load_detector(MODELS[precision], 0.6, 0.45, ["person"], threads), ByteTracker())
    k = (580.0, 580.0, 319.5, 239.5)
    for _ in range(5):
        pipeline.process(rgb, depth, k)
    times = []
    cpu0 = time.process_time()
    for _ in range(repeats):
        t0 = time.perf_counter()
        persons = pipeline.process(rgb, depth, k)
        times.append((time.perf_counter() - t0) * 1000.0)
    cpu = (time.process_time() - cpu0) * 1000.0 / repeats
    assert len(persons) == 2, persons
    return float(np.median(times)), cpu


def _cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def node_at_15_fps() -> dict:
    """The node process fed at 15 fps beside its middleware floor, an empty lifecycle twin with the same
    subscriptions (read from the graph: topics, types, QoS) fed the same messages in the same window:
    latency p50 / p95 (ms), each process's % of a core, messages and frames."""
    from sensor_msgs.msg import CameraInfo, Image

    from dec_common.floor_node import floor_command, node_subscriptions
    from dec_common.lifecycle_client import LifecycleClient
    from dec_common.qos import SENSOR_QOS
    from dec_common.testing import NodeProcess, RosHarness, wait_for
    from dec_interfaces.msg import PersonDetection

    rgb, depth = scene()
    mm = (depth * 1000).astype(np.uint16)
    latencies = []
    with NodeProcess.module("person_detection.person_detection_node",
                            ros_args=["-p", f"model_precision:={PRECISION}"]) as proc, RosHarness() as harness:
        node = harness.make_node("person_detection_bench")
        clock = node.get_clock()

        def on_data(msg):
            sent = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
            latencies.append(clock.now().nanoseconds * 1e-9 - sent)

        node.create_subscription(PersonDetection, "/person_detection/data", on_data, 50)
        color = node.create_publisher(Image, "/naoqi_driver/camera/front/image_raw", SENSOR_QOS)
        depth_pub = node.create_publisher(Image, "/naoqi_driver/camera/depth/image_raw", SENSOR_QOS)
        info = node.create_publisher(CameraInfo, "/naoqi_driver/camera/front/camera_info", SENSOR_QOS)
        client = LifecycleClient(node, "/person_detection")
        assert client.wait_for_services(30.0), proc.output()
        assert client.change_state("configure", timeout=60.0), proc.output()
        assert client.change_state("activate", timeout=30.0), proc.output()
        assert wait_for(lambda: color.get_subscription_count() and depth_pub.get_subscription_count(), 10.0)
        subs: list = []

        def graph_has_inputs() -> bool:     # colour, depth and camera info
            subs[:] = node_subscriptions(node, "person_detection")
            return len(subs) >= 3

        assert wait_for(graph_has_inputs, 10.0), subs
        with NodeProcess(floor_command("person_detection_floor", subs)) as twin:
            assert wait_for(lambda: color.get_subscription_count() == 2 and depth_pub.get_subscription_count() == 2
                            and info.get_subscription_count() == 2, 30.0), twin.output()
            k = [580.0, 0.0, 319.5, 0.0, 580.0, 239.5, 0.0, 0.0, 1.0]

            def send():
                stamp = clock.now().to_msg()
                ci = CameraInfo(width=640, height=480, k=k)
                ci.header.stamp = stamp
                info.publish(ci)
                depth_pub.publish(Image(header=ci.header, height=480, width=640, encoding="16UC1", step=1280,
                                        data=mm.tobytes()))
                color.publish(Image(header=ci.header, height=480, width=640, encoding="rgb8", step=1920,
                                    data=rgb.tobytes()))

            for _ in range(int(FPS * 2)):                # warm-up: tracks confirmed, caches filled
                send()
                time.sleep(1.0 / FPS)
            latencies.clear()
            cpu0, twin0, t0 = _cpu_seconds(proc.pid), _cpu_seconds(twin.pid), time.monotonic()
            frames, next_t = 0, time.monotonic()
            while time.monotonic() - t0 < SECONDS:
                send()
                frames += 1
                next_t += 1.0 / FPS
                time.sleep(max(0.0, next_t - time.monotonic()))
            elapsed = time.monotonic() - t0
            cpu = (_cpu_seconds(proc.pid) - cpu0) / elapsed * 100.0
            floor = (_cpu_seconds(twin.pid) - twin0) / elapsed * 100.0
        time.sleep(0.5)
        client.change_state("deactivate", timeout=10.0)
    ms = np.array(latencies) * 1000.0
    return {"p50": float(np.percentile(ms, 50)), "p95": float(np.percentile(ms, 95)), "cpu": cpu, "floor": floor,
            "messages": len(ms), "frames": frames, "floor_topics": [sub[0] for sub in subs]}


def main():
    floors = {precision: model_floor(precision) for precision in MODELS}
    (one, one_cpu), (two, _) = frame_time(1), frame_time(2)
    _, float_cpu = frame_time(1, "float")
    run = node_at_15_fps()
    p50, p95, cpu, floor, messages, frames = (run[key] for key in ("p50", "p95", "cpu", "floor", "messages",
                                                                    "frames"))
    print(f"# {messages} messages for {frames} frames at {FPS:.0f} fps; node {cpu:.1f} % of a core beside its "
          f"floor {floor:.1f} % (empty twin on {', '.join(run['floor_topics'])})", flush=True)
    rows = [{"name": f"person model floor ({precision}): onnxruntime CPU per frame, 1 thread", "value": ms,
             "unit": "ms", "target": "-", "ok": True} for precision, ms in floors.items()]
    print(json.dumps(rows + [
        {"name": "person detection + tracking CPU time per 640x480 frame, 1 thread, float", "value": float_cpu,
         "unit": "ms", "target": "-", "ok": True},
        {"name": f"person detection + tracking per 640x480 frame, 1 thread, {PRECISION}", "value": one,
         "unit": "ms", "target": "-", "ok": True},
        {"name": f"person detection + tracking CPU time per 640x480 frame, 1 thread, {PRECISION}",
         "value": one_cpu, "unit": "ms", "target": "-", "ok": True},
        {"name": f"person detection + tracking per 640x480 frame, 2 threads, {PRECISION}", "value": two,
         "unit": "ms", "target": "-", "ok": True},
        # the better of the two: on a loaded host the second thread often costs more than it gives
        {"name": f"person detection throughput on 2 cores ({1 if one <= two else 2} thread)",
         "value": 1000.0 / min(one, two), "unit": "fps", "target": ">= 30", "ok": bool(1000.0 / min(one, two) >= 30)},
        {"name": "person_detection latency image stamp -> message, p50 at 15 fps", "value": p50, "unit": "ms",
         "target": "-", "ok": True},
        {"name": "person_detection latency image stamp -> message, p95 at 15 fps", "value": p95, "unit": "ms",
         "target": "< 60", "ok": bool(p95 < 60)},
        {"name": f"person_detection CPU at 15 fps ({PRECISION})", "value": cpu, "unit": "% of a core",
         "target": "< 35", "ok": bool(cpu < 35)},
        # the middleware floor: an empty twin with the same subscriptions, fed the same frames at the same time
        {"name": "person_detection middleware floor at 15 fps (empty twin, same subscriptions)", "value": floor,
         "unit": "% of a core", "target": "-", "ok": True},
        # beside the model floor above: what the node spends per frame in all (ROS, decoding, tracking)
        {"name": f"person_detection CPU per frame at 15 fps ({PRECISION}, beside its model floor)",
         "value": cpu / 100.0 / FPS * 1000.0, "unit": "ms", "target": "-", "ok": True},
        {"name": "person_detection middleware floor CPU per frame at 15 fps (empty twin)",
         "value": floor / 100.0 / FPS * 1000.0, "unit": "ms", "target": "-", "ok": True},
        {"name": f"person_detection CPU per frame at 15 fps above its middleware floor ({PRECISION})",
         "value": (cpu - floor) / 100.0 / FPS * 1000.0, "unit": "ms", "target": "-", "ok": True},
        {"name": "person_detection messages per frame at 15 fps", "value": messages / max(frames, 1),
         "unit": "ratio", "target": "-", "ok": True},
    ]))


if __name__ == "__main__":
    main()
