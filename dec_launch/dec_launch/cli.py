"""`dec`: the ros2 command line for a workspace without ros2cli. Same verbs, arguments and YAML syntax.

  dec run PKG EXEC [args]            dec launch PROFILE [--set node.param=value]
  dec node list|info                 dec topic list|echo|pub|hz|info
  dec service list|type|call         dec action list|info|send_goal [--feedback]
  dec lifecycle nodes|get|set|list   dec param list|get|set|dump
  dec interface show|list            dec bag record|play|info
"""
from __future__ import annotations

import argparse
import math
import os
import signal
import statistics
import sys
import threading
import time
from collections import deque
from typing import Any, Optional

import yaml

EXIT_OK, EXIT_FAIL, EXIT_USAGE = 0, 1, 2


class CliError(Exception):
    """A user-facing error: printed without a traceback, exit code 1."""


def _dump(data: Any) -> str:
    return yaml.safe_dump(data, sort_keys=False, default_flow_style=False, allow_unicode=True).rstrip()


def _truncate(data: Any, limit: Optional[int]) -> Any:
    if limit is None:
        return data
    if isinstance(data, dict):
        return {k: _truncate(v, limit) for k, v in data.items()}
    if isinstance(data, list):
        items = [_truncate(v, limit) for v in data[:limit]]
        return items + ["..."] if len(data) > limit else items
    if isinstance(data, str) and len(data) > limit:
        return data[:limit] + "..."
    return data


def format_message(msg: Any, truncate: Optional[int] = 128) -> str:
    from dec_common.messages import message_to_dict
    return _dump(_truncate(message_to_dict(msg), truncate))


def _get_type(name: str) -> Any:
    from dec_common.messages import MessageError, get_interface
    try:
        return get_interface(name)
    except MessageError as exc:
        raise CliError(str(exc)) from None


def _fill(cls: Any, text: str) -> Any:
    from dec_common.messages import MessageError, message_from_yaml
    try:
        return message_from_yaml(cls, text)
    except MessageError as exc:
        raise CliError(f"{exc}") from None


def _type_string(cls: Any) -> str:
    from dec_common.messages import type_name
    return type_name(cls)


# ====================================================================== run / launch
def cmd_run(args: argparse.Namespace) -> int:
    from .executables import NotFoundError, find_executable
    try:
        path = find_executable(args.package, args.executable)
    except NotFoundError as exc:
        raise CliError(str(exc)) from None
    argv = [str(path), *args.argv]
    os.execv(argv[0], argv)
    return EXIT_FAIL  # not reached


def cmd_launch(args: argparse.Namespace) -> int:
    from .launcher import Launcher
    from .profile import ProfileError, load_profile, parse_set
    try:
        profile = load_profile(args.profile, parse_set(args.set))
    except (ProfileError, FileNotFoundError) as exc:
        raise CliError(str(exc)) from None
    launcher = Launcher(profile, run_dir=args.run_dir, echo=not args.quiet)
    return launcher.run(duration=args.duration)


