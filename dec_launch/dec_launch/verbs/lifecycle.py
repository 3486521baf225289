"""dec lifecycle nodes|get|set|list: managed nodes' states and transitions."""
from __future__ import annotations

import argparse

from ._common import EXIT_FAIL, EXIT_OK, CliError, add_spin_time, add_subverbs, cli_node

HELP = "lifecycle nodes"
USAGE = "dec lifecycle nodes|get|set|list"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    verbs = add_subverbs(parser, ("nodes", "get", "list", "set"))
    add_spin_time(verbs["nodes"])
    for verb in ("get", "list", "set"):
        p = verbs[verb]
        p.add_argument("node_name")
        if verb == "set":
            p.add_argument("transition")
        p.add_argument("--timeout", type=float, default=10.0)


def main(args: argparse.Namespace) -> int:
    from dec_common.lifecycle_client import LifecycleClient
    with cli_node() as cli:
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
