"""dec topic list|info|echo|pub|hz."""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections import deque
from typing import Any, Optional

from ._common import (
    EXIT_FAIL,
    EXIT_OK,
    EXIT_USAGE,
    CliError,
    add_graph_verbs,
    add_subverbs,
    cli_node,
    dump,
    fill,
    format_message,
    get_type,
    print_names,
    truncate,
)

HELP = "topics"
USAGE = "dec topic list|echo|pub|hz|info"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    verbs = add_subverbs(parser, ("list", "info", "echo", "pub", "hz"))
    info, pub = add_graph_verbs(verbs, "topic", "message_type", "values", info="info", send="pub", hidden="topics")
    info.add_argument("-v", "--verbose", action="store_true")
    p = verbs["echo"]
    p.add_argument("topic")
    p.add_argument("message_type", nargs="?")
    p.add_argument("--once", action="store_true")
    p.add_argument("--times", type=int, default=0, help="exit after this many messages")
    p.add_argument("--field", default="", help="print only this (dotted) field")
    p.add_argument("--timeout", type=float, default=0.0, help="give up after this many seconds")
    p.add_argument("--wait", type=float, default=5.0, help="seconds to wait for a publisher to learn the type")
    p.add_argument("--truncate-length", type=int, default=128)
    p.add_argument("--full-length", action="store_true")
    _add_qos(p)
    p = pub
    p.add_argument("-1", "--once", action="store_true")
    p.add_argument("-t", "--times", type=int, default=None)
    p.add_argument("-r", "--rate", type=float, default=1.0)
    p.add_argument("-w", "--wait-matching-subscriptions", type=int, default=None)
    p.add_argument("--max-wait", type=float, default=5.0, help="seconds to wait for subscribers")
    p.add_argument("--keep-alive", type=float, default=0.3)
    _add_qos(p)
    p = verbs["hz"]
    p.add_argument("topic")
    p.add_argument("message_type", nargs="?")
    p.add_argument("--window", "-w", type=int, default=10000)
    p.add_argument("--duration", type=float, default=None, help="stop after this many seconds")
    p.add_argument("--wait", type=float, default=5.0)
    _add_qos(p)


