"""Find, report and kill processes that a test run left behind (they carry DEC_TEST_RUN_ID)."""
from __future__ import annotations

import os
import signal
import sys
import time
from pathlib import Path


def processes_with(marker: str) -> list[tuple[int, str]]:
    """(pid, command line) of every process whose environment holds DEC_TEST_RUN_ID=<marker>."""
    needle = f"DEC_TEST_RUN_ID={marker}".encode()
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) == os.getpid():
            continue
        try:
            if needle in (entry / "environ").read_bytes().split(b"\0"):
                cmd = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
                found.append((int(entry.name), cmd.strip()))
        except OSError:
            continue
    return found


def main() -> int:
    marker = sys.argv[1]
    me = {os.getpid(), os.getppid()}
    left = [(pid, cmd) for pid, cmd in processes_with(marker) if pid not in me]
    if not left:
        return 0
    for pid, cmd in left:
        print(f"[test] LEFT BEHIND: pid {pid}: {cmd}", file=sys.stderr)
        try:
            os.kill(pid, signal.SIGINT)
        except OSError:
            pass
    time.sleep(2.0)
    for pid, _ in left:
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass
    print(f"[test] {len(left)} process(es) were left behind by the tests (now killed)", file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
