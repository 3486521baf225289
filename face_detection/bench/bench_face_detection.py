"""Benchmark: face_detection (mediapipe) time per 640x480 frame with 0, 1 and 3 faces (in process), and the
node as a process fed 15 fps of 640x480 images with 2 faces: image-to-message latency and CPU."""
import json
import os
import sys
import time
from pathlib import Path

import cv2
import numpy as np

FRAMES = 40
NODE_SECONDS = 12.0


def photo_faces() -> list[np.ndarray]:
    """Head-and-shoulder cut-outs of the shipped photos (scikit-image astronaut, matplotlib Grace Hopper)."""
    import matplotlib
    from skimage import data
    hopper = cv2.imread(str(Path(matplotlib.get_data_path()) / "sample_data" / "grace_hopper.jpg"))[:, :, ::-1]
    return [data.astronaut()[:300, 100:360], np.ascontiguousarray(hopper[:420, 40:470]),
            np.ascontiguousarray(data.astronaut()[:300, 100:360][:, ::-1])]


def scene(n_faces: int) -> np.ndarray:
    """A 640x480 frame with ``n_faces`` visitors side by side (faces about 55-75 px wide)."""
    rng = np.random.default_rng(n_faces)
    img = (rng.normal(120, 12, (480, 640, 3))).clip(0, 255).astype(np.uint8)
    for i, cut in enumerate(photo_faces()[:n_faces]):
        part = cv2.resize(np.ascontiguousarray(cut), (180, 200))
        x = 20 + i * 210
        img[60:260, x:x + 180] = part
    return img


def per_frame_times(n_faces: int) -> tuple[float, float, int, float]:
    """(median ms, p95 ms, faces found, mean CPU ms) of FacePipeline.process over FRAMES frames (the median:
    other programs on a shared machine stretch single frames; the CPU time per frame is what a loaded
    machine changes least)."""
    from face_detection.pipeline import FacePipeline, PipelineSettings
    pipe = FacePipeline(PipelineSettings(require_person_detection=False))
    img = scene(n_faces)
    for _ in range(5):
        found = pipe.process(img)
    times = []
    cpu0 = time.process_time()
    for _ in range(FRAMES):
        t0 = time.perf_counter()
        found = pipe.process(img)
        times.append((time.perf_counter() - t0) * 1000.0)
    cpu = (time.process_time() - cpu0) / FRAMES * 1000.0
    pipe.close()
    return float(np.median(times)), float(np.percentile(times, 95)), len(found), cpu


def cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def node_latency_and_cpu() -> tuple[float, float, float, int]:
    """(p50 ms, p95 ms, % of one core, messages) for the node at 15 fps with 2 faces."""
    from builtin_interfaces.msg import Time
    from sensor_msgs.msg import Image
    from std_msgs.msg import Header

    from dec_common.qos import RELIABLE_SENSOR_QOS, SENSOR_QOS
    from dec_common.testing import NodeProcess, RosHarness, bring_up, ros_env, wait_for
    from dec_interfaces.msg import FaceDetection

    img = scene(2)
    args = ["-p", "require_person_detection:=false", "-p", "use_depth:=false"]
    with NodeProcess.module("face_detection.face_detection_node", ros_args=args, env=ros_env()) as proc, \
            RosHarness() as harness:
        node = harness.make_node("face_bench")
        latencies, faces = [], []

        def on_faces(msg):
            now = time.time()
            latencies.append((now - (msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9)) * 1000.0)
            faces.append(len(msg.faces))

        node.create_subscription(FaceDetection, "/face_detection/data", on_faces, RELIABLE_SENSOR_QOS)
        pub = node.create_publisher(Image, "/naoqi_driver/camera/front/image_raw", SENSOR_QOS)
        bring_up(node, "/face_detection", timeout=60.0)
        if not wait_for(lambda: pub.get_subscription_count() > 0, 20.0):
            raise RuntimeError(proc.output())
        data = img.tobytes()

        def publish() -> None:
            t = time.time()
            pub.publish(Image(header=Header(stamp=Time(sec=int(t), nanosec=int((t % 1) * 1e9))), height=480,
                              width=640, encoding="rgb8", step=640 * 3, data=data))

        period = 1.0 / 15.0
        t_end = time.monotonic() + 2.0          # warm-up
        while time.monotonic() < t_end:
            publish()
            time.sleep(period)
        latencies.clear()
        faces.clear()
        c0, t0 = cpu_seconds(proc.pid), time.monotonic()
        next_t = t0
        while time.monotonic() - t0 < NODE_SECONDS:
            publish()
            next_t += period
            time.sleep(max(0.0, next_t - time.monotonic()))
        cpu = (cpu_seconds(proc.pid) - c0) / (time.monotonic() - t0) * 100.0
        time.sleep(0.5)
    if not latencies:
        raise RuntimeError("no face messages")
    print(f"node: {len(latencies)} messages in {NODE_SECONDS:.0f} s, faces per message {np.mean(faces):.2f}",
          file=sys.stderr)
    return float(np.percentile(latencies, 50)), float(np.percentile(latencies, 95)), cpu, len(latencies)


def main() -> None:
    results = []
    for n in (0, 1, 3):
        median, p95, found, cpu = per_frame_times(n)
        print(f"{n} faces: {median:.1f} ms median, {p95:.1f} ms p95, {found} found, {cpu:.1f} ms CPU",
              file=sys.stderr)
        entry = {"name": f"face_detection median time per 640x480 frame, {n} face(s) ({found} found)",
                 "value": median,
                 "unit": "ms", "target": "-", "ok": True}
        results.append({"name": f"face_detection CPU time per 640x480 frame, {n} face(s)", "value": cpu,
                        "unit": "ms", "target": "-", "ok": True})
        if n == 3:
            entry.update(target="<= 40 (25 fps)", ok=bool(median <= 40.0 and found == 3))
            results.append(entry)
            results.append({"name": "face_detection frames per second, 3 faces", "value": 1000.0 / median,
                            "unit": "fps", "target": ">= 25", "ok": bool(1000.0 / median >= 25.0)})
        else:
            results.append(entry)
    p50, p95, cpu, count = node_latency_and_cpu()
    results += [
        {"name": "face_detection latency image to message, p50 (15 fps, 2 faces)", "value": p50, "unit": "ms",
         "target": "-", "ok": True},
        {"name": "face_detection latency image to message, p95 (15 fps, 2 faces)", "value": p95, "unit": "ms",
         "target": "< 60", "ok": bool(p95 < 60.0)},
        {"name": "face_detection CPU at 15 fps, 2 faces", "value": cpu, "unit": "% of a core",
         "target": "< 40", "ok": bool(cpu < 40.0)},
        {"name": "face_detection messages per second at 15 fps input", "value": count / NODE_SECONDS,
         "unit": "Hz", "target": "-", "ok": True},
    ]
    print(json.dumps(results))


if __name__ == "__main__":
    main()
