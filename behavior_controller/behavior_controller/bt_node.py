"""The base of every mission node: a py_trees Behaviour with BehaviorTree.CPP v4's ports, ticking and
halting.

BT.CPP's IDLE is py_trees' INVALID. ``execute_tick`` is BT.CPP's ``executeTick``: pre-conditions
(``_failureIf``, ``_successIf``, ``_skipIf``, ``_onlyIf``, ``_while``), ``_onStart``, the node's own tick
(``initialise`` when it was not RUNNING, then ``update``), post-conditions (``_onSuccess``,
``_onFailure``, ``_post``) and the status change. ``SKIPPED`` is returned to the parent while the node
keeps its IDLE status. ``halt`` is what a parent does to a child (BT.CPP's ``haltChild``): a RUNNING node
is halted (``terminate(INVALID)``: leaves cancel their goals; ``_onHalted`` runs), then reset to IDLE.
Status changes are reported to the tree's observer."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Optional

import py_trees
from py_trees.common import Status

from .blackboard import Blackboard, PortError, convert, reference
from .scripting import ScriptError, truthy

IDLE = Status.INVALID
S, F, R = Status.SUCCESS, Status.FAILURE, Status.RUNNING


class _Skipped:
    """BT.CPP's SKIPPED: returned by execute_tick, never stored as a node's status."""
    name = value = "SKIPPED"

    def __repr__(self) -> str:
        return "Status.SKIPPED"


SKIPPED = _Skipped()
STATUS_NAMES = {"SUCCESS": S, "FAILURE": F, "RUNNING": R, "SKIPPED": SKIPPED, "IDLE": IDLE}
# BT.CPP's PreCond order, then _onStart (run only when the node really starts)
PRECONDITIONS = ("_failureIf", "_successIf", "_skipIf", "_onlyIf", "_while")
POSTCONDITIONS = ("_onSuccess", "_onFailure", "_post", "_onHalted", "_onStart")


@dataclass(frozen=True)
class Port:
    direction: str = "input"          # input | output | inout
    kind: type = str
    default: Any = None               # None: required (inputs); for outputs a "{key}" (or "{=}")
    description: str = ""

    @property
    def required(self) -> bool:
        return self.direction == "input" and self.default is None


def in_port(kind: type = str, default: Any = None, description: str = "") -> Port:
    return Port("input", kind, default, description)


def out_port(kind: type = object, description: str = "", default: Optional[str] = None) -> Port:
    """An output port; without ``default`` (for example "{=}") it is written only where the XML maps it."""
    return Port("output", kind, default, description)


@dataclass
class TreeContext:
    """What every node of one loaded tree shares: the observer of status changes, a clock, the services of
    the host (the ROS facade of the behaviour controller, or a fake in tests), scripting enums and the
    wake-up flag (BT.CPP's ``emitWakeUpSignal``: the tree is ticked again at once)."""
    observer: Callable[["BtNode", Status, Status], None] = lambda node, old, new: None
    clock: Callable[[], float] = None
    host: Any = None
    knowledge: Any = None
    enums: dict = field(default_factory=dict)
    wake_up: bool = False

    def __post_init__(self):
        if self.clock is None:
            import time
            self.clock = time.monotonic

    def emit_wake_up(self) -> None:
        self.wake_up = True


class BtNode(py_trees.behaviour.Behaviour):
    """A node with ports. ``PORTS`` declares them; ``attributes`` holds the XML attributes (literals or
    `{key}`); ``path`` is where it sits in the mission (for messages). ``conditions`` holds the compiled
    pre/post-condition scripts by attribute name (set by the loader)."""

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
        self.conditions: dict[str, Callable] = {}
        self.condition_blackboard: Optional[Blackboard] = None    # a SubTree's scripts see its parent's
        self.reset()

    def reset(self) -> None:
        """Forget the node's own state (the index of the running child, a retry count...)."""

    # ------------------------------------------------------------------ ports
    def get_input(self, name: str) -> Any:
        port = self.ports.get(name)
        if port is None:
            raise PortError(f"{self.path}: no port '{name}'")
        raw = self.attributes.get(name, port.default)
        what = f"{self.path}: port '{name}'"
        key = reference(raw)
        if key is not None:
            if key == "=":
                key = name
            value = self.blackboard.get(key, None)
            if value is None:
                raise PortError(f"{what}: blackboard entry '{key}' is not set")
            return convert(value, port.kind, what, self.context.enums)
        if raw is None:
            raise PortError(f"{what} has no value")
        return convert(raw, port.kind, what, self.context.enums)

    def has_input(self, name: str) -> bool:
        port = self.ports.get(name)
        return port is not None and self.attributes.get(name, port.default) is not None

    def set_output(self, name: str, value: Any) -> bool:
        """Write an output port; False (nothing written) where the port is neither mapped nor defaulted,
        as in BT.CPP."""
        port = self.ports.get(name)
        raw = self.attributes.get(name)
        if raw is None and port is not None:
            raw = port.default
        if raw is None:
            return False
        key = name if raw in ("=", "{=}") else reference(raw)
        if key is None:
            raise PortError(f"{self.path}: output port '{name}' must be a {{key}}, got {raw!r}")
        self.blackboard.set(name if key == "=" else key, value)
        return True

    # ------------------------------------------------------------------ ticking
    def tick(self):
        self.execute_tick()
        yield self

    def execute_tick(self) -> Any:
        """BT.CPP's executeTick: the status for the parent (SKIPPED included)."""
        new = None
        if self.conditions:
            try:
                new = self._check_preconditions()
                if new is None and self.status is not R:
                    start = self.conditions.get("_onStart")
                    if start is not None:
                        start(self._script_env())
            except (ScriptError, PortError) as exc:
                new = self._failed(f"{self.path}: {exc}")
        if new is None:
            if self.status is not R:
                self.initialise()
            try:
                new = self.update()
            except (ScriptError, PortError) as exc:
                new = self._failed(str(exc) if str(exc).startswith(self.path) else f"{self.path}: {exc}")
        if (new is S or new is F) and self.conditions:
            try:
                self._run_postconditions(new)
            except (ScriptError, PortError) as exc:
                self.report_error(f"{self.path}: {exc}")
        if new is not SKIPPED:
            self._set_status(new)
        return new

    def _failed(self, message: str) -> Status:
        """A port or script error: the node fails with an event (BT.CPP throws out of the tick)."""
        if self.status is R:
            self.halt_node()
        self.report_error(message)
        return F

    def _script_env(self) -> Blackboard:
        return self.condition_blackboard if self.condition_blackboard is not None else self.blackboard

    def _check_preconditions(self) -> Any:
        conds = self.conditions
        env = None
        if self.status is IDLE:
            for kind in PRECONDITIONS:
                script = conds.get(kind)
                if script is None:
                    continue
                env = env or self._script_env()
                value = truthy(script(env))
                if kind == "_failureIf" and value:
                    return F
                if kind == "_successIf" and value:
                    return S
                if kind == "_skipIf" and value:
                    return SKIPPED
                if kind in ("_onlyIf", "_while") and not value:
                    return SKIPPED
        elif self.status is R:
            script = conds.get("_while")
            if script is not None and not truthy(script(self._script_env())):
                self.halt_node()
                self._set_status(IDLE)
                return SKIPPED
        return None

    def _run_postconditions(self, status: Status) -> None:
        script = self.conditions.get("_onSuccess" if status is S else "_onFailure")
        env = self._script_env()
        if script is not None:
            script(env)
        script = self.conditions.get("_post")
        if script is not None:
            script(env)

    def _set_status(self, new: Status) -> None:
        old = self.status
        if new is not old:
            self.status = new
            self.bt_status = new
            self.context.observer(self, old, new)

    def tick_child(self, child: "BtNode") -> Any:
        return child.execute_tick()

    # ------------------------------------------------------------------ halting
    def halt(self) -> None:
        """What a parent does to a child (BT.CPP's haltChild): halt it if RUNNING, then reset it to IDLE."""
        if self.status is R:
            self.halt_node()
        self._set_status(IDLE)

    def halt_node(self) -> None:
        """BT.CPP's haltNode: the node's own halt, then the _onHalted script."""
        self.on_halt()
        script = self.conditions.get("_onHalted")
        if script is not None:
            try:
                script(self._script_env())
            except (ScriptError, PortError) as exc:
                self.report_error(f"{self.path}: _onHalted: {exc}")

    def on_halt(self) -> None:
        """A leaf's halt: py_trees' terminate(INVALID) while still RUNNING (leaves cancel their goals)."""
        self.terminate(IDLE)

    def reset_status(self) -> None:
        """BT.CPP's resetStatus: IDLE, without halting."""
        self._set_status(IDLE)

    def stop(self, new_status: Status = IDLE) -> None:
        """py_trees' stop: halting when the new status is INVALID."""
        if new_status == IDLE:
            self.halt()
        else:
            self._set_status(new_status)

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

    def halt_child(self, index: int) -> None:
        self.children[index].halt()

    def halt_children(self, start: int = 0) -> None:
        for child in self.children[start:]:
            if child.status is not IDLE:
                child.halt()

    def reset_children(self) -> None:
        """BT.CPP's resetChildren: halt the RUNNING ones, every child back to IDLE."""
        for child in self.children:
            if child.status is not IDLE:
                child.halt()

    def on_halt(self) -> None:
        """BT.CPP's ControlNode::halt: every child halted and reset, the control's own state forgotten."""
        self.reset_children()
        self.reset()

    def request_wake_up(self) -> None:
        self.context.emit_wake_up()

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
