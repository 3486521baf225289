"""dec interface show|list: the workspace's message, service and action definitions."""
from __future__ import annotations

import argparse

from ._common import EXIT_OK, CliError, add_subverbs

HELP = "interfaces"
USAGE = "dec interface show|list"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    verbs = add_subverbs(parser, ("list", "show"))
    verbs["list"].add_argument("--only", choices=("msg", "srv", "action"))
    verbs["show"].add_argument("type")
    verbs["show"].add_argument("--no-expand", action="store_true", help="do not expand nested message definitions")


def main(args: argparse.Namespace) -> int:
    from ..interfaces import interface_text, list_interfaces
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
