"""Controls and decorators against BehaviorTree.CPP's semantics, with scripted children."""
from py_trees.common import Status

from behavior_controller.bt_node import IDLE, BtNode, TreeContext
from behavior_controller.controls import (
    Fallback,
    IfThenElse,
    Parallel,
    ReactiveFallback,
    ReactiveSequence,
    Sequence,
    SequenceWithMemory,
    WhileDoElse,
)
from behavior_controller.decorators import (
    Delay,
    ForceFailure,
    ForceSuccess,
    Inverter,
    KeepRunningUntilFailure,
    Repeat,
    RetryUntilSuccessful,
    Sleep,
    Timeout,
)

S, F, R = Status.SUCCESS, Status.FAILURE, Status.RUNNING


class Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


class Scripted(BtNode):
    """Returns the next status of its script on each tick (the last one repeats); counts ticks and halts."""

    def __init__(self, name, script, ctx=None):
        super().__init__(name, context=ctx)
        self.script = list(script)
        self.ticks = 0
        self.halts = 0

    def update(self):
        status = self.script[min(self.ticks, len(self.script) - 1)]
        self.ticks += 1
        return status

    def terminate(self, new_status):
        if new_status == IDLE and self.status == R:
            self.halts += 1


def tick(node, n=1):
    for _ in range(n):
        node.tick_once()
    return node.status


def test_sequence_remembers_the_running_child_and_restarts_after_failure():
    a, b = Scripted("a", [S]), Scripted("b", [R, F, S])
    seq = Sequence("seq", children=[a, b])
    assert tick(seq) == R and (a.ticks, b.ticks) == (1, 1)
    assert tick(seq) == F and (a.ticks, b.ticks) == (1, 2)      # a not re-ticked while b ran
    assert tick(seq) == S and (a.ticks, b.ticks) == (2, 3)      # restarted from a


def test_sequence_with_memory_resumes_at_the_failed_child():
    a, b = Scripted("a", [S]), Scripted("b", [F, S])
    seq = SequenceWithMemory("seq", children=[a, b])
    assert tick(seq) == F and tick(seq) == S
    assert a.ticks == 1 and b.ticks == 2


def test_reactive_sequence_reticks_conditions_and_halts_the_running_child():
    cond, act = Scripted("cond", [S, S, F]), Scripted("act", [R])
    seq = ReactiveSequence("rs", children=[cond, act])
    assert tick(seq, 2) == R and cond.ticks == 2 and act.ticks == 2
    assert tick(seq) == F and act.halts == 1


def test_fallback_and_reactive_fallback():
    a, b = Scripted("a", [F]), Scripted("b", [R, S])
    fb = Fallback("fb", children=[a, b])
    assert tick(fb) == R and tick(fb) == S and a.ticks == 1
    c, d = Scripted("c", [F, S]), Scripted("d", [R])
    rf = ReactiveFallback("rf", children=[c, d])
    assert tick(rf) == R and tick(rf) == S and d.halts == 1


def test_parallel_thresholds_and_halting():
    a, b, c = Scripted("a", [S]), Scripted("b", [R, R, S]), Scripted("c", [R])
    par = Parallel("p", attributes={"success_count": "2", "failure_count": "1"}, children=[a, b, c])
    assert tick(par) == R and tick(par) == R
    assert tick(par) == S and c.halts == 1 and a.ticks == 1          # finished children are not re-ticked
    x, y = Scripted("x", [F]), Scripted("y", [R])
    par = Parallel("p", children=[x, y])                              # defaults: all must succeed, 1 failure
    assert tick(par) == F and y.ticks == 0          # BT.CPP decides after each child: y is never started
    u, v, w = Scripted("u", [F]), Scripted("v", [F]), Scripted("w", [R])
    par = Parallel("p", attributes={"success_count": "1", "failure_count": "-1"}, children=[u, v, w])
    assert tick(par) == R                                              # -1 = all three must fail
    w.script = [S]
    assert tick(par) == S


def test_if_then_else_and_while_do_else():
    cond, then, other = Scripted("c", [F]), Scripted("t", [S]), Scripted("e", [R, S])
    ite = IfThenElse("ite", children=[cond, then, other])
    assert tick(ite) == R and tick(ite) == S and cond.ticks == 1       # not re-evaluated while running
    assert tick(IfThenElse("ite2", children=[Scripted("c", [F]), Scripted("t", [S])])) == F
    cond, do, els = Scripted("c", [S, F]), Scripted("d", [R]), Scripted("e", [R])
    wde = WhileDoElse("wde", children=[cond, do, els])
    assert tick(wde) == R and tick(wde) == R
    assert do.halts == 1 and els.ticks == 1                            # the condition flipped: do halted


def test_decorators():
    assert tick(Inverter("i", children=[Scripted("a", [S])])) == F
    assert tick(ForceSuccess("fs", children=[Scripted("a", [F])])) == S
    assert tick(ForceFailure("ff", children=[Scripted("a", [S])])) == F
    child = Scripted("a", [F, F, S])
    retry = RetryUntilSuccessful("r", attributes={"num_attempts": "3"}, children=[child])
    assert [tick(retry) for _ in range(3)] == [R, R, S]
    retry = RetryUntilSuccessful("r", attributes={"num_attempts": "2"}, children=[Scripted("a", [F])])
    assert [tick(retry) for _ in range(2)] == [R, F]
    keep = KeepRunningUntilFailure("k", children=[Scripted("a", [S, S, F])])
    assert [tick(keep) for _ in range(3)] == [R, R, F]
    rep = Repeat("rep", attributes={"num_cycles": "3"}, children=[Scripted("a", [S])])
    assert [tick(rep) for _ in range(3)] == [R, R, S]


def test_timeout_delay_and_sleep_use_the_tree_clock():
    clock = Clock()
    ctx = TreeContext(clock=clock)
    slow = Scripted("slow", [R], ctx)
    to = Timeout("to", attributes={"msec": "500"}, context=ctx, children=[slow])
    assert tick(to) == R
    clock.t = 0.6
    assert tick(to) == F and slow.halts == 1
    clock.t = 0.0
    child = Scripted("a", [S], ctx)
    delay = Delay("d", attributes={"delay_msec": "200"}, context=ctx, children=[child])
    assert tick(delay) == R and child.ticks == 0
    clock.t = 0.25
    assert tick(delay) == S and child.ticks == 1
    sleep = Sleep("s", attributes={"msec": "100"}, context=ctx)
    assert tick(sleep) == R
    clock.t = 0.4
    assert tick(sleep) == S


def test_halting_a_running_subtree_halts_its_leaves():
    leaf = Scripted("leaf", [R])
    root = Sequence("root", children=[Fallback("fb", children=[Scripted("no", [F]), leaf])])
    assert tick(root) == R
    root.halt()
    assert leaf.halts == 1 and leaf.status == IDLE and root.status == IDLE


def test_status_changes_reach_the_observer():
    seen = []
    ctx = TreeContext(observer=lambda node, old, new: seen.append((node.name, old, new)))
    a = Scripted("a", [R, S], ctx)
    seq = Sequence("seq", context=ctx, children=[a])
    tick(seq, 2)
    assert ("a", IDLE, R) in seen and ("a", R, S) in seen and ("seq", R, S) in seen