def _add_qos(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--qos-reliability", choices=("reliable", "best_effort"))
    parser.add_argument("--qos-durability", choices=("volatile", "transient_local"))


def main(args: argparse.Namespace) -> int:
    with cli_node() as cli:
        if args.verb == "list":
            cli.settle(args.spin_time)
            print_names(cli.topics(args.include_hidden_topics), args.show_types)
            return EXIT_OK
        if args.verb == "info":
            return _info(cli, args)
        if args.verb == "echo":
            return _echo(cli, args)
        if args.verb == "pub":
            return _pub(cli, args)
        if args.verb == "hz":
            return _hz(cli, args)
    return EXIT_USAGE


# ---------------------------------------------------------------------- info
def _info(cli, args: argparse.Namespace) -> int:
    cli.settle(args.spin_time, until=lambda: args.topic in cli.topics(True))
    types = cli.topics(True).get(args.topic)
    if not types:
        raise CliError(f"unknown topic '{args.topic}'")

    def endpoints():
        return (cli.node.get_publishers_info_by_topic(args.topic),
                cli.node.get_subscriptions_info_by_topic(args.topic))

    # endpoint owners are known only once the node's discovery info has arrived too
    cli.settle(args.spin_time, until=lambda: all(i.node_name != "_NODE_NAME_UNKNOWN_"
                                                 for group in endpoints() for i in group))
    pubs, subs = endpoints()
    print(f"Type: {', '.join(types)}")
    print(f"Publisher count: {len(pubs)}")
    if args.verbose:
        _print_endpoints(pubs)
    print(f"Subscription count: {len(subs)}")
    if args.verbose:
        _print_endpoints(subs)
    return EXIT_OK


def _print_endpoints(infos) -> None:
    for info in infos:
        qos = info.qos_profile
        print(f"\n  Node name: {info.node_name}\n  Node namespace: {info.node_namespace}\n"
              f"  Topic type: {info.topic_type}\n  Endpoint type: {info.endpoint_type.name}\n"
              f"  QoS profile:\n    Reliability: {qos.reliability.name}\n    History (Depth): "
              f"{qos.history.name} ({qos.depth})\n    Durability: {qos.durability.name}")
    if infos:
        print()


# ---------------------------------------------------------------------- subscribing: echo, hz
def _qos_for(cli, topic: str, args: argparse.Namespace):
    """Match the publishers' QoS like ros2 topic echo: best effort if any publisher is best effort."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    qos = QoSProfile(depth=10)
    infos = cli.node.get_publishers_info_by_topic(topic)
    if args.qos_reliability:
        qos.reliability = ReliabilityPolicy.BEST_EFFORT if args.qos_reliability == "best_effort" \
            else ReliabilityPolicy.RELIABLE
    elif infos and any(i.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT for i in infos):
        qos.reliability = ReliabilityPolicy.BEST_EFFORT
    if args.qos_durability:
        qos.durability = DurabilityPolicy.TRANSIENT_LOCAL if args.qos_durability == "transient_local" \
            else DurabilityPolicy.VOLATILE
    elif infos and all(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for i in infos):
        qos.durability = DurabilityPolicy.TRANSIENT_LOCAL
    return qos


def _resolve_type(cli, topic: str, given: Optional[str], wait: float) -> Any:
    if given:
        return get_type(given)
    found = cli.wait_for_topic_type(topic, wait)
    if not found:
        raise CliError(f"could not determine the type for '{topic}' (no publisher seen in {wait:.0f} s); "
                       f"pass it: dec topic echo {topic} pkg/msg/Type")
    return get_type(found)


def _echo(cli, args: argparse.Namespace) -> int:
    cls = _resolve_type(cli, args.topic, args.message_type, args.wait)
    qos = _qos_for(cli, args.topic, args)
    received = []
    limit = None if args.full_length else args.truncate_length

    def on_msg(msg):
        received.append(msg)
        if (args.once and len(received) > 1) or (args.times and len(received) > args.times):
            return
        if args.field:
            value = msg
            for part in args.field.split("."):
                value = getattr(value, part)
            from dec_common.messages import message_to_dict
            print(dump(truncate(message_to_dict(value), limit)))
        else:
            print(format_message(msg, limit))
        print("---", flush=True)

    cli.node.create_subscription(cls, args.topic, on_msg, qos)
    deadline = time.monotonic() + args.timeout if args.timeout else None
    while True:
        if args.once and received:
            return EXIT_OK
        if args.times and len(received) >= args.times:
            return EXIT_OK
        if deadline is not None and time.monotonic() > deadline:
            if args.once or args.times:
                print(f"no message on {args.topic} within {args.timeout:.1f} s", file=sys.stderr)
                return EXIT_FAIL
            return EXIT_OK
        time.sleep(0.01)


def _hz(cli, args: argparse.Namespace) -> int:
    cls = _resolve_type(cli, args.topic, args.message_type, args.wait)
    qos = _qos_for(cli, args.topic, args)
    stamps: deque = deque(maxlen=args.window + 1)
    cli.node.create_subscription(cls, args.topic, lambda _m: stamps.append(time.monotonic()), qos)
    end = time.monotonic() + args.duration if args.duration else None
    last_print = time.monotonic()
    while end is None or time.monotonic() < end:
        time.sleep(0.05)
        if time.monotonic() - last_print >= 1.0:
            last_print = time.monotonic()
            _print_rate(stamps)
    _print_rate(stamps)
    return EXIT_OK


def _print_rate(stamps) -> None:
    values = list(stamps)
    if len(values) < 2:
        print("no new messages", flush=True)
        return
    deltas = [b - a for a, b in zip(values, values[1:])]
    mean = statistics.mean(deltas)
    std = statistics.pstdev(deltas)
    print(f"average rate: {1.0 / mean:.3f}\n\tmin: {min(deltas):.3f}s max: {max(deltas):.3f}s "
          f"std dev: {std:.5f}s window: {len(values)}", flush=True)


# ---------------------------------------------------------------------- pub
def _pub(cli, args: argparse.Namespace) -> int:
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    cls = get_type(args.message_type)
    msg = fill(cls, args.values)
    qos = QoSProfile(depth=10)
    if args.qos_reliability == "best_effort":
        qos.reliability = ReliabilityPolicy.BEST_EFFORT
    if args.qos_durability == "transient_local":
        qos.durability = DurabilityPolicy.TRANSIENT_LOCAL
    pub = cli.node.create_publisher(cls, args.topic, qos)
    times = 1 if args.once else args.times
    wait_subs = args.wait_matching_subscriptions
    if wait_subs is None:
        wait_subs = 1 if times else 0
    end = time.monotonic() + args.max_wait
    while pub.get_subscription_count() < wait_subs and time.monotonic() < end:
        time.sleep(0.02)
    print("publisher: beginning loop")
    count = 0
    period = 1.0 / args.rate if args.rate > 0 else 0.0
    next_t = time.monotonic()
    while times is None or times == 0 or count < times:
        if "header" in msg.get_fields_and_field_types() and args.values and "auto" in args.values:
            msg = fill(cls, args.values)
        pub.publish(msg)
        count += 1
        print(f"publishing #{count}: {format_message(msg, 16).replace(chr(10), ' ')}\n", flush=True)
        if times and count >= times:
            break
        next_t += period
        time.sleep(max(0.0, next_t - time.monotonic()))
    time.sleep(args.keep_alive)  # reliable delivery of the last message before the publisher goes away
    return EXIT_OK
