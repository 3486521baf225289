"""Processes of a launch read from /proc: which child process runs which node."""
from __future__ import annotations

from pathlib import Path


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
