"""The scripting language: BehaviorTree.CPP 4.x's script_parser_test.cpp translated (each test names the
BT.CPP test it ports), plus the module's own checks (precedence, errors, parse once)."""
import enum

import pytest
from py_trees.common import Status

from behavior_controller.blackboard import Blackboard
from behavior_controller.bt_node import BtNode, in_port, out_port
from behavior_controller.bt_testing import SaySomething, load_text, register_test_tick
from behavior_controller.library import DEC_LIBRARY
from behavior_controller.mission_loader import Registry
from behavior_controller.scripting import ScriptError, evaluate, parse, parse_literal

S, F = Status.SUCCESS, Status.FAILURE


def run(text, bb, enums=None):
    return evaluate(text, bb, enums)


def test_parser_any_types():
    # ports script_parser_test.cpp: ParserTest.AnyTypes
    cases = {"628": 628, "-628": -628, "0x100": 256, "0X100": 256, "3.14": 3.14, "-3.14": -3.14,
             "3.14e2": 314, "3.14e-2": 0.0314, "3e2": 300, "3e-2": 0.03, "'hello world '": "hello world ",
             "true": 1, "false": 0}
    for text, expected in cases.items():
        assert parse_literal(text) == pytest.approx(expected) if not isinstance(expected, str) else \
            parse_literal(text) == expected


def test_parser_any_types_failing():
    # ports script_parser_test.cpp: ParserTest.AnyTypes_Failing
    for text in ("0X100g", "0X100.", "3foo", "65.", "65.43foo", "foo"):
        with pytest.raises(ScriptError):
            parse_literal(text)


def test_parser_equations():
    # ports script_parser_test.cpp: ParserTest.Equations
    bb = Blackboard()
    assert run("x:= 3; y:=5; x+y", bb) == 8
    assert len(bb.items()) == 2 and bb.get("x") == 3 and bb.get("y") == 5
    for text, x in (("x+=1", 4), ("x += 1", 5), ("x-=1", 4), ("x -= 1", 3), ("x*=2", 6)):
        assert run(text, bb) == x and bb.get("x") == x
    assert run("-x", bb) == -6
    assert run("x/=2", bb) == 3 and bb.get("x") == 3
    assert run("y", bb) == 5 and run("y/2", bb) == 2.5 and run("y*2", bb) == 10 and run("y-x", bb) == 2
    assert run("y & x", bb) == (5 & 3) and run("y | x", bb) == (5 | 3) and run("y ^ x", bb) == (5 ^ 3)
    with pytest.raises(ScriptError):
        run("y ^ 5.1", bb)
    assert run("A:='hello'; B:=' '; C:='world'; A+B+C", bb) == "hello world"
    assert len(bb.items()) == 5 and (bb.get("A"), bb.get("B"), bb.get("C")) == ("hello", " ", "world")
    assert run("A= '   right'; B= ' center '; C= 'left    '  ", bb)
    assert (bb.get("A"), bb.get("B"), bb.get("C")) == ("   right", " center ", "left    ")
    for text in ("x=A", "x='msg'", "A=1.0"):               # an entry keeps its type
        with pytest.raises(ScriptError):
            run(text, bb)
    for text in (" 'hello' = 'world' ", " 'hello' = 2.0 ", " 3.0 = 2.0 "):
        with pytest.raises(ScriptError):
            run(text, bb)
    size = len(bb.items())
    with pytest.raises(ScriptError):
        run("new_var=69", bb)
    assert len(bb.items()) == size
    assert run("x < y", bb) and run("y > x", bb) and run("y != x", bb) and not run("y == x", bb)
    assert run(" 'hello' == 'hello'", bb) and run(" 'hello' != 'world'", bb)
    assert run(" 'hello' < 'world'", bb) and not run(" 'hello' > 'world'", bb)
    assert not run("x > y", bb) and not run("y < x", bb)
    assert run("y == x ? 'T' : 'F'", bb) == "F" and run("y != x ? 'T' : 'F'", bb) == "T"
    assert run("y == 5", bb) and run("x == 3", bb)
    assert run(" true ", bb) == 1 and run(" 'true' ", bb) == "true"
    run("v1:= true; v2:= false", bb)
    assert bb.get("v1") == 1 and bb.get("v2") == 0
    assert run(" v2 = true ", bb) == 1 and run(" v2 = !false ", bb) == 1 and run(" v2 = !v2 ", bb) == 0
    assert run("v1 && v2", bb) == 0 and run("v1 || v2", bb) == 1
    assert run("(y == x) && (x == 3)", bb) == 0 and run("(y == x) || (x == 3)", bb) == 1
    assert run(" y == x  &&  x == 3 ", bb) == 0 and run(" y == x  ||  x == 3 ", bb) == 1


def test_parser_not_initialized_comparison():
    # ports script_parser_test.cpp: ParserTest.NotInitializedComparison
    bb = Blackboard()
    bb.declare("x")
    for text in ("x < 0", "x == 0", "x > 0", "x + 1", "x += 1"):
        with pytest.raises(ScriptError):
            run(text, bb)


