"""BehaviorTree.CPP v4 decorators and built-in leaves (Script, ScriptCondition, Sleep, SetBlackboard...).

Timers (Timeout, Delay, Sleep) are read from the tree's clock on each tick instead of BT.CPP's timer
thread, so they resolve on the first tick after they expire."""
from __future__ import annotations

from py_trees.common import Status

from .blackboard import PortError, reference
from .bt_node import IDLE, SKIPPED, STATUS_NAMES, BtNode, DecoratorNode, StatefulAction, in_port
from .scripting import parse, truthy

S, F, R = Status.SUCCESS, Status.FAILURE, Status.RUNNING


class Inverter(DecoratorNode):
    def update(self) -> Status:
        status = self.child.execute_tick()
        if status is S or status is F:
            self.child.reset_status()
            return F if status is S else S
        return status


class ForceSuccess(DecoratorNode):
    def update(self) -> Status:
        status = self.child.execute_tick()
        if status is S or status is F:
            self.child.reset_status()
            return S
        return status


class ForceFailure(DecoratorNode):
    def update(self) -> Status:
        status = self.child.execute_tick()
        if status is S or status is F:
            self.child.reset_status()
            return F
        return status


class RetryUntilSuccessful(DecoratorNode):
    """Retries a failing child up to num_attempts times (-1 = forever; 0 = FAILURE without ticking it).
    A child that was RUNNING and fails is ticked again in the same tick; one that failed in a single tick
    is ticked again after a wake-up (the tree re-ticks at once), as in BT.CPP."""
    PORTS = {"num_attempts": in_port(int, None, "attempts before failing (-1 = forever)")}

    def reset(self) -> None:
        self.tries = 0

    def update(self) -> Status:
        limit = self.get_input("num_attempts")
        go_on = self.tries < limit or limit == -1
        while go_on:
            before = self.child.status
            status = self.child.execute_tick()
            if status is S:
                self.tries = 0
                self.child.reset_status()
                return S
            if status is F:
                self.tries += 1
                limit = self.get_input("num_attempts")
                go_on = self.tries < limit or limit == -1
                self.child.reset_status()
                if before is IDLE and go_on:
                    self.context.emit_wake_up()
                    return R
            elif status is R:
                return R
            else:                                # SKIPPED
                self.child.reset_status()
                return SKIPPED
        self.tries = 0
        return F


class KeepRunningUntilFailure(DecoratorNode):
    def update(self) -> Status:
        status = self.child.execute_tick()
        if status is S:
            self.child.reset_status()
            return R
        if status is F:
            self.child.reset_status()
        return status


class Repeat(DecoratorNode):
    """Runs a succeeding child num_cycles times (-1 = forever; 0 = SUCCESS without ticking it); a failure
    fails it. The next cycle of a child that succeeded in one tick starts after a wake-up, as in BT.CPP."""
    PORTS = {"num_cycles": in_port(int, None, "repetitions (-1 = forever)")}

    def reset(self) -> None:
        self.count = 0

    def update(self) -> Status:
        cycles = self.get_input("num_cycles")
        go_on = self.count < cycles or cycles == -1
        while go_on:
            before = self.child.status
            status = self.child.execute_tick()
            if status is S:
                self.count += 1
                go_on = self.count < cycles or cycles == -1
                self.child.reset_status()
                if before is IDLE and go_on:
                    self.context.emit_wake_up()
                    return R
            elif status is F:
                self.count = 0
                self.child.reset_status()
                return F
            elif status is R:
                return R
            else:                                # SKIPPED: the count is kept
                self.child.reset_status()
                return SKIPPED
        self.count = 0
        return S


class Timeout(DecoratorNode):
    """Fails (halting the child) when the child runs longer than msec; msec 0 = no timeout."""
    PORTS = {"msec": in_port(int, None, "milliseconds (0 = none)")}

    def reset(self) -> None:
        self.started = None

    def update(self) -> Status:
        msec = self.get_input("msec")
        now = self.context.clock()
        if self.started is None or self.status is not R:       # a new run: the timer starts now
            self.started = now
        elif msec > 0 and (now - self.started) * 1000.0 >= msec and self.child.status is R:
            self.child.halt()
            self.started = None
            return F
        status = self.child.execute_tick()
        if status is S or status is F:
            self.started = None
            self.child.reset_status()
        return status


class Delay(DecoratorNode):
    """Waits delay_msec, then ticks the child and returns its status."""
    PORTS = {"delay_msec": in_port(int, None, "milliseconds before the child runs")}

    def reset(self) -> None:
        self.started = None

    def update(self) -> Status:
        if self.started is None or self.status is not R:       # a new run: the delay starts now
            self.started = self.context.clock()
        if (self.context.clock() - self.started) * 1000.0 < self.get_input("delay_msec"):
            return R
        status = self.child.execute_tick()
        if status is S or status is F:
            self.started = None
            self.child.reset_status()
        return status