# ====================================================================== node
def cmd_node(args: argparse.Namespace) -> int:
    from .graph import CliNode, split_node_name
    with CliNode() as cli:
        if args.verb == "list":
            cli.settle(args.spin_time)
            for name in cli.nodes():
                print(name)
            return EXIT_OK
        fqn = args.node if args.node.startswith("/") else "/" + args.node

        def known() -> bool:
            # the node's endpoints follow its name: wait for its parameter services
            if fqn not in cli.nodes():
                return False
            try:
                return bool(cli.node.get_service_names_and_types_by_node(*split_node_name(fqn)))
            except Exception:
                return False

        cli.settle(args.spin_time, until=known)
        time.sleep(0.3)  # endpoints follow the participant
        if fqn not in cli.nodes():
            raise CliError(f"unable to find node '{fqn}'")
        name, ns = split_node_name(fqn)
        node = cli.node
        print(fqn)

        def section(title, items):
            print(f"  {title}:")
            for topic, types in sorted(items):
                print(f"    {topic}: {', '.join(types)}")

        pubs = node.get_publisher_names_and_types_by_node(name, ns)
        subs = node.get_subscriber_names_and_types_by_node(name, ns)
        srvs = node.get_service_names_and_types_by_node(name, ns)
        clis = node.get_client_names_and_types_by_node(name, ns)
        hidden = "/_action/"
        section("Subscribers", [s for s in subs if hidden not in s[0]])
        section("Publishers", [p for p in pubs if hidden not in p[0]])
        section("Service Servers", [s for s in srvs if hidden not in s[0]])
        section("Service Clients", [c for c in clis if hidden not in c[0]])
        section("Action Servers", [(s[0][: -len("/_action/send_goal")], [t.replace("_SendGoal", "") for t in s[1]])
                                   for s in srvs if s[0].endswith("/_action/send_goal")])
        section("Action Clients", [(c[0][: -len("/_action/send_goal")], [t.replace("_SendGoal", "") for t in c[1]])
                                   for c in clis if c[0].endswith("/_action/send_goal")])
    return EXIT_OK


# ====================================================================== topic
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


def _resolve_topic_type(cli, topic: str, given: Optional[str], wait: float) -> Any:
    if given:
        return _get_type(given)
    found = cli.wait_for_topic_type(topic, wait)
    if not found:
        raise CliError(f"could not determine the type for '{topic}' (no publisher seen in {wait:.0f} s); "
                       f"pass it: dec topic echo {topic} pkg/msg/Type")
    return _get_type(found)


def cmd_topic(args: argparse.Namespace) -> int:
    from .graph import CliNode
    with CliNode() as cli:
        if args.verb == "list":
            cli.settle(args.spin_time)
            for name, types in sorted(cli.topics(args.include_hidden_topics).items()):
                print(f"{name} [{', '.join(types)}]" if args.show_types else name)
            return EXIT_OK
        if args.verb == "info":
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
        if args.verb == "echo":
            return _topic_echo(cli, args)
        if args.verb == "pub":
            return _topic_pub(cli, args)
        if args.verb == "hz":
            return _topic_hz(cli, args)
    return EXIT_USAGE


def _print_endpoints(infos) -> None:
    for info in infos:
        qos = info.qos_profile
        print(f"\n  Node name: {info.node_name}\n  Node namespace: {info.node_namespace}\n"
              f"  Topic type: {info.topic_type}\n  Endpoint type: {info.endpoint_type.name}\n"
              f"  QoS profile:\n    Reliability: {qos.reliability.name}\n    History (Depth): "
              f"{qos.history.name} ({qos.depth})\n    Durability: {qos.durability.name}")
    if infos:
        print()


def _topic_echo(cli, args) -> int:
    cls = _resolve_topic_type(cli, args.topic, args.message_type, args.wait)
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
            print(_dump(_truncate(message_to_dict(value), limit)))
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


def _topic_pub(cli, args) -> int:
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    cls = _get_type(args.message_type)
    msg = _fill(cls, args.values)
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
    print(f"publisher: beginning loop")
    count = 0
    period = 1.0 / args.rate if args.rate > 0 else 0.0
    next_t = time.monotonic()
    while times is None or times == 0 or count < times:
        if "header" in msg.get_fields_and_field_types() and args.values and "auto" in args.values:
            msg = _fill(cls, args.values)
        pub.publish(msg)
        count += 1
        print(f"publishing #{count}: {format_message(msg, 16).replace(chr(10), ' ')}\n", flush=True)
        if times and count >= times:
            break
        next_t += period
        time.sleep(max(0.0, next_t - time.monotonic()))
    time.sleep(args.keep_alive)  # reliable delivery of the last message before the publisher goes away
    return EXIT_OK


def _topic_hz(cli, args) -> int:
    cls = _resolve_topic_type(cli, args.topic, args.message_type, args.wait)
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


