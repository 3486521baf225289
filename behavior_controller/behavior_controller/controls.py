"""BehaviorTree.CPP v4 control nodes with BT.CPP's semantics (not py_trees' policies where they differ):
Sequence, SequenceWithMemory, AsyncSequence, ReactiveSequence, Fallback, AsyncFallback, ReactiveFallback,
Parallel, ParallelAll, IfThenElse, WhileDoElse, Switch2..Switch6."""
from __future__ import annotations

from py_trees.common import Status

from .bt_node import IDLE, SKIPPED, ControlNode, PortError, in_port

S, F, R = Status.SUCCESS, Status.FAILURE, Status.RUNNING


class _InOrder(ControlNode):
    """Sequence and Fallback (BT.CPP's SequenceNode / FallbackNode): children in order from the one that
    was running. ``ENDS_ON`` is the child status that ends the node at once (FAILURE for a Sequence,
    SUCCESS for a Fallback) and resets every child; when all children returned the other status (or were
    skipped) the node returns it (SKIPPED when all were skipped). ``ASYNC``: after a child that finished in
    one tick, return RUNNING and ask for a wake-up (the tree ticks again at once), so the node can be
    interrupted between children."""
    ENDS_ON = F
    ASYNC = False

    def reset(self) -> None:
        self.index = 0
        self.skipped = 0

    def update(self) -> Status:
        n = len(self.children)
        if self.status is not R:
            self.skipped = 0
        goes_on = S if self.ENDS_ON is F else F
        while self.index < n:
            child = self.children[self.index]
            before = child.status
            status = child.execute_tick()
            if status is R:
                return R
            if status is self.ENDS_ON:
                self.reset_children()
                self.index = 0
                return status
            if status is goes_on:
                self.index += 1
                if self.ASYNC and before is IDLE and self.index < n:
                    self.request_wake_up()
                    return R
            else:                              # SKIPPED
                self.index += 1
                self.skipped += 1
        all_skipped = self.skipped == n
        self.reset_children()
        self.reset()
        return SKIPPED if all_skipped else goes_on


class Sequence(_InOrder):
    """Ticks children in order; remembers the running child; a failure resets to the first child."""
    ENDS_ON = F


class AsyncSequence(Sequence):
    """A Sequence that yields (RUNNING plus a wake-up) after each child that finished in one tick."""
    ASYNC = True


class Fallback(_InOrder):
    """Ticks children in order until one succeeds; remembers the running child."""
    ENDS_ON = S


class AsyncFallback(Fallback):
    """A Fallback that yields (RUNNING plus a wake-up) after each child that failed in one tick."""
    ASYNC = True


class SequenceWithMemory(ControlNode):
    """Like Sequence, but a failure does not reset the index (the next tick resumes at the child that
    failed, halting only it and the ones after it), and neither does a halt."""

    def reset(self) -> None:
        self.index = 0
        self.skipped = 0

    def on_halt(self) -> None:
        # BT.CPP keeps current_child_idx_ across a halt
        index = self.index
        super().on_halt()
        self.index = index

    def update(self) -> Status:
        n = len(self.children)
        if self.status is not R:
            self.skipped = 0
        while self.index < n:
            status = self.children[self.index].execute_tick()
            if status is R:
                return R
            if status is F:
                self.halt_children(self.index)
                return F
            self.index += 1
            if status is SKIPPED:
                self.skipped += 1
        all_skipped = self.skipped == n
        self.reset_children()
        self.index = 0
        return SKIPPED if all_skipped else S


class _Reactive(ControlNode):
    """ReactiveSequence and ReactiveFallback: every tick starts again from the first child; a RUNNING
    child halts (resets to IDLE) every other child; ``ENDS_ON`` ends the node at once with that status."""
    ENDS_ON = F

    def update(self) -> Status:
        all_skipped = True
        for i, child in enumerate(self.children):
            status = child.execute_tick()
            all_skipped = all_skipped and status is SKIPPED
            if status is R:
                for j, other in enumerate(self.children):
                    if j != i and other.status is not IDLE:
                        other.halt()
                return R
            if status is self.ENDS_ON:
                self.reset_children()
                return status
            if status is SKIPPED:
                child.halt()
        self.reset_children()
        if all_skipped:
            return SKIPPED
        return S if self.ENDS_ON is F else F


class ReactiveSequence(_Reactive):
    """Ticks every child from the first on each tick; a RUNNING child resets the others."""
    ENDS_ON = F


class ReactiveFallback(_Reactive):
    """Ticks every child from the first on each tick until one succeeds."""
    ENDS_ON = S


def threshold(value: int, n: int) -> int:
    """A Parallel count: negative counts from the number of children (-1 = all)."""
    return max(n + value + 1, 0) if value < 0 else value


class Parallel(ControlNode):
    """BT.CPP's ParallelNode: ticks the children in order that have not finished; after each child it
    decides: SUCCESS once success_count succeeded, FAILURE once failure_count failed or success became
    impossible (so a later child is not started that tick). Every child is reset when it completes."""
    PORTS = {"success_count": in_port(int, -1, "children that must succeed (-1 = all)"),
             "failure_count": in_port(int, 1, "children whose failure fails the node")}

    def reset(self) -> None:
        self.completed: set[int] = set()
        self.successes = 0
        self.failures = 0

    def update(self) -> Status:
        n = len(self.children)
        raw_success = self.get_input("success_count")
        need_success = threshold(raw_success, n)
        need_failure = threshold(self.get_input("failure_count"), n)
        if n < need_success:
            raise PortError(f"{self.path}: success_count {need_success} is more than the {n} children")
        if n < need_failure:
            raise PortError(f"{self.path}: failure_count {need_failure} is more than the {n} children")
        skipped = 0
        for i, child in enumerate(self.children):
            if i not in self.completed:
                status = child.execute_tick()
                if status is SKIPPED:
                    skipped += 1
                elif status is S:
                    self.completed.add(i)
                    self.successes += 1
                elif status is F:
                    self.completed.add(i)
                    self.failures += 1
            if self.successes >= need_success or (raw_success < 0 and self.successes + skipped >= need_success):
                self.reset_children()
                self.reset()
                return S
            if n - self.failures < need_success or self.failures == need_failure:
                self.reset_children()
                self.reset()
                return F
        return SKIPPED if skipped == n else R


