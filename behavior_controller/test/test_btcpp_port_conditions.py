"""BehaviorTree.CPP 4.x's own tests of the scripting nodes, pre- and post-conditions and skipping,
translated (gtest_preconditions.cpp, gtest_postconditions.cpp, gtest_skipping.cpp). Each test names the
BT.CPP test it ports."""
import pytest
from py_trees.common import Status

from behavior_controller.bt_node import SKIPPED, BtNode, StatefulAction, TreeContext, out_port
from behavior_controller.bt_testing import FakeClock, KeepRunning, counting_registry, load_text
from behavior_controller.mission_loader import MissionError

S, F, R = Status.SUCCESS, Status.FAILURE, Status.RUNNING


def registry(n=4):
    reg, counters = counting_registry(n)
    reg.register("KeepRunning", KeepRunning)
    return reg, counters


def tree(body, n=4, main=""):
    reg, counters = registry(n)
    m = load_text(f'<root BTCPP_format="4">{body}</root>', reg, TreeContext(clock=FakeClock()), main)
    return m, counters


# ---------------------------------------------------------------------- gtest_preconditions.cpp
def test_precondition_decorator_integers():
    # ports gtest_preconditions.cpp: PreconditionsDecorator.Integers
    m, c = tree('''<BehaviorTree ID="MainTree"><Sequence>
        <Script code = "A:=1; B:=1; C:=3" />
        <Precondition if="A==B" else="FAILURE"><TestA/></Precondition>
        <Precondition if="A==C" else="SUCCESS"><TestB/></Precondition>
        <Precondition if="A!=C" else="FAILURE"><TestC/></Precondition>
      </Sequence></BehaviorTree>''', 3)
    assert m.tick_while_running() is S and c == [1, 0, 1]


def test_precondition_decorator_double_equals():
    # ports gtest_preconditions.cpp: PreconditionsDecorator.DoubleEquals
    m, c = tree('''<BehaviorTree ID="MainTree"><Sequence>
        <Script code = " A:=1.1; B:=(1.0+0.1); C:= 2.0 " />
        <Precondition if="A==B" else="FAILURE"><TestA/></Precondition>
        <Precondition if="A==C" else="SUCCESS"><TestB/></Precondition>
        <Precondition if="A!=C" else="FAILURE"><TestC/></Precondition>
      </Sequence></BehaviorTree>''', 3)
    assert m.tick_while_running() is S and c == [1, 0, 1]


def test_precondition_decorator_string_equals():
    # ports gtest_preconditions.cpp: PreconditionsDecorator.StringEquals
    m, c = tree('''<BehaviorTree ID="MainTree"><Sequence>
        <Script code = "A:='hello'" /><Script code = "B:='world'" /><Script code = "C:='world'" />
        <Precondition if=" A==B " else="SUCCESS"><TestA/></Precondition>
        <Precondition if=" B==C " else="FAILURE"><TestB/></Precondition>
      </Sequence></BehaviorTree>''', 2)
    assert m.tick_while_running() is S and c == [0, 1]


def test_precondition_decorator_checks_condition_once():
    # ports gtest_preconditions.cpp: PreconditionsDecorator.ChecksConditionOnce
    m, _ = tree('''<BehaviorTree ID="MainTree"><Sequence>
        <Script code = "A:=0" /><Script code = "B:=0" />
        <Precondition if=" A==0 " else="FAILURE"><KeepRunning _while="B==0" /></Precondition>
      </Sequence></BehaviorTree>''')
    assert m.tick_once() is R
    m.blackboard.set("A", 1)
    assert m.tick_once() is R
    m.blackboard.set("B", 1)
    assert m.tick_once() is S


def test_precondition_decorator_checks_condition_after_halt():
    # ports gtest_preconditions.cpp: PreconditionsDecorator.ChecksConditionAfterHalt
    m, _ = tree('<BehaviorTree ID="MainTree"><Precondition if="A==0" else="FAILURE"><KeepRunning/>'
                '</Precondition></BehaviorTree>')
    m.blackboard.set("A", 0)
    assert m.tick_once() is R
    m.halt_tree()
    m.blackboard.set("A", 1)
    assert m.tick_once() is F


def test_precondition_decorator_checks_condition_after_skipped_child():
    # ports gtest_preconditions.cpp: PreconditionsDecorator.ChecksConditionAfterSkippedChild
    m, _ = tree('<BehaviorTree ID="MainTree"><Precondition if="A==0" else="FAILURE"><KeepRunning _skipIf="skip"/>'
                '</Precondition></BehaviorTree>')
    m.blackboard.set("A", 0)
    m.blackboard.set("skip", True)
    assert m.tick_once() is SKIPPED
    m.blackboard.set("A", 1)
    m.blackboard.set("skip", False)
    assert m.tick_once() is F