# ====================================================================== service
def cmd_service(args: argparse.Namespace) -> int:
    from .graph import CliNode
    with CliNode() as cli:
        if args.verb == "list":
            cli.settle(args.spin_time)
            for name, types in sorted(cli.services(args.include_hidden_services).items()):
                print(f"{name} [{', '.join(types)}]" if args.show_types else name)
            return EXIT_OK
        if args.verb == "type":
            end = time.monotonic() + args.spin_time
            while time.monotonic() < end:
                types = cli.services(True).get(args.service)
                if types:
                    print("\n".join(types))
                    return EXIT_OK
                time.sleep(0.05)
            raise CliError(f"unknown service '{args.service}'")
        srv = _get_type(args.service_type)
        request = _fill(srv.Request, args.values)
        client = cli.node.create_client(srv, args.service)
        if not client.wait_for_service(timeout_sec=args.timeout):
            raise CliError(f"service {args.service} is not available (waited {args.timeout:.0f} s)")
        print(f"requester: making request: {format_message(request, 16).replace(chr(10), ' ')}\n")
        response = _call(client, request, args.timeout)
        print("response:")
        print(format_message(response, None))
    return EXIT_OK


# ====================================================================== action
def cmd_action(args: argparse.Namespace) -> int:
    from .graph import CliNode
    with CliNode() as cli:
        if args.verb == "list":
            cli.settle(args.spin_time)
            for name, types in sorted(cli.actions().items()):
                print(f"{name} [{', '.join(types)}]" if args.show_types else name)
            return EXIT_OK
        if args.verb == "info":
            name = args.action_name
            # a node's own endpoints are known a little after the action's services are
            cli.settle(args.spin_time, until=lambda: any(_action_ends(cli, name)))
            time.sleep(0.3)                     # the other ends of a graph still being discovered
            servers, clients = _action_ends(cli, name)
            if not servers and not clients:
                raise CliError(f"unknown action '{name}'")
            print(f"Action: {name}")
            print(f"Action clients: {len(clients)}")
            for c in clients:
                print(f"    {c}")
            print(f"Action servers: {len(servers)}")
            for s in servers:
                print(f"    {s}")
            return EXIT_OK
        return _send_goal(cli, args)


def _action_ends(cli, name: str) -> tuple[list[str], list[str]]:
    """The nodes that serve ``name`` and the nodes that are its clients, from the graph."""
    from .graph import split_node_name
    servers, clients = [], []
    goal_service = f"{name}/_action/send_goal"
    for node_fqn in cli.nodes():
        n, ns = split_node_name(node_fqn)
        try:
            if any(s[0] == goal_service for s in cli.node.get_service_names_and_types_by_node(n, ns)):
                servers.append(node_fqn)
            if any(c[0] == goal_service for c in cli.node.get_client_names_and_types_by_node(n, ns)):
                clients.append(node_fqn)
        except Exception:      # the node left the graph between the two calls
            continue
    return servers, clients


