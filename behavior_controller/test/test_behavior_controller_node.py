"""The behaviour controller node in-process against fake action servers: leaves send goals and the tree
goes on, a server that is not up fails its leaf with a TourEvent naming it, deactivate cancels the running
goal, activate starts again from the root, a broken mission fails configure."""

from rclpy.lifecycle import TransitionCallbackReturn
from rclpy.parameter import Parameter

from behavior_controller.behavior_controller_node import BehaviorControllerNode, tick_statistics
from dec_common.action_server import DecActionServer
from dec_common.testing import RosHarness, wait_for
from dec_interfaces.action import TTS, Gesture
from dec_interfaces.msg import TourEvent

MISSION = '''<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <TTS text="{phrase_greeting}"/>
      <Gesture gesture_type="nod" bow_nod_angle="15"/>
      <Fallback>
        <AnimateBehavior duration_seconds="1"/>
        <LogEvent event="no_animation" message="carried on without animation"/>
      </Fallback>
      <TTS text="A very long speech."/>
    </Sequence>
  </BehaviorTree>
</root>'''


def test_node_runs_a_mission_against_fake_servers(tmp_path):
    mission = tmp_path / "mission.xml"
    mission.write_text(MISSION)
    with RosHarness() as harness:
        probe = harness.make_node("fake_servers")
        goals, cancels = [], []

        def speak(ctx):
            goals.append(("tts", ctx.goal.text))
            duration = 30.0 if "long" in ctx.goal.text else 0.2
            if not ctx.wait(duration):
                cancels.append(ctx.goal.text)
                return False, "stopped", {"interrupted": True}
            return True, "spoken", {"interrupted": False}

        def gesture(ctx):
            goals.append(("gesture", ctx.goal.gesture_type, ctx.goal.bow_nod_angle))
            return True, "done", {"actual_duration_seconds": 0.1}

        tts_server = DecActionServer(probe, TTS, "/text_to_speech", speak, concurrent=True)
        gesture_server = DecActionServer(probe, Gesture, "/gesture_execution", gesture)
        events = []
        probe.create_subscription(TourEvent, "/behavior_controller/events", events.append, 100)
        node = harness.add_node(BehaviorControllerNode(context=harness.context, parameter_overrides=[
            Parameter("scenario_specification", value=str(mission)), Parameter("server_timeout", value=1.0),
            Parameter("output_dir", value=str(tmp_path / "run"))]))
        assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS
        assert node.trigger_activate() == TransitionCallbackReturn.SUCCESS
        assert wait_for(lambda: ("tts", "A very long speech.") in goals, 20.0), (goals, [e.message for e in events])
        assert goals[0][0] == "tts" and "welcome" in goals[0][1].lower()     # the culture KB's greeting
        assert ("gesture", "nod", 15) in goals
        assert wait_for(lambda: any(e.event == "no_animation" for e in events), 5.0)   # events arrive asynchronously
        problem = [e for e in events if e.event == "server_problem"]
        assert problem and "/animate_behavior" in problem[0].message and "not available" in problem[0].message
        assert wait_for(lambda: len([e for e in events if e.event == "status"
                                     and e.source == "Main/Sequence/Gesture"]) >= 2, 5.0)
        gesture_status = [e.message for e in events if e.event == "status" and e.source == "Main/Sequence/Gesture"]
        assert gesture_status[:2] == ["INVALID -> RUNNING", "RUNNING -> SUCCESS"], gesture_status

        node.trigger_deactivate()                       # halts the tree: the running speech is cancelled
        assert wait_for(lambda: cancels == ["A very long speech."], 10.0), cancels
        before = len(goals)
        assert node.trigger_activate() == TransitionCallbackReturn.SUCCESS     # from the root again
        assert wait_for(lambda: len(goals) > before and goals[before][0] == "tts"
                        and "welcome" in goals[before][1].lower(), 10.0), goals[before:]
        node.trigger_deactivate()
        node.trigger_cleanup()
        tts_server.destroy()
        gesture_server.destroy()
        assert (tmp_path / "run" / "tour_events.jsonl").read_text().count("robot_speech") >= 3

        broken = tmp_path / "broken.xml"
        broken.write_text(MISSION.replace("<Gesture ", "<Gestur "))
        bad = harness.add_node(BehaviorControllerNode(context=harness.context, parameter_overrides=[
            Parameter("scenario_specification", value=str(broken))]))
        assert bad.trigger_configure() == TransitionCallbackReturn.FAILURE


def test_tick_statistics_from_tick_times():
    times = [10.0 + 0.02 * i for i in range(101)]
    times[50] += 0.01                     # one tick 10 ms late: one 30 ms period, then a 10 ms one
    stats = tick_statistics(times, [0.001] * 101)
    assert stats["ticks"] == 101
    assert abs(stats["p50_ms"] - 20.0) < 1e-6
    assert abs(stats["max_ms"] - 30.0) < 1e-6
    assert 20.0 < stats["p99_ms"] <= 30.0
    assert abs(stats["duration_p99_ms"] - 1.0) < 1e-6
    assert stats["window_monotonic_s"] == [10.0, times[-1]]
    assert tick_statistics([1.0, 1.02], []) == {}
