"""dec service list|type|call."""
from __future__ import annotations

import argparse
import time

from ._common import (
    EXIT_OK,
    CliError,
    add_graph_verbs,
    add_subverbs,
    call_service,
    cli_node,
    fill,
    format_message,
    get_type,
    print_names,
)

HELP = "services"
USAGE = "dec service list|type|call"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    verbs = add_subverbs(parser, ("list", "type", "call"))
    _, call = add_graph_verbs(verbs, "service", "service_type", "values", info="type", send="call",
                              hidden="services")
    call.add_argument("--timeout", type=float, default=10.0)


def main(args: argparse.Namespace) -> int:
    with cli_node() as cli:
        if args.verb == "list":
            cli.settle(args.spin_time)
            print_names(cli.services(args.include_hidden_services), args.show_types)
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
        srv = get_type(args.service_type)
        request = fill(srv.Request, args.values)
        client = cli.node.create_client(srv, args.service)
        if not client.wait_for_service(timeout_sec=args.timeout):
            raise CliError(f"service {args.service} is not available (waited {args.timeout:.0f} s)")
        print(f"requester: making request: {format_message(request, 16).replace(chr(10), ' ')}\n")
        response = call_service(client, request, args.timeout)
        print("response:")
        print(format_message(response, None))
    return EXIT_OK
