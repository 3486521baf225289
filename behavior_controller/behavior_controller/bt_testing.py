"""Test doubles for missions, after the ones BehaviorTree.CPP's own tests use (ROS-free): counting
leaves (``register_test_tick``: TestA, TestB, ... like BT.CPP's RegisterTestTick), a condition and a
synchronous action with a settable result, an asynchronous action that runs for a time on the tree's
clock, an action that keeps running, an action that says its message (BT.CPP's SaySomething), a fake
clock, an observer that counts statuses per node (BT.CPP's TreeObserver), and ``load_text`` (BT.CPP's
createTreeFromText)."""
from __future__ import annotations

from collections import defaultdict
from typing import Optional

from py_trees.common import Status

from .bt_node import IDLE, BtNode, StatefulAction, TreeContext, in_port
from .library import DEC_LIBRARY
from .mission_loader import Mission, MissionLoader, Registry

S, F, R = Status.SUCCESS, Status.FAILURE, Status.RUNNING


class FakeClock:
    """The tree's clock, moved by hand (``sleep(ms)``) instead of waiting."""

    def __init__(self, t: float = 0.0):
        self.t = t

    def __call__(self) -> float:
        return self.t

    def sleep(self, msec: float) -> None:
        self.t += msec / 1000.0


class Observer:
    """Counts every status a node reached, by node name (BT.CPP's TreeObserver statistics)."""

    def __init__(self):
        self.counts: dict[str, dict[str, int]] = defaultdict(lambda: defaultdict(int))
        self.transitions: list[tuple[str, str, str]] = []

    def __call__(self, node: BtNode, old: Status, new: Status) -> None:
        self.counts[node.name][new.name] += 1
        self.transitions.append((node.name, old.name, new.name))

    def success_count(self, name: str) -> int:
        return self.counts[name]["SUCCESS"]

    def failure_count(self, name: str) -> int:
        return self.counts[name]["FAILURE"]


class ConditionTest(BtNode):
    """BT.CPP's ConditionTestNode: returns ``result`` (SUCCESS by default), counts its ticks."""
    CATEGORY = "condition"

    def __init__(self, name: str = "condition", result: Status = S, **kwargs):
        super().__init__(name, **kwargs)
        self.result = result
        self.tick_count = 0

    def update(self) -> Status:
        self.tick_count += 1
        return self.result


class SyncActionTest(ConditionTest):
    """BT.CPP's SyncActionTest: an action that completes in one tick with ``result``."""
    CATEGORY = "action"

    def __init__(self, name: str = "action", result: Status = S, **kwargs):
        super().__init__(name, result, **kwargs)


class AsyncActionTest(StatefulAction):
    """BT.CPP's AsyncActionTest: RUNNING for ``msec`` on the tree's clock after it starts, then
    ``result``; counts ticks, successes, failures and halts."""

    def __init__(self, name: str = "action", msec: float = 100.0, result: Status = S, **kwargs):
        super().__init__(name, **kwargs)
        self.msec, self.result = msec, result
        self.tick_count = self.success_count = self.failure_count = self.halt_count = 0

    def on_start(self) -> Status:
        self.tick_count += 1
        self.until = self.context.clock() + self.msec / 1000.0
        return R

    def on_running(self) -> Status:
        if self.context.clock() < self.until:
            return R
        if self.result is S:
            self.success_count += 1
        elif self.result is F:
            self.failure_count += 1
        return self.result

    def on_halted(self) -> None:
        self.halt_count += 1


class KeepRunning(StatefulAction):
    """RUNNING forever; counts halts."""

    def __init__(self, name: str = "KeepRunning", **kwargs):
        super().__init__(name, **kwargs)
        self.halt_count = 0

    def on_start(self) -> Status:
        return R

    def on_running(self) -> Status:
        return R

    def on_halted(self) -> None:
        self.halt_count += 1


class SaySomething(BtNode):
    """Appends its ``message`` input to ``SaySomething.said`` (reset it before a test) and succeeds."""
    PORTS = {"message": in_port(str, None)}
    said: list = []

    def update(self) -> Status:
        SaySomething.said.append(self.get_input("message"))
        return S


def register_test_tick(registry: Registry, prefix: str = "Test", count: int = 6,
                       counters: Optional[list[int]] = None) -> list[int]:
    """``{prefix}A``, ``{prefix}B``, ... synchronous actions that count their ticks in the returned list
    and succeed (BT.CPP's RegisterTestTick)."""
    counters = counters if counters is not None else [0] * count
    for i in range(len(counters)):
        def update(self, i=i):
            counters[i] += 1
            return S
        cls = type(f"{prefix}{chr(ord('A') + i)}", (BtNode,), {"update": update, "PORTS": {}})
        registry.register(cls.__name__, cls)
    return counters


def counting_registry(count: int = 6, prefix: str = "Test") -> tuple[Registry, list[int]]:
    """The DEC library plus ``register_test_tick``'s counting leaves: (registry, their tick counters)."""
    registry = Registry(DEC_LIBRARY)
    return registry, register_test_tick(registry, prefix, count)


def register_class(registry: Registry, name: str, cls: type, **fixed) -> None:
    """Register ``cls`` under ``name``, with constructor arguments fixed (BT.CPP's registerNodeType with
    extra arguments)."""
    if fixed:
        cls = type(name, (cls,), {"__init__": lambda self, *a, _base=cls, **k: _base.__init__(
            self, *a, **{**fixed, **k})})
    registry.register(name, cls)


def load_text(xml: str, registry: Optional[Registry] = None, context: Optional[TreeContext] = None,
              main_tree: str = "") -> Mission:
    """A mission from XML text, with the DEC library unless ``registry`` is given."""
    registry = registry if registry is not None else Registry(DEC_LIBRARY)
    return MissionLoader(registry, context or TreeContext()).load_text(xml, main_tree)


def find(mission: Mission, name: str) -> BtNode:
    """The first node with this name (or ID)."""
    for node in mission.nodes():
        if node.name == name or getattr(node, "node_id", "") == name:
            return node
    raise KeyError(name)


__all__ = ["IDLE", "FakeClock", "Observer", "ConditionTest", "SyncActionTest", "AsyncActionTest", "KeepRunning",
           "register_test_tick", "register_class", "load_text", "find"]
