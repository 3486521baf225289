"""BehaviorTree.CPP 4.x's own SubTree, blackboard and port tests, translated (gtest_subtree.cpp,
gtest_blackboard.cpp, gtest_ports.cpp, gtest_factory.cpp). Each test names the BT.CPP test it ports."""
import pytest
from py_trees.common import Status

from behavior_controller.blackboard import Blackboard
from behavior_controller.bt_node import BtNode, in_port, out_port
from behavior_controller.bt_testing import SaySomething, load_text, register_test_tick
from behavior_controller.library import DEC_LIBRARY
from behavior_controller.mission_loader import MissionError, Registry

S, F, R = Status.SUCCESS, Status.FAILURE, Status.RUNNING


class CopyPorts(BtNode):
    PORTS = {"in": in_port(str, None), "out": out_port(str)}

    def update(self):
        if not self.set_output("out", self.get_input("in")):
            self.report_error(f"{self.path}: output 'out' is not mapped")
            return F
        return S


class BBTestNode(BtNode):
    """gtest_blackboard.cpp's BB_TestNode: out_port = in_port * 2; fails when the output cannot be written."""
    PORTS = {"in_port": in_port(int, None), "out_port": out_port(int)}

    def update(self):
        return S if self.set_output("out_port", self.get_input("in_port") * 2) else F


class Assert(BtNode):
    PORTS = {"condition": in_port(bool, None)}

    def update(self):
        return S if self.get_input("condition") else F


@pytest.fixture
def reg():
    SaySomething.said = []
    registry = Registry(DEC_LIBRARY)
    for name, cls in (("SaySomething", SaySomething), ("CopyPorts", CopyPorts), ("BB_TestNode", BBTestNode),
                      ("Assert", Assert), ("PrintToConsole", SaySomething)):
        registry.register(name, cls)
    registry.counters = register_test_tick(registry, "Test", 2)
    return registry


def load(xml, registry, main=""):
    return load_text(f'<root BTCPP_format="4">{xml}</root>', registry, main_tree=main)


# ---------------------------------------------------------------------- gtest_subtree.cpp
def test_subtree_sibling_ports_issue_72(reg):
    # ports gtest_subtree.cpp: SubTree.SiblingPorts_Issue_72
    m = load('''<BehaviorTree ID="MainTree"><Sequence>
        <Script code = " myParam = 'hello' " />
        <SubTree ID="mySubtree" param="{myParam}" />
        <Script code = " myParam = 'world' " />
        <SubTree ID="mySubtree" param="{myParam}" />
      </Sequence></BehaviorTree>
      <BehaviorTree ID="mySubtree"><SaySomething message="{param}" /></BehaviorTree>''', reg, "MainTree")
    assert m.tick_while_running() is S and SaySomething.said == ["hello", "world"]


def test_subtree_good_remapping(reg):
    # ports gtest_subtree.cpp: SubTree.GoodRemapping
    m = load('''<BehaviorTree ID="MainTree"><Sequence>
        <Script code = " thoughts = 'hello' " />
        <SubTree ID="CopySubtree" in_arg="{thoughts}" out_arg="{greetings}"/>
        <SaySomething  message="{greetings}" />
      </Sequence></BehaviorTree>
      <BehaviorTree ID="CopySubtree"><CopyPorts in="{in_arg}" out="{out_arg}"/></BehaviorTree>''', reg, "MainTree")
    assert m.tick_while_running() is S and SaySomething.said == ["hello"]


@pytest.mark.parametrize("remap", ['out_arg="{greetings}"', 'in_arg="{thoughts}"'])
def test_subtree_bad_remapping(reg, remap):
    # ports gtest_subtree.cpp: SubTree.BadRemapping (BT.CPP throws at the tick; here the node fails)
    m = load(f'''<BehaviorTree ID="MainTree"><Sequence>
        <Script code = " thoughts='hello' " />
        <SubTree ID="CopySubtree" {remap}/>
        <SaySomething  message="{{greetings}}" />
      </Sequence></BehaviorTree>
      <BehaviorTree ID="CopySubtree"><CopyPorts in="{{in_arg}}" out="{{out_arg}}"/></BehaviorTree>''', reg, "MainTree")
    assert m.tick_while_running() is F and SaySomething.said == []