class RunOnce(DecoratorNode):
    """Ticks the child until it completes once; afterwards SKIPPED (then_skip, the default) or the
    status it returned."""
    PORTS = {"then_skip": in_port(bool, "true", "after the first run: SKIPPED (true) or the same status")}

    def reset(self) -> None:
        if not hasattr(self, "done"):
            self.done = None

    def update(self) -> Status:
        if self.done is not None:
            return SKIPPED if self.get_input("then_skip") else self.done
        status = self.child.execute_tick()
        if status is S or status is F:
            self.done = status
            self.child.reset_status()
        return status


class _Scripted:
    """Compiles the script of port ``SCRIPT_PORT`` at load (``compile``); a `{key}` script is compiled
    when it changes."""
    SCRIPT_PORT = "code"

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.compile()

    def compile(self) -> None:
        raw = self.attributes.get(self.SCRIPT_PORT)
        self._source = None
        self._script = None
        if raw is not None and reference(raw) is None:
            self._source = raw
            self._script = parse(raw, self.context.enums)

    def script(self):
        raw = self.attributes.get(self.SCRIPT_PORT)
        if raw is not None and reference(raw) is None and self._script is not None:
            return self._script
        text = self.get_input(self.SCRIPT_PORT)
        if text != self._source:
            self._script, self._source = parse(text, self.context.enums), text
        return self._script


class Precondition(_Scripted, DecoratorNode):
    """Ticks the child when the ``if`` script is true (checked when the child is not running), else
    returns ``else`` (FAILURE by default)."""
    SCRIPT_PORT = "if"
    PORTS = {"if": in_port(str, None, "script"),
             "else": in_port(str, "FAILURE", "status when the condition is false")}

    def reset(self) -> None:
        self.child_running = False

    def update(self) -> Status:
        otherwise = self.get_input("else").strip().upper()
        if otherwise not in STATUS_NAMES or otherwise == "IDLE":
            raise PortError(f"{self.path}: port 'else': {otherwise!r} is not SUCCESS, FAILURE, RUNNING or SKIPPED")
        if not self.child_running:
            self.child_running = truthy(self.script()(self.blackboard))
        if not self.child_running:
            return STATUS_NAMES[otherwise]
        status = self.child.execute_tick()
        if status is not R:                      # completed or SKIPPED: the condition is checked again
            self.child.reset_status()
            self.child_running = False
        return status


class AlwaysSuccess(BtNode):
    def update(self) -> Status:
        return S


class AlwaysFailure(BtNode):
    def update(self) -> Status:
        return F


class Script(_Scripted, BtNode):
    """Runs the ``code`` script on the blackboard; SUCCESS (a script error fails it with an event)."""
    PORTS = {"code": in_port(str, None, "script")}

    def update(self) -> Status:
        self.script()(self.blackboard)
        return S


class ScriptCondition(_Scripted, BtNode):
    """SUCCESS when the ``code`` script is true, else FAILURE."""
    CATEGORY = "condition"
    PORTS = {"code": in_port(str, None, "script returning a boolean")}

    def update(self) -> Status:
        return S if truthy(self.script()(self.blackboard)) else F


class Sleep(StatefulAction):
    PORTS = {"msec": in_port(int, None, "milliseconds")}

    def on_start(self) -> Status:
        msec = self.get_input("msec")
        if msec <= 0:
            return S
        self.until = self.context.clock() + msec / 1000.0
        return R

    def on_running(self) -> Status:
        return S if self.context.clock() >= self.until else R


class SetBlackboard(BtNode):
    """Writes ``value`` (a literal or a {key}) to the entry named by ``output_key`` (`@key`: the root
    blackboard)."""
    PORTS = {"value": in_port(str, None, "value to write"), "output_key": in_port(str, None, "entry to write")}

    def update(self) -> Status:
        key = self.attributes.get("output_key", "")
        name = reference(key) or key
        raw = self.attributes.get("value", "")
        ref = reference(raw)
        if ref is not None:
            if not self.blackboard.has(ref):
                raise PortError(f"{self.path}: port 'value': blackboard entry '{ref}' is not set")
            self.blackboard.set(name, self.blackboard.get(ref))
        else:
            self.blackboard.set(name, raw)
        return S


DECORATORS = {cls.__name__: cls for cls in (Inverter, ForceSuccess, ForceFailure, RetryUntilSuccessful,
                                            KeepRunningUntilFailure, Repeat, Timeout, Delay, RunOnce, Precondition)}
BUILTIN_LEAVES = {cls.__name__: cls for cls in (AlwaysSuccess, AlwaysFailure, Script, ScriptCondition, Sleep,
                                                SetBlackboard)}
for _cls in (AlwaysSuccess, AlwaysFailure, Script, Sleep, SetBlackboard):
    _cls.CATEGORY = "action"
