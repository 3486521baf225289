"""dec launch PROFILE: start a launch profile's nodes and supervise them (dec_launch.launcher)."""
from __future__ import annotations

import argparse

from ._common import CliError

HELP = "start a launch profile (config/launch/<PROFILE>.yaml)"
USAGE = "dec launch PROFILE [--set node.param=value]"
OWN_SIGNALS = True  # the launcher turns Ctrl-C and SIGTERM into an orderly shutdown of its nodes


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("profile")
    parser.add_argument("--set", action="append", default=[], metavar="NODE.PARAM=VALUE")
    parser.add_argument("--run-dir", default=None, help="folder for logs and outputs (default runs/<time>-<profile>)")
    parser.add_argument("--duration", type=float, default=None, help="stop after this many seconds")
    parser.add_argument("--quiet", action="store_true", help="do not echo node output (it is still logged)")
    parser.add_argument("--allow-duplicates", action="store_true",
                        help="start even when nodes of the same names already run in this ROS domain")
    parser.add_argument("--transition-timeout", type=float, default=15.0,
                        help="seconds a node may take to answer a lifecycle transition (a loaded machine wants more)")


def main(args: argparse.Namespace) -> int:
    from ..launcher import Launcher
    from ..profile import ProfileError, load_profile, parse_set
    try:
        profile = load_profile(args.profile, parse_set(args.set))
    except (ProfileError, FileNotFoundError) as exc:
        raise CliError(str(exc)) from None
    if not args.transition_timeout > 0:
        raise CliError(f"--transition-timeout must be positive, got {args.transition_timeout}")
    launcher = Launcher(profile, run_dir=args.run_dir, echo=not args.quiet, allow_duplicates=args.allow_duplicates,
                        transition_timeout=args.transition_timeout)
    return launcher.run(duration=args.duration)
