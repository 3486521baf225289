"""BehaviorTree.CPP 4.x's own decorator tests, translated (gtest_decorator.cpp, gtest_wakeup.cpp and the
decorators' sources: retry_node.cpp, repeat_node.cpp, timeout_node.cpp, run_once_node.h, sleep_node.cpp).
Each test names the BT.CPP test it ports."""
import pytest
from py_trees.common import Status

from behavior_controller.bt_node import IDLE, SKIPPED, TreeContext
from behavior_controller.bt_testing import (
    AsyncActionTest,
    FakeClock,
    Observer,
    SyncActionTest,
    counting_registry,
    load_text,
)
from behavior_controller.decorators import Inverter, Repeat, RetryUntilSuccessful, Timeout
from behavior_controller.mission_loader import MissionError

S, F, R = Status.SUCCESS, Status.FAILURE, Status.RUNNING


def tick_like_btcpp(node, ctx):
    """executeTick on a node inside a tree: re-tick while a wake-up was asked (Tree::tickOnce)."""
    ctx.wake_up = False
    status = node.execute_tick()
    while status is R and ctx.wake_up:
        ctx.wake_up = False
        status = node.execute_tick()
    return status


# ---------------------------------------------------------------------- gtest_decorator.cpp
def test_deadline_triggered(ctx):
    # ports gtest_decorator.cpp: DeadlineTest.DeadlineTriggeredTest
    action = AsyncActionTest("action", 500, context=ctx)
    root = Timeout("deadline", attributes={"msec": "300"}, context=ctx, children=[action])
    assert root.execute_tick() is R and action.status is R
    ctx.clock.sleep(400)
    assert root.execute_tick() is F and action.status is IDLE and action.halt_count == 1


def test_deadline_not_triggered(ctx):
    # ports gtest_decorator.cpp: DeadlineTest.DeadlineNotTriggeredTest
    action = AsyncActionTest("action", 200, context=ctx)
    root = Timeout("deadline", attributes={"msec": "300"}, context=ctx, children=[action])
    assert root.execute_tick() is R and action.status is R
    # BT.CPP's threaded action finishes at 200 ms by itself; a polled one is seen finishing on the next tick,
    # so this tick comes before the 300 ms deadline (documented: timers resolve on ticks)
    ctx.clock.sleep(250)
    assert root.execute_tick() is S and action.status is IDLE


def test_retry_test_a(ctx):
    # ports gtest_decorator.cpp: RetryTest.RetryTestA
    action = SyncActionTest("action", F, context=ctx)
    root = RetryUntilSuccessful("retry", attributes={"num_attempts": "3"}, context=ctx, children=[action])
    assert tick_like_btcpp(root, ctx) is F and action.tick_count == 3
    action.result, action.tick_count = S, 0
    assert tick_like_btcpp(root, ctx) is S and action.tick_count == 1


def test_repeat_test_a(ctx):
    # ports gtest_decorator.cpp: RepeatTest.RepeatTestA
    action = SyncActionTest("action", F, context=ctx)
    root = Repeat("repeat", attributes={"num_cycles": "3"}, context=ctx, children=[action])
    assert tick_like_btcpp(root, ctx) is F and action.tick_count == 1
    action.result, action.tick_count = S, 0
    assert tick_like_btcpp(root, ctx) is S and action.tick_count == 3


def test_repeat_test_async(ctx):
    # ports gtest_decorator.cpp: RepeatTestAsync.RepeatTestAsync
    action = AsyncActionTest("action", 100, context=ctx)
    root = Repeat("repeat", attributes={"num_cycles": "3"}, context=ctx, children=[action])
    status = root.execute_tick()
    while status is R:
        ctx.clock.sleep(20)
        status = root.execute_tick()
    assert status is S and action.success_count == 3 and action.failure_count == 0
    action.result, action.success_count = F, 0
    status = root.execute_tick()
    while status is R:
        ctx.clock.sleep(20)
        status = root.execute_tick()
    assert status is F and action.success_count == 0 and action.failure_count == 1


def test_timeout_and_retry_issue_57(ctx):
    # ports gtest_decorator.cpp: TimeoutAndRetry.Issue57 (never IDLE, never stuck)
    action = SyncActionTest("action", F, context=ctx)
    retry = RetryUntilSuccessful("retry", attributes={"num_attempts": "1000"}, context=ctx, children=[action])
    root = Timeout("deadline", attributes={"msec": "9"}, context=ctx, children=[retry])
    seen = set()
    for _ in range(2000):
        seen.add(root.execute_tick())
        ctx.clock.sleep(0.05)
    assert IDLE not in seen and F in seen


def test_decorator_run_once():
    # ports gtest_decorator.cpp: Decorator.RunOnce
    registry, counters = counting_registry(2)
    m = load_text('<root BTCPP_format="4"><BehaviorTree><Sequence><RunOnce> <TestA/> </RunOnce><TestB/>'
                  '</Sequence></BehaviorTree></root>', registry)
    for _ in range(5):
        assert m.tick_while_running() is S
    assert counters == [1, 5]


