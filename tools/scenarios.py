#!/usr/bin/env python3
"""make scenarios: every simulated visitor scenario with a test section (config/sim/*.yaml) as a whole tour,
through tests/test_scenarios.py, in an isolated ROS domain; then a table scenario / outcome / duration.
Run folders (each with its report.html) stay under runs/scenarios-<time>/<scenario>/.

  ./dec python tools/scenarios.py [NAME ...]      (default: all of them)
"""
from __future__ import annotations

import os
import random
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main(argv: list[str]) -> int:
    sys.path.insert(0, str(ROOT))
    from dec_launch.tour_scenarios import load_events, outcome_line, scenario_tests
    names = argv or scenario_tests()
    runs = ROOT / "runs" / f"scenarios-{time.strftime('%Y%m%d-%H%M%S')}"
    runs.mkdir(parents=True, exist_ok=True)
    junit = runs / "junit.xml"
    env = dict(os.environ, DEC_SCENARIOS=",".join(names) if argv else "all", DEC_SCENARIO_RUNS=str(runs),
               DEC_CONFIG_DIR=str(ROOT / "config"), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    env.setdefault("ROS_DOMAIN_ID", str(20 + random.randrange(60)))
    env.setdefault("ROS_LOG_DIR", tempfile.mkdtemp(prefix="dec-roslog-"))
    selection = " or ".join(names)
    cmd = [sys.executable, "-m", "pytest", "tests/test_scenarios.py", "-k", f"test_scenario and ({selection})",
           "-q", "-p", "no:cacheprovider", f"--junitxml={junit}", "-o", "timeout=900"]
    print(f"[scenarios] {len(names)} scenario(s), run folders in {runs}", flush=True)
    rc = subprocess.call(cmd, cwd=ROOT, env=env)
    rows = []
    if junit.is_file():
        for case in ET.parse(junit).getroot().iter("testcase"):
            name = case.get("name", "").split("[", 1)[-1].rstrip("]")
            if name not in names:
                continue
            failed = case.find("failure")
            failed = failed if failed is not None else case.find("error")
            skipped = case.find("skipped")
            if failed is not None:
                message = (failed.get("message") or "").strip().splitlines()
                result = "FAIL: " + (message[0].removeprefix("AssertionError: ")[:150] if message else "")
            elif skipped is not None:
                result = "SKIP: " + (skipped.get("message") or "")[:100]
            else:
                result = "pass"
            events = load_events(runs / name)
            rows.append((name, result, outcome_line(events) if events else "-", float(case.get("time", 0.0))))
    width = max([len(r[0]) for r in rows] + [8])
    print(f"\n{'scenario':<{width}}  {'duration':>8}  outcome")
    for name, result, outcome, seconds in rows:
        print(f"{name:<{width}}  {seconds:7.0f}s  {result}\n{'':<{width}}            {outcome}")
    print(f"\nreports: {runs}/<scenario>/report.html")
    return rc


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
