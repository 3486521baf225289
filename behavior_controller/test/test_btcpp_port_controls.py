"""BehaviorTree.CPP 4.x's own control-node tests, translated (gtest_sequence.cpp, gtest_fallback.cpp,
gtest_reactive.cpp, gtest_parallel.cpp, gtest_switch.cpp, gtest_if_then_else.cpp, gtest_while_do_else.cpp).
Each test names the BT.CPP test it ports. BT.CPP's sleeps are moves of a fake clock; its threaded
AsyncActionTest is an action that runs for a time on that clock."""
import pytest
from py_trees.common import Status

from behavior_controller.bt_node import IDLE, SKIPPED, ControlNode, StatefulAction, TreeContext
from behavior_controller.bt_testing import (
    AsyncActionTest,
    ConditionTest,
    FakeClock,
    KeepRunning,
    Observer,
    SyncActionTest,
    counting_registry,
    load_text,
)
from behavior_controller.controls import (
    SWITCHES,
    Fallback,
    IfThenElse,
    Parallel,
    ReactiveFallback,
    ReactiveSequence,
    Sequence,
    SequenceWithMemory,
    WhileDoElse,
)
from behavior_controller.library import DEC_LIBRARY
from behavior_controller.mission_loader import MissionError, Registry

S, F, R = Status.SUCCESS, Status.FAILURE, Status.RUNNING


def sleep(ctx, msec):
    ctx.clock.sleep(msec)


# ---------------------------------------------------------------------- gtest_sequence.cpp
def simple_sequence(ctx, cls=Sequence):
    condition = ConditionTest("condition", context=ctx)
    action = AsyncActionTest("action", 100, context=ctx)
    return cls("root_sequence", context=ctx, children=[condition, action]), condition, action


def test_simple_sequence_condition_true(ctx):
    # ports gtest_sequence.cpp: SimpleSequenceTest.ConditionTrue
    root, condition, action = simple_sequence(ctx)
    assert root.execute_tick() is R
    assert action.status is R


def test_simple_sequence_condition_turn_to_false(ctx):
    # ports gtest_sequence.cpp: SimpleSequenceTest.ConditionTurnToFalse
    root, condition, action = simple_sequence(ctx)
    condition.result = F
    root.execute_tick()
    assert root.execute_tick() is F
    assert condition.status is IDLE and action.status is IDLE


def complex_sequence(ctx):
    c1, c2 = ConditionTest("condition_1", context=ctx), ConditionTest("condition_2", context=ctx)
    seq_conditions = Sequence("sequence_conditions", context=ctx, children=[c1, c2])
    action = AsyncActionTest("action_1", 100, context=ctx)
    root = ReactiveSequence("root", context=ctx, children=[seq_conditions, action])
    return root, seq_conditions, c1, c2, action


def test_complex_sequence_conditions_true(ctx):
    # ports gtest_sequence.cpp: ComplexSequenceTest.ComplexSequenceConditionsTrue
    root, seq, c1, c2, action = complex_sequence(ctx)
    assert root.execute_tick() is R
    # the reactive node has already reset seq_conditions
    assert seq.status is IDLE and c1.status is IDLE and c2.status is IDLE and action.status is R


@pytest.mark.parametrize("which", [1, 2])
def test_complex_sequence_condition_to_false(ctx, which):
    # ports gtest_sequence.cpp: ComplexSequenceTest.ComplexSequenceConditions1ToFalse (which=1) and
    # ComplexSequenceTest.ComplexSequenceConditions2ToFalse (which=2)
    root, seq, c1, c2, action = complex_sequence(ctx)
    root.execute_tick()
    (c1 if which == 1 else c2).result = F
    assert root.execute_tick() is F
    assert seq.status is IDLE and c1.status is IDLE and c2.status is IDLE and action.status is IDLE
    assert action.halt_count == 1


def test_sequence_triple_action(ctx):
    # ports gtest_sequence.cpp: SequenceTripleActionTest.TripleAction
    condition = ConditionTest("condition", context=ctx)
    a1 = AsyncActionTest("action_1", 300, context=ctx)
    a2 = SyncActionTest("action_2", context=ctx)
    a3 = AsyncActionTest("action_3", 300, context=ctx)
    root = Sequence("root_sequence", context=ctx, children=[condition, a1, a2, a3])
    state = root.execute_tick()
    assert state is R and a1.status is R and a2.status is IDLE and a3.status is IDLE
    for _ in range(700):
        if state is S:
            break
        sleep(ctx, 1)
        state = root.execute_tick()
    assert state is S and ctx.clock() <= 0.62
    assert (condition.tick_count, a1.tick_count, a2.tick_count, a3.tick_count) == (1, 1, 1, 1)
    assert a1.status is IDLE and a2.status is IDLE and a3.status is IDLE


def test_complex_sequence_two_actions(ctx):
    # ports gtest_sequence.cpp: ComplexSequence2ActionsTest.ConditionsTrue
    c1, c2 = ConditionTest("condition_1", context=ctx), ConditionTest("condition_2", context=ctx)
    a1, a2 = AsyncActionTest("action_1", 100, context=ctx), AsyncActionTest("action_2", 100, context=ctx)
    seq1 = Sequence("sequence_1", context=ctx, children=[c1, a1])
    seq2 = Sequence("sequence_2", context=ctx, children=[c2, a2])
    root = Sequence("root_sequence", context=ctx, children=[seq1, seq2])
    root.execute_tick()
    assert root.execute_tick() is R
    assert (seq1.status, c1.status, a1.status) == (R, S, R)
    assert (seq2.status, c2.status, a2.status) == (IDLE, IDLE, IDLE)
    sleep(ctx, 300)
    assert root.execute_tick() is R
    assert (seq1.status, c1.status, a1.status) == (S, IDLE, IDLE)
    assert (seq2.status, c2.status, a2.status) == (R, S, R)


def test_simple_sequence_with_memory_condition_true(ctx):
    # ports gtest_sequence.cpp: SimpleSequenceWithMemoryTest.ConditionTrue
    root, condition, action = simple_sequence(ctx, SequenceWithMemory)
    assert root.execute_tick() is R
    sleep(ctx, 50)
    assert condition.status is S and action.status is R


