"""dec bag record|play|info: the command line of the bag library (dec_launch.bag)."""
from __future__ import annotations

import argparse
import sys
import threading
import time
from pathlib import Path

from ._common import EXIT_OK, CliError, add_subverbs, cli_node

HELP = "rosbag2 bags (mcap, sqlite3)"
USAGE = "dec bag record|play|info"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    verbs = add_subverbs(parser, ("record", "play", "info"))
    p = verbs["record"]
    p.add_argument("topics", nargs="*")
    p.add_argument("-a", "--all", action="store_true")
    p.add_argument("-o", "--output", default=None)
    p.add_argument("-s", "--storage", choices=("mcap", "sqlite3"), default="mcap")
    p.add_argument("--compress", action="store_true", help="zstd chunk compression (mcap)")
    p.add_argument("--duration", type=float, default=None, help="stop after this many seconds")
    p.add_argument("--max-wait", type=float, default=5.0, help="seconds to wait for the topics to appear")
    p = verbs["play"]
    p.add_argument("bag_path")
    p.add_argument("-r", "--rate", type=float, default=1.0)
    p.add_argument("-l", "--loop", action="store_true")
    p.add_argument("--topics", nargs="+", default=None)
    p.add_argument("-m", "--remap", nargs="+", default=[], metavar="FROM:=TO",
                   help="publish the bag's topic FROM as TO (e.g. a robot bag's camera topics)")
    p.add_argument("--start-offset", type=float, default=0.0)
    p.add_argument("--clock", type=float, nargs="?", const=40.0, default=None,
                   help="publish /clock at this rate in Hz (default 40 when given)")
    p.add_argument("--wait-for-subscribers", type=float, default=0.5,
                   help="longest wait (s) for a subscriber on every topic before playing")
    verbs["info"].add_argument("bag_path")


def main(args: argparse.Namespace) -> int:
    from .. import bag
    try:
        if args.verb == "info":
            print(bag.info_text(args.bag_path))
            return EXIT_OK
        if args.verb == "record":
            return _record(args)
        return _play(args)
    except bag.BagError as exc:
        raise CliError(str(exc)) from None


def _record(args: argparse.Namespace) -> int:
    from ..bag import BagRecorder
    if not args.all and not args.topics:
        raise CliError("name the topics to record, or pass --all")
    output = Path(args.output or time.strftime("rosbag2_%Y_%m_%d-%H_%M_%S"))
    with cli_node("dec_bag_record") as cli:
        recorder = BagRecorder(cli.node, output, None if args.all else args.topics, args.storage,
                               compress=args.compress)
        print(f"[dec bag] recording to {output} ({args.storage}); Ctrl-C to stop", flush=True)
        end = time.monotonic() + args.duration if args.duration else None
        warned = time.monotonic() + args.max_wait
        try:
            while end is None or time.monotonic() < end:
                time.sleep(0.05)
                if warned and time.monotonic() > warned:
                    warned = 0
                    for topic in recorder.missing():
                        print(f"[dec bag] waiting for topic {topic} (no publisher yet)", flush=True)
        except KeyboardInterrupt:
            pass
        counts = recorder.close()
    print(f"[dec bag] recorded {sum(counts.values())} messages on {len(counts)} topics to {output}")
    return EXIT_OK


def _play(args: argparse.Namespace) -> int:
    from ..bag import BagPlayer, parse_remaps
    # an executor thread would cost the player's timing precision: this node only publishes
    with cli_node("dec_bag_play", spin=False) as cli:
        player = BagPlayer(cli.node, args.bag_path, rate=args.rate, topics=args.topics,
                           start_offset=args.start_offset, loop=args.loop, clock_hz=args.clock,
                           remap=parse_remaps(args.remap))
        player.wait_for_subscribers(args.wait_for_subscribers)
        stop = threading.Event()
        try:
            stats = player.play(stop)
            if not player.wait_for_acknowledgements(2.0):
                print("[dec bag] some subscribers did not acknowledge every message within 2 s", file=sys.stderr)
        except KeyboardInterrupt:
            stop.set()
            return 130
        finally:
            player.close()
    errors = sorted(stats.timing_errors)
    if errors:
        p95 = errors[int(0.95 * (len(errors) - 1))]
        print(f"[dec bag] published {sum(stats.published.values())} messages; timing error p95 "
              f"{p95 * 1000:.2f} ms")
    return EXIT_OK