def test_subtree_plus_a(reg):
    # ports gtest_subtree.cpp: SubTree.SubtreePlusA
    m = load('''<BehaviorTree ID="MainTree"><Sequence>
        <Script code = "myParam = 'Hello' " />
        <SubTree ID="mySubtree" param="{myParam}" />
        <SubTree ID="mySubtree" param="World" />
        <Script code = "param = 'Auto remapped' " />
        <SubTree ID="mySubtree" _autoremap="1"  />
      </Sequence></BehaviorTree>
      <BehaviorTree ID="mySubtree"><SaySomething message="{param}" /></BehaviorTree>''', reg, "MainTree")
    assert m.tick_while_running() is S
    assert SaySomething.said == ["Hello", "World", "Auto remapped"]


def test_subtree_plus_b(reg):
    # ports gtest_subtree.cpp: SubTree.SubtreePlusB
    m = load('''<BehaviorTree ID="MainTree"><Sequence>
        <Script code = "myParam = 'Hello World'; param3:='Auto remapped' " />
        <SubTree ID="mySubtree" _autoremap="1" param1="{myParam}" param2="Straight Talking" />
      </Sequence></BehaviorTree>
      <BehaviorTree ID="mySubtree"><Sequence>
        <SaySomething message="{param1}" /><SaySomething message="{param2}" /><SaySomething message="{param3}" />
      </Sequence></BehaviorTree>''', reg, "MainTree")
    assert m.tick_while_running() is S
    assert SaySomething.said == ["Hello World", "Straight Talking", "Auto remapped"]


def test_subtree_plus_d(reg):
    # ports gtest_subtree.cpp: SubTree.SubtreePlusD
    m = load('''<BehaviorTree ID="MainTree"><Sequence><SubTree ID="mySubtree" _autoremap="1"/></Sequence>
      </BehaviorTree><BehaviorTree ID="mySubtree"><SaySomething message="{message}" /></BehaviorTree>''',
             reg, "MainTree")
    m.blackboard.set("message", "hello")
    assert m.tick_while_running() is S


def test_subtree_script_remap(reg):
    # ports gtest_subtree.cpp: SubTree.ScriptRemap
    m = load('''<BehaviorTree ID="MainTree"><Sequence>
        <Script code = "value:=0" /><SubTree ID="mySubtree" value="{value}"  />
      </Sequence></BehaviorTree>
      <BehaviorTree ID="mySubtree"><Script code = "value:=1" /></BehaviorTree>''', reg, "MainTree")
    m.tick_once()
    assert m.blackboard.get("value") == 1


def test_subtree_nav2_issue_563(reg):
    # ports gtest_subtree.cpp: SubTree.SubtreeNav2_Issue563
    m = load('''<BehaviorTree ID="Tree1"><Sequence>
        <SetBlackboard output_key="the_message" value="hello world"/>
        <SubTree ID="Tree2" _autoremap="true"/>
        <SaySomething message="{reply}" />
      </Sequence></BehaviorTree>
      <BehaviorTree ID="Tree2"><SubTree ID="Tree3" _autoremap="true"/></BehaviorTree>
      <BehaviorTree ID="Tree3"><SubTree ID="Talker" _autoremap="true"/></BehaviorTree>
      <BehaviorTree ID="Talker"><Sequence>
        <SaySomething message="{the_message}" /><Script code=" reply:='done' "/>
      </Sequence></BehaviorTree>''', reg, "Tree1")
    assert m.tick_once() is S and SaySomething.said == ["hello world", "done"]