def test_simple_sequence_with_memory_condition_turn_to_false(ctx):
    # ports gtest_sequence.cpp: SimpleSequenceWithMemoryTest.ConditionTurnToFalse
    root, condition, action = simple_sequence(ctx, SequenceWithMemory)
    assert root.execute_tick() is R and condition.status is S and action.status is R
    condition.result = F
    assert root.execute_tick() is R
    assert condition.status is S and action.status is R       # not re-ticked: memory


def complex_sequence_with_memory(ctx):
    c1, c2 = ConditionTest("condition_1", context=ctx), ConditionTest("condition_2", context=ctx)
    a1, a2 = AsyncActionTest("action_1", 100, context=ctx), AsyncActionTest("action_2", 100, context=ctx)
    seq_conditions = SequenceWithMemory("sequence_conditions", context=ctx, children=[c1, c2])
    seq_actions = SequenceWithMemory("sequence_actions", context=ctx, children=[a1, a2])
    root = SequenceWithMemory("root_sequence", context=ctx, children=[seq_conditions, seq_actions])
    return root, seq_conditions, seq_actions, c1, c2, a1, a2


def test_complex_sequence_with_memory_conditions_true(ctx):
    # ports gtest_sequence.cpp: ComplexSequenceWithMemoryTest.ConditionsTrue
    root, sc, sa, c1, c2, a1, a2 = complex_sequence_with_memory(ctx)
    assert root.execute_tick() is R
    assert (sc.status, c1.status, c2.status) == (S, IDLE, IDLE)
    assert (sa.status, a1.status, a2.status) == (R, R, IDLE)


def test_complex_sequence_with_memory_condition1_to_false(ctx):
    # ports gtest_sequence.cpp: ComplexSequenceWithMemoryTest.Conditions1ToFalse
    root, sc, sa, c1, c2, a1, a2 = complex_sequence_with_memory(ctx)
    root.execute_tick()
    c1.result = F
    assert root.execute_tick() is R                  # seq_conditions already done
    assert (sc.status, c1.status, c2.status) == (S, IDLE, IDLE)
    assert (sa.status, a1.status, a2.status) == (R, R, IDLE)


def test_sequence_with_memory_issue_636():
    # ports gtest_sequence.cpp: SequenceWithMemoryTest.Issue_636
    registry, counters = counting_registry(3)
    m = load_text('''<root BTCPP_format="4" main_tree_to_execute="MainTree">
      <BehaviorTree ID="MainTree">
        <SequenceWithMemory>
          <Script code=" var := 0 "/>
          <TestA/>
          <ScriptCondition code="var+=1; var >= 5"/>
          <TestB/>
          <TestC/>
        </SequenceWithMemory>
      </BehaviorTree></root>''', registry)
    ticks = 1
    status = m.tick_once()
    while status is not S and ticks < 20:
        status = m.tick_once()
        ticks += 1
    assert counters[:3] == [1, 1, 1] and ticks == 5


def test_sequence_with_memory_keeps_its_index_across_a_halt(ctx):
    # ports sequence_with_memory_node.cpp: SequenceWithMemory::halt keeps current_child_idx_ (the issue's
    # "restarts from its first child after a halt")
    first = SyncActionTest("first", context=ctx)
    second = AsyncActionTest("second", 100, context=ctx)
    root = SequenceWithMemory("seq", context=ctx, children=[first, second])
    assert root.execute_tick() is R and first.tick_count == 1
    root.halt()
    assert second.halt_count == 1 and root.status is IDLE
    assert root.execute_tick() is R and first.tick_count == 1     # resumed at the second child
    sleep(ctx, 150)
    assert root.execute_tick() is S


# ---------------------------------------------------------------------- gtest_fallback.cpp
def simple_fallback(ctx):
    condition = ConditionTest("condition", context=ctx)
    action = AsyncActionTest("action", 100, context=ctx)
    return Fallback("root_fallback", context=ctx, children=[condition, action]), condition, action


def test_simple_fallback_condition_true(ctx):
    # ports gtest_fallback.cpp: SimpleFallbackTest.ConditionTrue
    root, condition, action = simple_fallback(ctx)
    assert root.execute_tick() is S
    assert condition.status is IDLE and action.status is IDLE


def test_simple_fallback_condition_change_while_running(ctx):
    # ports gtest_fallback.cpp: SimpleFallbackTest.ConditionChangeWhileRunning
    root, condition, action = simple_fallback(ctx)
    condition.result = F
    assert root.execute_tick() is R and condition.status is F and action.status is R
    condition.result = S
    assert root.execute_tick() is R and condition.status is F and action.status is R


def reactive_fallback(ctx):
    c1, c2 = ConditionTest("condition_1", F, context=ctx), ConditionTest("condition_2", F, context=ctx)
    action = AsyncActionTest("action_1", 100, context=ctx)
    return ReactiveFallback("root_first", context=ctx, children=[c1, c2, action]), c1, c2, action


@pytest.mark.parametrize("which", [1, 2])
def test_reactive_fallback_condition_to_true(ctx, which):
    # ports gtest_fallback.cpp: ReactiveFallbackTest.Condition1ToTrue (which=1) and
    # ReactiveFallbackTest.Condition2ToTrue (which=2)
    root, c1, c2, action = reactive_fallback(ctx)
    assert root.execute_tick() is R
    assert c1.status is IDLE and c2.status is IDLE and action.status is R
    (c1 if which == 1 else c2).result = S
    assert root.execute_tick() is S
    assert c1.status is IDLE and c2.status is IDLE and action.status is IDLE and action.halt_count == 1


def test_simple_fallback_with_memory_condition_false(ctx):
    # ports gtest_fallback.cpp: SimpleFallbackWithMemoryTest.ConditionFalse and ConditionTurnToTrue
    root, condition, action = simple_fallback(ctx)
    condition.result = F
    assert root.execute_tick() is R and condition.status is F and action.status is R
    condition.result = S
    assert root.execute_tick() is R and condition.status is F and action.status is R


