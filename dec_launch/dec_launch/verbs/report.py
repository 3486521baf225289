"""dec report RUN_DIR: write a run folder's tour report, report.html and report.png (dec_launch.tour_report)."""
from __future__ import annotations

import argparse
from pathlib import Path

from ._common import CliError

HELP = "write a run folder's tour report (report.html, report.png)"
USAGE = "dec report RUN_DIR [--screenshot]"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("run_dir", help="a run folder (runs/<time>-<profile>)")
    parser.add_argument("--no-png", action="store_true", help="write report.html only")
    parser.add_argument("--screenshot", action="store_true",
                        help="also render report.html in a headless browser (chromium or firefox, where "
                             "installed) to report_screenshot.png")


def main(args: argparse.Namespace) -> int:
    from ..tour_report import find_browser, screenshot, write_report
    run_dir = Path(args.run_dir)
    if not run_dir.is_dir():
        raise CliError(f"{run_dir} is not a folder")
    page, image = write_report(run_dir, png=not args.no_png)
    print(f"report: {page}" + (f", {image}" if image else ""))
    if args.screenshot:
        if find_browser() is None:
            raise CliError("no headless browser found (chromium, google-chrome or firefox on PATH)")
        shot = screenshot(page, run_dir / "report_screenshot.png")
        if shot is None:
            raise CliError("the browser wrote no screenshot")
        print(f"screenshot: {shot}")
    return 0