def _send_goal(cli, args) -> int:
    from action_msgs.msg import GoalStatus
    from dec_common.calls import DecActionClient
    action = _get_type(args.action_type)
    goal = _fill(action.Goal, args.goal)
    client = DecActionClient(cli.node, action, args.action_name)
    print("Waiting for an action server to become available...", flush=True)
    if not client.wait_for_server(timeout_sec=args.timeout):
        raise CliError(f"action server {args.action_name} is not available (waited {args.timeout:.0f} s)")
    print("Sending goal:")
    print("   " + format_message(goal, 16).replace("\n", "\n   "), flush=True)

    def on_feedback(msg):
        print("Feedback:")
        print("    " + format_message(msg.feedback, 16).replace("\n", "\n    "), flush=True)

    goal_future = client.send_goal_async(goal, feedback_callback=on_feedback if args.feedback else None)
    handle = None
    try:
        while not goal_future.done():
            time.sleep(0.01)
        handle = goal_future.result()
        if not handle.accepted:
            print("Goal was rejected.")
            return EXIT_FAIL
        print(f"\nGoal accepted with ID: {bytes(handle.goal_id.uuid).hex()}\n", flush=True)
        result_future = handle.get_result_async()
        while not result_future.done():
            time.sleep(0.01)
    except KeyboardInterrupt:
        if handle is not None and handle.accepted:
            print("Canceling goal...", flush=True)
            cancel = handle.cancel_goal_async()
            end = time.monotonic() + 5.0
            while not cancel.done() and time.monotonic() < end:
                time.sleep(0.01)
            if cancel.done() and cancel.result().goals_canceling:
                print("Goal canceled.")
            else:
                print("Failed to cancel goal.")
        return 130
    wrapped = result_future.result()
    print("Result:")
    print("    " + format_message(wrapped.result, None).replace("\n", "\n    "))
    names = {GoalStatus.STATUS_SUCCEEDED: "SUCCEEDED", GoalStatus.STATUS_ABORTED: "ABORTED",
             GoalStatus.STATUS_CANCELED: "CANCELED"}
    print(f"\nGoal finished with status: {names.get(wrapped.status, wrapped.status)}")
    return EXIT_OK if wrapped.status == GoalStatus.STATUS_SUCCEEDED else EXIT_FAIL


# ====================================================================== lifecycle
def cmd_lifecycle(args: argparse.Namespace) -> int:
    from dec_common.lifecycle_client import LifecycleClient
    from .graph import CliNode
    with CliNode() as cli:
        if args.verb == "nodes":
            cli.settle(args.spin_time)
            for name, types in sorted(cli.services().items()):
                if name.endswith("/get_state") and "lifecycle_msgs/srv/GetState" in types:
                    print(name[: -len("/get_state")])
            return EXIT_OK
        client = LifecycleClient(cli.node, args.node_name)
        if not client.wait_for_services(args.timeout):
            raise CliError(f"node {args.node_name} has no lifecycle services (waited {args.timeout:.0f} s)")
        if args.verb == "get":
            print(client.get_state())
            return EXIT_OK
        if args.verb == "list":
            for label, tid, goal in client.available_transitions():
                print(f"- {label} [{tid}]\n\tStart: {client.get_state()}\n\tGoal: {goal}")
            return EXIT_OK
        transition = args.transition
        available = {label: tid for label, tid, _ in client.available_transitions()}
        if transition.isdigit():
            ok = client.change_state(int(transition))
        else:
            if transition not in available:
                raise CliError(f"unknown transition '{transition}' from state {client.get_state()} "
                               f"(available: {', '.join(available) or 'none'})")
            ok = client.change_state(transition)
        print("Transitioning successful" if ok else "Transitioning failed")
        return EXIT_OK if ok else EXIT_FAIL


# ====================================================================== param
def _param_client(cli, node_name: str, srv_name: str, srv_type, timeout: float):
    fqn = node_name if node_name.startswith("/") else "/" + node_name
    client = cli.node.create_client(srv_type, f"{fqn}/{srv_name}")
    if not client.wait_for_service(timeout_sec=timeout):
        raise CliError(f"node {fqn} offers no {srv_name} service (waited {timeout:.0f} s)")
    return client


def _call(client, request, timeout: float):
    """Call a service and wait for the answer (the CLI's main thread; the node spins elsewhere)."""
    future = client.call_async(request)
    end = time.monotonic() + timeout
    while not future.done() and time.monotonic() < end:
        time.sleep(0.01)
    if not future.done():
        raise CliError(f"{client.srv_name} did not answer within {timeout:.0f} s")
    return future.result()


