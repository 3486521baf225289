"""dec run PKG EXEC [args]: replace this process with an executable of a package."""
from __future__ import annotations

import argparse
import os

from ._common import EXIT_FAIL, CliError

HELP = "run an executable of a package"
USAGE = "dec run PKG EXEC [args]"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("package")
    parser.add_argument("executable")
    parser.add_argument("argv", nargs=argparse.REMAINDER, help="arguments, e.g. --ros-args --params-file F")


def main(args: argparse.Namespace) -> int:
    from ..executables import NotFoundError, find_executable
    try:
        path = find_executable(args.package, args.executable)
    except NotFoundError as exc:
        raise CliError(str(exc)) from None
    argv = [str(path), *args.argv]
    os.execv(argv[0], argv)
    return EXIT_FAIL  # not reached
