"""BehaviorTree.CPP v4 decorators and built-in leaves."""
from __future__ import annotations

from py_trees.common import Status

from .bt_node import BtNode, DecoratorNode, StatefulAction, in_port

S, F, R = Status.SUCCESS, Status.FAILURE, Status.RUNNING


class Inverter(DecoratorNode):
    def update(self) -> Status:
        status = self.tick_child(self.child)
        return {S: F, F: S}.get(status, status)


class ForceSuccess(DecoratorNode):
    def update(self) -> Status:
        status = self.tick_child(self.child)
        return R if status == R else S


class ForceFailure(DecoratorNode):
    def update(self) -> Status:
        status = self.tick_child(self.child)
        return R if status == R else F


class RetryUntilSuccessful(DecoratorNode):
    """Retries a failing child up to num_attempts times (-1 = forever); the retry happens on the next tick,
    so the tree never loops inside one tick."""
    PORTS = {"num_attempts": in_port(int, None, "attempts before failing (-1 = forever)")}

    def reset(self) -> None:
        self.tries = 0

    def initialise(self) -> None:
        if not hasattr(self, "tries"):
            self.tries = 0

    def update(self) -> Status:
        limit = self.get_input("num_attempts")
        status = self.tick_child(self.child)
        if status == S:
            self.tries = 0
            return S
        if status == F:
            self.tries += 1
            self.child.halt()
            if limit >= 0 and self.tries >= limit:
                self.tries = 0
                return F
            return R
        return status


class KeepRunningUntilFailure(DecoratorNode):
    def update(self) -> Status:
        status = self.tick_child(self.child)
        if status == S:
            self.child.halt()
            return R
        return status


class Repeat(DecoratorNode):
    """Runs a succeeding child num_cycles times (-1 = forever); a failure fails it."""
    PORTS = {"num_cycles": in_port(int, None, "repetitions (-1 = forever)")}

    def reset(self) -> None:
        self.count = 0

    def initialise(self) -> None:
        if not hasattr(self, "count"):
            self.count = 0

    def update(self) -> Status:
        cycles = self.get_input("num_cycles")
        status = self.tick_child(self.child)
        if status == S:
            self.count += 1
            self.child.halt()
            if 0 <= cycles <= self.count:
                self.count = 0
                return S
            return R
        if status == F:
            self.count = 0
        return status


class Timeout(DecoratorNode):
    """Fails (halting the child) when the child runs longer than msec."""
    PORTS = {"msec": in_port(int, None, "milliseconds")}

    def initialise(self) -> None:
        self.started = self.context.clock()

    def update(self) -> Status:
        if (self.context.clock() - self.started) * 1000.0 >= self.get_input("msec"):
            self.child.halt()
            return F
        return self.tick_child(self.child)


class Delay(DecoratorNode):
    """Waits delay_msec, then ticks the child and returns its status."""
    PORTS = {"delay_msec": in_port(int, None, "milliseconds before the child runs")}

    def initialise(self) -> None:
        self.started = self.context.clock()

    def update(self) -> Status:
        if (self.context.clock() - self.started) * 1000.0 < self.get_input("delay_msec"):
            return R
        return self.tick_child(self.child)


class AlwaysSuccess(BtNode):
    def update(self) -> Status:
        return S


class AlwaysFailure(BtNode):
    def update(self) -> Status:
        return F


class Sleep(StatefulAction):
    PORTS = {"msec": in_port(int, None, "milliseconds")}

    def on_start(self) -> Status:
        self.until = self.context.clock() + self.get_input("msec") / 1000.0
        return self.on_running()

    def on_running(self) -> Status:
        return S if self.context.clock() >= self.until else R


class SetBlackboard(BtNode):
    """Writes ``value`` (a literal or a {key}) to the entry named by ``output_key``."""
    PORTS = {"value": in_port(str, None, "value to write"), "output_key": in_port(str, None, "entry to write")}

    def update(self) -> Status:
        key = self.attributes.get("output_key", "")
        from .blackboard import reference
        name = reference(key) or key
        raw = self.attributes.get("value", "")
        ref = reference(raw)
        self.blackboard.set(name, self.blackboard.get(ref) if ref else raw)
        return S


DECORATORS = {cls.__name__: cls for cls in (Inverter, ForceSuccess, ForceFailure, RetryUntilSuccessful,
                                            KeepRunningUntilFailure, Repeat, Timeout, Delay)}
BUILTIN_LEAVES = {cls.__name__: cls for cls in (AlwaysSuccess, AlwaysFailure, Sleep, SetBlackboard)}
for _cls in BUILTIN_LEAVES.values():
    _cls.CATEGORY = "action"