def cmd_param(args: argparse.Namespace) -> int:
    from rcl_interfaces.srv import GetParameters, ListParameters, SetParameters
    from rclpy.parameter import Parameter, parameter_value_to_python
    from .graph import CliNode
    with CliNode() as cli:
        fqn = args.node_name if args.node_name.startswith("/") else "/" + args.node_name
        if args.verb in ("list", "dump"):
            names = _call(_param_client(cli, fqn, "list_parameters", ListParameters, args.timeout),
                          ListParameters.Request(), args.timeout).result.names
            names = sorted(names)
            if args.verb == "list":
                print(f"{fqn}:")
                for n in names:
                    print(f"  {n}")
                return EXIT_OK
            values = _call(_param_client(cli, fqn, "get_parameters", GetParameters, args.timeout),
                           GetParameters.Request(names=names), args.timeout).values
            params = {n: parameter_value_to_python(v) for n, v in zip(names, values)}
            print(_dump({fqn: {"ros__parameters": _nest(params)}}))
            return EXIT_OK
        if args.verb == "get":
            values = _call(_param_client(cli, fqn, "get_parameters", GetParameters, args.timeout),
                           GetParameters.Request(names=[args.parameter_name]), args.timeout).values
            if not values or values[0].type == 0:
                raise CliError(f"parameter not set: {args.parameter_name}")
            value = parameter_value_to_python(values[0])
            kinds = {bool: "Boolean", int: "Integer", float: "Double", str: "String"}
            kind = kinds.get(type(value), "Array")
            print(f"{kind} value is: {value}")
            return EXIT_OK
        value = yaml.safe_load(args.value) if args.value != "" else ""
        msg = Parameter(args.parameter_name, value=value).to_parameter_msg()
        results = _call(_param_client(cli, fqn, "set_parameters", SetParameters, args.timeout),
                        SetParameters.Request(parameters=[msg]), args.timeout).results
        if results and results[0].successful:
            print("Set parameter successful")
            return EXIT_OK
        reason = results[0].reason if results else "no answer"
        print(f"Set parameter failed: {reason}")
        return EXIT_FAIL


def _nest(flat: dict) -> dict:
    """'a.b.c' keys -> nested mappings, as params files write them."""
    out: dict = {}
    for key, value in flat.items():
        parts = key.split(".")
        cursor = out
        for part in parts[:-1]:
            cursor = cursor.setdefault(part, {})
        cursor[parts[-1]] = value
    return out


# ====================================================================== interface
def cmd_interface(args: argparse.Namespace) -> int:
    from .interfaces import interface_text, list_interfaces
    if args.verb == "list":
        found = list_interfaces()
        for kind, title in (("msg", "Messages"), ("srv", "Services"), ("action", "Actions")):
            items = [n for n in found if n.split("/")[1] == kind]
            if args.only is None or args.only == kind:
                print(f"{title}:")
                for n in items:
                    print(f"    {n}")
        return EXIT_OK
    try:
        print(interface_text(args.type, expand=not args.no_expand))
    except FileNotFoundError as exc:
        raise CliError(str(exc)) from None
    return EXIT_OK


# ====================================================================== bag
def cmd_bag(args: argparse.Namespace) -> int:
    from . import bag
    try:
        if args.verb == "info":
            print(bag.info_text(args.bag_path))
            return EXIT_OK
        if args.verb == "record":
            return bag.record_cli(args)
        return bag.play_cli(args)
    except bag.BagError as exc:
        raise CliError(str(exc)) from None


