"""dec launch PROFILE: start a launch profile's nodes and supervise them (dec_launch.launcher)."""
from __future__ import annotations

import argparse
from pathlib import Path

from ._common import CliError

HELP = "start a launch profile (config/launch/<PROFILE>.yaml)"
USAGE = "dec launch PROFILE [--set node.param=value]"
OWN_SIGNALS = True  # the launcher turns Ctrl-C and SIGTERM into an orderly shutdown of its nodes


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("profile")
    parser.add_argument("--set", action="append", default=[], metavar="NODE.PARAM=VALUE",
                        help="a node parameter, or a profile argument (ARGUMENT=VALUE: see --arguments)")
    parser.add_argument("--arguments", action="store_true",
                        help="list the profile's arguments and the node parameters each sets, and exit")
    parser.add_argument("--run-dir", default=None, help="folder for logs and outputs (default runs/<time>-<profile>)")
    parser.add_argument("--duration", type=float, default=None, help="stop after this many seconds")
    parser.add_argument("--quiet", action="store_true", help="do not echo node output (it is still logged)")
    parser.add_argument("--allow-duplicates", action="store_true",
                        help="start even when nodes of the same names already run in this ROS domain")
    parser.add_argument("--transition-timeout", type=float, default=15.0, metavar="S",
                        help="how long a node may take for one lifecycle transition (configure loads models)")
    parser.add_argument("--no-report", action="store_true",
                        help="do not write the tour report (report.html, report.png) of a run with TourEvents")


def main(args: argparse.Namespace) -> int:
    from ..launcher import Launcher
    from ..profile import ProfileError, load_profile, parse_set
    try:
        profile = load_profile(args.profile, parse_set(args.set))
    except (ProfileError, FileNotFoundError) as exc:
        raise CliError(str(exc)) from None
    if args.arguments:
        print(describe_arguments(profile))
        return 0
    if args.transition_timeout <= 0:
        raise CliError(f"--transition-timeout must be positive, got {args.transition_timeout}")
    launcher = Launcher(profile, run_dir=args.run_dir, echo=not args.quiet, allow_duplicates=args.allow_duplicates,
                        transition_timeout=args.transition_timeout)
    code = launcher.run(duration=args.duration)
    if not args.no_report:
        tour_report(launcher.run_dir)
    return code


def describe_arguments(profile) -> str:
    """The profile's arguments, one paragraph each: name, description, the parameters it sets."""
    if not profile.arguments:
        return f"profile '{profile.name}' has no arguments"
    lines = [f"arguments of profile '{profile.name}' (dec launch {profile.name} --set NAME=VALUE):"]
    for argument in profile.arguments.values():
        lines.append(f"  {argument.name}: {argument.description}")
        lines += [f"      {key}: {value}" for key, value in argument.sets.items()]
    return "\n".join(lines)


def tour_report(run_dir: Path) -> None:
    """The tour report of a run whose mission wrote TourEvents; a report that fails does not fail the run."""
    if not (run_dir / "tour_events.jsonl").is_file():
        return
    try:
        from ..tour_report import write_report
        page, image = write_report(run_dir)
        print(f"[launch] tour report: {page}" + (f" ({image.name})" if image else ""), flush=True)
    except Exception as exc:   # the run's own records stay; the report can be written again with dec report
        print(f"[launch] WARNING tour report not written: {type(exc).__name__}: {exc}", flush=True)