def test_run_once_then_skip_false_returns_the_first_status():
    # ports run_once_node.h: then_skip="false" returns the status of the first run again
    registry, counters = counting_registry(1)
    m = load_text('<root BTCPP_format="4"><BehaviorTree><RunOnce then_skip="false"><Inverter><TestA/>'
                  '</Inverter></RunOnce></BehaviorTree></root>', registry)
    assert [m.tick_once() for _ in range(3)] == [F, F, F] and counters[0] == 1
    m2 = load_text('<root BTCPP_format="4"><BehaviorTree><RunOnce><TestA/></RunOnce></BehaviorTree></root>',
                   registry)
    assert [m2.tick_once() for _ in range(2)] == [S, SKIPPED]


# ---------------------------------------------------------------------- retry / repeat edge cases
def test_retry_zero_attempts_never_ticks_the_child():
    # ports retry_node.cpp: do_loop is false when num_attempts is 0 (the issue's difference)
    registry, counters = counting_registry(1)
    m = load_text('<root BTCPP_format="4"><BehaviorTree><RetryUntilSuccessful num_attempts="0"><TestA/>'
                  '</RetryUntilSuccessful></BehaviorTree></root>', registry)
    assert m.tick_once() is F and counters[0] == 0


def test_repeat_zero_cycles_never_ticks_the_child():
    # ports repeat_node.cpp: do_loop is false when num_cycles is 0 (the issue's difference)
    registry, counters = counting_registry(1)
    m = load_text('<root BTCPP_format="4"><BehaviorTree><Repeat num_cycles="0"><TestA/></Repeat>'
                  '</BehaviorTree></root>', registry)
    assert m.tick_once() is S and counters[0] == 0


def test_retry_of_a_running_child_that_fails_retries_in_the_same_tick(ctx):
    # ports retry_node.cpp: a child that was RUNNING and fails is ticked again at once (no wake-up)
    action = AsyncActionTest("action", 10, F, context=ctx)
    root = RetryUntilSuccessful("retry", attributes={"num_attempts": "2"}, context=ctx, children=[action])
    assert root.execute_tick() is R and action.tick_count == 1
    ctx.clock.sleep(20)
    assert root.execute_tick() is R and action.tick_count == 2 and not ctx.wake_up
    ctx.clock.sleep(20)
    assert root.execute_tick() is F


def test_retry_and_repeat_ask_for_a_wake_up_after_an_instant_child(ctx):
    # ports retry_node.cpp / repeat_node.cpp: emitWakeUpSignal after a child that completed in one tick
    action = SyncActionTest("action", F, context=ctx)
    root = RetryUntilSuccessful("retry", attributes={"num_attempts": "3"}, context=ctx, children=[action])
    assert root.execute_tick() is R and ctx.wake_up and action.status is IDLE


def test_retry_skipped_child_skips_the_decorator():
    # ports retry_node.cpp: case SKIPPED (the child is reset so it can be skipped again)
    m = load_text('<root BTCPP_format="4"><BehaviorTree><RetryUntilSuccessful num_attempts="3">'
                  '<AlwaysFailure _skipIf="true"/></RetryUntilSuccessful></BehaviorTree></root>')
    assert m.tick_once() is SKIPPED and m.tick_once() is SKIPPED


def test_wakeup_basic_retry_finishes_in_one_tree_tick():
    # ports gtest_wakeup.cpp: WakeUp.BasicTest (the tree re-ticks at once when a node asks for it: a Retry
    # over a failing child finishes in one tick_once instead of one period per attempt)
    registry, counters = counting_registry(1)
    m = load_text('''<root BTCPP_format="4"><BehaviorTree>
      <RetryUntilSuccessful num_attempts="4"><Sequence><TestA/><AlwaysFailure/></Sequence>
      </RetryUntilSuccessful></BehaviorTree></root>''', registry)
    assert m.tick_once() is F and counters[0] == 4
    assert m.tick_exactly_once() is R and counters[0] == 5     # without the re-tick: one attempt


def test_async_sequence_yields_between_children():
    # ports sequence_node.cpp (asynch_): AsyncSequence returns RUNNING and a wake-up after each child that
    # finished in one tick; Tree::tickOnce runs them all in one tick
    registry, counters = counting_registry(3)
    m = load_text('<root BTCPP_format="4"><BehaviorTree><AsyncSequence><TestA/><TestB/><TestC/></AsyncSequence>'
                  '</BehaviorTree></root>', registry)
    assert [m.tick_exactly_once() for _ in range(3)] == [R, R, S] and counters == [1, 1, 1]
    assert m.tick_once() is S and counters == [2, 2, 2]


