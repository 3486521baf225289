"""Loading BT.CPP v4 missions: the shipped ones load (under 200 ms), SubTree remapping and _autoremap,
include, TreeNodesModel defaults; broken missions are refused with file, line and node path."""

import xml.etree.ElementTree as ET

import pytest
from py_trees.common import Status

from behavior_controller.bt_node import TreeContext
from behavior_controller.library import DEC_LIBRARY
from behavior_controller.mission_loader import MissionError, MissionLoader, Registry
from behavior_controller.tree_view import render_ascii, render_image, to_groot_xml
from dec_common.paths import config_dir

TOUR = config_dir() / "tour"


def loader():
    return MissionLoader(Registry(DEC_LIBRARY), TreeContext())


def write(tmp_path, body, name="m.xml", main="Main"):
    path = tmp_path / name
    path.write_text(f'<root BTCPP_format="4" main_tree_to_execute="{main}">\n{body}\n</root>\n')
    return path


@pytest.mark.parametrize("mission", sorted(p.name for p in TOUR.glob("*.xml") if p.name != "dec_tour_nodes.xml"))
def test_shipped_missions_load(mission):
    """(How fast they load is the benchmark's: bench_behavior_controller.py.)"""
    m = loader().load(TOUR / mission)
    ids = {getattr(n, "node_id", "") for n in m.nodes()}
    assert {"Parallel", "SubTree", "TTS", "Gesture"} <= ids
    text = render_ascii(m.root)
    assert "(SubTree DetectVisitor)" in text


def test_the_tour_mission_uses_the_dec_library_and_its_model():
    m = loader().load(TOUR / "dec_tour.xml")
    ids = {getattr(n, "node_id", "") for n in m.nodes()}
    assert {"Navigate", "GetVisitorResponse", "ConversationManager", "RetryUntilSuccessful", "Fallback",
            "IsVisitorPresent", "SetOvertAttentionMode", "KeepRunningUntilFailure", "Switch3"} <= ids
    assert len(m.files) == 2                                     # the include was read
    # the TreeNodesModel declares every library node the mission uses, with the library's defaults
    registry = Registry(DEC_LIBRARY)
    model = {el.get("ID"): {p.get("name"): p.get("default") for p in el}
             for el in ET.parse(TOUR / "dec_tour_nodes.xml").getroot().find("TreeNodesModel")}
    for node_id in sorted(ids & set(DEC_LIBRARY)):
        ports = registry.specs[node_id].ports
        assert model.get(node_id) == {name: None if port.default is None else str(port.default)
                                      for name, port in ports.items()}, node_id


def test_subtree_remapping_autoremap_and_literals(tmp_path):
    path = write(tmp_path, '''
  <BehaviorTree ID="Main">
    <Sequence>
      <SetBlackboard value="hello" output_key="greeting"/>
      <SubTree ID="Inner" said="{greeting}" literal="42" result="{out}"/>
      <SubTree ID="Shared" _autoremap="true"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Inner">
    <Sequence>
      <CheckBlackboard key="said" expected="hello"/>
      <CheckBlackboard key="literal" expected="42"/>
      <SetBlackboard value="{said}" output_key="result"/>
      <SetBlackboard value="private" output_key="local_only"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Shared">
    <SetBlackboard value="{greeting}" output_key="copied"/>
  </BehaviorTree>''')
    m = loader().load(path)
    m.root.tick_once()
    assert m.root.status == Status.SUCCESS
    bb = m.blackboard
    assert bb.get("out") == "hello" and bb.get("copied") == "hello" and not bb.has("local_only")


def test_tree_nodes_model_defaults_and_groot_export(tmp_path):
    path = write(tmp_path, '''
  <TreeNodesModel>
    <Action ID="Gesture"><input_port name="gesture_duration" type="int" default="1500"/></Action>
  </TreeNodesModel>
  <BehaviorTree ID="Main"><Gesture gesture_type="nod"/></BehaviorTree>''')
    registry = Registry(DEC_LIBRARY)
    m = MissionLoader(registry, TreeContext()).load(path)
    assert m.root.get_input("gesture_duration") == 1500
    xml = to_groot_xml(m, registry)
    assert 'main_tree_to_execute="Main"' in xml and '<Action ID="Gesture">' in xml
    assert '<input_port name="gesture_type" type="std::string"' in xml
    again = tmp_path / "again.xml"
    again.write_text(xml)
    assert MissionLoader(registry, TreeContext()).load(again).main_tree == "Main"
    image = render_image(m.root, tmp_path / "tree.png")
    assert image.stat().st_size > 1000


@pytest.mark.parametrize("body, message", [
    ('<BehaviorTree ID="Main"><Sequence>\n<Dance/></Sequence></BehaviorTree>',
     r"m.xml:3: unknown node ID 'Dance' at Main/Sequence/Dance"),
    ('<BehaviorTree ID="Main"><Sequence>\n\n<Gesture gesture_name="wave"/></Sequence></BehaviorTree>',
     r"m.xml:4: Main/Sequence/Gesture: required port 'gesture_type' of 'Gesture' is missing"),
    ('<BehaviorTree ID="Main">\n<Parallel success_count="two"><AlwaysSuccess/></Parallel></BehaviorTree>',
     r"m.xml:3: Main/Parallel: bad value for port success_count: 'two' is not a number"),
    ('<BehaviorTree ID="Main">\n<SubTree ID="Missing"/></BehaviorTree>',
     r"m.xml:3: Main/Missing: SubTree 'Missing' is not defined"),
    ('<BehaviorTree ID="Main">\n<TTS text="hi" volume="3"/></BehaviorTree>',
     r"m.xml:3: Main/TTS: 'TTS' has no port 'volume'"),
    ('<BehaviorTree ID="Main">\n<Inverter><AlwaysSuccess/><AlwaysFailure/></Inverter></BehaviorTree>',
     r"'Inverter' needs exactly 1 children, has 2"),
    ('<BehaviorTree ID="Main">\n<Sequence><AlwaysSuccess></Sequence></BehaviorTree>',
     r"m.xml:3: not well-formed XML"),
    ('<BehaviorTree ID="Other"><AlwaysSuccess/></BehaviorTree>',
     r"main_tree_to_execute 'Main' is not defined \(trees: Other\)"),
    ('<BehaviorTree ID="Main">\n<SubTree ID="Main"/></BehaviorTree>', r"SubTree 'Main' includes itself"),
    ('<include path="nowhere.xml"/><BehaviorTree ID="Main"><AlwaysSuccess/></BehaviorTree>',
     r"included file .*nowhere.xml does not exist"),
    ('<BehaviorTree ID="Main">\n<Navigate goal_x="1" goal_y="2" distance_remaining="3"/></BehaviorTree>',
     r"output port 'distance_remaining' must be a \{key\}"),
])
def test_broken_missions_are_refused_with_file_line_and_path(tmp_path, body, message):
    path = write(tmp_path, body)
    with pytest.raises(MissionError, match=message):
        loader().load(path)


def test_wrong_format_version(tmp_path):
    path = tmp_path / "v3.xml"
    path.write_text('<root BTCPP_format="3"><BehaviorTree ID="Main"><AlwaysSuccess/></BehaviorTree></root>')
    with pytest.raises(MissionError, match='BTCPP_format="3" is not supported'):
        loader().load(path)