# ====================================================================== parser
def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="dec", description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    verbs = parser.add_subparsers(dest="command", required=True, metavar="VERB")

    def spin(p):
        # Fast DDS re-announces a participant every 3 s: a first announcement that is missed on a busy
        # machine is seen within 5 s; a graph that is found and stays unchanged for 1 s ends the wait early
        p.add_argument("--spin-time", type=float, default=5.0, help="longest wait for discovery (s)")

    p = verbs.add_parser("run", help="run an executable of a package")
    p.add_argument("package")
    p.add_argument("executable")
    p.add_argument("argv", nargs=argparse.REMAINDER, help="arguments, e.g. --ros-args --params-file F")
    p.set_defaults(func=cmd_run)

    p = verbs.add_parser("launch", help="start a launch profile (config/launch/<PROFILE>.yaml)")
    p.add_argument("profile")
    p.add_argument("--set", action="append", default=[], metavar="NODE.PARAM=VALUE")
    p.add_argument("--run-dir", default=None, help="folder for logs and outputs (default runs/<time>-<profile>)")
    p.add_argument("--duration", type=float, default=None, help="stop after this many seconds")
    p.add_argument("--quiet", action="store_true", help="do not echo node output (it is still logged)")
    p.set_defaults(func=cmd_launch)

    node = verbs.add_parser("node", help="nodes").add_subparsers(dest="verb", required=True)
    spin(node.add_parser("list"))
    p = node.add_parser("info")
    p.add_argument("node")
    spin(p)
    for choice in node.choices.values():
        choice.set_defaults(func=cmd_node)

    topic = verbs.add_parser("topic", help="topics").add_subparsers(dest="verb", required=True)
    p = topic.add_parser("list")
    p.add_argument("-t", "--show-types", action="store_true")
    p.add_argument("--include-hidden-topics", action="store_true")
    spin(p)
    p = topic.add_parser("info")
    p.add_argument("topic")
    p.add_argument("-v", "--verbose", action="store_true")
    spin(p)

    def qos(p):
        p.add_argument("--qos-reliability", choices=("reliable", "best_effort"))
        p.add_argument("--qos-durability", choices=("volatile", "transient_local"))

    p = topic.add_parser("echo")
    p.add_argument("topic")
    p.add_argument("message_type", nargs="?")
    p.add_argument("--once", action="store_true")
    p.add_argument("--times", type=int, default=0, help="exit after this many messages")
    p.add_argument("--field", default="", help="print only this (dotted) field")
    p.add_argument("--timeout", type=float, default=0.0, help="give up after this many seconds")
    p.add_argument("--wait", type=float, default=5.0, help="seconds to wait for a publisher to learn the type")
    p.add_argument("--truncate-length", type=int, default=128)
    p.add_argument("--full-length", action="store_true")
    qos(p)
    p = topic.add_parser("pub")
    p.add_argument("topic")
    p.add_argument("message_type")
    p.add_argument("values", nargs="?", default="{}")
    p.add_argument("-1", "--once", action="store_true")
    p.add_argument("-t", "--times", type=int, default=None)
    p.add_argument("-r", "--rate", type=float, default=1.0)
    p.add_argument("-w", "--wait-matching-subscriptions", type=int, default=None)
    p.add_argument("--max-wait", type=float, default=5.0, help="seconds to wait for subscribers")
    p.add_argument("--keep-alive", type=float, default=0.3)
    qos(p)
    p = topic.add_parser("hz")
    p.add_argument("topic")
    p.add_argument("message_type", nargs="?")
    p.add_argument("--window", "-w", type=int, default=10000)
    p.add_argument("--duration", type=float, default=None, help="stop after this many seconds")
    p.add_argument("--wait", type=float, default=5.0)
    qos(p)
    for choice in topic.choices.values():
        choice.set_defaults(func=cmd_topic)

    service = verbs.add_parser("service", help="services").add_subparsers(dest="verb", required=True)
    p = service.add_parser("list")
    p.add_argument("-t", "--show-types", action="store_true")
    p.add_argument("--include-hidden-services", action="store_true")
    spin(p)
    p = service.add_parser("type")
    p.add_argument("service")
    spin(p)
    p = service.add_parser("call")
    p.add_argument("service")
    p.add_argument("service_type")
    p.add_argument("values", nargs="?", default="{}")
    p.add_argument("--timeout", type=float, default=10.0)
    for choice in service.choices.values():
        choice.set_defaults(func=cmd_service)

    action = verbs.add_parser("action", help="actions").add_subparsers(dest="verb", required=True)
    p = action.add_parser("list")
    p.add_argument("-t", "--show-types", action="store_true")
    spin(p)
    p = action.add_parser("info")
    p.add_argument("action_name")
    spin(p)
    p = action.add_parser("send_goal")
    p.add_argument("action_name")
    p.add_argument("action_type")
    p.add_argument("goal", nargs="?", default="{}")
    p.add_argument("-f", "--feedback", action="store_true")
    p.add_argument("--timeout", type=float, default=10.0, help="seconds to wait for the server")
    for choice in action.choices.values():
        choice.set_defaults(func=cmd_action)

    lifecycle = verbs.add_parser("lifecycle", help="lifecycle nodes").add_subparsers(dest="verb", required=True)
    spin(lifecycle.add_parser("nodes"))
    for verb in ("get", "list", "set"):
        p = lifecycle.add_parser(verb)
        p.add_argument("node_name")
        if verb == "set":
            p.add_argument("transition")
        p.add_argument("--timeout", type=float, default=10.0)
    for choice in lifecycle.choices.values():
        choice.set_defaults(func=cmd_lifecycle)

    param = verbs.add_parser("param", help="parameters").add_subparsers(dest="verb", required=True)
    for verb in ("list", "get", "set", "dump"):
        p = param.add_parser(verb)
        p.add_argument("node_name")
        if verb in ("get", "set"):
            p.add_argument("parameter_name")
        if verb == "set":
            p.add_argument("value")
        p.add_argument("--timeout", type=float, default=10.0)
        p.set_defaults(func=cmd_param)

    interface = verbs.add_parser("interface", help="interfaces").add_subparsers(dest="verb", required=True)
    p = interface.add_parser("list")
    p.add_argument("--only", choices=("msg", "srv", "action"))
    p = interface.add_parser("show")
    p.add_argument("type")
    p.add_argument("--no-expand", action="store_true", help="do not expand nested message definitions")
    for choice in interface.choices.values():
        choice.set_defaults(func=cmd_interface)

    bag = verbs.add_parser("bag", help="rosbag2 bags (mcap, sqlite3)").add_subparsers(dest="verb", required=True)
    p = bag.add_parser("record")
    p.add_argument("topics", nargs="*")
    p.add_argument("-a", "--all", action="store_true")
    p.add_argument("-o", "--output", default=None)
    p.add_argument("-s", "--storage", choices=("mcap", "sqlite3"), default="mcap")
    p.add_argument("--duration", type=float, default=None, help="stop after this many seconds")
    p.add_argument("--max-wait", type=float, default=5.0, help="seconds to wait for the topics to appear")
    p = bag.add_parser("play")
    p.add_argument("bag_path")
    p.add_argument("-r", "--rate", type=float, default=1.0)
    p.add_argument("-l", "--loop", action="store_true")
    p.add_argument("--topics", nargs="+", default=None)
    p.add_argument("--start-offset", type=float, default=0.0)
    p.add_argument("--clock", type=float, nargs="?", const=40.0, default=None,
                   help="publish /clock at this rate in Hz (default 40 when given)")
    p.add_argument("--wait-for-subscribers", type=float, default=0.5,
                   help="longest wait (s) for a subscriber on every topic before playing")
    p = bag.add_parser("info")
    p.add_argument("bag_path")
    for choice in bag.choices.values():
        choice.set_defaults(func=cmd_bag)
    return parser


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def main(argv: Optional[list[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command != "launch" and threading.current_thread() is threading.main_thread():
        # Ctrl-C and SIGTERM cancel cleanly even when the shell started us with SIGINT ignored
        signal.signal(signal.SIGINT, _interrupt)
        signal.signal(signal.SIGTERM, _interrupt)
    try:
        return args.func(args)
    except CliError as exc:
        print(f"dec: error: {exc}", file=sys.stderr)
        return EXIT_FAIL
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