def test_precondition_decorator_can_run_children_multiple_times():
    # ports gtest_preconditions.cpp: PreconditionsDecorator.CanRunChildrenMultipleTimes
    m, c = tree('''<BehaviorTree ID="MainTree"><Sequence>
        <Script code = "A:=0" /><Script code = "B:=0" /><Script code = "C:=1" />
        <Repeat num_cycles="3"><Sequence>
          <Precondition if=" A==0 " else="SUCCESS"><TestA/></Precondition>
          <KeepRunning _while="C==0" />
          <KeepRunning _while="B==0" />
        </Sequence></Repeat>
      </Sequence></BehaviorTree>''', 1)
    assert m.tick_once() is R and c[0] == 1
    for key, value in (("A", 1), ("B", 1), ("C", 0)):
        m.blackboard.set(key, value)
    assert m.tick_once() is R and c[0] == 1
    m.blackboard.set("A", 0)
    m.blackboard.set("C", 1)
    assert m.tick_once() is S and c[0] == 2


def test_preconditions_basic():
    # ports gtest_preconditions.cpp: Preconditions.Basic
    m, c = tree('''<BehaviorTree ID="MainTree"><Sequence>
        <Script code = "A:=1" />
        <TestA _successIf= "A==1"/>
        <TestB _successIf= "A==2"/>
        <Fallback><TestC _failureIf= "A==1"/><TestD _failureIf= "A!=1"/></Fallback>
      </Sequence></BehaviorTree>''')
    assert m.tick_while_running() is S and c == [0, 1, 0, 1]


def test_preconditions_issue_533():
    # ports gtest_preconditions.cpp: Preconditions.Issue533
    m, c = tree('''<BehaviorTree ID="MainTree"><Sequence>
        <TestA _skipIf="A!=1" />
        <TestB _skipIf="A!=2" _onSuccess="A=1"/>
        <TestC _skipIf="A!=3" _onSuccess="A=2"/>
      </Sequence></BehaviorTree>''', 3)
    m.blackboard.set("A", 3)
    m.tick_once()
    assert c == [0, 0, 1]
    m.tick_once()
    assert c == [0, 1, 1]
    m.tick_once()
    assert c == [1, 1, 1]


class CoroTest(StatefulAction):
    def __init__(self, *a, **k):
        super().__init__(*a, **k)
        self.times_ticked = 0

    def on_start(self):
        return self.on_running()

    def on_running(self):
        self.times_ticked += 1
        return R if self.times_ticked < 10 else S


def test_preconditions_issue_585():
    # ports gtest_preconditions.cpp: Preconditions.Issue585
    reg, _ = registry()
    reg.register("CoroTest", CoroTest)
    m = load_text('''<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>
        <Script code="A:=1" /><CoroTest _skipIf="A==1" /></Sequence></BehaviorTree></root>''', reg)
    m.tick_while_running()
    assert m.nodes()[-1].times_ticked == 0


def test_preconditions_issue_615_no_skip_when_running_a():
    # ports gtest_preconditions.cpp: Preconditions.Issue615_NoSkipWhenRunning_A
    m, _ = tree('<BehaviorTree><KeepRunningUntilFailure _skipIf="check == true"><AlwaysSuccess/>'
                '</KeepRunningUntilFailure></BehaviorTree>')
    m.blackboard.set("check", False)
    assert m.tick_once() is R
    m.blackboard.set("check", True)
    assert m.tick_once() is R                 # not evaluated: the node is RUNNING


def test_preconditions_issue_615_no_skip_when_running_b():
    # ports gtest_preconditions.cpp: Preconditions.Issue615_NoSkipWhenRunning_B
    m, _ = tree('<BehaviorTree><KeepRunning _skipIf="check==false"/></BehaviorTree>')
    m.blackboard.set("check", False)
    assert m.tick_once() is SKIPPED
    m.blackboard.set("check", True)
    assert m.tick_once() is R
    m.blackboard.set("check", False)
    assert m.tick_once() is R


class SimpleOutput(BtNode):
    PORTS = {"output": out_port(bool)}

    def update(self):
        self.set_output("output", True)
        return S


