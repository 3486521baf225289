"""BehaviorTree.CPP v4 control nodes with BT.CPP's semantics (not py_trees' policies where they differ)."""
from __future__ import annotations

from py_trees.common import Status

from .bt_node import IDLE, ControlNode, in_port

S, F, R = Status.SUCCESS, Status.FAILURE, Status.RUNNING


class _InOrder(ControlNode):
    """Sequence and Fallback: tick children in order, remembering the running child. ``ENDS_ON`` is the
    child status that ends the node with that status at once (FAILURE for a Sequence, SUCCESS for a
    Fallback); when every child returned the other status, the node returns it."""
    ENDS_ON = F
    MEMORY_ON_END = False

    def reset(self) -> None:
        self.index = 0

    def initialise(self) -> None:
        if not hasattr(self, "index"):
            self.index = 0

    def update(self) -> Status:
        while self.index < len(self.children):
            status = self.tick_child(self.children[self.index])
            if status == R:
                return R
            if status == self.ENDS_ON:
                keep = self.index if self.MEMORY_ON_END else 0
                self.halt_children()
                self.index = keep
                return status
            self.index += 1
        self.index = 0
        return S if self.ENDS_ON == F else F

    def stop(self, new_status: Status = IDLE) -> None:
        keep = getattr(self, "index", 0) if (self.MEMORY_ON_END and new_status == self.ENDS_ON) else 0
        super().stop(new_status)
        self.index = keep


class Sequence(_InOrder):
    """Ticks children in order; remembers the running child; a failure resets to the first child."""
    ENDS_ON = F


class SequenceWithMemory(Sequence):
    """Like Sequence, but after a failure the next tick resumes at the child that failed."""
    MEMORY_ON_END = True


class _Reactive(ControlNode):
    """ReactiveSequence and ReactiveFallback: every tick starts again from the first child; a RUNNING
    child halts the ones after it; ``ENDS_ON`` ends the node at once with that status."""
    ENDS_ON = F

    def update(self) -> Status:
        for i, child in enumerate(self.children):
            status = self.tick_child(child)
            if status == R:
                self.halt_children(i + 1)
                return R
            if status == self.ENDS_ON:
                self.halt_children()
                return status
        return S if self.ENDS_ON == F else F


class ReactiveSequence(_Reactive):
    """Ticks every child from the first on each tick; a RUNNING child halts the ones after it."""
    ENDS_ON = F


class Fallback(_InOrder):
    """Ticks children in order until one succeeds; remembers the running child."""
    ENDS_ON = S


class ReactiveFallback(_Reactive):
    """Ticks every child from the first on each tick until one succeeds."""
    ENDS_ON = S


def _threshold(value: int, n: int) -> int:
    return n + value + 1 if value < 0 else value


class Parallel(ControlNode):
    """Ticks all children; SUCCESS once success_count succeeded, FAILURE once failure_count failed (or
    success became impossible); negative counts count from the number of children (-1 = all). Finished
    children are not ticked again; the rest are halted when the node completes."""
    PORTS = {"success_count": in_port(int, -1, "children that must succeed (-1 = all)"),
             "failure_count": in_port(int, 1, "children whose failure fails the node")}

    def reset(self) -> None:
        self.done: dict[int, Status] = {}

    def initialise(self) -> None:
        if not hasattr(self, "done"):
            self.done = {}

    def update(self) -> Status:
        n = len(self.children)
        need_success = _threshold(self.get_input("success_count"), n)
        need_failure = _threshold(self.get_input("failure_count"), n)
        for i, child in enumerate(self.children):
            if i in self.done:
                continue
            status = self.tick_child(child)
            if status in (S, F):
                self.done[i] = status
        successes = sum(1 for s in self.done.values() if s == S)
        failures = sum(1 for s in self.done.values() if s == F)
        if successes >= need_success:
            self.halt_children()
            self.done = {}
            return S
        if failures >= need_failure or n - failures < need_success:
            self.halt_children()
            self.done = {}
            return F
        return R


class IfThenElse(ControlNode):
    """Child 1 is the condition; SUCCESS ticks child 2, FAILURE ticks child 3 (or fails with 2 children).
    Not reactive: the condition is not re-evaluated while a branch runs."""
    MIN_CHILDREN, MAX_CHILDREN = 2, 3

    def reset(self) -> None:
        self.branch = 0

    def initialise(self) -> None:
        if not hasattr(self, "branch"):
            self.branch = 0

    def update(self) -> Status:
        if self.branch == 0:
            status = self.tick_child(self.children[0])
            if status == R:
                return R
            if status == S:
                self.branch = 1
            elif len(self.children) == 3:
                self.branch = 2
            else:
                return F
        status = self.tick_child(self.children[self.branch])
        if status != R:
            self.branch = 0
        return status


class WhileDoElse(ControlNode):
    """Reactive: the condition (child 1) is ticked every time; SUCCESS runs child 2 (halting child 3),
    FAILURE runs child 3 (halting child 2), or fails with 2 children."""
    MIN_CHILDREN, MAX_CHILDREN = 2, 3

    def update(self) -> Status:
        status = self.tick_child(self.children[0])
        if status == R:
            return R
        if status == S:
            if len(self.children) == 3:
                self.children[2].halt()
            branch = self.children[1]
        else:
            self.children[1].halt()
            if len(self.children) == 2:
                return F
            branch = self.children[2]
        return self.tick_child(branch)


CONTROLS = {cls.__name__: cls for cls in (Sequence, SequenceWithMemory, ReactiveSequence, Fallback,
                                          ReactiveFallback, Parallel, IfThenElse, WhileDoElse)}