def complex_fallback(ctx):
    c1, c2 = ConditionTest("condition_1", context=ctx), ConditionTest("condition_2", context=ctx)
    a1, a2 = AsyncActionTest("action_1", 100, context=ctx), AsyncActionTest("action_2", 100, context=ctx)
    fc = Fallback("fallback_conditions", context=ctx, children=[c1, c2])
    fa = Fallback("fallback_actions", context=ctx, children=[a1, a2])
    return Fallback("root_fallback", context=ctx, children=[fc, fa]), fc, fa, c1, c2, a1, a2


@pytest.mark.parametrize("c1_result", [S, F])
def test_complex_fallback_conditions_true(ctx, c1_result):
    # ports gtest_fallback.cpp: ComplexFallbackWithMemoryTest.ConditionsTrue (c1 SUCCESS) and
    # ComplexFallbackWithMemoryTest.Condition1False (c1 FAILURE)
    root, fc, fa, c1, c2, a1, a2 = complex_fallback(ctx)
    c1.result = c1_result
    assert root.execute_tick() is S
    assert all(n.status is IDLE for n in (fc, c1, c2, fa, a1, a2))


def test_complex_fallback_conditions_false(ctx):
    # ports gtest_fallback.cpp: ComplexFallbackWithMemoryTest.ConditionsFalse
    root, fc, fa, c1, c2, a1, a2 = complex_fallback(ctx)
    c1.result = c2.result = F
    assert root.execute_tick() is R
    assert (fc.status, c1.status, c2.status) == (F, IDLE, IDLE)
    assert (fa.status, a1.status, a2.status) == (R, R, IDLE)


@pytest.mark.parametrize("which", [1, 2])
def test_complex_fallback_condition_to_true_while_running(ctx, which):
    # ports gtest_fallback.cpp: ComplexFallbackWithMemoryTest.Conditions1ToTrue (which=1) and
    # ComplexFallbackWithMemoryTest.Conditions2ToTrue (which=2)
    root, fc, fa, c1, c2, a1, a2 = complex_fallback(ctx)
    c1.result = c2.result = F
    root.execute_tick()
    (c1 if which == 1 else c2).result = S
    assert root.execute_tick() is R
    assert (fc.status, c1.status, c2.status) == (F, IDLE, IDLE)
    assert (fa.status, a1.status, a2.status) == (R, R, IDLE)


def test_complex_fallback_action1_failed(ctx):
    # ports gtest_fallback.cpp: ComplexFallbackWithMemoryTest.Action1Failed
    root, fc, fa, c1, c2, a1, a2 = complex_fallback(ctx)
    a1.result, a2.result = F, S
    c1.result = c2.result = F
    root.execute_tick()
    root.execute_tick()
    sleep(ctx, 500)
    assert root.execute_tick() is R
    assert (fc.status, c1.status, c2.status) == (F, IDLE, IDLE)
    assert (fa.status, a1.status, a2.status) == (R, F, R)


# ---------------------------------------------------------------------- gtest_reactive.cpp
def test_reactive_running_children():
    # ports gtest_reactive.cpp: Reactive.RunningChildren
    registry, counters = counting_registry(6)
    m = load_text('''<root BTCPP_format="4"><BehaviorTree ID="MainTree">
      <ReactiveSequence>
        <Sequence name="first"><TestA/><TestB/><TestC/></Sequence>
        <AsyncSequence name="second"><TestD/><TestE/><TestF/></AsyncSequence>
      </ReactiveSequence></BehaviorTree></root>''', registry)
    status, count = IDLE, 0
    while status not in (S, F) and count < 100:
        count += 1
        status = m.tick_exactly_once()
    assert count < 100 and status is S
    assert counters == [3, 3, 3, 1, 1, 1]


def test_reactive_issue_587():
    # ports gtest_reactive.cpp: Reactive.Issue587
    registry, counters = counting_registry(2)
    m = load_text('''<root BTCPP_format="4"><BehaviorTree ID="Example_A">
      <Sequence>
        <Script code="test := false"/>
        <ReactiveSequence>
          <RetryUntilSuccessful name="Retry 1" num_attempts="-1" _skipIf="test ">
            <TestA name="Success 1" _onSuccess="test = true"/>
          </RetryUntilSuccessful>
          <RetryUntilSuccessful name="Retry 2" num_attempts="5">
            <AlwaysFailure name="Failure 2"/>
          </RetryUntilSuccessful>
        </ReactiveSequence>
      </Sequence></BehaviorTree></root>''', registry)
    m.tick_while_running()
    assert counters[0] == 1


def test_reactive_logging_counts_one_success_per_tick(ctx):
    # ports gtest_reactive.cpp: Reactive.TestLogging (the issue's "an observer counting SUCCESS per tick
    # sees 1 instead of one per tick")
    registry, counters = counting_registry(1)
    observer = Observer()
    context = TreeContext(observer=observer, clock=FakeClock())
    m = load_text('''<root BTCPP_format="4"><BehaviorTree ID="Main">
      <ReactiveSequence>
        <TestA name="testA"/>
        <AlwaysSuccess name="success"/>
        <Sleep msec="100"/>
      </ReactiveSequence></BehaviorTree></root>''', registry, context)
    assert m.tick_while_running(between=lambda: context.clock.sleep(30)) is S
    ticks = counters[0]
    assert ticks >= 2
    assert observer.success_count("testA") == ticks and observer.success_count("success") == ticks


def test_reactive_sequence_first_child_fails():
    # ports gtest_reactive.cpp: Reactive.ReactiveSequence_FirstChildFails
    registry, counters = counting_registry(2)
    m = load_text('<root BTCPP_format="4"><BehaviorTree><ReactiveSequence><AlwaysFailure/><TestA/>'
                  '</ReactiveSequence></BehaviorTree></root>', registry)
    assert m.tick_while_running() is F and counters[0] == 0