def test_subtree_issue_592(reg):
    # ports gtest_subtree.cpp: SubTree.SubtreeIssue592
    m = load('''<BehaviorTree ID="Outer_Tree"><Sequence>
        <Script code="variable := 'test'"/>
        <Script code="var := 'test'"/>
        <SubTree ID="Inner_Tree" _autoremap="false" variable="{var}" />
        <SubTree ID="Inner_Tree" _autoremap="true"/>
      </Sequence></BehaviorTree>
      <BehaviorTree ID="Inner_Tree"><Sequence><TestA _skipIf="variable != 'test'"/></Sequence></BehaviorTree>''',
             reg, "Outer_Tree")
    assert m.tick_while_running() is S and reg.counters[0] == 2


def test_subtree_issue_653_set_blackboard(reg):
    # ports gtest_subtree.cpp: SubTree.Issue653_SetBlackboard
    m = load('''<BehaviorTree ID="MainTree"><Sequence>
        <SubTree ID="Init" test="{test}" /><Assert condition="{test}" /></Sequence></BehaviorTree>
      <BehaviorTree ID="Init"><SetBlackboard output_key="test" value="true"/></BehaviorTree>''', reg, "MainTree")
    assert m.tick_while_running() is S


def test_subtree_models(reg):
    # ports gtest_subtree.cpp: SubTree.SubtreeModels (TreeNodesModel defaults of a SubTree's ports)
    m = load('''<TreeNodesModel><SubTree ID="MySub">
        <input_port name="in_value" default="42"/><input_port name="in_name"/>
        <output_port name="out_result" default="{output}"/><output_port name="out_state"/>
      </SubTree></TreeNodesModel>
      <BehaviorTree ID="MainTree"><Sequence>
        <Script code="my_name:= 'john' "/>
        <SubTree ID="MySub" in_name="{my_name}"  out_state="{my_state}"/>
        <ScriptCondition code=" output==69 &amp;&amp; my_state=='ACTIVE' " />
      </Sequence></BehaviorTree>
      <BehaviorTree ID="MySub"><Sequence>
        <ScriptCondition code="in_name=='john' &amp;&amp; in_value==42" />
        <Script code="out_result:=69; out_state:='ACTIVE'" />
      </Sequence></BehaviorTree>''', reg, "MainTree")
    assert m.tick_while_running() is S
    assert m.blackboard.get("output") == 69 and m.blackboard.get("my_state") == "ACTIVE"


def test_subtree_remapping_issue_696(reg):
    # ports gtest_subtree.cpp: SubTree.RemappingIssue696
    m = load('''<BehaviorTree ID="Subtree1"><Sequence>
        <PrintToConsole message="{msg1}"/><PrintToConsole message="{msg2}"/></Sequence></BehaviorTree>
      <BehaviorTree ID="Subtree2"><Sequence>
        <SubTree ID="Subtree1" msg1="foo1" _autoremap="true"/>
        <SubTree ID="Subtree1" msg1="foo2" _autoremap="true"/>
      </Sequence></BehaviorTree>
      <BehaviorTree ID="MainTree"><SubTree ID="Subtree2" msg2="bar"/></BehaviorTree>''', reg, "MainTree")
    m.tick_while_running()
    assert SaySomething.said == ["foo1", "bar", "foo2", "bar"]


def test_subtree_private_auto_remapping(reg):
    # ports gtest_subtree.cpp: SubTree.PrivateAutoRemapping (keys beginning with _ stay in the SubTree)
    m = load('''<BehaviorTree ID="Subtree"><Sequence>
        <SetBlackboard output_key="public_value"   value="hello"/>
        <SetBlackboard output_key="_private_value" value="world"/>
      </Sequence></BehaviorTree>
      <BehaviorTree ID="MainTree"><Sequence>
        <SubTree ID="Subtree" _autoremap="true"/>
        <PrintToConsole message="{public_value}"/>
        <PrintToConsole message="{_private_value}"/>
      </Sequence></BehaviorTree>''', reg, "MainTree")
    assert m.tick_while_running() is F and SaySomething.said == ["hello"]


