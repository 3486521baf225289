"""dec graph check: compare the running graph with the interface registry (config/interfaces.yaml)."""
from __future__ import annotations

import argparse
import time

from ._common import EXIT_FAIL, EXIT_OK, CliError, add_spin_time, add_subverbs, cli_node

HELP = "check the running graph against the interface registry"
USAGE = "dec graph check [--profile P] [--namespace NS] [--no-ground-truth]"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    verbs = add_subverbs(parser, ("check",))
    check = verbs["check"]
    check.add_argument("--profile", default="", help="launch profile whose nodes must all be running")
    check.add_argument("--namespace", default="/", help="the robot's namespace (default: /)")
    check.add_argument("--camera-type", default="pepper", choices=("pepper", "realsense"))
    check.add_argument("--registry", default="", help="registry file (default: config/interfaces.yaml)")
    check.add_argument("--all", action="store_true", help="also list entries whose provider is not running")
    check.add_argument("--no-ground-truth", action="store_true",
                       help="also list the subscribers of every sim/ topic (the simulator's ground truth) and "
                            "fail where one is a module")
    add_spin_time(check)


def main(args: argparse.Namespace) -> int:
    from dec_common.interfaces import InterfaceError, InterfaceRegistry, qualify

    from ..graph_check import check, format_rows, ground_truth_rows, snapshot
    from ..profile import ProfileError, load_profile

    try:
        registry = InterfaceRegistry.load(args.registry or None)
    except InterfaceError as exc:
        raise CliError(str(exc)) from None
    expected_nodes = None
    if args.profile:
        try:
            profile = load_profile(args.profile)
        except (ProfileError, FileNotFoundError) as exc:
            raise CliError(str(exc)) from None
        expected_nodes = [qualify(n.name, n.namespace if n.namespace.strip("/") else args.namespace)
                          for n in profile.nodes]
    with cli_node("dec_graph_check") as cli:
        if expected_nodes:
            cli.settle(args.spin_time, until=lambda: set(expected_nodes) <= set(cli.nodes()))
        cli.settle(args.spin_time)
        time.sleep(0.5)   # endpoints follow the participants
        graph = snapshot(cli.node)
    rows = check(registry, graph, args.namespace, args.camera_type, expected_nodes)
    if args.no_ground_truth:
        rows += ground_truth_rows(registry, graph, args.namespace)
    print(format_rows(rows, show_all=args.all))
    return EXIT_FAIL if any(r.failing for r in rows) else EXIT_OK
