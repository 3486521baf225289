"""Fast DDS shared-memory housekeeping (no ROS)."""
from __future__ import annotations

import shutil
import subprocess


def clean_shared_memory() -> None:
    """Remove Fast DDS shared-memory files of dead processes (fastdds shm clean), if the tool is there."""
    tool = shutil.which("fastdds")
    if tool:
        subprocess.run([tool, "shm", "clean"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                       timeout=20, check=False)