def test_subtree_name_not_registered(reg):
    # ports gtest_subtree.cpp: SubTree.SubtreeNameNotRegistered (a tree ID equal to a node ID is refused)
    with pytest.raises(MissionError, match=r"<text>:1: BehaviorTree ID 'PrintToConsole' is the ID of a "
                                           r"registered node"):
        load('''<BehaviorTree ID="PrintToConsole"><Sequence><PrintToConsole message="world"/></Sequence>
          </BehaviorTree><BehaviorTree ID="MainTree"><Sequence><PrintToConsole message="hello"/>
          <SubTree ID="PrintToConsole"/></Sequence></BehaviorTree>''', reg, "MainTree")


def test_subtree_recursive_subtree(reg):
    # ports gtest_subtree.cpp: SubTree.RecursiveSubtree
    with pytest.raises(MissionError, match="SubTree 'MainTree' includes itself"):
        load('<BehaviorTree ID="MainTree"><Sequence name="root"><AlwaysSuccess/><SubTree ID="MainTree" />'
             '</Sequence></BehaviorTree>', reg)


def test_subtree_recursive_cycle(reg):
    # ports gtest_subtree.cpp: SubTree.RecursiveCycle
    with pytest.raises(MissionError, match=r"SubTree 'MainTree' includes itself \(MainTree -> TreeA -> TreeB\)"):
        load('''<BehaviorTree ID="MainTree"><Sequence><AlwaysSuccess/><SubTree ID="TreeA" /></Sequence></BehaviorTree>
          <BehaviorTree ID="TreeA"><Sequence><AlwaysSuccess/><SubTree ID="TreeB" /></Sequence></BehaviorTree>
          <BehaviorTree ID="TreeB"><Sequence><AlwaysSuccess/><SubTree ID="MainTree" /></Sequence></BehaviorTree>''',
             reg, "MainTree")


def test_subtree_substring_tree_ids_are_not_recursive(reg):
    # ports gtest_subtree.cpp: SubTree.SubstringTreeIDsAreNotRecursive
    m = load('<BehaviorTree ID="Tree"><SubTree ID="TreeABC" /></BehaviorTree>'
             '<BehaviorTree ID="TreeABC"><AlwaysSuccess/></BehaviorTree>', reg, "Tree")
    assert m.tick_once() is S


def test_subtree_duplicate_subtree_name(reg):
    # ports gtest_subtree.cpp: SubTree.DuplicateSubTreeName_Groot2Issue56 and DuplicateSubTreeName_ErrorMessage
    with pytest.raises(MissionError, match="two SubTrees named 'my_task' under the same parent"):
        load('''<BehaviorTree ID="MainTree"><Sequence><SubTree ID="Task" name="my_task"/>
          <SubTree ID="Task" name="my_task"/></Sequence></BehaviorTree>
          <BehaviorTree ID="Task"><AlwaysSuccess/></BehaviorTree>''', reg, "MainTree")


def test_subtree_unique_subtree_names_work(reg):
    # ports gtest_subtree.cpp: SubTree.UniqueSubTreeNames_WorksCorrectly and NoNameAttribute_AutoGeneratesUniquePaths
    m = load('''<BehaviorTree ID="MainTree"><ParallelAll><SubTree ID="Worker" name="worker_1"/>
      <SubTree ID="Worker" name="worker_2"/><SubTree ID="Worker"/></ParallelAll></BehaviorTree>
      <BehaviorTree ID="Worker"><AlwaysSuccess name="do_work"/></BehaviorTree>''', reg, "MainTree")
    assert m.tick_while_running() is S