def test_reactive_sequence_halt_on_condition_change(ctx):
    # ports gtest_reactive.cpp: Reactive.ReactiveSequence_HaltOnConditionChange
    condition = ConditionTest("DynamicCondition", context=ctx)
    action = KeepRunning("TrackingAction", context=ctx)
    root = ReactiveSequence("rs", context=ctx, children=[condition, action])
    assert root.execute_tick() is R and root.execute_tick() is R and action.halt_count == 0
    condition.result = F
    assert root.execute_tick() is F and action.halt_count == 1


def test_reactive_fallback_first_child_succeeds():
    # ports gtest_reactive.cpp: Reactive.ReactiveFallback_FirstChildSucceeds
    registry, counters = counting_registry(2)
    m = load_text('<root BTCPP_format="4"><BehaviorTree><ReactiveFallback><AlwaysSuccess/><TestA/>'
                  '</ReactiveFallback></BehaviorTree></root>', registry)
    assert m.tick_while_running() is S and counters[0] == 0


def test_reactive_fallback_all_children_fail():
    # ports gtest_reactive.cpp: Reactive.ReactiveFallback_AllChildrenFail
    m = load_text('<root BTCPP_format="4"><BehaviorTree><ReactiveFallback><AlwaysFailure/><AlwaysFailure/>'
                  '<AlwaysFailure/></ReactiveFallback></BehaviorTree></root>')
    assert m.tick_while_running() is F


def test_reactive_fallback_second_child_succeeds():
    # ports gtest_reactive.cpp: Reactive.ReactiveFallback_SecondChildSucceeds
    registry, counters = counting_registry(2)
    m = load_text('<root BTCPP_format="4"><BehaviorTree><ReactiveFallback><AlwaysFailure/><TestA/>'
                  '</ReactiveFallback></BehaviorTree></root>', registry)
    assert m.tick_while_running() is S and counters[0] == 1


def test_reactive_sequence_all_children_succeed():
    # ports gtest_reactive.cpp: Reactive.ReactiveSequence_AllChildrenSucceed
    registry, counters = counting_registry(3)
    m = load_text('<root BTCPP_format="4"><BehaviorTree><ReactiveSequence><TestA/><TestB/><TestC/>'
                  '</ReactiveSequence></BehaviorTree></root>', registry)
    assert m.tick_while_running() is S and counters == [1, 1, 1]


def test_reactive_sequence_re_evaluates_on_every_tick():
    # ports gtest_reactive.cpp: Reactive.ReactiveSequence_ReEvaluatesOnEveryTick
    registry, counters = counting_registry(1)
    context = TreeContext(clock=FakeClock())
    m = load_text('<root BTCPP_format="4"><BehaviorTree><ReactiveSequence><TestA/><Sleep msec="50"/>'
                  '</ReactiveSequence></BehaviorTree></root>', registry, context)
    assert m.tick_while_running(between=lambda: context.clock.sleep(20)) is S
    assert counters[0] >= 2


def test_reactive_sequence_skipped_children_and_all_skipped():
    # ports reactive_sequence.cpp: a SKIPPED child is reset so that it can be skipped again; all skipped
    # is SKIPPED
    m = load_text('<root BTCPP_format="4"><BehaviorTree><ReactiveSequence><AlwaysSuccess _skipIf="skip"/>'
                  '</ReactiveSequence></BehaviorTree></root>')
    m.blackboard.set("skip", True)
    assert m.tick_once() is SKIPPED
    m.blackboard.set("skip", False)
    assert m.tick_once() is S


# ---------------------------------------------------------------------- gtest_parallel.cpp
def simple_parallel(ctx, success=-1, failure=1):
    c1, c2 = ConditionTest("condition_1", context=ctx), ConditionTest("condition_2", context=ctx)
    a1, a2 = AsyncActionTest("action_1", 100, context=ctx), AsyncActionTest("action_2", 300, context=ctx)
    root = Parallel("root_parallel", attributes={"success_count": str(success), "failure_count": str(failure)},
                    context=ctx, children=[c1, a1, c2, a2])
    return root, c1, a1, c2, a2


def test_simple_parallel_conditions_true(ctx):
    # ports gtest_parallel.cpp: SimpleParallelTest.ConditionsTrue
    root, c1, a1, c2, a2 = simple_parallel(ctx)
    assert root.execute_tick() is R
    assert (c1.status, c2.status, a1.status, a2.status) == (S, S, R, R)
    sleep(ctx, 200)
    assert root.execute_tick() is R
    assert (c1.status, c2.status, a1.status, a2.status) == (S, S, S, R)
    sleep(ctx, 200)
    assert root.execute_tick() is S
    assert all(n.status is IDLE for n in (c1, c2, a1, a2))


@pytest.mark.parametrize("threshold", [3, -2])
def test_simple_parallel_threshold_3(ctx, threshold):
    # ports gtest_parallel.cpp: SimpleParallelTest.Threshold_3 (3) and SimpleParallelTest.Threshold_neg2 (-2)
    root, c1, a1, c2, a2 = simple_parallel(ctx, threshold)
    a2.msec = 500
    assert root.execute_tick() is R
    assert (c1.status, c2.status, a1.status, a2.status) == (S, S, R, R)
    sleep(ctx, 150)
    assert root.execute_tick() is S
    assert all(n.status is IDLE for n in (c1, c2, a1, a2)) and a2.halt_count == 1


def test_simple_parallel_threshold_neg1(ctx):
    # ports gtest_parallel.cpp: SimpleParallelTest.Threshold_neg1
    root, c1, a1, c2, a2 = simple_parallel(ctx, -1)
    a2.msec = 500
    assert root.execute_tick() is R
    sleep(ctx, 150)
    assert root.execute_tick() is R
    assert (c1.status, c2.status, a1.status, a2.status) == (S, S, S, R)
    sleep(ctx, 650)
    assert root.execute_tick() is S
    assert all(n.status is IDLE for n in (c1, c2, a1, a2))


def test_simple_parallel_threshold_failure_neg1(ctx):
    # ports gtest_parallel.cpp: SimpleParallelTest.Threshold_thresholdFneg1
    root, c1, a1, c2, a2 = simple_parallel(ctx, 1, -1)
    a1.msec, a2.msec = 100, 200
    for node in (c1, a1, c2, a2):
        node.result = F
    assert root.execute_tick() is R
    sleep(ctx, 250)
    assert root.execute_tick() is F


