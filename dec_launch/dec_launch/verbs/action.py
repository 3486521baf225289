"""dec action list|info|send_goal [--feedback]."""
from __future__ import annotations

import argparse
import time

from ._common import (
    EXIT_FAIL,
    EXIT_OK,
    CliError,
    add_graph_verbs,
    add_subverbs,
    cli_node,
    fill,
    format_message,
    get_type,
    print_names,
    wait_done,
)

HELP = "actions"
USAGE = "dec action list|info|send_goal [--feedback]"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    verbs = add_subverbs(parser, ("list", "info", "send_goal"))
    _, p = add_graph_verbs(verbs, "action_name", "action_type", "goal", info="info", send="send_goal")
    p.add_argument("-f", "--feedback", action="store_true")
    p.add_argument("--timeout", type=float, default=10.0, help="seconds to wait for the server")


def main(args: argparse.Namespace) -> int:
    with cli_node() as cli:
        if args.verb == "list":
            cli.settle(args.spin_time)
            print_names(cli.actions(), args.show_types)
            return EXIT_OK
        if args.verb == "info":
            return _info(cli, args.action_name, args.spin_time)
        return _send_goal(cli, args)


def _info(cli, name: str, spin_time: float) -> int:
    # a node's own endpoints are known a little after the action's services are
    cli.settle(spin_time, until=lambda: any(_action_ends(cli, name)))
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


def _action_ends(cli, name: str) -> tuple[list[str], list[str]]:
    """The nodes that serve ``name`` and the nodes that are its clients, from the graph."""
    from ..graph import split_node_name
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


def _send_goal(cli, args: argparse.Namespace) -> int:
    from action_msgs.msg import GoalStatus

    from dec_common.calls import DecActionClient
    action = get_type(args.action_type)
    goal = fill(action.Goal, args.goal)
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
        wait_done(goal_future)
        handle = goal_future.result()
        if not handle.accepted:
            print("Goal was rejected.")
            return EXIT_FAIL
        print(f"\nGoal accepted with ID: {bytes(handle.goal_id.uuid).hex()}\n", flush=True)
        result_future = handle.get_result_async()
        wait_done(result_future)
    except KeyboardInterrupt:
        if handle is not None and handle.accepted:
            _cancel(handle)
        return 130
    wrapped = result_future.result()
    print("Result:")
    print("    " + format_message(wrapped.result, None).replace("\n", "\n    "))
    names = {GoalStatus.STATUS_SUCCEEDED: "SUCCEEDED", GoalStatus.STATUS_ABORTED: "ABORTED",
             GoalStatus.STATUS_CANCELED: "CANCELED"}
    print(f"\nGoal finished with status: {names.get(wrapped.status, wrapped.status)}")
    return EXIT_OK if wrapped.status == GoalStatus.STATUS_SUCCEEDED else EXIT_FAIL


def _cancel(handle) -> None:
    """Ctrl-C during a goal cancels it (waiting up to 5 s for the server's answer)."""
    print("Canceling goal...", flush=True)
    cancel = handle.cancel_goal_async()
    end = time.monotonic() + 5.0
    while not cancel.done() and time.monotonic() < end:
        time.sleep(0.01)
    if cancel.done() and cancel.result().goals_canceling:
        print("Goal canceled.")
    else:
        print("Failed to cancel goal.")