def test_parser_enums():
    # ports script_parser_test.cpp: ParserTest.Enums
    class Color(enum.IntEnum):
        RED = 1
        BLUE = 3
        GREEN = 5
    registry = Registry(DEC_LIBRARY)
    registry.register_enum("THE_ANSWER", 42)
    registry.register_enums(Color)
    m = load_text('<root BTCPP_format="4"><BehaviorTree ID="MainTree">'
                  '<Script code = "A:=THE_ANSWER; color1:=RED; color2:=BLUE; color3:=GREEN" />'
                  '</BehaviorTree></root>', registry)
    assert m.tick_while_running() is S
    assert [m.blackboard.get(k) for k in ("A", "color1", "color2", "color3")] == [42, 1, 3, 5]


class CheckLevel(BtNode):
    CATEGORY = "condition"
    PORTS = {"percentage": in_port(float, None), "deviceType": in_port(int, None), "isLowBattery": out_port(bool)}

    def update(self):
        if self.get_input("deviceType") == 1:                 # BATT
            self.set_output("isLowBattery", self.get_input("percentage") < 25)
        return S


def test_parser_enums_issue_523():
    # ports script_parser_test.cpp: ParserTest.Enums_Issue_523
    registry = Registry(DEC_LIBRARY)
    registry.register("CheckLevel", CheckLevel)
    registry.register("SaySomething", SaySomething)
    registry.register_enum("BATT", 1)
    registry.register_enum("CONTROLLER", 2)
    SaySomething.said = []
    m = load_text('''<root BTCPP_format="4"><BehaviorTree ID="PowerManagerT"><ReactiveSequence>
        <Script code=" deviceA:=BATT; deviceB:=CONTROLLER; battery_level:=30 "/>
        <CheckLevel deviceType="{deviceA}" percentage="{battery_level}" isLowBattery="{isLowBattery}"/>
        <SaySomething message="FIRST low batteries!" _skipIf="!isLowBattery" />
        <Script code=" battery_level:=20 "/>
        <CheckLevel deviceType="{deviceA}" percentage="{battery_level}" isLowBattery="{isLowBattery}"/>
        <SaySomething message="SECOND low batteries!" _skipIf="!isLowBattery" />
      </ReactiveSequence></BehaviorTree></root>''', registry)
    assert m.tick_while_running() is S
    assert m.blackboard.get("deviceA") == 1 and m.blackboard.get("deviceB") == 2
    assert m.blackboard.get("isLowBattery") is True and SaySomething.said == ["SECOND low batteries!"]


class SampleNode595(BtNode):
    PORTS = {"find_enemy": out_port(int)}

    def update(self):
        self.set_output("find_enemy", 0)
        return S


def test_parser_issue_595():
    # ports script_parser_test.cpp: ParserTest.Issue595
    registry = Registry(DEC_LIBRARY)
    counters = register_test_tick(registry, "Test", 1)
    registry.register("SampleNode595", SampleNode595)
    m = load_text('''<root BTCPP_format="4"><BehaviorTree ID="PowerManagerT"><Sequence>
        <SampleNode595 find_enemy="{find_enemy}" /><TestA _skipIf="find_enemy==0"/>
      </Sequence></BehaviorTree></root>''', registry)
    assert m.tick_while_running() is S and counters[0] == 0


def test_parser_new_line():
    # ports script_parser_test.cpp: ParserTest.NewLine
    m = load_text('<root BTCPP_format="4"><BehaviorTree ID="Main"><Script code="A:=5;&#10;B:=6"/>'
                  '</BehaviorTree></root>')
    assert m.tick_while_running() is S and (m.blackboard.get("A"), m.blackboard.get("B")) == (5, 6)


def test_parser_operator_associativity_issue_1029():
    # ports script_parser_test.cpp: ParserTest.OperatorAssociativity_Issue1029
    bb = Blackboard()
    for text, expected in (("5 - 2 + 1", 4), ("10 - 3 - 2", 5), ("2 + 3 - 1", 4), ("12 / 3 / 2", 2),
                           ("12 / 3 * 2", 8), ("2 + 3 * 4 - 1", 13)):
        assert run(text, bb) == expected
    assert run("A:='hello'; B:=' world'; A .. B", bb) == "hello world"
    assert run("A .. ' ' .. B", bb) == "hello  world"


def test_parser_validate_script_large_error_issue_923():
    # ports script_parser_test.cpp: ParserTest.ValidateScriptLargeError_Issue923 (a clean error, no crash)
    script = ("+6e66>6666.6+66\r6>6;6e62=6+6e66>66666'; en';o';o'; en'; \x7fn\x7fr;6.6+66.H>6+6\x806\x1e;@e66") * 10
    with pytest.raises(ScriptError):
        parse(script)


