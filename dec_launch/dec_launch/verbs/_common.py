"""What the verb modules share: the user-error exception, exit codes, YAML printing of messages, type look-up,
the discovery-wait option, the CLI node and bounded service calls. rclpy is imported only when used."""
from __future__ import annotations

import argparse
import time
from typing import Any, Iterable, Optional

import yaml

EXIT_OK, EXIT_FAIL, EXIT_USAGE = 0, 1, 2


class CliError(Exception):
    """A user-facing error: printed without a traceback, exit code 1."""


# ---------------------------------------------------------------------- YAML printing
def dump(data: Any) -> str:
    """Block-style YAML in the order given, as ros2 prints messages and parameters."""
    return yaml.safe_dump(data, sort_keys=False, default_flow_style=False, allow_unicode=True).rstrip()


def truncate(data: Any, limit: Optional[int]) -> Any:
    """Lists and strings longer than ``limit`` cut to ``limit`` items/characters and '...'."""
    if limit is None:
        return data
    if isinstance(data, dict):
        return {k: truncate(v, limit) for k, v in data.items()}
    if isinstance(data, list):
        items = [truncate(v, limit) for v in data[:limit]]
        return items + ["..."] if len(data) > limit else items
    if isinstance(data, str) and len(data) > limit:
        return data[:limit] + "..."
    return data


def format_message(msg: Any, limit: Optional[int] = 128) -> str:
    """A message (or a field of one) as YAML, long arrays and strings truncated."""
    from dec_common.messages import message_to_dict
    return dump(truncate(message_to_dict(msg), limit))


def print_names(items: dict[str, list[str]], show_types: bool) -> None:
    """The lines of `dec topic|service|action list [-t]`."""
    for name, types in sorted(items.items()):
        print(f"{name} [{', '.join(types)}]" if show_types else name)


# ---------------------------------------------------------------------- interfaces
def get_type(name: str) -> Any:
    """The message, service or action class of 'pkg/msg/Name'."""
    from dec_common.messages import MessageError, get_interface
    try:
        return get_interface(name)
    except MessageError as exc:
        raise CliError(str(exc)) from None


def fill(cls: Any, text: str) -> Any:
    """A message of ``cls`` from its YAML text, as the command line gives it."""
    from dec_common.messages import MessageError, message_from_yaml
    try:
        return message_from_yaml(cls, text)
    except MessageError as exc:
        raise CliError(f"{exc}") from None


# ---------------------------------------------------------------------- graph
def add_spin_time(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """The --spin-time option of the verbs that wait for discovery."""
    # Fast DDS re-announces a participant every 3 s: a first announcement that is missed on a busy
    # machine is seen within 5 s; a graph that is found and stays unchanged for 1 s ends the wait early
    parser.add_argument("--spin-time", type=float, default=5.0, help="longest wait for discovery (s)")
    return parser


def add_subverbs(parser: argparse.ArgumentParser, names: Iterable[str]) -> dict[str, argparse.ArgumentParser]:
    """The sub-verbs of a family (``args.verb``), in order, each with its own parser."""
    sub = parser.add_subparsers(dest="verb", required=True)
    return {name: sub.add_parser(name) for name in names}


def add_graph_verbs(verbs: dict[str, argparse.ArgumentParser], name: str, type_name: str, payload: str,
                    info: str, send: str, hidden: str = "") -> tuple[argparse.ArgumentParser, argparse.ArgumentParser]:
    """The arguments every graph family (topic, service, action) shares: ``list [-t]`` (with
    ``--include-hidden-<hidden>`` when given) and ``<info> <name>``, both waiting for discovery, and
    ``<send> <name> <type_name> [<payload>]`` (YAML, default ``{}``); the info and send parsers, for the
    family's own options."""
    p = verbs["list"]
    p.add_argument("-t", "--show-types", action="store_true")
    if hidden:
        p.add_argument(f"--include-hidden-{hidden}", action="store_true")
    add_spin_time(p)
    info_parser = verbs[info]
    info_parser.add_argument(name)
    add_spin_time(info_parser)
    p = verbs[send]
    p.add_argument(name)
    p.add_argument(type_name)
    p.add_argument(payload, nargs="?", default="{}")
    return info_parser, p


def cli_node(name: str = "dec_cli", spin: bool = True):
    """The short-lived node a verb talks through (a context manager, see dec_launch.graph.CliNode)."""
    from ..graph import CliNode
    return CliNode(name, spin=spin)


def node_fqn(name: str) -> str:
    """'/name' for 'name' and '/name'."""
    return name if name.startswith("/") else "/" + name


def call_service(client, request, timeout: float):
    """Call a service and wait for the answer (the CLI's main thread; the node spins elsewhere)."""
    future = client.call_async(request)
    end = time.monotonic() + timeout
    while not future.done() and time.monotonic() < end:
        time.sleep(0.01)
    if not future.done():
        raise CliError(f"{client.srv_name} did not answer within {timeout:.0f} s")
    return future.result()


def wait_done(future, poll: float = 0.01) -> None:
    """Wait for a future that the node's executor completes (interruptible with Ctrl-C)."""
    while not future.done():
        time.sleep(poll)