def test_async_fallback_yields_between_failing_children():
    # ports fallback_node.cpp (asynch_): AsyncFallback yields after each child that failed in one tick
    registry, counters = counting_registry(1)
    m = load_text('<root BTCPP_format="4"><BehaviorTree><AsyncFallback><AlwaysFailure/><AlwaysFailure/>'
                  '<TestA/></AsyncFallback></BehaviorTree></root>', registry)
    assert [m.tick_exactly_once() for _ in range(3)] == [R, R, S] and counters[0] == 1


def test_wake_ups_are_bounded_in_one_tick():
    # deliberate difference: Repeat num_cycles=-1 over an instant child loops forever inside one BT.CPP
    # tickOnce; here one tick_once re-ticks at most MAX_WAKE_UPS times
    from behavior_controller.mission_loader import MAX_WAKE_UPS
    registry, counters = counting_registry(1)
    m = load_text('<root BTCPP_format="4"><BehaviorTree><Repeat num_cycles="-1"><TestA/></Repeat>'
                  '</BehaviorTree></root>', registry)
    assert m.tick_once() is R and counters[0] == MAX_WAKE_UPS + 1


# ---------------------------------------------------------------------- timeout, sleep, delay, inverters
def test_timeout_zero_means_no_timeout(ctx):
    # ports timeout_node.cpp: the timer is only started when msec > 0 (the issue's difference)
    action = AsyncActionTest("action", 500, context=ctx)
    root = Timeout("t", attributes={"msec": "0"}, context=ctx, children=[action])
    assert root.execute_tick() is R
    ctx.clock.sleep(400)
    assert root.execute_tick() is R
    ctx.clock.sleep(200)
    assert root.execute_tick() is S


def test_sleep_zero_succeeds_at_once():
    # ports sleep_node.cpp: msec <= 0 returns SUCCESS from onStart
    m = load_text('<root BTCPP_format="4"><BehaviorTree><Sleep msec="0"/></BehaviorTree></root>')
    assert m.tick_once() is S


def test_inverter_and_force_reset_their_child(ctx):
    # ports inverter_node.cpp / force_success_node.h: resetChild() on completion, RUNNING passes through
    action = AsyncActionTest("action", 10, context=ctx)
    inv = Inverter("inv", context=ctx, children=[action])
    assert inv.execute_tick() is R
    ctx.clock.sleep(20)
    assert inv.execute_tick() is F and action.status is IDLE


def test_delay_from_xml():
    # ports delay_node.cpp: RUNNING until delay_msec passed, then the child's status
    context = TreeContext(clock=FakeClock())
    registry, counters = counting_registry(1)
    m = load_text('<root BTCPP_format="4"><BehaviorTree><Delay delay_msec="100"><TestA/></Delay>'
                  '</BehaviorTree></root>', registry, context)
    assert m.tick_once() is R and counters[0] == 0
    context.clock.sleep(50)
    assert m.tick_once() is R
    context.clock.sleep(60)
    assert m.tick_once() is S and counters[0] == 1


def test_keep_running_until_failure_resets_child():
    # ports keep_running_until_failure_node.h: SUCCESS -> RUNNING (child reset), FAILURE -> FAILURE
    registry, counters = counting_registry(1)
    m = load_text('''<root BTCPP_format="4"><BehaviorTree><KeepRunningUntilFailure>
      <Sequence><TestA/><ScriptCondition code="n := n + 1; n &lt; 3"/></Sequence>
      </KeepRunningUntilFailure></BehaviorTree></root>''', registry)
    m.blackboard.set("n", 0)
    assert [m.tick_once() for _ in range(3)] == [R, R, F] and counters[0] == 3


def test_observer_sees_a_repeat_child_succeed_each_cycle():
    # ports repeat_node.cpp: the child is reset after each cycle, so an observer sees one SUCCESS per cycle
    observer = Observer()
    context = TreeContext(observer=observer)
    m = load_text('<root BTCPP_format="4"><BehaviorTree><Repeat num_cycles="3"><AlwaysSuccess name="ok"/>'
                  '</Repeat></BehaviorTree></root>', context=context)
    assert m.tick_once() is S and observer.success_count("ok") == 3


def test_unknown_decorator_is_refused_with_file_line():
    # the loader refuses what it does not support (BT.CPP 4 nodes not in this engine), naming the node
    with pytest.raises(MissionError, match=r"<text>:3: unknown node ID 'LoopInt'"):
        load_text('<root BTCPP_format="4">\n<BehaviorTree>\n<LoopInt queue="1;2"><AlwaysSuccess/></LoopInt>'
                  '</BehaviorTree></root>')
    with pytest.raises(MissionError, match=r"<text>:2: unknown node ID 'TryCatch'"):
        load_text('<root BTCPP_format="4"><BehaviorTree>\n<TryCatch><AlwaysSuccess/><AlwaysSuccess/></TryCatch>'
                  '</BehaviorTree></root>')
