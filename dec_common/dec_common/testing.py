"""Test helpers shared by every package: in-process executors, node processes, lifecycle clients."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import threading
from pathlib import Path
from typing import Any, Iterable, Optional, Sequence

import rclpy
from lifecycle_msgs.msg import State
from rclpy.context import Context
from rclpy.node import Node

from .executor import DecExecutor
from .lifecycle_client import TRANSITIONS, LifecycleClient, wait_for  # noqa: F401 (re-exported for tests)


class RosHarness:
    """An rclpy context with the nodes' executor (DecExecutor) spinning in a background thread.

    Use as a context manager; nodes created with ``make_node`` or passed to ``add_node`` are spun and
    destroyed on exit.
    """

    def __init__(self, args: Optional[list[str]] = None, threads: int = 4):
        self.context = Context()
        rclpy.init(args=args, context=self.context)
        self.executor = DecExecutor(num_threads=threads, context=self.context)
        self.nodes: list[Node] = []
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        try:
            self.executor.spin()
        except Exception:  # shut down under us
            pass

    def add_node(self, node: Node) -> Node:
        self.nodes.append(node)
        self.executor.add_node(node)
        return node

    def make_node(self, name: str, **kwargs: Any) -> Node:
        """A plain helper node in this harness's context."""
        return self.add_node(Node(name, context=self.context, **kwargs))

    def close(self) -> None:
        # stop spinning before destroying nodes, so no callback runs on a node being destroyed
        self.executor.shutdown(timeout_sec=2.0)
        self._thread.join(timeout=5.0)
        for node in reversed(self.nodes):
            node.destroy_node()
        rclpy.try_shutdown(context=self.context)

    def __enter__(self) -> "RosHarness":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def bring_up(node: Node, target: str, timeout: float = 30.0) -> LifecycleClient:
    """Wait for a lifecycle node's services, configure and activate it; asserts each step."""
    client = LifecycleClient(node, target)
    assert client.wait_for_services(timeout), f"{target}: no lifecycle services within {timeout} s"
    assert client.change_state("configure", timeout=timeout), f"{target}: configure failed"
    assert client.change_state("activate", timeout=timeout), f"{target}: activate failed"
    return client


def ros_env(extra: Optional[dict] = None) -> dict:
    """The environment for a child ROS process: the caller's (already isolated by the test setup)."""
    env = dict(os.environ)
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    env.setdefault("PYTHONUNBUFFERED", "1")
    if extra:
        env.update(extra)
    return env


class NodeProcess:
    """A node (or any command) in its own process group; ``stop()`` always leaves nothing behind.

    ``command`` is a list; use ``NodeProcess.module("pkg.module_node", ros_args=[...])`` for a node main.
    Output goes to a log file whose text is available as ``output()`` for failure messages.
    """

    def __init__(self, command: Sequence[str], env: Optional[dict] = None, cwd: Optional[str] = None):
        self.command = list(command)
        self._log = tempfile.NamedTemporaryFile(prefix="node-", suffix=".log", delete=False)
        self._final_output: Optional[str] = None
        self.proc = subprocess.Popen(self.command, stdout=self._log, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL, env=ros_env(env), cwd=cwd,
                                     start_new_session=True)

    @classmethod
    def module(cls, module: str, ros_args: Iterable[str] = (), **kwargs: Any) -> "NodeProcess":
        ros_args = list(ros_args)
        cmd = [sys.executable, "-m", module] + (["--ros-args", *ros_args] if ros_args else [])
        return cls(cmd, **kwargs)

    @property
    def pid(self) -> int:
        return self.proc.pid

    def alive(self) -> bool:
        return self.proc.poll() is None

    def output(self) -> str:
        """Everything the process printed so far (kept after the log file is removed)."""
        if self._final_output is not None:
            return self._final_output
        if not self._log.closed:
            self._log.flush()
        return Path(self._log.name).read_text(errors="replace")

    def signal(self, sig: int) -> None:
        try:
            os.killpg(self.proc.pid, sig)
        except ProcessLookupError:
            pass

    def stop(self, timeout: float = 8.0) -> Optional[int]:
        """SIGINT, then SIGTERM, then SIGKILL to the whole process group; returns the exit code."""
        for sig, wait in ((signal.SIGINT, timeout), (signal.SIGTERM, 3.0), (signal.SIGKILL, 3.0)):
            if self.proc.poll() is not None:
                break
            self.signal(sig)
            try:
                self.proc.wait(timeout=wait)
            except subprocess.TimeoutExpired:
                continue
        # children that outlived the leader
        self.signal(signal.SIGKILL)
        self._log.close()
        return self.proc.returncode

    def cleanup_log(self) -> None:
        self._final_output = self.output()
        try:
            os.unlink(self._log.name)
        except OSError:
            pass

    def __enter__(self) -> "NodeProcess":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.stop()
        self.cleanup_log()


PRIMARY_STATES = {State.PRIMARY_STATE_UNCONFIGURED: "unconfigured", State.PRIMARY_STATE_INACTIVE: "inactive",
                  State.PRIMARY_STATE_ACTIVE: "active", State.PRIMARY_STATE_FINALIZED: "finalized"}