def test_simple_parallel_threshold_2(ctx):
    # ports gtest_parallel.cpp: SimpleParallelTest.Threshold_2
    root, c1, a1, c2, a2 = simple_parallel(ctx, 2)
    assert root.execute_tick() is S
    assert all(n.status is IDLE for n in (c1, c2, a1, a2))
    assert a2.tick_count == 0                       # decided before the last child started


def complex_parallel(ctx):
    cl1, cl2 = ConditionTest("condition_1", context=ctx), ConditionTest("condition_2", context=ctx)
    al1, al2 = AsyncActionTest("action_1", 100, context=ctx), AsyncActionTest("action_2", 200, context=ctx)
    cr, ar = ConditionTest("condition_3", context=ctx), AsyncActionTest("action_3", 400, context=ctx)
    left = Parallel("par1", attributes={"success_count": "3"}, context=ctx, children=[cl1, al1, cl2, al2])
    right = Parallel("par2", attributes={"success_count": "1"}, context=ctx, children=[cr, ar])
    root = Parallel("root", attributes={"success_count": "2"}, context=ctx, children=[left, right])
    return root, left, right, cl1, al1, cl2, al2, cr, ar


def test_complex_parallel_conditions_true(ctx):
    # ports gtest_parallel.cpp: ComplexParallelTest.ConditionsTrue
    root, left, right, cl1, al1, cl2, al2, cr, ar = complex_parallel(ctx)
    assert root.execute_tick() is R
    assert (left.status, cl1.status, cl2.status, al1.status, al2.status) == (R, S, S, R, R)
    assert (right.status, cr.status, ar.status) == (S, IDLE, IDLE)
    sleep(ctx, 200)
    assert root.execute_tick() is S
    assert all(n.status is IDLE for n in (left, cl1, cl2, al1, al2, right, cr, ar))


def test_complex_parallel_conditions_left_false(ctx):
    # ports gtest_parallel.cpp: ComplexParallelTest.ConditionsLeftFalse
    root, left, right, cl1, al1, cl2, al2, cr, ar = complex_parallel(ctx)
    left.attributes.update(failure_count="3", success_count="3")
    cl1.result = cl2.result = F
    assert root.execute_tick() is F                   # left can no longer succeed
    assert all(n.status is IDLE for n in (left, cl1, cl2, al1, al2, right, cr, ar))


def test_complex_parallel_condition_right_false(ctx):
    # ports gtest_parallel.cpp: ComplexParallelTest.ConditionRightFalse
    root, left, right, cl1, al1, cl2, al2, cr, ar = complex_parallel(ctx)
    cr.result = F
    assert root.execute_tick() is F
    assert all(n.status is IDLE for n in (left, cl1, cl2, al1, al2, right, cr, ar))


def test_complex_parallel_condition_right_false_threshold_f2(ctx):
    # ports gtest_parallel.cpp: ComplexParallelTest.ConditionRightFalse_thresholdF_2
    root, left, right, cl1, al1, cl2, al2, cr, ar = complex_parallel(ctx)
    right.attributes["failure_count"] = "2"
    cr.result = F
    assert root.execute_tick() is R
    assert (left.status, cl1.status, cl2.status, al1.status, al2.status) == (R, S, S, R, R)
    assert (right.status, cr.status, ar.status) == (R, F, R)
    sleep(ctx, 500)
    assert root.execute_tick() is S
    assert all(n.status is IDLE for n in (left, cl1, cl2, al1, al2, right, cr, ar))


def test_complex_parallel_condition_right_false_action1_done(ctx):
    # ports gtest_parallel.cpp: ComplexParallelTest.ConditionRightFalseAction1Done
    root, left, right, cl1, al1, cl2, al2, cr, ar = complex_parallel(ctx)
    cr.result = F
    right.attributes["failure_count"] = "2"
    left.attributes["success_count"] = "4"
    root.execute_tick()
    sleep(ctx, 300)
    assert left.status is R and right.status is R
    assert root.execute_tick() is R
    assert left.status is S and all(n.status is IDLE for n in (cl1, cl2, al1, al2))
    assert right.status is R and ar.status is R
    sleep(ctx, 300)
    assert root.execute_tick() is S
    assert left.status is IDLE and right.status is IDLE and ar.status is IDLE


def parallel_registry():
    registry = Registry(DEC_LIBRARY)
    for name, msec, result in (("GoodTest", 200, S), ("BadTest", 100, F), ("SlowTest", 300, S)):
        registry.register(name, type(name, (AsyncActionTest,), {
            "__init__": lambda self, n, *a, _m=msec, _r=result, **k: AsyncActionTest.__init__(self, n, _m, _r, **k)}))
    return registry


def run_with_clock(m, context, step=10):
    return m.tick_while_running(between=lambda: context.clock.sleep(step))


def test_parallel_failing_parallel():
    # ports gtest_parallel.cpp: Parallel.FailingParallel
    observer = Observer()
    context = TreeContext(observer=observer, clock=FakeClock())
    m = load_text('''<root BTCPP_format="4"><BehaviorTree ID="MainTree">
      <Parallel name="parallel" success_count="1" failure_count="3">
        <GoodTest name="first"/><BadTest name="second"/><SlowTest name="third"/>
      </Parallel></BehaviorTree></root>''', parallel_registry(), context)
    assert run_with_clock(m, context) is S
    assert observer.success_count("first") == 1 and observer.failure_count("second") == 1
    assert observer.failure_count("third") == 0


@pytest.mark.parametrize("max_failures, expected", [("1", F), ("2", S)])
def test_parallel_all(max_failures, expected):
    # ports gtest_parallel.cpp: Parallel.ParallelAll
    observer = Observer()
    context = TreeContext(observer=observer, clock=FakeClock())
    m = load_text(f'''<root BTCPP_format="4"><BehaviorTree ID="MainTree">
      <ParallelAll max_failures="{max_failures}">
        <BadTest name="first"/><GoodTest name="second"/><GoodTest name="third"/>
      </ParallelAll></BehaviorTree></root>''', parallel_registry(), context)
    assert run_with_clock(m, context) is expected
    assert observer.failure_count("first") == 1
    assert observer.success_count("second") == 1 and observer.success_count("third") == 1