def test_preconditions_remapping():
    # ports gtest_preconditions.cpp: Preconditions.Remapping
    reg, c = registry(2)
    reg.register("SimpleOutput", SimpleOutput)
    m = load_text('''<root BTCPP_format="4">
      <BehaviorTree ID="Main"><Sequence>
        <SimpleOutput output="{param}" />
        <Script code="value:=true" />
        <SubTree ID="Sub1" param="{param}"/>
        <SubTree ID="Sub1" param="{value}"/>
        <SubTree ID="Sub1" param="true"/>
        <TestA/>
      </Sequence></BehaviorTree>
      <BehaviorTree ID="Sub1"><Sequence><SubTree ID="Sub2" _skipIf="param != true" /></Sequence></BehaviorTree>
      <BehaviorTree ID="Sub2"><TestB/></BehaviorTree></root>''', reg, main_tree="Main")
    assert m.tick_while_running() is S and c == [1, 3]


def test_preconditions_while_calls_on_halt():
    # ports gtest_preconditions.cpp: Preconditions.WhileCallsOnHalt
    m, _ = tree('<BehaviorTree ID="Main"><Sequence><KeepRunning _while="A==1" _onHalted="B=69" /></Sequence>'
                '</BehaviorTree>')
    m.blackboard.set("A", 1)
    m.blackboard.set("B", 0)
    assert m.tick_once() is R and m.blackboard.get("B") == 0
    m.blackboard.set("A", 0)
    assert m.tick_once() is SKIPPED and m.blackboard.get("B") == 69


def test_preconditions_skipped_sequence():
    # ports gtest_preconditions.cpp: Preconditions.SkippedSequence
    m, _ = tree('<BehaviorTree ID="MainTree"><Sequence><AlwaysSuccess _skipIf="skip"/></Sequence></BehaviorTree>')
    for skip, expected in ((True, SKIPPED), (False, S), (True, SKIPPED), (False, S)):
        m.blackboard.set("skip", skip)
        assert m.tick_while_running() is expected


def test_preconditions_on_start():
    # ports gtest_preconditions.cpp: Preconditions.OnStart
    m, c = tree('''<BehaviorTree ID="MainTree"><Sequence>
        <Script code="A:=0; B:=0; C:=0"/>
        <TestA _skipIf="A==1" _onStart="A:=1"/>
        <TestB _skipIf="A==1" _onStart="B:=1"/>
        <TestC _successIf="true" _onStart="C:=1"/>
      </Sequence></BehaviorTree>''', 3)
    assert m.tick_while_running() is S and c == [1, 0, 0]
    assert [m.blackboard.get(k) for k in "ABC"] == [1, 0, 0]


def test_preconditions_on_start_runs_once_per_execution():
    # ports gtest_preconditions.cpp: Preconditions.OnStartRunsOncePerExecution
    m, _ = tree('<BehaviorTree><KeepRunning _onStart="count += 1"/></BehaviorTree>')
    m.blackboard.set("count", 0)
    assert m.tick_once() is R and m.tick_once() is R and m.blackboard.get("count") == 1
    m.halt_tree()
    assert m.tick_once() is R and m.blackboard.get("count") == 2


def test_preconditions_only_if():
    # ports gtest_preconditions.cpp: Preconditions.OnlyIf
    m, c = tree('''<BehaviorTree ID="MainTree"><Sequence>
        <Script code="A:=1"/>
        <TestA _onlyIf="A==1"/>
        <TestB _onlyIf="A==2"/>
        <TestC _onlyIf="A==1" _skipIf="A==1"/>
      </Sequence></BehaviorTree>''', 3)
    assert m.tick_while_running() is S and c == [1, 0, 0]


def test_preconditions_only_if_not_checked_when_running():
    # ports gtest_preconditions.cpp: Preconditions.OnlyIfNotCheckedWhenRunning
    m, _ = tree('<BehaviorTree><KeepRunning _onlyIf="check"/></BehaviorTree>')
    m.blackboard.set("check", False)
    assert m.tick_once() is SKIPPED
    m.blackboard.set("check", True)
    assert m.tick_once() is R
    m.blackboard.set("check", False)
    assert m.tick_once() is R


def test_preconditions_only_if_false_does_not_run_on_start():
    # ports gtest_preconditions.cpp: Preconditions.OnlyIfFalseDoesNotRunOnStart
    m, c = tree('<BehaviorTree ID="MainTree"><TestA _onlyIf="go" _onStart="starts += 1"/></BehaviorTree>', 1)
    m.blackboard.set("starts", 0)
    m.blackboard.set("go", False)
    assert m.tick_once() is SKIPPED and c[0] == 0 and m.blackboard.get("starts") == 0
    m.blackboard.set("go", True)
    assert m.tick_once() is S and c[0] == 1 and m.blackboard.get("starts") == 1


