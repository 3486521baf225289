"""`dec`: the ros2 command line for a workspace without ros2cli. Same verbs, arguments and YAML syntax.

This module only assembles the parser and dispatches (``python -m dec_launch.cli``, the ``dec`` entry point).
Each verb family is one module ``dec_launch/verbs/<verb>.py`` (the ros2cli verb pattern) that defines

  HELP                   its line in ``dec --help``
  USAGE                  its synopsis in the table at the end of ``dec --help``
  add_arguments(parser)  its sub-verbs (``args.verb``) and options, on the family's own parser
  main(args) -> int      runs it and returns the exit code; ``raise CliError(...)`` for a user error
  OWN_SIGNALS = True     (optional) the verb handles SIGINT/SIGTERM itself

and is listed in ``VERBS`` below: a new family is one module and one line. Helpers that verbs share (YAML
printing, type look-up, --spin-time, the CLI node, service calls) are in ``verbs/_common.py``. rclpy and other
heavy imports stay inside functions, so that ``dec --help`` stays fast. The ``./dec`` wrapper sends its first
argument here when ``dec_launch/verbs/<argument>.py`` exists, and runs it as a program otherwise.
"""
from __future__ import annotations

import argparse
import importlib
import signal
import sys
import threading
from types import ModuleType
from typing import Optional

from .verbs._common import EXIT_FAIL, CliError

__all__ = ["VERBS", "CliError", "build_parser", "main"]

# the verb families, in the order of `dec --help`; each is the module dec_launch.verbs.<name>
VERBS = (
    "run",
    "launch",
    "node",
    "topic",
    "service",
    "action",
    "lifecycle",
    "param",
    "interface",
    "graph",
    "bag",
    "tf",
    "report",
    "doctor",
)

DESCRIPTION = __doc__.split("\n\n")[0]


def verb_modules() -> dict[str, ModuleType]:
    """Verb name -> its module, in the order of ``VERBS``."""
    return {name: importlib.import_module(f"{__package__}.verbs.{name}") for name in VERBS}


def _usage_table(modules: dict[str, ModuleType]) -> str:
    usages = [module.USAGE for module in modules.values()]
    rows = [usages[i:i + 2] for i in range(0, len(usages), 2)]
    return "\n".join("  " + "".join(f"{u:<35}" for u in row[:-1]) + row[-1] for row in rows)


def build_parser(modules: Optional[dict[str, ModuleType]] = None) -> argparse.ArgumentParser:
    """The `dec` parser: one sub-parser per verb family, set up by the family's module."""
    modules = modules or verb_modules()
    parser = argparse.ArgumentParser(prog="dec", description=DESCRIPTION,
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog=f"{DESCRIPTION}\n\n{_usage_table(modules)}")
    verbs = parser.add_subparsers(dest="command", required=True, metavar="VERB")
    for name, module in modules.items():
        module.add_arguments(verbs.add_parser(name, help=module.HELP))
    return parser


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def main(argv: Optional[list[str]] = None) -> int:
    modules = verb_modules()
    args = build_parser(modules).parse_args(argv)
    module = modules[args.command]
    if not getattr(module, "OWN_SIGNALS", False) and threading.current_thread() is threading.main_thread():
        # Ctrl-C and SIGTERM cancel cleanly even when the shell started us with SIGINT ignored
        signal.signal(signal.SIGINT, _interrupt)
        signal.signal(signal.SIGTERM, _interrupt)
    try:
        return module.main(args)
    except CliError as exc:
        print(f"dec: error: {exc}", file=sys.stderr)
        return EXIT_FAIL
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