def test_subtree_literal_numeric_ports_preserve_type(reg):
    # ports gtest_subtree.cpp: SubTree.LiteralNumericPortsPreserveType
    m = load('''<BehaviorTree ID="MainTree"><Sequence>
        <SubTree ID="DoMath" int_val="42" dbl_val="3.14" str_val="hello" remapped_val="{from_parent}" />
      </Sequence></BehaviorTree>
      <BehaviorTree ID="DoMath"><Sequence>
        <ScriptCondition code=" int_val + 1 == 43 " />
        <ScriptCondition code=" dbl_val > 3.0 " />
        <ScriptCondition code=" remapped_val + 1 == 101 " />
        <ScriptCondition code=" str_val == 'hello' " />
      </Sequence></BehaviorTree>''', reg, "MainTree")
    m.blackboard.set("from_parent", 100)
    assert m.tick_while_running() is S


def test_behavior_tree_without_id_is_named(reg):
    # ports xml_parsing.cpp: a <BehaviorTree> without ID is named (BT.CPP: "BehaviorTree_0"), and with a
    # single tree it is the one executed (many BT.CPP tests rely on it)
    m = load('<BehaviorTree><AlwaysSuccess/></BehaviorTree>', reg)
    assert m.main_tree == "BehaviorTree_0" and m.tick_once() is S


# ---------------------------------------------------------------------- gtest_blackboard.cpp
def test_blackboard_get_inputs_from_blackboard():
    # ports gtest_blackboard.cpp: BlackboardTest.GetInputsFromBlackboard (the default remapping "{=}")
    bb = Blackboard()
    node = BBTestNode("good_one", attributes={"in_port": "{=}", "out_port": "{=}"}, blackboard=bb)
    bb.set("in_port", 11)
    node.execute_tick()
    assert bb.get("out_port") == 22


def test_blackboard_basic_remapping():
    # ports gtest_blackboard.cpp: BlackboardTest.BasicRemapping
    bb = Blackboard()
    node = BBTestNode("good_one", attributes={"in_port": "{my_input_port}", "out_port": "{my_output_port}"},
                      blackboard=bb)
    bb.set("my_input_port", 11)
    node.execute_tick()
    assert bb.get("my_output_port") == 22


def test_blackboard_get_inputs_from_text():
    # ports gtest_blackboard.cpp: BlackboardTest.GetInputsFromText (an unmapped output is not written)
    bb = Blackboard()
    missing_out = BBTestNode("missing_output", attributes={"in_port": "11"}, blackboard=bb)
    assert missing_out.execute_tick() is F and not bb.has("out_port")
    node = BBTestNode("good_one", attributes={"in_port": "11", "out_port": "{=}"}, blackboard=bb)
    assert node.execute_tick() is S and bb.get("out_port") == 22


def test_blackboard_set_output_from_text(reg):
    # ports gtest_blackboard.cpp: BlackboardTest.SetOutputFromText
    m = load('''<BehaviorTree ID="MainTree"><Sequence>
        <BB_TestNode in_port="11" out_port="{my_port}"/><Script code="my_port=-43" />
      </Sequence></BehaviorTree>''', reg)
    assert m.tick_while_running() is S and m.blackboard.get("my_port") == -43


def test_blackboard_with_factory(reg):
    # ports gtest_blackboard.cpp: BlackboardTest.WithFactory
    m = load('''<BehaviorTree ID="MainTree"><Sequence>
        <BB_TestNode in_port="11" out_port="{my_input_port}"/>
        <BB_TestNode in_port="{my_input_port}" out_port="{my_input_port}" />
        <BB_TestNode in_port="{my_input_port}" out_port="{my_output_port}" />
      </Sequence></BehaviorTree>''', reg)
    assert m.tick_while_running() is S
    assert m.blackboard.get("my_input_port") == 44 and m.blackboard.get("my_output_port") == 88


def test_blackboard_typo_in_port_name(reg):
    # ports gtest_blackboard.cpp: BlackboardTest.TypoInPortName
    with pytest.raises(MissionError, match="'BB_TestNode' has no port 'inpuuuut_port'"):
        load('<BehaviorTree ID="MainTree"><BB_TestNode inpuuuut_port="{value}" /></BehaviorTree>', reg)