def test_preconditions_on_start_runs_again_after_while_interruption():
    # ports gtest_preconditions.cpp: Preconditions.OnStartRunsAgainAfterWhileInterruption
    m, _ = tree('<BehaviorTree><KeepRunning _while="go" _onStart="starts += 1" _onHalted="halted += 1"/>'
                '</BehaviorTree>')
    bb = m.blackboard
    for key, value in (("starts", 0), ("halted", 0), ("go", True)):
        bb.set(key, value)
    assert m.tick_once() is R and m.tick_once() is R and bb.get("starts") == 1
    bb.set("go", False)
    assert m.tick_once() is SKIPPED and bb.get("halted") == 1 and bb.get("starts") == 1
    bb.set("go", True)
    assert m.tick_once() is R and m.tick_once() is R and bb.get("starts") == 2


def test_preconditions_only_if_and_on_start_on_subtree_use_parent_blackboard():
    # ports gtest_preconditions.cpp: Preconditions.OnlyIfAndOnStartOnSubTreeUseParentBlackboard
    m, c = tree('''<BehaviorTree ID="Main"><Sequence><SubTree ID="Child" _onlyIf="go" _onStart="starts += 1"/>
      </Sequence></BehaviorTree><BehaviorTree ID="Child"><TestA/></BehaviorTree>''', 1, "Main")
    bb = m.blackboard
    bb.set("starts", 0)
    bb.set("go", False)
    assert m.tick_while_running() is SKIPPED and c[0] == 0 and bb.get("starts") == 0
    bb.set("go", True)
    assert m.tick_while_running() is S and c[0] == 1 and bb.get("starts") == 1
    subtree = [n for n in m.nodes() if getattr(n, "node_id", "") == "SubTree"][0]
    assert "starts" not in subtree.blackboard.items()


def test_preconditions_on_start_runs_on_every_tick_in_reactive_sequence():
    # ports gtest_preconditions.cpp: Preconditions.OnStartRunsOnEveryTickInReactiveSequence
    m, _ = tree('<BehaviorTree><ReactiveSequence><AlwaysSuccess _onStart="starts += 1"/><KeepRunning/>'
                '</ReactiveSequence></BehaviorTree>')
    m.blackboard.set("starts", 0)
    for i in range(1, 4):
        assert m.tick_once() is R and m.blackboard.get("starts") == i


# ---------------------------------------------------------------------- gtest_postconditions.cpp
def test_postconditions_basic():
    # ports gtest_postconditions.cpp: PostConditions.BasicTest
    m, _ = tree('''<BehaviorTree ID="MainTree"><Sequence>
        <Script code = "A:=1; B:=1; C:=1; D:=1" />
        <AlwaysSuccess _onSuccess="B=42"/>
        <ForceSuccess><AlwaysSuccess _failureIf="A!=0" _onFailure="C=42"/></ForceSuccess>
        <ForceSuccess><AlwaysFailure _onFailure="D=42"/></ForceSuccess>
      </Sequence></BehaviorTree>''')
    assert m.tick_while_running() is S
    assert [m.blackboard.get(k) for k in "BCD"] == [42, 42, 42]


def test_postconditions_issue_539():
    # ports gtest_postconditions.cpp: PostConditions.Issue539
    m, _ = tree('''<BehaviorTree ID="MainTree"><Sequence>
        <Script code = "x:=0; y:=0" />
        <RetryUntilSuccessful num_attempts="5"><AlwaysFailure _onFailure="x  += 1"  _post="y  += 1" />
        </RetryUntilSuccessful></Sequence></BehaviorTree>''')
    assert m.tick_while_running() is F
    assert m.blackboard.get("x") == 5 and m.blackboard.get("y") == 5


def test_postconditions_issue_601():
    # ports gtest_postconditions.cpp: PostConditions.Issue601
    m, _ = tree('''<BehaviorTree ID="test_tree"><Sequence>
        <Script code="test := 'start'"/>
        <Parallel failure_count="1" success_count="-1">
          <Sleep msec="1000" _onHalted="test = 'halted'" _post="test = 'post'"/>
          <AlwaysFailure/>
        </Parallel></Sequence></BehaviorTree>''')
    m.tick_while_running()
    assert m.blackboard.get("test") == "halted"


# ---------------------------------------------------------------------- gtest_skipping.cpp
def test_skipping_logic_sequence():
    # ports gtest_skipping.cpp: SkippingLogic.Sequence
    m, c = tree('''<BehaviorTree ID="MainTree"><Sequence>
        <Script code = "A:=1"/>
        <TestA _successIf="A==2" _failureIf="A!=1" _skipIf="A==1"/>
        <TestB/></Sequence></BehaviorTree>''', 2)
    assert m.tick_while_running() is S and c == [0, 1]