def test_parallel_issue_593():
    # ports gtest_parallel.cpp: Parallel.Issue593
    registry, counters = counting_registry(1)
    context = TreeContext(clock=FakeClock())
    m = load_text('''<root BTCPP_format="4"><BehaviorTree ID="TestTree">
      <Sequence>
        <Script code="test := true"/>
        <Parallel failure_count="1" success_count="-1">
          <TestA _skipIf="test == true"/>
          <Sleep msec="100"/>
        </Parallel>
      </Sequence></BehaviorTree></root>''', registry, context)
    assert run_with_clock(m, context) is S
    assert counters[0] == 0


def test_parallel_pause_with_retry():
    # ports gtest_parallel.cpp: Parallel.PauseWithRetry (milliseconds on the fake clock, 1 ms per tick)
    context = TreeContext(clock=FakeClock())
    m = load_text('''<root BTCPP_format="4"><BehaviorTree ID="TestTree">
      <Parallel>
        <Sequence>
          <Sleep msec="150"/>
          <Script code="paused := false"/>
          <Sleep msec="150"/>
        </Sequence>
        <Sequence>
          <Script code="paused := true; done := false"/>
          <RetryUntilSuccessful _while="paused" num_attempts="-1" _onHalted="done = true">
            <AlwaysFailure/>
          </RetryUntilSuccessful>
        </Sequence>
      </Parallel></BehaviorTree></root>''', Registry(DEC_LIBRARY), context)
    status = m.tick_exactly_once()
    done_at = None
    while status not in (S, F) and context.clock() < 1.0:
        context.clock.sleep(1)
        if done_at is None and m.blackboard.get("done"):
            done_at = context.clock()
        status = m.tick_exactly_once()
    assert status is S
    assert done_at == pytest.approx(0.151, abs=0.0015)
    assert context.clock() == pytest.approx(0.301, abs=0.003)


def test_parallel_decides_in_child_order():
    # ports parallel_node.cpp (the issue's example): success_count=1 failure_count=1 over AlwaysFailure,
    # AlwaysSuccess is FAILURE, and the later child is never ticked
    registry, counters = counting_registry(1)
    m = load_text('<root BTCPP_format="4"><BehaviorTree><Parallel success_count="1" failure_count="1">'
                  '<AlwaysFailure/><TestA/></Parallel></BehaviorTree></root>', registry)
    assert m.tick_once() is F and counters[0] == 0


def test_parallel_threshold_above_the_children_is_refused_at_load():
    # ports parallel_node.cpp: "Number of children is less than threshold" (BT.CPP throws at the first
    # tick; a literal count is refused at load here)
    with pytest.raises(MissionError, match=r"<text>:1: .*success_count=3 needs more than its 2 children"):
        load_text('<root BTCPP_format="4"><BehaviorTree><Parallel success_count="3">'
                  '<AlwaysSuccess/><AlwaysSuccess/></Parallel></BehaviorTree></root>')


# ---------------------------------------------------------------------- gtest_switch.cpp
@pytest.fixture
def switch(ctx):
    bb_ctx = ctx
    a1 = AsyncActionTest("action_1", 200, context=bb_ctx)
    a42 = AsyncActionTest("action_42", 200, context=bb_ctx)
    default = AsyncActionTest("action_default", 200, context=bb_ctx)
    root = SWITCHES[0]("simple_switch", attributes={"variable": "{my_var}", "case_1": "1", "case_2": "42"},
                       context=bb_ctx, children=[a1, a42, default])
    return root, a1, a42, default


def statuses(*nodes):
    return tuple(n.status for n in nodes)


def test_switch_default_case(ctx, switch):
    # ports gtest_switch.cpp: SwitchTest.DefaultCase
    root, a1, a42, d = switch
    assert root.execute_tick() is R and statuses(a1, a42, d) == (IDLE, IDLE, R)
    sleep(ctx, 300)
    assert root.execute_tick() is S and statuses(a1, a42, d) == (IDLE, IDLE, IDLE)


@pytest.mark.parametrize("value, running", [("1", 0), ("42", 1), ("none", 2)])
def test_switch_cases(ctx, switch, value, running):
    # ports gtest_switch.cpp: SwitchTest.Case1 ("1"), SwitchTest.Case2 ("42"), SwitchTest.CaseNone ("none")
    root, *actions = switch
    root.blackboard.set("my_var", value)
    assert root.execute_tick() is R
    assert statuses(*actions) == tuple(R if i == running else IDLE for i in range(3))
    sleep(ctx, 300)
    assert root.execute_tick() is S and statuses(*actions) == (IDLE, IDLE, IDLE)


def test_switch_case_switch_to_default(ctx, switch):
    # ports gtest_switch.cpp: SwitchTest.CaseSwitchToDefault
    root, a1, a42, d = switch
    root.blackboard.set("my_var", "1")
    assert root.execute_tick() is R and statuses(a1, a42, d) == (R, IDLE, IDLE)
    sleep(ctx, 20)
    assert root.execute_tick() is R and statuses(a1, a42, d) == (R, IDLE, IDLE)
    root.blackboard.set("my_var", "")
    assert statuses(a1, a42, d, root) == (R, IDLE, IDLE, R)        # not reactive between ticks
    sleep(ctx, 20)
    assert root.execute_tick() is R and statuses(a1, a42, d) == (IDLE, IDLE, R) and a1.halt_count == 1
    sleep(ctx, 300)
    assert root.execute_tick() is S and statuses(a1, a42, d) == (IDLE, IDLE, IDLE)


def test_switch_case_switch_to_action2(ctx, switch):
    # ports gtest_switch.cpp: SwitchTest.CaseSwitchToAction2
    root, a1, a42, d = switch
    root.blackboard.set("my_var", "1")
    assert root.execute_tick() is R and statuses(a1, a42, d) == (R, IDLE, IDLE)
    root.blackboard.set("my_var", "42")
    sleep(ctx, 20)
    assert root.execute_tick() is R and statuses(a1, a42, d) == (IDLE, R, IDLE)
    sleep(ctx, 300)
    assert root.execute_tick() is S and statuses(a1, a42, d) == (IDLE, IDLE, IDLE)