def test_parser_issue_605_whitespaces(reg):
    # ports gtest_blackboard.cpp: ParserTest.Issue605_whitespaces
    m = load('''<BehaviorTree ID="MySubtree"><Script code=" sub_value:=false " /></BehaviorTree>
      <BehaviorTree ID="MainTree"><Sequence>
        <Script code=" my_value:=true " /><SubTree ID="MySubtree" sub_value="{my_value}  "/>
      </Sequence></BehaviorTree>''', reg, "MainTree")
    assert m.tick_while_running() is S and m.blackboard.get("my_value") is False


def test_blackboard_issue_set_blackboard(reg):
    # ports gtest_blackboard.cpp: BlackboardTest.IssueSetBlackboard
    class ComparisonNode(BtNode):
        PORTS = {"first": in_port(int, None), "second": in_port(int, None), "operator": in_port(str, None)}

        def update(self):
            a, b, op = self.get_input("first"), self.get_input("second"), self.get_input("operator")
            return S if {"==": a == b, "!=": a != b, "<": a < b, ">": a > b}[op] else F
    reg.register("ComparisonNode", ComparisonNode)
    m = load('''<BehaviorTree ID="MySubtree"><ComparisonNode first="{value}" second="42" operator="==" />
      </BehaviorTree><BehaviorTree ID="MainTree"><Sequence>
        <SetBlackboard value="42" output_key="value" /><SubTree ID="MySubtree" value="{value}  "/>
      </Sequence></BehaviorTree>''', reg, "MainTree")
    assert m.tick_while_running() is S and int(m.blackboard.get("value")) == 42


def test_blackboard_set_blackboard_issue_725(reg):
    # ports gtest_blackboard.cpp: BlackboardTest.SetBlackboard_Issue725 (any value is copied as it is)
    m = load('<BehaviorTree ID="MainTree"><SetBlackboard value="{first_point}" output_key="other_point" />'
             '</BehaviorTree>', reg)
    m.blackboard.set("first_point", (2.0, 7.0))
    assert m.tick_once() is S and m.blackboard.get("other_point") == (2.0, 7.0)


def test_blackboard_null_output_remapping():
    # ports gtest_blackboard.cpp: BlackboardTest.NullOutputRemapping (an empty remapping cannot be written)
    bb = Blackboard()
    node = BBTestNode("good_one", attributes={"in_port": "{my_input_port}", "out_port": ""}, blackboard=bb)
    bb.set("my_input_port", 11)
    assert node.execute_tick() is F


def test_blackboard_root_blackboard(reg):
    # ports gtest_blackboard.cpp: BlackboardTest.RootBlackboard (the @ prefix)
    m = load('''<BehaviorTree ID="SubA"><Sequence><SubTree ID="SubB" /><Script code=" @var3:=3 " /></Sequence>
      </BehaviorTree>
      <BehaviorTree ID="SubB"><Sequence><SaySomething message="{@msg}" /><Script code=" @var4:=4 " /></Sequence>
      </BehaviorTree>
      <BehaviorTree ID="Sub_Issue823"><BB_TestNode in_port="2" out_port="{@var5}" /></BehaviorTree>
      <BehaviorTree ID="MainTree"><Sequence>
        <Script code=" msg:='hello' " /><SubTree ID="SubA" />
        <Script code="@var5:=0" /><SubTree ID="Sub_Issue823" />
        <Script code=" var1:=1 " /><Script code=" @var2:=2 " />
      </Sequence></BehaviorTree>''', reg, "MainTree")
    assert m.tick_while_running() is S and SaySomething.said == ["hello"]
    assert [m.blackboard.get(f"var{i}") for i in range(1, 6)] == [1, 2, 3, 4, 4]


