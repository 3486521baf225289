"""Benchmark: the attention controller against the simulated Pepper: controller loop rate, and the time
from activation until a visitor standing off-centre is centred in the image (camera at 15 fps)."""
import json
import math
import sys
import tempfile
import time

from dec_common.testing import NodeProcess, RosHarness, bring_up, ros_env, wait_for
from dec_interfaces.msg import AttentionState, FaceDetection

CX, CY = 319.5, 239.5
TRIALS = 3


def centring_trial(out: str) -> tuple[float, float]:
    """(seconds to centre the visitor, controller state rate in Hz) for one fresh bridge + controller."""
    bridge = ["-p", "scenario:=off_centre_visitor", "-p", "camera_fps:=15.0", "-p", "laser_rate:=0.0",
              "-p", f"output_dir:={out}"]
    attention = ["-p", "start_mode:=social", "-p", "interface_overrides:=[faces=sim/face_detection/data]"]
    with NodeProcess.module("naoqi_bridge.naoqi_bridge_node", ros_args=bridge, env=ros_env()), \
            NodeProcess.module("overt_attention.overt_attention_node", ros_args=attention, env=ros_env()), \
            RosHarness() as harness:
        node = harness.make_node("attention_bench")
        seen = {"faces": None}
        states: list[float] = []
        node.create_subscription(FaceDetection, "/sim/face_detection/data", lambda m: seen.__setitem__("faces", m), 10)
        node.create_subscription(AttentionState, "/overt_attention/state",
                                 lambda m: states.append(time.monotonic()), 100)
        bring_up(node, "/naoqi_bridge")
        if not wait_for(lambda: seen["faces"] is not None and seen["faces"].faces, 20.0):
            raise RuntimeError("the simulated visitor never appeared")

        def centred() -> bool:
            faces = seen["faces"].faces
            return bool(faces) and abs(faces[0].centroid.x - CX) < 30 and abs(faces[0].centroid.y - CY) < 40

        bring_up(node, "/overt_attention")
        t0 = time.monotonic()
        ok = wait_for(centred, 15.0, period=0.01)
        elapsed = time.monotonic() - t0 if ok else math.inf
        states.clear()
        time.sleep(5.0)
        rate = (len(states) - 1) / (states[-1] - states[0]) if len(states) > 1 else 0.0
        return elapsed, rate


def main() -> None:
    times, rates = [], []
    for _ in range(TRIALS):
        with tempfile.TemporaryDirectory() as out:
            t, r = centring_trial(out)
        times.append(t)
        rates.append(r)
        print(f"centred in {t:.2f} s, controller {r:.1f} Hz", file=sys.stderr)
    worst = max(times)
    print(json.dumps([
        {"name": "overt_attention controller loop rate (sim, worst of 3)", "value": min(rates), "unit": "Hz",
         "target": ">= 20", "ok": bool(min(rates) >= 20.0)},
        {"name": "time to centre an off-centre visitor (sim, worst of 3)", "value": worst, "unit": "s",
         "target": "< 2", "ok": bool(worst < 2.0)},
    ]))


if __name__ == "__main__":
    main()
