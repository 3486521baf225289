"""Run every benchmark (<pkg>/bench/bench_*.py and tests/bench/bench_*.py) and collect the results.

Each benchmark script prints one JSON list of results on its last stdout line:
  [{"name": ..., "value": float, "unit": "ms", "target": "< 20", "ok": bool}, ...]
They run one at a time in their own process (and ROS domain), so they do not disturb each other.
Results go to bench/results.json and a readable table to bench/results.md and stdout; the "History" section
of bench/results.md (measurement notes, committed) is kept below the new table. A filtered run (-k) keeps
the previous bench/results.json rows of the scripts it did not run, so it updates only its own rows.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def find_benchmarks(pattern: str) -> list[Path]:
    """Benchmark scripts whose path contains one of the comma-separated ``pattern`` parts."""
    found = sorted(ROOT.glob("*/bench/bench_*.py"))
    parts = [part for part in pattern.split(",") if part] or [""]
    return [p for p in found if any(part in str(p.relative_to(ROOT)) for part in parts)]


def script_timeout(path: Path, default: float) -> float:
    """A script may need longer than the default: a line ``BENCH_TIMEOUT_S = <seconds>`` in it says so."""
    for line in path.read_text().splitlines():
        if line.startswith("BENCH_TIMEOUT_S"):
            try:
                return max(default, float(line.split("=", 1)[1].split("#")[0]))
            except ValueError:
                break
    return default


def run_one(path: Path, domain: int, timeout: float) -> tuple[list[dict], str]:
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
               PYTHONUNBUFFERED="1")
    try:
        proc = subprocess.run([sys.executable, str(path)], capture_output=True, text=True, env=env,
                              timeout=timeout, cwd=ROOT)
    except subprocess.TimeoutExpired:
        return [], f"timed out after {timeout:.0f} s"
    lines = [line for line in proc.stdout.strip().splitlines() if line.strip()]
    try:
        results = json.loads(lines[-1])
    except (IndexError, json.JSONDecodeError):
        return [], f"exit {proc.returncode}: {(proc.stderr or proc.stdout)[-800:]}"
    return results, "" if proc.returncode == 0 else f"exit {proc.returncode}"


HISTORY_HEADING = "## History"


def kept_history(results_md: Path) -> str:
    """The hand-kept history section of bench/results.md (how figures were found and changed), which a
    new run keeps below its table."""
    if not results_md.is_file():
        return ""
    text = results_md.read_text()
    at = text.find(HISTORY_HEADING)
    return "" if at < 0 else "\n" + text[at:]


def kept_rows(results_json: Path, run: set[str]) -> list[dict]:
    """The previous results of the scripts not run this time (a filtered run updates only its own rows)."""
    try:
        previous = json.loads(results_json.read_text()).get("results", [])
    except (OSError, ValueError, AttributeError):
        return []
    return [r for r in previous if isinstance(r, dict) and r.get("script") not in run]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-k", "--filter", default="",
                        help="only benchmarks whose path contains this (comma-separated: any of them)")
    parser.add_argument("--timeout", type=float, default=600.0, help="seconds per benchmark script")
    args = parser.parse_args()
    benches = find_benchmarks(args.filter)
    if not benches:
        print("no benchmarks found")
        return 1
    rows, failures = [], []
    for i, path in enumerate(benches):
        rel = str(path.relative_to(ROOT))
        print(f"[bench] {rel} ...", flush=True)
        t0 = time.monotonic()
        results, error = run_one(path, 30 + i % 60, script_timeout(path, args.timeout))
        if error:
            failures.append(f"{rel}: {error}")
            print(f"[bench]   FAILED: {error}", flush=True)
        for r in results:
            r["script"] = rel
            rows.append(r)
            print(f"[bench]   {r['name']}: {r['value']:.3f} {r['unit']} (target {r.get('target', '-')})"
                  f"{'' if r.get('ok', True) else '  MISSED'}", flush=True)
        print(f"[bench]   ({time.monotonic() - t0:.1f} s)", flush=True)
    out_dir = ROOT / "bench"
    out_dir.mkdir(exist_ok=True)
    kept = kept_rows(out_dir / "results.json", {str(p.relative_to(ROOT)) for p in benches}) if args.filter else []
    rows = kept + rows
    meta = {"date": time.strftime("%Y-%m-%d %H:%M:%S"), "host": platform.node(), "cpus": os.cpu_count(),
            "python": platform.python_version()}
    (out_dir / "results.json").write_text(json.dumps({"meta": meta, "results": rows,
                                                      "failures": failures}, indent=2))
    table = ["| benchmark | result | unit | target | met |", "|---|---|---|---|---|"]
    for r in rows:
        table.append(f"| {r['name']} | {r['value']:.3f} | {r['unit']} | {r.get('target', '-')} | "
                     f"{'yes' if r.get('ok', True) else 'NO'} |")
    text = f"# Benchmarks ({meta['date']}, {meta['cpus']} CPUs)\n\n" + "\n".join(table) + "\n"
    if failures:
        text += "\nFailed scripts:\n" + "\n".join(f"- {f}" for f in failures) + "\n"
    (out_dir / "results.md").write_text(text + kept_history(out_dir / "results.md"))
    print()
    print(text)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
