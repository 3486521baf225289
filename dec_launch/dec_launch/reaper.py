"""The launcher's reaper: a small process that outlives a launcher killed without warning (SIGKILL, OOM).

The launcher starts it with the read end of a pipe and writes one line per node process group it starts
(``pgid <n>``). When the launcher shuts down normally it writes ``done`` and the reaper exits. When the
pipe closes without ``done``, the launcher died: the nodes already got SIGTERM from their parent-death
signal; the reaper gives them ``grace`` seconds, kills what is left of their process groups, and removes
the Fast DDS shared-memory files of dead processes. No ROS here.
"""
from __future__ import annotations

import os
import signal
import sys
import time

from .shared_memory import clean_shared_memory


def _alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
        return True
    except (ProcessLookupError, PermissionError):
        return False


def reap(read_fd: int, grace: float = 10.0) -> int:
    """Wait on the pipe; after an unannounced end, stop the launcher's process groups and clean up."""
    groups: set[int] = set()
    buffer = b""
    with os.fdopen(read_fd, "rb", buffering=0) as pipe:
        while True:
            chunk = pipe.read(4096)
            if not chunk:
                break
            buffer += chunk
            *lines, buffer = buffer.split(b"\n")
            for line in lines:
                word, _, value = line.decode(errors="replace").partition(" ")
                if word == "done":
                    return 0
                if word == "pgid" and value.strip().isdigit():
                    groups.add(int(value))
    deadline = time.monotonic() + grace
    while time.monotonic() < deadline and any(_alive(g) for g in groups):
        time.sleep(0.2)
    for pgid in groups:
        if _alive(pgid):
            try:
                os.killpg(pgid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
    time.sleep(0.5)
    clean_shared_memory()
    return 0


if __name__ == "__main__":
    signal.signal(signal.SIGINT, signal.SIG_IGN)   # a Ctrl-C meant for the launcher is not for us
    sys.exit(reap(int(sys.argv[1])))
