"""dec param list|get|set|dump: a node's parameters through its parameter services."""
from __future__ import annotations

import argparse

import yaml

from ._common import EXIT_FAIL, EXIT_OK, CliError, add_subverbs, call_service, cli_node, dump, node_fqn

HELP = "parameters"
USAGE = "dec param list|get|set|dump"
KINDS = {bool: "Boolean", int: "Integer", float: "Double", str: "String"}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    verbs = add_subverbs(parser, ("list", "get", "set", "dump"))
    for verb, p in verbs.items():
        p.add_argument("node_name")
        if verb in ("get", "set"):
            p.add_argument("parameter_name")
        if verb == "set":
            p.add_argument("value")
        p.add_argument("--timeout", type=float, default=10.0)


def main(args: argparse.Namespace) -> int:
    from rcl_interfaces.srv import GetParameters, ListParameters, SetParameters
    from rclpy.parameter import Parameter, parameter_value_to_python
    with cli_node() as cli:
        fqn = node_fqn(args.node_name)

        def call(srv_name: str, srv_type, request):
            client = cli.node.create_client(srv_type, f"{fqn}/{srv_name}")
            if not client.wait_for_service(timeout_sec=args.timeout):
                raise CliError(f"node {fqn} offers no {srv_name} service (waited {args.timeout:.0f} s)")
            return call_service(client, request, args.timeout)

        if args.verb in ("list", "dump"):
            names = sorted(call("list_parameters", ListParameters, ListParameters.Request()).result.names)
            if args.verb == "list":
                print(f"{fqn}:")
                for n in names:
                    print(f"  {n}")
                return EXIT_OK
            values = call("get_parameters", GetParameters, GetParameters.Request(names=names)).values
            params = {n: parameter_value_to_python(v) for n, v in zip(names, values)}
            print(dump({fqn: {"ros__parameters": _nest(params)}}))
            return EXIT_OK
        if args.verb == "get":
            values = call("get_parameters", GetParameters, GetParameters.Request(names=[args.parameter_name])).values
            if not values or values[0].type == 0:
                raise CliError(f"parameter not set: {args.parameter_name}")
            value = parameter_value_to_python(values[0])
            print(f"{KINDS.get(type(value), 'Array')} value is: {value}")
            return EXIT_OK
        value = yaml.safe_load(args.value) if args.value != "" else ""
        msg = Parameter(args.parameter_name, value=value).to_parameter_msg()
        results = call("set_parameters", SetParameters, SetParameters.Request(parameters=[msg])).results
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
