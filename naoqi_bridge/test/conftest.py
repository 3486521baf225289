"""Shared fixtures of the naoqi_bridge tests: pepper_sim's fake NAOqi in its own process, and the bridge
(naoqi backend) started against it beside a RosHarness."""
import signal
import socket
from dataclasses import dataclass
from typing import Iterator

import pytest

from dec_common.testing import LifecycleClient, NodeProcess, RosHarness
from pepper_sim.fake_naoqi import spawn


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class FakeNaoqi:
    """The fake robot on a free port; after ``stop()``, ``start()`` brings a fresh one up on the same port
    (a robot that went away and came back)."""

    def __init__(self) -> None:
        self.port = free_port()
        self.process = spawn(self.port)

    def start(self) -> None:
        self.process = spawn(self.port)

    def stop(self) -> None:
        if self.process.alive():
            self.process.signal(signal.SIGCONT)      # a paused one (a cut link) must hear the stop
        self.process.stop()
        self.process.cleanup_log()

    def bridge_args(self, *extra: str) -> list[str]:
        """The bridge's ROS arguments for this robot: naoqi backend, 5 fps camera, reconnect within 1 s."""
        return ["-p", "backend:=naoqi", "-p", "robot_ip:=127.0.0.1", "-p", f"port:={self.port}",
                "-p", "camera_fps:=5.0", "-p", "reconnect_max_delay:=1.0", "-p", "cmd_vel_timeout:=0.0", *extra]


@dataclass
class BridgeOnFakeNaoqi:
    fake: FakeNaoqi
    bridge: NodeProcess
    harness: RosHarness

    def activate(self, node) -> LifecycleClient:
        """Configure and activate the bridge from ``node``; its lifecycle client."""
        lifecycle = LifecycleClient(node, "/naoqi_bridge")
        assert lifecycle.wait_for_services(20.0), self.bridge.output()
        assert lifecycle.change_state("configure", timeout=30.0) and lifecycle.change_state("activate"), \
            self.bridge.output()[-2000:]
        return lifecycle


@pytest.fixture
def fake_naoqi() -> Iterator[FakeNaoqi]:
    fake = FakeNaoqi()
    try:
        yield fake
    finally:
        fake.stop()


@pytest.fixture
def bridge_on_fake_naoqi(fake_naoqi) -> Iterator[BridgeOnFakeNaoqi]:
    """The bridge process (not configured yet) connected to ``fake_naoqi``, and a harness for the test's
    nodes; the bridge stops before the fake robot does."""
    with NodeProcess.module("naoqi_bridge.naoqi_bridge_node", ros_args=fake_naoqi.bridge_args()) as bridge, \
            RosHarness() as harness:
        yield BridgeOnFakeNaoqi(fake_naoqi, bridge, harness)