def test_switch_action_failure(ctx, switch):
    # ports gtest_switch.cpp: SwitchTest.ActionFailure
    root, a1, a42, d = switch
    root.blackboard.set("my_var", "1")
    assert root.execute_tick() is R
    a1.result = F
    sleep(ctx, 300)
    assert root.execute_tick() is F and statuses(a1, a42, d) == (IDLE, IDLE, IDLE)


def test_switch_from_xml_with_enums():
    # ports switch_node.h: CheckStringEquality (strings, integers with enum names, reals); Switch3..6 in XML
    registry, counters = counting_registry(4)
    registry.register_enum("GREEN", 5)
    m = load_text('''<root BTCPP_format="4"><BehaviorTree>
      <Switch3 variable="{v}" case_1="1" case_2="GREEN" case_3="2.5">
        <TestA/><TestB/><TestC/><TestD/>
      </Switch3></BehaviorTree></root>''', registry)
    for value in ("1", 5, "GREEN", 2.5, "other"):
        m.blackboard.set("v", value)
        assert m.tick_once() is S
    assert counters == [1, 2, 1, 1]
    with pytest.raises(MissionError, match="'Switch2' needs exactly 3 children, has 2"):
        load_text('<root BTCPP_format="4"><BehaviorTree><Switch2 variable="1"><TestA/><TestB/></Switch2>'
                  '</BehaviorTree></root>', registry)


# ---------------------------------------------------------------------- gtest_if_then_else.cpp / while_do_else
class RunningThenSuccess(ConditionTest):
    """Returns RUNNING on its first tick, then SUCCESS."""

    def update(self):
        self.tick_count += 1
        return R if self.tick_count == 1 else S


class Toggle(ConditionTest):
    """FAILURE on its first tick, then SUCCESS (or the other way round with first=S)."""
    FIRST = F

    def update(self):
        self.tick_count += 1
        return self.FIRST if self.tick_count == 1 else (S if self.FIRST is F else F)


def two_branch_tree(control, condition, then="<TestA/>", other="<TestB/>", extra=""):
    registry, counters = counting_registry(4)
    registry.register("RunningThenSuccess", RunningThenSuccess)
    registry.register("ToggleCondition", Toggle)
    registry.register("ToggleCondition2", type("Toggle2", (Toggle,), {"FIRST": S}))
    m = load_text(f'<root BTCPP_format="4"><BehaviorTree><{control}>{condition}{then}{other}{extra}</{control}>'
                  '</BehaviorTree></root>', registry)
    return m, counters


@pytest.mark.parametrize("control", ["IfThenElse", "WhileDoElse"])
def test_condition_true_then_branch(control):
    # ports gtest_if_then_else.cpp: IfThenElseTest.ConditionTrue_ThenBranch and
    # gtest_while_do_else.cpp: WhileDoElseTest.ConditionTrue_DoBranch
    m, c = two_branch_tree(control, "<AlwaysSuccess/>")
    assert m.tick_while_running() is S and c[:2] == [1, 0]


@pytest.mark.parametrize("control", ["IfThenElse", "WhileDoElse"])
def test_condition_false_else_branch(control):
    # ports gtest_if_then_else.cpp: IfThenElseTest.ConditionFalse_ElseBranch and
    # gtest_while_do_else.cpp: WhileDoElseTest.ConditionFalse_ElseBranch
    m, c = two_branch_tree(control, "<AlwaysFailure/>")
    assert m.tick_while_running() is S and c[:2] == [0, 1]


@pytest.mark.parametrize("control", ["IfThenElse", "WhileDoElse"])
def test_condition_false_two_children_returns_failure(control):
    # ports gtest_if_then_else.cpp: IfThenElseTest.ConditionFalse_TwoChildren_ReturnsFailure and
    # gtest_while_do_else.cpp: WhileDoElseTest.ConditionFalse_TwoChildren_ReturnsFailure
    m, c = two_branch_tree(control, "<AlwaysFailure/>", other="")
    assert m.tick_while_running() is F and c[0] == 0


@pytest.mark.parametrize("control", ["IfThenElse", "WhileDoElse"])
def test_then_branch_fails(control):
    # ports gtest_if_then_else.cpp: IfThenElseTest.ThenBranchFails and
    # gtest_while_do_else.cpp: WhileDoElseTest.DoBranchFails
    m, c = two_branch_tree(control, "<AlwaysSuccess/>", then="<AlwaysFailure/>", other="<TestA/>")
    assert m.tick_while_running() is F and c[0] == 0


@pytest.mark.parametrize("control", ["IfThenElse", "WhileDoElse"])
def test_else_branch_fails(control):
    # ports gtest_if_then_else.cpp: IfThenElseTest.ElseBranchFails and
    # gtest_while_do_else.cpp: WhileDoElseTest.ElseBranchFails
    m, c = two_branch_tree(control, "<AlwaysFailure/>", then="<TestA/>", other="<AlwaysFailure/>")
    assert m.tick_while_running() is F and c[0] == 0


@pytest.mark.parametrize("control", ["IfThenElse", "WhileDoElse"])
def test_condition_running(control):
    # ports gtest_if_then_else.cpp: IfThenElseTest.ConditionRunning and
    # gtest_while_do_else.cpp: WhileDoElseTest.ConditionRunning
    m, c = two_branch_tree(control, "<RunningThenSuccess/>")
    assert m.tick_once() is R and c[:2] == [0, 0]
    assert m.tick_while_running() is S and c[0] == 1


@pytest.mark.parametrize("control", ["IfThenElse", "WhileDoElse"])
def test_halt_behavior(control):
    # ports gtest_if_then_else.cpp: IfThenElseTest.HaltBehavior and
    # gtest_while_do_else.cpp: WhileDoElseTest.HaltBehavior
    m, c = two_branch_tree(control, "<AlwaysSuccess/>")
    assert m.tick_while_running() is S and c[0] == 1
    m.halt_tree()
    assert m.tick_while_running() is S and c[0] == 2