def test_skipping_logic_skip_all():
    # ports gtest_skipping.cpp: SkippingLogic.SkipAll
    m, c = tree('''<BehaviorTree ID="MainTree"><Sequence>
        <TestA _skipIf="A==1"/><TestB _skipIf="A&lt;2"/><TestC _skipIf="A>0"/>
      </Sequence></BehaviorTree>''', 3)
    m.blackboard.set("A", 1)
    assert m.tick_while_running() is SKIPPED and c == [0, 0, 0]


def test_skipping_logic_skip_subtree():
    # ports gtest_skipping.cpp: SkippingLogic.SkipSubtree
    m, c = tree("""<BehaviorTree ID="main"><Sequence>
        <TestA/><Script code=" data:=true "/><SubTree ID="sub" _skipIf="data"/></Sequence></BehaviorTree>
      <BehaviorTree ID="sub"><TestB/></BehaviorTree>""", 3, "main")
    m.blackboard.set("A", 1)
    assert m.tick_while_running() is S and c[:2] == [1, 0]


def test_skipping_logic_reactive_single_child():
    # ports gtest_skipping.cpp: SkippingLogic.ReactiveSingleChild
    m, _ = tree('<BehaviorTree ID="Untitled"><ReactiveSequence><AlwaysSuccess _skipIf="flag"/>'
                '</ReactiveSequence></BehaviorTree>')
    m.blackboard.set("flag", True)
    assert m.tick_while_running() is SKIPPED


def test_skipping_logic_skipping_reactive_sequence():
    # ports gtest_skipping.cpp: SkippingLogic.SkippingReactiveSequence
    from behavior_controller.bt_testing import AsyncActionTest
    reg, counters = registry(2)
    reg.register("AsyncActionTest", AsyncActionTest)
    expected_a = 0
    for letter, value in (("A", 50), ("B", 10)):
        context = TreeContext(clock=FakeClock())
        m = load_text(f"""<root BTCPP_format="4"><BehaviorTree><ReactiveSequence>
            <Script code=" value:={value} "/><Test{letter} _skipIf="value &lt; 25"/><AsyncActionTest/>
          </ReactiveSequence></BehaviorTree></root>""", reg, context)
        for _ in range(3):
            status = None
            while status not in (S, F):
                status = m.tick_once()
                if letter == "A":
                    expected_a += 1
                context.clock.sleep(15)
            assert status is S
    assert counters == [expected_a, 0]


def test_skipping_logic_while_skip():
    # ports gtest_skipping.cpp: SkippingLogic.WhileSkip
    reg, counters = registry(2)
    for letter, doit in (("A", "true"), ("B", "false")):
        m = load_text(f"""<root BTCPP_format="4"><BehaviorTree><Sequence>
            <Script code=" doit:={doit} "/><Sequence><Test{letter} _while="doit"/></Sequence>
          </Sequence></BehaviorTree></root>""", reg)
        assert m.tick_while_running() is S
    assert counters[:2] == [1, 0]


# ---------------------------------------------------------------------- errors (deliberate differences)
def test_a_script_error_at_run_time_fails_the_node_with_an_event():
    # deliberate difference: BT.CPP throws out of tickOnce; here the node fails and the host gets an event
    events = []
    host = type("Host", (), {"event": lambda self, *a, **k: events.append(a)})()
    m = load_text('<root BTCPP_format="4"><BehaviorTree><Sequence><Script code="x = 1"/></Sequence>'
                  '</BehaviorTree></root>', context=TreeContext(host=host))
    assert m.tick_once() is F
    assert events and events[-1][2] == "node_error" and "'x' does not exist" in events[-1][3]


def test_a_script_syntax_error_is_refused_at_load_with_file_line():
    # ports xml_parsing.cpp: scripts are parsed when the tree is created (BT.CPP throws there too)
    with pytest.raises(MissionError, match=r"<text>:3: Main/Script: .*expected a value"):
        load_text('<root BTCPP_format="4">\n<BehaviorTree ID="Main">\n<Script code="A := (1 +"/>'
                  '</BehaviorTree></root>')
    with pytest.raises(MissionError, match=r"<text>:2: Main/AlwaysSuccess: _skipIf: "):
        load_text('<root BTCPP_format="4"><BehaviorTree ID="Main">\n<AlwaysSuccess _skipIf="a =="/>'
                  '</BehaviorTree></root>')
