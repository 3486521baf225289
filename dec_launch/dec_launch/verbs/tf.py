"""dec tf echo FROM TO: the transform between two frames from /tf and /tf_static (tf2_echo's output)."""
from __future__ import annotations

import argparse
import math
import sys
import time

from ._common import EXIT_FAIL, EXIT_OK, CliError, add_subverbs, cli_node

HELP = "transforms on /tf and /tf_static"
USAGE = "dec tf echo FROM TO [--rate HZ] [--times N] [--timeout S]"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    verbs = add_subverbs(parser, ("echo",))
    p = verbs["echo"]
    p.add_argument("source_frame", help="the frame the pose is given in, e.g. map")
    p.add_argument("target_frame", help="the frame whose pose is printed, e.g. base_footprint")
    p.add_argument("--rate", type=float, default=1.0, help="prints per second")
    p.add_argument("--times", type=int, default=0, help="exit after this many prints (0: until Ctrl-C)")
    p.add_argument("--timeout", type=float, default=5.0, help="give up when nothing connects them this long")


def _rpy(q) -> tuple[float, float, float]:
    x, y, z, w = q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


def main(args: argparse.Namespace) -> int:
    from dec_common.qos import COMMAND_QOS, LATCHED_QOS
    from dec_common.transforms import TransformBuffer, TransformError, add_tf_message
    try:
        from tf2_msgs.msg import TFMessage
    except ImportError:
        raise CliError("tf2_msgs is not built (run tools/setup.sh)") from None
    if args.rate <= 0:
        raise CliError("--rate must be > 0")
    buffer = TransformBuffer(cache_time=10.0, tolerance=1.0)
    with cli_node() as cli:
        cli.node.create_subscription(TFMessage, "/tf", lambda m: add_tf_message(buffer, m.transforms), COMMAND_QOS)
        cli.node.create_subscription(TFMessage, "/tf_static", lambda m: add_tf_message(buffer, m.transforms, True),
                                     LATCHED_QOS)
        printed, last_ok = 0, time.monotonic()
        while True:
            try:
                t = buffer.lookup(args.source_frame, args.target_frame)
            except TransformError as exc:
                if time.monotonic() - last_ok > args.timeout:
                    print(f"no transform from '{args.source_frame}' to '{args.target_frame}': {exc}", file=sys.stderr)
                    return EXIT_FAIL
                time.sleep(0.05)
                continue
            last_ok = time.monotonic()
            roll, pitch, yaw = _rpy(t.rotation)
            print(f"At time {time.time():.3f}\n"
                  f"- Translation: [{t.translation[0]:.3f}, {t.translation[1]:.3f}, {t.translation[2]:.3f}]\n"
                  f"- Rotation: in Quaternion [{t.rotation[0]:.3f}, {t.rotation[1]:.3f}, {t.rotation[2]:.3f}, "
                  f"{t.rotation[3]:.3f}]\n"
                  f"- Rotation: in RPY (degree) [{math.degrees(roll):.3f}, {math.degrees(pitch):.3f}, "
                  f"{math.degrees(yaw):.3f}]", flush=True)
            printed += 1
            if args.times and printed >= args.times:
                return EXIT_OK
            time.sleep(1.0 / args.rate)