@pytest.mark.parametrize("control", ["IfThenElse", "WhileDoElse"])
@pytest.mark.parametrize("children", ["<AlwaysSuccess/>", "<AlwaysSuccess/><TestA/><TestB/><TestC/>"])
def test_invalid_child_count(control, children):
    # ports gtest_if_then_else.cpp: IfThenElseTest.InvalidChildCount_One / _Four and
    # gtest_while_do_else.cpp: WhileDoElseTest.InvalidChildCount_One / _Four (BT.CPP throws at the first
    # tick; refused at load here)
    registry, _ = counting_registry(4)
    with pytest.raises(MissionError, match=f"'{control}' needs 2 to 3 children"):
        load_text(f'<root BTCPP_format="4"><BehaviorTree><{control}>{children}</{control}></BehaviorTree></root>',
                  registry)


@pytest.mark.parametrize("condition, ran", [("<ToggleCondition/>", [0, 1]), ("<ToggleCondition2/>", [1, 0])])
def test_while_do_else_condition_changes(condition, ran):
    # ports gtest_while_do_else.cpp: WhileDoElseTest.ConditionChanges_HaltsElse and ConditionChanges_HaltsDo
    m, c = two_branch_tree("WhileDoElse", condition)
    assert m.tick_while_running() is S and c[:2] == ran


def test_if_then_else_condition_not_reevaluated_while_running(ctx):
    # ports if_then_else_node.cpp: the condition is not ticked again while a branch runs
    cond = ConditionTest("c", S, context=ctx)
    then = AsyncActionTest("then", 100, context=ctx)
    root = IfThenElse("ite", context=ctx, children=[cond, then, SyncActionTest("else", context=ctx)])
    assert root.execute_tick() is R
    cond.result = F
    assert root.execute_tick() is R and cond.tick_count == 1
    ctx.clock.sleep(150)
    assert root.execute_tick() is S


def test_while_do_else_condition_change_halts_the_running_branch(ctx):
    # ports while_do_else_node.cpp: a condition that flips halts the running branch (haltChild)
    cond = ConditionTest("c", S, context=ctx)
    do, other = AsyncActionTest("do", 100, context=ctx), AsyncActionTest("else", 100, context=ctx)
    root = WhileDoElse("wde", context=ctx, children=[cond, do, other])
    assert root.execute_tick() is R and do.status is R
    cond.result = F
    assert root.execute_tick() is R and do.status is IDLE and do.halt_count == 1 and other.status is R
    ctx.clock.sleep(150)
    assert root.execute_tick() is S and statuses(cond, do, other) == (IDLE, IDLE, IDLE)


# ---------------------------------------------------------------------- gtest_reactive.cpp: running siblings
class LoggedAction(StatefulAction):
    """Logs on_start and on_halted; on_start returns START, then RUNNING."""
    START = R
    log: list = []

    def on_start(self):
        LoggedAction.log.append(f"{self.name}:start")
        return self.START

    def on_running(self):
        return R

    def on_halted(self):
        LoggedAction.log.append(f"{self.name}:halted")


class TickAllChildren(ControlNode):
    """Keeps every child running at once (like nav2's PipelineSequence): restarts the ones that completed."""

    def update(self):
        for i, child in enumerate(self.children):
            if child.execute_tick() in (S, F):
                self.halt_child(i)
        return R


@pytest.fixture
def logged():
    LoggedAction.log = []
    registry = Registry(DEC_LIBRARY)
    registry.register("QuickSuccess", type("QuickSuccess", (LoggedAction,), {"START": S}))
    registry.register("QuickFailure", type("QuickFailure", (LoggedAction,), {"START": F}))
    registry.register("LongAction", LoggedAction)
    registry.register("CoroCheck", type("CoroCheck", (LoggedAction,), {"START": S}))
    registry.register("TickAllChildren", TickAllChildren)
    return registry, LoggedAction.log


def test_reactive_sequence_completed_siblings_do_not_restart_running_child(logged):
    # ports gtest_reactive.cpp: Reactive.ReactiveSequence_CompletedSiblingsDoNotRestartRunningChild
    registry, log = logged
    m = load_text('<root BTCPP_format="4"><BehaviorTree><ReactiveSequence><QuickSuccess name="Check"/>'
                  '<CoroCheck name="CoroCheck"/><LongAction name="Long"/></ReactiveSequence></BehaviorTree></root>',
                  registry)
    assert [m.tick_once() for _ in range(5)] == [R] * 5
    assert (log.count("Check:start"), log.count("CoroCheck:start")) == (5, 5)
    assert (log.count("Long:start"), log.count("Long:halted")) == (1, 0)


def test_reactive_fallback_completed_siblings_do_not_restart_running_child(logged):
    # ports gtest_reactive.cpp: Reactive.ReactiveFallback_CompletedSiblingsDoNotRestartRunningChild
    registry, log = logged
    m = load_text('<root BTCPP_format="4"><BehaviorTree><ReactiveFallback><QuickFailure name="Check"/>'
                  '<LongAction name="Long"/></ReactiveFallback></BehaviorTree></root>', registry)
    assert [m.tick_once() for _ in range(5)] == [R] * 5
    assert log.count("Check:start") == 5 and (log.count("Long:start"), log.count("Long:halted")) == (1, 0)


def test_reactive_concurrent_children_of_custom_control_are_not_halted(logged):
    # ports gtest_reactive.cpp: Reactive.ConcurrentChildrenOfCustomControlAreNotHalted
    registry, log = logged
    m = load_text('''<root BTCPP_format="4"><BehaviorTree><ReactiveSequence><QuickSuccess name="Guard"/>
      <TickAllChildren><QuickSuccess name="Replan"/><LongAction name="Follow"/></TickAllChildren>
      </ReactiveSequence></BehaviorTree></root>''', registry)
    assert [m.tick_once() for _ in range(5)] == [R] * 5
    assert log.count("Replan:start") == 5
    assert (log.count("Follow:start"), log.count("Follow:halted")) == (1, 0)
