"""dec service list|type|call."""
from __future__ import annotations

import argparse
import time

from ._common import (
    EXIT_OK,
    CliError,
    add_spin_time,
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
    p = verbs["list"]
    p.add_argument("-t", "--show-types", action="store_true")
    p.add_argument("--include-hidden-services", action="store_true")
    add_spin_time(p)
    p = verbs["type"]
    p.add_argument("service")
    add_spin_time(p)
    p = verbs["call"]
    p.add_argument("service")
    p.add_argument("service_type")
    p.add_argument("values", nargs="?", default="{}")
    p.add_argument("--timeout", type=float, default=10.0)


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