def test_parser_compare_with_negative_number_issue_832():
    # ports script_parser_test.cpp: ParserTest.CompareWithNegativeNumber_Issue832
    bb = Blackboard()
    for text, expected in (("A:=0; A!=-1", 1), ("A:=-1; A!=-1", 0), ("A:=0; A==-1", 0), ("A:=0; A>-1", 1),
                           ("A:=0; A<-1", 0)):
        assert run(text, bb) == expected
    m = load_text('<root BTCPP_format="4"><BehaviorTree><Sequence><Script code=" A:=0 " />'
                  '<AlwaysSuccess _failureIf="A!=-1"/></Sequence></BehaviorTree></root>')
    assert m.tick_while_running() is F


def test_parser_tokenizer_edge_cases():
    # ports script_parser_test.cpp: ParserTest.TokenizerEdgeCases
    for text in ("'hello", "0x", "0xG", "3e", "3e+", "", "   ", "\t\n\r"):
        with pytest.raises(ScriptError):
            parse(text)
    assert run("A:='65'; B:='66'; A..B", Blackboard()) == "6566"


def test_parser_chained_comparisons():
    # ports script_parser_test.cpp: ParserTest.ChainedComparisons
    bb = Blackboard()
    for text, expected in (("1 < 2 < 3", 1), ("3 > 2 > 1", 1), ("1 < 2 > 3", 0), ("5 == 5 == 5", 1),
                           ("5 == 5 != 3", 1), ("1 <= 2 <= 3", 1), ("3 >= 2 >= 1", 1)):
        assert run(text, bb) == expected


def test_parser_operator_precedence():
    # ports script_parser_test.cpp: ParserTest.OperatorPrecedence
    bb = Blackboard()
    for text, expected in (("6 | 3 & 5", 7), ("true && (6 | 0)", 1), ("false || true && true", 1),
                           ("false && true || true", 1), ("(2 + 3) * 4", 20), ("2 * (3 + 4)", 14)):
        assert run(text, bb) == expected


def test_parser_unary_operators():
    # ports script_parser_test.cpp: ParserTest.UnaryOperators
    bb = Blackboard()
    for text, expected in (("!true", 0), ("!false", 1), ("!!true", 1), ("~0", -1), ("-(3 + 2)", -5),
                           ("10 + -3", 7)):
        assert run(text, bb) == expected


def test_parser_ternary_expressions():
    # ports script_parser_test.cpp: ParserTest.TernaryExpressions
    bb = Blackboard()
    for text, expected in (("true ? 1 : 2", 1), ("false ? 1 : 2", 2), ("true ? 2 + 3 : 10", 5),
                           ("false ? 10 : 2 + 3", 5), ("3 > 2 ? 'yes' : 'no'", "yes"),
                           ("3 < 2 ? 'yes' : 'no'", "no")):
        assert run(text, bb) == expected


def test_parser_multiple_statements():
    # ports script_parser_test.cpp: ParserTest.MultipleStatements
    bb = Blackboard()
    run("a:=1;;; b:=2;;", bb)
    assert (bb.get("a"), bb.get("b")) == (1, 2)
    assert run("a:=10; b:=20; a+b", bb) == 30


def test_parser_chained_comparison_and_ternary_precedence():
    # ports operators.hpp: comparisons are an op_list (a < b < c), ?: binds loosest
    bb = Blackboard()
    assert run("1 < 2 < 3", bb) and not run("3 > 2 > 2", bb)
    assert run("x := 1 < 2 ? 10 : 20", bb) == 10 and bb.get("x") == 10


# ---------------------------------------------------------------------- the module's own checks
def test_syntax_errors_name_the_column():
    with pytest.raises(ScriptError, match=r"column 10 \(found the end\)"):
        parse("a := (1 +")
    with pytest.raises(ScriptError, match="unexpected"):
        parse("a := #")
    with pytest.raises(ScriptError, match="empty script"):
        parse("  ;  ")


def test_strings_compared_with_numbers_are_read_as_numbers():
    bb = Blackboard()
    bb.set("s", "42")
    bb.set("flag", "true")
    assert run("s == 42", bb) and run("flag == true", bb) and not run("s != 42", bb)
    for text in ("'abc' < 3", "s + 1"):             # not a number; no arithmetic on strings
        with pytest.raises(ScriptError):
            run(text, bb)


def test_scripts_are_parsed_once_at_load():
    m = load_text('<root BTCPP_format="4"><BehaviorTree><Sequence><Script code="n := 1"/>'
                  '<Repeat num_cycles="5"><Script code="n += 1"/></Repeat></Sequence></BehaviorTree></root>')
    script_node = [n for n in m.nodes() if getattr(n, "node_id", "") == "Script"][1]
    compiled = script_node._script
    assert m.tick_once() is S and m.blackboard.get("n") == 6
    assert script_node._script is compiled


def test_root_blackboard_prefix_in_scripts():
    root = Blackboard()
    scope = Blackboard(root, {}, False)
    run("@total := 1; local := 2", scope)
    assert root.get("total") == 1 and not root.has("local") and scope.get("@total") == 1