def test_set_blackboard_output_key_at_root(reg):
    # ports set_blackboard_node.h with the @ prefix: output_key="@key" writes the root blackboard
    m = load('''<BehaviorTree ID="MainTree"><SubTree ID="Sub"/></BehaviorTree>
      <BehaviorTree ID="Sub"><SetBlackboard output_key="@flag" value="on"/></BehaviorTree>''', reg, "MainTree")
    assert m.tick_once() is S and m.blackboard.get("flag") == "on"


# ---------------------------------------------------------------------- gtest_ports.cpp
class NodeWithPorts(BtNode):
    PORTS = {"in_port_A": in_port(int, "42"), "in_port_B": in_port(int, None)}

    def update(self):
        return S if (self.get_input("in_port_A"), self.get_input("in_port_B")) == (42, 66) else F


def test_ports_default_input():
    # ports gtest_ports.cpp: PortTest.DefaultPorts
    registry = Registry(DEC_LIBRARY)
    registry.register("NodeWithPorts", NodeWithPorts)
    m = load('<BehaviorTree><NodeWithPorts in_port_B="66" /></BehaviorTree>', registry)
    assert m.tick_once() is S


def test_ports_missing_required_port_is_refused():
    # ports gtest_ports.cpp: PortTest.MissingPort (BT.CPP throws at the tick; refused at load here)
    registry = Registry(DEC_LIBRARY)
    registry.register("NodeWithPorts", NodeWithPorts)
    with pytest.raises(MissionError, match="required port 'in_port_B' of 'NodeWithPorts' is missing"):
        load('<BehaviorTree><NodeWithPorts/></BehaviorTree>', registry)


def test_ports_wrong_remap_literal_is_refused():
    # ports xml_parsing.cpp: a literal that does not convert to the port's type is refused at load
    registry = Registry(DEC_LIBRARY)
    registry.register("NodeWithPorts", NodeWithPorts)
    with pytest.raises(MissionError, match="bad value for port in_port_B: 'sixty' is not a number"):
        load('<BehaviorTree><NodeWithPorts in_port_B="sixty"/></BehaviorTree>', registry)


def test_ports_same_name_remapping():
    # ports tree_node.cpp: getRemappedKey, "{=}" is the entry named like the port
    registry = Registry(DEC_LIBRARY)
    registry.register("NodeWithPorts", NodeWithPorts)
    m = load('<BehaviorTree><NodeWithPorts in_port_B="{=}"/></BehaviorTree>', registry)
    m.blackboard.set("in_port_B", 66)
    assert m.tick_once() is S
    assert "=" not in m.blackboard.items()


def test_ports_enums_as_numbers():
    # ports basic_types.cpp: a registered scripting enum name converts to its number in a numeric port
    registry = Registry(DEC_LIBRARY)
    registry.register("NodeWithPorts", NodeWithPorts)
    registry.register_enum("SIXTY_SIX", 66)
    m = load('<BehaviorTree><NodeWithPorts in_port_B="SIXTY_SIX"/></BehaviorTree>', registry)
    assert m.tick_once() is S


def test_ports_output_without_mapping_is_not_written(reg):
    # ports tree_node.h: setOutput fails for a port neither in the XML nor defaulted (the issue's difference)
    m = load('<BehaviorTree><CopyPorts in="x"/></BehaviorTree>', reg)
    assert m.tick_once() is F and not m.blackboard.has("out")


class NodeWithDefaultStrings(BtNode):
    PORTS = {"input": in_port(str, None), "msgA": in_port(str, "hello"), "msgB": in_port(str, "{msg}"),
             "msgC": in_port(str, "{=}")}

    def update(self):
        got = [self.get_input(p) for p in ("input", "msgA", "msgB", "msgC")]
        return S if got == ["from XML", "hello", "ciao", "hola"] else F


