"""Fuzzing every interface of the running system (tour_sim's nodes) with hypothesis: hostile goals,
requests and messages (dec_common.fuzzing) go to every action server, service and subscribed topic that
the interface registry lists for a running node. Every goal and request must get an answer (a refusal or a
result) within a bounded time, and every node must still be alive and active at the end. The test prints
how many cases each interface got. FUZZ_EXAMPLES sets the cases per interface (a few in make test; make
fuzz runs many more)."""
import os
import subprocess
import sys
import time

import pytest
from hypothesis import HealthCheck, Phase, given, settings

from dec_common.calls import ActionCall, CallState, DecActionClient, ServiceCall
from dec_common.fuzzing import message_strategy
from dec_common.interfaces import InterfaceRegistry
from dec_common.lifecycle_client import LifecycleClient
from dec_common.messages import get_interface
from dec_common.qos import profile
from dec_common.testing import NodeProcess, RosHarness, wait_for
from dec_launch.profile import load_profile

pytestmark = pytest.mark.process
EXAMPLES = int(os.environ.get("FUZZ_EXAMPLES", "4"))
ANSWER_TIMEOUT = 15.0


def fuzz_settings():
    return settings(max_examples=EXAMPLES, deadline=None, database=None, derandomize=True,
                    phases=[Phase.explicit, Phase.generate], suppress_health_check=list(HealthCheck))


def targets(registry: InterfaceRegistry, running: set[str]):
    """(entry, ROS name, what the fuzzer sends) for every interface a running node serves or listens to."""
    for entry in registry.interfaces.values():
        name = entry.name_for("pepper")
        if name is None:
            continue
        try:
            cls = get_interface(entry.type)
        except Exception:
            continue                      # a package this workspace does not have
        if entry.kind == "topic" and running & set(entry.users):
            yield entry, "/" + name, cls
        elif entry.kind in ("service", "action") and running & set(entry.providers):
            yield entry, "/" + name, cls


def test_every_interface_survives_hostile_input(tmp_path):
    profile_nodes = load_profile("tour_sim").nodes
    running = {n.name for n in profile_nodes}
    command = [sys.executable, "-m", "dec_launch.cli", "launch", "tour_sim", "--quiet", "--run-dir",
               str(tmp_path / "run"), "--set", "behavior_controller.exit_when_done=false",
               "--set", "behavior_controller.restart_when_done=true", "--set", "naoqi_bridge.camera_fps=5.0"]
    counts: dict[str, int] = {}
    with NodeProcess(command) as launch, RosHarness() as harness:
        assert wait_for(lambda: "nodes up" in launch.output(), 120.0), launch.output()[-3000:]
        probe = harness.make_node("fuzzer")
        registry = InterfaceRegistry.load()
        for entry, name, cls in targets(registry, running):
            count = 0
            if entry.kind == "topic":
                publisher = probe.create_publisher(cls, name, profile(entry.qos, entry.depth))
                time.sleep(0.3)

                @fuzz_settings()
                @given(message_strategy(cls))
                def send(msg):
                    nonlocal count
                    publisher.publish(msg)
                    count += 1
                    time.sleep(0.02)
            elif entry.kind == "service":
                client = probe.create_client(cls, name)

                @fuzz_settings()
                @given(message_strategy(cls.Request))
                def send(request):
                    nonlocal count
                    call = ServiceCall(client, request, server_timeout=ANSWER_TIMEOUT, response_timeout=ANSWER_TIMEOUT)
                    state = call.wait()
                    assert state is CallState.SUCCEEDED, f"{name}: no answer to {request}: {call.error}"
                    count += 1
            else:
                client = DecActionClient(probe, cls, name)

                @fuzz_settings()
                @given(message_strategy(cls.Goal))
                def send(goal):
                    nonlocal count
                    call = ActionCall(client, goal, server_timeout=ANSWER_TIMEOUT, accept_timeout=ANSWER_TIMEOUT,
                                      result_timeout=3 * ANSWER_TIMEOUT)
                    end = time.monotonic() + 0.3
                    while not call.poll().done and time.monotonic() < end:
                        time.sleep(0.01)
                    call.cancel()
                    state = call.wait()
                    assert state is not CallState.TIMEOUT and state is not CallState.UNAVAILABLE, \
                        f"{name}: goal {goal} got no answer: {call.error}"
                    assert "did not answer" not in call.error, f"{name}: {call.error}"
                    count += 1
            send()
            counts[f"{entry.kind} {name}"] = count
        time.sleep(1.0)
        output = launch.output()
        assert " died " not in output, output[-4000:]
        for node in profile_nodes:
            if node.managed:
                client = LifecycleClient(probe, node.fqn)
                assert client.wait_for_services(10.0), f"{node.fqn} does not answer any more"
                assert client.get_state() == "active", f"{node.fqn} left active"
    width = max(len(k) for k in counts)
    print("\ncases per interface:\n" + "\n".join(f"  {k:<{width}}  {v}" for k, v in sorted(counts.items())))
    assert counts and all(v >= 1 for v in counts.values()), counts   # a request type without fields has one case
    assert sum(k.startswith("action") for k in counts) >= 5 and sum(k.startswith("service") for k in counts) >= 5


if __name__ == "__main__":        # make fuzz
    sys.exit(subprocess.call([sys.executable, "-m", "pytest", __file__, "-s", "-q"]))
