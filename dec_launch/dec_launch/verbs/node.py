"""dec node list|info: the nodes of the graph and the endpoints of one node."""
from __future__ import annotations

import argparse
import time

from ._common import EXIT_OK, CliError, add_spin_time, add_subverbs, cli_node, node_fqn

HELP = "nodes"
USAGE = "dec node list|info"
ACTION_GOAL = "/_action/send_goal"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    verbs = add_subverbs(parser, ("list", "info"))
    add_spin_time(verbs["list"])
    verbs["info"].add_argument("node")
    add_spin_time(verbs["info"])


def main(args: argparse.Namespace) -> int:
    with cli_node() as cli:
        if args.verb == "list":
            cli.settle(args.spin_time)
            for name in cli.nodes():
                print(name)
            return EXIT_OK
        return _info(cli, node_fqn(args.node), args.spin_time)


def _info(cli, fqn: str, spin_time: float) -> int:
    from ..graph import split_node_name

    def known() -> bool:
        # the node's endpoints follow its name: wait for its parameter services
        if fqn not in cli.nodes():
            return False
        try:
            return bool(cli.node.get_service_names_and_types_by_node(*split_node_name(fqn)))
        except Exception:
            return False

    cli.settle(spin_time, until=known)
    time.sleep(0.3)  # endpoints follow the participant
    if fqn not in cli.nodes():
        raise CliError(f"unable to find node '{fqn}'")
    name, ns = split_node_name(fqn)
    node = cli.node
    print(fqn)
    pubs = node.get_publisher_names_and_types_by_node(name, ns)
    subs = node.get_subscriber_names_and_types_by_node(name, ns)
    srvs = node.get_service_names_and_types_by_node(name, ns)
    clis = node.get_client_names_and_types_by_node(name, ns)
    hidden = "/_action/"
    _section("Subscribers", [s for s in subs if hidden not in s[0]])
    _section("Publishers", [p for p in pubs if hidden not in p[0]])
    _section("Service Servers", [s for s in srvs if hidden not in s[0]])
    _section("Service Clients", [c for c in clis if hidden not in c[0]])
    _section("Action Servers", _actions(srvs))
    _section("Action Clients", _actions(clis))
    return EXIT_OK


def _section(title: str, items) -> None:
    print(f"  {title}:")
    for topic, types in sorted(items):
        print(f"    {topic}: {', '.join(types)}")


def _actions(services) -> list[tuple[str, list[str]]]:
    """Actions (name, types) from the hidden send_goal services among ``services``."""
    return [(s[0][: -len(ACTION_GOAL)], [t.replace("_SendGoal", "") for t in s[1]])
            for s in services if s[0].endswith(ACTION_GOAL)]