def test_ports_default_input_strings():
    # ports gtest_ports.cpp: PortTest.DefaultInputStrings (defaults that are literals, {key} and {=})
    registry = Registry(DEC_LIBRARY)
    registry.register("NodeWithDefaultStrings", NodeWithDefaultStrings)
    m = load('<BehaviorTree><NodeWithDefaultStrings input="from XML"/></BehaviorTree>', registry)
    m.blackboard.set("msg", "ciao")
    m.blackboard.set("msgC", "hola")
    assert m.tick_once() is S


def test_ports_wrong_port():
    # ports gtest_ports.cpp: PortTest.WrongPort
    registry = Registry(DEC_LIBRARY)
    registry.register("NodeWithPorts", NodeWithPorts)
    with pytest.raises(MissionError, match="'NodeWithPorts' has no port 'da_port'"):
        load('<BehaviorTree ID="MainTree"><NodeWithPorts da_port="66" /></BehaviorTree>', registry)


def test_ports_descriptions():
    # ports gtest_ports.cpp: PortTest.Descriptions (_description is accepted everywhere)
    registry = Registry(DEC_LIBRARY)
    registry.register("NodeWithPorts", NodeWithPorts)
    m = load("""<BehaviorTree ID="MainTree" _description="this is my tree"><Sequence>
        <NodeWithPorts name="first"  in_port_B="66" _description="this is my action" />
        <SubTree ID="mySubTree" name="second" _description="this is a subtree"/>
      </Sequence></BehaviorTree>
      <BehaviorTree ID="mySubTree" _description="this is a subtree"><NodeWithPorts name="third" in_port_B="99" />
      </BehaviorTree>""", registry, "MainTree")
    assert m.tick_while_running() is F                  # in_port_B="99"


def test_ports_non_ports():
    # ports gtest_ports.cpp: PortsTest.NonPorts (other _attributes are accepted and are not ports)
    registry = Registry(DEC_LIBRARY)
    registry.register("NodeWithPorts", NodeWithPorts)
    m = load('<BehaviorTree ID="MainTree"><Action ID="NodeWithPorts" name="NodeWithPortsName" in_port_B="66" '
             '_not_da_port="whateva" _skipIf="true" /></BehaviorTree>', registry)
    assert m.root.node_id == "NodeWithPorts" and "_not_da_port" not in m.root.attributes
    assert set(m.root.conditions) == {"_skipIf"}


class NodeInPorts(BtNode):
    PORTS = {"int_port": in_port(int, None), "any_port": in_port(object, None)}

    def update(self):
        self.get_input("int_port")
        self.get_input("any_port")
        return S


class NodeOutPorts(BtNode):
    PORTS = {"int_port": out_port(int), "any_port": out_port(object)}


def test_ports_empty_port():
    # ports gtest_ports.cpp: PortTest.EmptyPort (an entry that was never written fails the reader)
    registry = Registry(DEC_LIBRARY)
    registry.register("NodeInPorts", NodeInPorts)
    registry.register("NodeOutPorts", NodeOutPorts)
    m = load('<BehaviorTree ID="MainTree"><Sequence><NodeInPorts int_port="{ip}" any_port="{ap}" />'
             '<NodeOutPorts int_port="{ip}" any_port="{ap}" /></Sequence></BehaviorTree>', registry)
    assert m.tick_while_running() is F


class ActionVectorStringIn(BtNode):
    PORTS = {"states": in_port(list, None)}
    got = None

    def update(self):
        ActionVectorStringIn.got = self.get_input("states")
        return S


def test_ports_subtree_string_input_string_vector():
    # ports gtest_ports.cpp: PortTest.SubtreeStringInput_StringVector
    registry = Registry(DEC_LIBRARY)
    registry.register("ActionVectorStringIn", ActionVectorStringIn)
    m = load('<BehaviorTree ID="Main"><ActionVectorStringIn states="hello;world;with spaces"/></BehaviorTree>',
             registry)
    assert m.tick_while_running() is S and ActionVectorStringIn.got == ["hello", "world", "with spaces"]