class ParallelAll(ControlNode):
    """BT.CPP's ParallelAllNode: runs every child to completion; FAILURE if at least max_failures failed
    (negative counts from the number of children), else SUCCESS."""
    PORTS = {"max_failures": in_port(int, 1, "failures that fail the node (-1 = all)")}

    def reset(self) -> None:
        self.completed: set[int] = set()
        self.failures = 0

    def update(self) -> Status:
        n = len(self.children)
        need_failure = threshold(self.get_input("max_failures"), n)
        if n < need_failure:
            raise PortError(f"{self.path}: max_failures {need_failure} is more than the {n} children")
        skipped = 0
        for i, child in enumerate(self.children):
            if i in self.completed:
                continue
            status = child.execute_tick()
            if status is S:
                self.completed.add(i)
            elif status is F:
                self.completed.add(i)
                self.failures += 1
            elif status is SKIPPED:
                skipped += 1
        if skipped == n:
            return SKIPPED
        if skipped + len(self.completed) >= n:
            result = F if self.failures >= need_failure else S
            self.reset_children()
            self.reset()
            return result
        return R


class IfThenElse(ControlNode):
    """Child 1 is the condition; SUCCESS ticks child 2, FAILURE ticks child 3 (or fails with 2 children).
    Not reactive: the condition is not re-evaluated while a branch runs."""
    MIN_CHILDREN, MAX_CHILDREN = 2, 3

    def reset(self) -> None:
        self.branch = 0

    def update(self) -> Status:
        if self.branch == 0:
            status = self.children[0].execute_tick()
            if status is R:
                return R
            if status is S:
                self.branch = 1
            elif status is F:
                if len(self.children) == 3:
                    self.branch = 2
                else:
                    return F
            else:
                return status                   # a skipped condition
        status = self.children[self.branch].execute_tick()
        if status is R:
            return R
        self.reset_children()
        self.branch = 0
        return status


class WhileDoElse(ControlNode):
    """Reactive: the condition (child 1) is ticked every time; SUCCESS runs child 2 (halting child 3),
    FAILURE runs child 3 (halting child 2), or fails with 2 children."""
    MIN_CHILDREN, MAX_CHILDREN = 2, 3

    def update(self) -> Status:
        status = self.children[0].execute_tick()
        if status is R:
            return R
        if status is S:
            if len(self.children) == 3:
                self.halt_child(2)
            result = self.children[1].execute_tick()
        elif status is F:
            if len(self.children) == 3:
                self.halt_child(1)
                result = self.children[2].execute_tick()
            else:
                result = F
        else:
            return status
        if result is R:
            return R
        self.reset_children()
        return result


def _text(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def _number(text: str, enums: dict, kind: type):
    text = text.strip()
    if text in enums:
        return enums[text]
    try:
        return kind(text)
    except ValueError:
        return None


def switch_matches(variable: str, case: str, enums: dict) -> bool:
    """BT.CPP's CheckStringEquality: equal strings, or equal as integers (enum names read as their
    value), or equal as real numbers."""
    if variable == case:
        return True
    a, b = _number(variable, enums, int), _number(case, enums, int)
    if a is not None and b is not None and a == b:
        return True
    try:
        x, y = float(variable), float(case)
    except ValueError:
        return False
    return abs(x - y) <= 1.2e-7


class _Switch(ControlNode):
    """SwitchN: ``variable`` compared with ``case_1`` .. ``case_N``; the matching child runs, the last
    child is the default. A child that was running is halted when another case matches."""
    CASES = 2

    def reset(self) -> None:
        self.running = -1

    def update(self) -> Status:
        match = self.CASES
        attrs = self.attributes
        if "variable" in attrs:
            try:
                variable = _text(self.get_input("variable"))
            except PortError:
                variable = None
            if variable is not None:
                enums = self.context.enums
                for i in range(self.CASES):
                    key = f"case_{i + 1}"
                    if key in attrs and switch_matches(variable, _text(self.get_input(key)), enums):
                        match = i
                        break
        if self.running != -1 and self.running != match:
            self.halt_child(self.running)
        status = self.children[match].execute_tick()
        if status is SKIPPED:
            self.running = -1
        elif status is R:
            self.running = match
        else:
            self.reset_children()
            self.running = -1
        return status


def _switch(n: int) -> type:
    ports = {"variable": in_port(str, "", "the value compared with the cases")}
    ports.update({f"case_{i + 1}": in_port(str, "", f"case {i + 1}") for i in range(n)})
    cls = type(f"Switch{n}", (_Switch,), {"CASES": n, "PORTS": ports, "MIN_CHILDREN": n + 1,
                                          "MAX_CHILDREN": n + 1,
                                          "__doc__": f"Switch over {n} cases plus a default child."})
    cls.__module__ = __name__
    return cls


SWITCHES = [_switch(n) for n in range(2, 7)]
CONTROLS = {cls.__name__: cls for cls in (Sequence, SequenceWithMemory, AsyncSequence, ReactiveSequence, Fallback,
                                          AsyncFallback, ReactiveFallback, Parallel, ParallelAll, IfThenElse,
                                          WhileDoElse, *SWITCHES)}
