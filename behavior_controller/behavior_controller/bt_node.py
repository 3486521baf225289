"""The base of every mission node: a py_trees Behaviour with BehaviorTree.CPP ports and halting.

BT.CPP's IDLE is py_trees' INVALID; halting a node is ``stop(Status.INVALID)``, which py_trees propagates
to the children of composites and decorators and which calls ``terminate`` (leaves cancel their goals
there). Status changes are reported to the tree's observer."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Optional

import py_trees
from py_trees.common import Status

from .blackboard import Blackboard, PortError, convert, reference

IDLE = Status.INVALID


@dataclass(frozen=True)
class Port:
    direction: str = "input"          # input | output | inout
    kind: type = str
    default: Any = None               # None: required (inputs)
    description: str = ""

    @property
    def required(self) -> bool:
        return self.direction == "input" and self.default is None


def in_port(kind: type = str, default: Any = None, description: str = "") -> Port:
    return Port("input", kind, default, description)


def out_port(kind: type = object, description: str = "") -> Port:
    return Port("output", kind, None, description)


@dataclass
class TreeContext:
    """What every node of one loaded tree shares: the observer of status changes, a clock, and the
    services of the host (the ROS facade of the behaviour controller, or a fake in tests)."""
    observer: Callable[["BtNode", Status, Status], None] = lambda node, old, new: None
    clock: Callable[[], float] = None
    host: Any = None
    knowledge: Any = None

    def __post_init__(self):
        if self.clock is None:
            import time
            self.clock = time.monotonic


class BtNode(py_trees.behaviour.Behaviour):
    """A node with ports. ``PORTS`` declares them; ``attributes`` holds the XML attributes (literals or
    `{key}`); ``path`` is where it sits in the mission (for messages)."""

    PORTS: dict[str, Port] = {}
    CATEGORY = "action"               # action | condition | control | decorator | subtree

    def __init__(self, name: str, attributes: Optional[dict[str, str]] = None, blackboard: Optional[Blackboard] = None,
                 context: Optional[TreeContext] = None, ports: Optional[dict[str, Port]] = None, path: str = ""):
        super().__init__(name=name)
        self.attributes = dict(attributes or {})
        self.blackboard = blackboard if blackboard is not None else Blackboard()
        self.context = context or TreeContext()
        self.ports = dict(ports if ports is not None else self.PORTS)
        self.path = path or name
        self.bt_status = IDLE

    # ------------------------------------------------------------------ ports
    def get_input(self, name: str) -> Any:
        port = self.ports.get(name)
        if port is None:
            raise PortError(f"{self.path}: no port '{name}'")
        raw = self.attributes.get(name, port.default)
        what = f"{self.path}: port '{name}'"
        key = reference(raw)
        if key is not None:
            if not self.blackboard.has(key):
                raise PortError(f"{what}: blackboard entry '{key}' is not set")
            return convert(self.blackboard.get(key), port.kind, what)
        if raw is None:
            raise PortError(f"{what} has no value")
        return convert(raw, port.kind, what)

    def set_output(self, name: str, value: Any) -> None:
        raw = self.attributes.get(name, "{" + name + "}")
        key = reference(raw)
        if key is None:
            raise PortError(f"{self.path}: output port '{name}' must be a {{key}}, got {raw!r}")
        self.blackboard.set(key, value)

    # ------------------------------------------------------------------ ticking
    def tick(self):
        old = self.bt_status
        if self.status != Status.RUNNING:
            self.initialise()
        try:
            new = self.update()
        except PortError as exc:
            self.report_error(str(exc))
            new = Status.FAILURE
        self.status = new
        if new != old:
            self.bt_status = new
            self.context.observer(self, old, new)
        if new != Status.RUNNING:
            self.stop(new)
        yield self

    def tick_child(self, child: "BtNode") -> Status:
        child.tick_once()
        return child.status

    def halt(self) -> None:
        """Halt this node (and below) if it is running; reset a finished one to IDLE."""
        if self.status != IDLE:
            self.stop(IDLE)

    def stop(self, new_status: Status = IDLE) -> None:
        super().stop(new_status)
        if new_status == IDLE and self.bt_status != IDLE:
            old, self.bt_status = self.bt_status, IDLE
            self.context.observer(self, old, IDLE)

    def report_error(self, message: str) -> None:
        """Tell the host (a TourEvent at level error); the node has already failed."""
        host = self.context.host
        if host is not None and hasattr(host, "event"):
            host.event("error", self.path, "node_error", message)

    def update(self) -> Status:           # py_trees' hook; BT nodes override
        return Status.SUCCESS


class StatefulAction(BtNode):
    """BT.CPP's StatefulActionNode: ``on_start`` on the first tick, ``on_running`` while RUNNING,
    ``on_halted`` when halted while RUNNING. Never blocks."""

    def initialise(self) -> None:
        self._started = False

    def update(self) -> Status:
        if not getattr(self, "_started", False):
            self._started = True
            return self.on_start()
        return self.on_running()

    def terminate(self, new_status: Status) -> None:
        if new_status == IDLE and self.status == Status.RUNNING:
            self.on_halted()

    def on_start(self) -> Status:
        return Status.SUCCESS

    def on_running(self) -> Status:
        return Status.SUCCESS

    def on_halted(self) -> None:
        pass


class ControlNode(BtNode):
    CATEGORY = "control"
    MIN_CHILDREN = 1
    MAX_CHILDREN = 10_000

    def __init__(self, *args, children: Optional[list[BtNode]] = None, **kwargs):
        super().__init__(*args, **kwargs)
        self.children: list[BtNode] = []
        for child in children or []:
            self.add_child(child)

    def add_child(self, child: BtNode) -> None:
        child.parent = self
        self.children.append(child)

    def halt_children(self, start: int = 0) -> None:
        for child in self.children[start:]:
            child.halt()

    def stop(self, new_status: Status = IDLE) -> None:
        # BT.CPP resets every child when a control finishes or is halted
        for child in self.children:
            if child.status != IDLE:
                child.stop(IDLE)
        self.reset()
        BtNode.stop(self, new_status)

    def reset(self) -> None:
        """Forget the control's own state (the index of the running child...)."""

    def iterate(self, direct_descendants: bool = False):
        yield self
        for child in self.children:
            if direct_descendants:
                yield child
            else:
                yield from child.iterate()


class DecoratorNode(ControlNode):
    CATEGORY = "decorator"
    MIN_CHILDREN = 1
    MAX_CHILDREN = 1

    @property
    def child(self) -> BtNode:
        return self.children[0]
