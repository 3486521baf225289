"""Processes of a launch: which child process runs which node (read from /proc), and ending a launcher."""
from __future__ import annotations

import subprocess
from pathlib import Path
from typing import Optional


def node_pids(parent: int) -> dict[str, int]:
    """Node name (from ``__node:=``) -> pid, for the child processes of ``parent`` (a launcher)."""
    out = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            ppid = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
            if ppid != parent:
                continue
            args = (entry / "cmdline").read_bytes().split(b"\0")
        except (OSError, ValueError, IndexError):
            continue
        for arg in args:
            if arg.startswith(b"__node:="):
                out[arg.split(b"=", 1)[1].decode()] = int(entry.name)
    return out


def end_process(proc: subprocess.Popen, grace: float = 60.0, kill_wait: float = 10.0) -> Optional[int]:
    """End a child process that stops cleanly on SIGTERM (``dec launch`` shuts its nodes down on it): SIGTERM,
    up to ``grace`` s for it to exit, then SIGKILL (a killed launcher's reaper ends its nodes). Returns the
    exit code (None when it outlived even SIGKILL's ``kill_wait``)."""
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(grace)
        except subprocess.TimeoutExpired:
            proc.kill()
            try:
                proc.wait(kill_wait)
            except subprocess.TimeoutExpired:
                pass
    return proc.returncode
