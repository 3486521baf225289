"""The DEC leaves against a fake host: goals and requests built from ports, success, failure, a server
that is not up (the leaf fails with an event naming it), cancel on halt, perception conditions, the
exhibit list leaves and blackboard leaves."""
import math
from types import SimpleNamespace

import pytest
from py_trees.common import Status

from behavior_controller.bt_node import TreeContext
from behavior_controller.knowledge import KnowledgeManager
from behavior_controller.library import DEC_LIBRARY, is_affirmative
from behavior_controller.mission_loader import MissionLoader, Registry
from dec_common.paths import config_dir
from dec_interfaces.action import NavigateToPose

S, F, R = Status.SUCCESS, Status.FAILURE, Status.RUNNING
TOUR = config_dir() / "tour"


class FakeCall:
    def __init__(self, request, states, result=None, error=""):
        self.request, self.states, self.result, self.response = request, list(states), result, result
        self.error, self.feedback, self.cancelled = error, None, False

    def poll(self):
        state = self.states.pop(0) if len(self.states) > 1 else self.states[0]
        return SimpleNamespace(value=state)

    def cancel(self):
        self.cancelled = True


class FakeHost:
    uses_speech_with_feedback = False

    def __init__(self):
        self.calls, self.events, self.script, self.topics = [], [], {}, {}

    def send_goal(self, role, goal):
        states, result, error = self.script.get(role, (["pending", "succeeded"], SimpleNamespace(success=True,
                                                                                             message="ok"), ""))
        call = FakeCall(goal, states, result, error)
        self.calls.append((role, call))
        return call

    call_service = send_goal

    def latest(self, role):
        return self.topics.get(role, (None, -1.0))

    def navigate_goal(self):
        return NavigateToPose.Goal()

    def event(self, level, source, event, message, **values):
        self.events.append((level, event, message))


class Clock:
    t = 100.0

    def __call__(self):
        return self.t


def build(tmp_path, xml, host=None, clock=None):
    path = tmp_path / "m.xml"
    path.write_text(f'<root BTCPP_format="4"><BehaviorTree ID="Main">{xml}</BehaviorTree></root>')
    host = host or FakeHost()
    k = KnowledgeManager.load(TOUR / "dec_environment.yaml", TOUR / "dec_culture.yaml")
    ctx = TreeContext(host=host, knowledge=k, clock=clock or Clock())
    return MissionLoader(Registry(DEC_LIBRARY), ctx).load(path), host


def run(mission, ticks=5):
    for _ in range(ticks):
        mission.root.tick_once()
        if mission.root.status != R:
            break
    return mission.root.status


def test_every_dec_id_is_registered():
    for node_id in ("AnimateBehavior", "StopAnimateBehavior", "SetOvertAttention", "SetSpeechListening", "Gesture",
                    "TTS", "SpeechWithFeedback", "Navigate", "SpeechRecognition", "GetVisitorResponse",
                    "ListenForSpeech", "ConversationManager", "IsVisitorResponseYes", "CheckFaceDetected",
                    "IsVisitorDiscovered", "IsMutualGazeDiscovered", "SelectExhibit", "RetrieveListOfExhibits",
                    "PopExhibitFromList", "IsListWithExhibit", "LogEvent", "SetBlackboardValue", "CheckBlackboard",
                    "SetOvertAttentionMode"):
        assert node_id in DEC_LIBRARY


def test_action_leaves_build_goals_from_ports_and_poll(tmp_path):
    m, host = build(tmp_path, '<Sequence><Gesture gesture_type="Point" location_x="1.5" location_y="2" '
                              'location_z="{z}"/><TTS text="Hello" language="sw"/>'
                              '<Navigate goal_x="3" goal_y="4" goal_theta="1.5708"/></Sequence>')
    m.blackboard.set("z", 1.2)
    assert run(m, 10) == S
    (role1, gesture), (role2, tts), (role3, nav) = host.calls
    assert role1 == "gesture" and gesture.request.gesture_type == "point" and gesture.request.location_z == 1.2
    assert gesture.request.gesture_duration == 3000
    assert role2 == "tts" and tts.request.text == "Hello" and tts.request.language == "sw"
    assert nav.request.pose.pose.position.x == 3.0 and nav.request.pose.header.frame_id == "map"
    assert nav.request.pose.pose.orientation.z == pytest.approx(math.sin(1.5708 / 2))
    assert ("info", "robot_speech", "Hello") in host.events


def test_navigate_reports_its_goal_and_the_pose_reached(tmp_path):
    m, host = build(tmp_path, '<Navigate goal_x="3" goal_y="7.6" goal_theta="1.5708"/>')
    result = NavigateToPose.Result(error_code=0)
    host.script["navigate"] = (["pending", "succeeded"], result, "")
    feedback = NavigateToPose.Feedback(distance_remaining=0.05, number_of_recoveries=1)
    feedback.current_pose.pose.position.x, feedback.current_pose.pose.position.y = 2.96, 7.58
    feedback.current_pose.pose.orientation.z = math.sin(1.55 / 2)
    feedback.current_pose.pose.orientation.w = math.cos(1.55 / 2)
    m.root.tick_once()
    host.calls[0][1].feedback = feedback          # the last feedback came with the result
    assert run(m) == S
    assert ("info", "navigation_goal", "to (3.00, 7.60, 1.571 rad)") in host.events
    assert ("info", "navigation_succeeded", "at (2.960, 7.580)") in host.events
    m, host = build(tmp_path, '<Navigate goal_x="3" goal_y="7.6"/>')
    host.script["navigate"] = (["pending", "failed"], NavigateToPose.Result(error_code=9003, error_msg="timed out"),
                               "")
    assert run(m) == F and ("warn", "navigation_failed", "timed out") in host.events
    assert not [e for e in host.events if e[1] == "navigation_succeeded"]


def test_failure_missing_server_and_cancel_on_halt(tmp_path):
    m, host = build(tmp_path, '<TTS text="Hi"/>')
    host.script["tts"] = (["pending", "failed"], SimpleNamespace(success=False, message="engine broke"), "")
    assert run(m) == F and ("warn", "goal_failed", "engine broke") in host.events
    m, host = build(tmp_path, '<Gesture gesture_type="nod"/>')
    host.script["gesture"] = (["waiting", "unavailable"], None,
                              "action server /gesture_execution not available within 5.0 s")
    assert run(m) == F
    assert ("warn", "server_problem", "action server /gesture_execution not available within 5.0 s") in host.events
    m, host = build(tmp_path, '<AnimateBehavior/>')
    host.script["animate"] = (["pending"], None, "")
    assert run(m, 3) == R
    m.root.halt()
    assert host.calls[0][1].cancelled and m.root.status == Status.INVALID


def _first_tour(main_tree, host):
    k = KnowledgeManager.load(TOUR / "dec_environment.yaml", TOUR / "dec_culture.yaml")
    mission = MissionLoader(Registry(DEC_LIBRARY), TreeContext(host=host, knowledge=k, clock=Clock())).load(
        TOUR / "first_tour.xml", main_tree=main_tree)
    mission.blackboard.set("tour_intent", "AFFIRMATIVE")
    mission.blackboard.set("tour_outcome", "completed")
    for key, value in k.blackboard_entries().items():
        mission.blackboard.set(key, value)
    # a visitor who stays in view and says nothing after the descriptions
    host.topics.setdefault("faces", (SimpleNamespace(faces=[SimpleNamespace(mutual_gaze=True)]), Clock.t))
    host.script.setdefault("speech_recognition", (["pending", "succeeded"], SimpleNamespace(transcription=""), ""))
    return mission, k


def _requests(host):
    """What the mission asked, in order: (role, the request's telling field)."""
    out = []
    for role, call in host.calls:
        r = call.request
        if role == "navigate":
            p = r.pose.pose
            out.append((role, (p.position.x, p.position.y, round(2 * math.atan2(p.orientation.z, p.orientation.w), 4))))
        elif role == "attention_enabled":
            out.append((role, r.data))
        elif role == "attention_mode":
            out.append((role, r.mode))
    return out


def test_first_tour_drives_to_each_exhibit_with_attention_off(tmp_path):
    host = FakeHost()
    mission, k = _first_tour("PresentExhibits", host)
    assert run(mission, 400) == S
    asked = _requests(host)
    navigated = [(i, value) for i, (role, value) in enumerate(asked) if role == "navigate"]
    # after each exhibit but the last the robot turns round on the spot (to see the visitor who followed)
    turns = [(i, g) for n, (i, g) in enumerate(navigated) if n and g[:2] == navigated[n - 1][1][:2]]
    goals = [g for i, g in navigated if (i, g) not in turns]
    # each exhibit's pose, theta from the knowledge base's degrees in radians
    assert goals == [(loc.x, loc.y, round(loc.theta, 4)) for loc in k.exhibits()]
    assert goals[0] == (3.0, 7.6, round(math.pi / 2, 4)) and goals[-1] == (9.9, 3.9, round(3 * math.pi / 2, 4))
    assert [g for _, g in turns] == [(loc.x, loc.y, round(loc.theta + 3.14159, 4)) for loc in k.exhibits()[:-1]]
    drives = {i for i, g in navigated if (i, g) not in turns}
    for i in sorted(drives):                 # attention off before every drive, back on after it
        assert asked[i - 1] == ("attention_enabled", False) and asked[i + 1] == ("attention_mode", "social")
        assert asked[i + 2] == ("attention_mode", "location")
    reached = [m for _, e, m in host.events if e == "exhibit_reached"]
    assert reached == [loc.description for loc in k.exhibits()]
    assert [m for _, e, m in host.events if e == "exhibit_presented"] == reached


def test_first_tour_skips_an_exhibit_it_cannot_reach_and_returns_to_the_start(tmp_path):
    host = FakeHost()
    failed = (["pending", "failed"], NavigateToPose.Result(error_code=9000, error_msg="no path"), "")
    host.script["navigate"] = failed
    mission, k = _first_tour("PresentExhibits", host)
    assert run(mission, 400) == S
    goals = [value for role, value in _requests(host) if role == "navigate"]
    assert len(goals) == 2 * len(k.exhibits())                     # two tries each
    assert [m for _, e, m in host.events if e == "exhibit_skipped"] == \
        [loc.description for loc in k.exhibits()]
    assert not [e for e in host.events if e[1] == "exhibit_presented"]
    assert _requests(host)[-1] == ("attention_mode", "social")     # attention back after the last try
    host = FakeHost()
    mission, k = _first_tour("EndTour", host)
    host.script["speech_recognition"] = (["pending", "succeeded"], SimpleNamespace(transcription="No thanks"), "")
    host.script["conversation"] = (["pending", "succeeded"], SimpleNamespace(response="Goodbye", intent="NEGATIVE"),
                                   "")
    assert run(mission, 200) == S
    goals = [value for role, value in _requests(host) if role == "navigate"]
    start = k.start()
    assert goals == [(start.x, start.y, round(start.theta, 4))]
    assert ("info", "returned_to_start", "back at the start") in host.events


def test_services_and_conditions(tmp_path):
    m, host = build(tmp_path, '<Sequence><SetOvertAttention enabled="false"/><SetOvertAttentionMode mode="seeking"/>'
                              '<StopAnimateBehavior/></Sequence>')
    assert run(m, 10) == S
    assert host.calls[0][1].request.data is False and host.calls[1][1].request.mode == "seeking"
    clock = Clock()
    m, host = build(tmp_path, '<IsMutualGazeDiscovered timeout="2" min_duration="0.5"/>', clock=clock)
    face = SimpleNamespace(faces=[SimpleNamespace(mutual_gaze=True)])
    assert run(m, 1) == R
    host.topics["faces"] = (face, clock.t)
    assert run(m, 1) == R                      # gaze starts
    clock.t += 0.6
    host.topics["faces"] = (face, clock.t)
    assert run(m, 1) == S
    m, host = build(tmp_path, '<IsVisitorDiscovered timeout="1"/>', clock=clock)
    assert run(m, 1) == R
    clock.t += 1.5
    assert run(m, 1) == F                      # nobody came


def test_exhibit_list_leaves_walk_the_tour(tmp_path):
    m, host = build(tmp_path, '''<Sequence>
      <RetrieveListOfExhibits exhibit_list="{queue}"/>
      <SelectExhibit exhibit_list="{queue}" language="sw"/>
      <PopExhibitFromList exhibit_list="{queue}" remaining_count="{left}"/></Sequence>''')
    assert run(m) == S
    bb = m.blackboard
    assert bb.get("queue") == [3, 4, 5, 6] and bb.get("left") == 4
    assert bb.get("exhibit_name") == "Smart farming kiosk" and bb.get("exhibit_speech").startswith("Hapa")
    assert bb.get("exhibit_goal_theta") == pytest.approx(math.pi / 2)
    assert bb.get("exhibit_location_z") == 1.35


def test_visitor_response_classification_and_blackboard_leaves(tmp_path):
    assert is_affirmative("Yes please, I would love a tour") and is_affirmative("sure")
    assert not is_affirmative("No thank you") and not is_affirmative("not now") and not is_affirmative("")
    m, _ = build(tmp_path, '<Sequence><SetBlackboardValue key="answer" value="yes"/>'
                           '<CheckBlackboard key="answer" expected="YES"/>'
                           '<IsVisitorResponseYes visitor_response="{answer}"/></Sequence>')
    assert run(m) == S
    m, host = build(tmp_path, '<LogEvent level="loud" message="x"/>')
    assert run(m) == F and host.events[-1][1] == "node_error"


def test_a_missing_blackboard_entry_fails_the_leaf_with_an_event(tmp_path):
    m, host = build(tmp_path, '<TTS text="{never_set}"/>')
    assert run(m) == F
    assert host.events[-1][0] == "error" and "blackboard entry 'never_set' is not set" in host.events[-1][2]


class TourHost(FakeHost):
    """A visitor who looks at the robot and answers from ``answers`` (one per listening goal), a conversation
    manager that answers every prompt, a navigation stack that fails the goals whose (x, y) is in
    ``unreachable``, and an animation that runs until it is cancelled."""

    def __init__(self, clock, answers, unreachable=()):
        super().__init__()
        self.clock, self.answers, self.unreachable = clock, list(answers), set(unreachable)
        self.script["animate"] = (["pending"], None, "")

    def send_goal(self, role, goal):
        if role == "speech_recognition":
            text = self.answers.pop(0) if self.answers else ""
            self.script[role] = (["pending", "succeeded"], SimpleNamespace(transcription=text), "")
        elif role == "conversation":
            self.script[role] = (["pending", "succeeded"], SimpleNamespace(
                success=True, response=f"You asked: {goal.prompt}", intent="ASK_EXHIBIT_QUESTION"), "")
        elif role == "navigate":
            where = (goal.pose.pose.position.x, goal.pose.pose.position.y)
            code = 1 if where in self.unreachable else 0
            self.script[role] = (["pending", "succeeded"], SimpleNamespace(error_code=code, error_msg="blocked"), "")
        return super().send_goal(role, goal)

    def latest(self, role):
        if role == "faces":
            return SimpleNamespace(faces=[SimpleNamespace(mutual_gaze=True)]), self.clock.t
        return None, -1.0

    def said(self):
        return [call.request.text for role, call in self.calls if role == "tts"]


def run_mission(host, mission, max_ticks=20000):
    """A tour mission of config/tour ticked against ``host`` (its clock advanced 20 ms a tick) until it ends:
    (status, knowledge)."""
    k = KnowledgeManager.load(TOUR / "dec_environment.yaml", TOUR / "dec_culture.yaml")
    m = MissionLoader(Registry(DEC_LIBRARY), TreeContext(host=host, knowledge=k, clock=host.clock)).load(
        TOUR / mission)
    for key, value in k.blackboard_entries("english").items():
        m.blackboard.set(key, value)
    for _ in range(max_ticks):
        m.root.tick_once()
        host.clock.t += 0.02
        if m.root.status != R:
            break
    return m.root.status, k


def test_the_dec_tour_mission_runs_to_the_end_with_a_willing_visitor():
    answers = ["yes please", "what powers this kiosk"] + ["no"] * 10
    host = TourHost(Clock(), answers)
    status, k = run_mission(host, "dec_tour.xml", max_ticks=5000)
    assert status == S
    goals = [(c.request.pose.pose.position.x, c.request.pose.pose.position.y) for r, c in host.calls
             if r == "navigate"]
    exhibits = k.exhibits()
    assert goals == [(e.x, e.y) for e in exhibits] + [(k.start().x, k.start().y)]   # each exhibit, then home
    points = [(c.request.location_x, c.request.location_y) for r, c in host.calls
              if r == "gesture" and c.request.gesture_type == "point"]
    assert points == [pytest.approx(e.target[:2]) for e in exhibits]
    said = host.said()
    assert k.phrase("offer_tour") in said and k.phrase("goodbye") in said
    assert [e.message() for e in exhibits] == [t for t in said if t in {e.message() for e in exhibits}]
    assert "You asked: what powers this kiosk" in said                     # the answer to the one question
    assert host.calls[0][0] == "attention_enabled" and host.calls[1][1].cancelled   # animation halted on sight
    assert len(answers) - len(host.answers) == 1 + len(exhibits)          # the offer, then once per exhibit


def test_the_dec_tour_mission_when_the_visitor_declines_or_an_exhibit_cannot_be_reached():
    host = TourHost(Clock(), ["no thank you"])
    status, k = run_mission(host, "dec_tour.xml", max_ticks=5000)
    assert status == S
    assert not [r for r, _ in host.calls if r == "navigate"]
    assert k.phrase("decline") in host.said()
    assert any(r == "gesture" and c.request.gesture_type == "bow" for r, c in host.calls)

    exhibits = k.exhibits()
    host = TourHost(Clock(), ["yes"] + ["no"] * 10, unreachable=[(exhibits[1].x, exhibits[1].y)])
    status, _ = run_mission(host, "dec_tour.xml", max_ticks=5000)
    assert status == S
    goals = [(c.request.pose.pose.position.x, c.request.pose.pose.position.y) for r, c in host.calls
             if r == "navigate"]
    second = (exhibits[1].x, exhibits[1].y)
    assert goals == [(exhibits[0].x, exhibits[0].y)] + [second] * 3 + [(k.start().x, k.start().y)]  # 3 tries, end
    assert sum(1 for level, event, _ in host.events if event == "navigation_failed") == 3
    assert k.phrase("goodbye") in host.said()


class FirstTourHost(TourHost):
    """TourHost for first_tour.xml: the conversation manager's intent follows the words (yes, no, stop), and
    the visitor can vanish from view once an exhibit has been presented (``leaves``), coming back when asked
    whether they are still there (``comes_back``)."""

    def __init__(self, clock, answers, leaves=False, comes_back=False):
        super().__init__(clock, answers)
        self.leaves, self.comes_back, self.gone = leaves, comes_back, False

    def send_goal(self, role, goal):
        call = super().send_goal(role, goal)
        if role == "conversation":
            low = goal.prompt.lower()
            intent = "STOP" if "stop" in low else "NEGATIVE" if low.startswith("no") else \
                "AFFIRMATIVE" if "yes" in low else "ASK_EXHIBIT_QUESTION"
            call.result = SimpleNamespace(success=True, response=f"You asked: {goal.prompt}", intent=intent)
        elif role == "tts" and goal.text == "Are you still with me?" and self.comes_back:
            self.gone = False
        return call

    def event(self, level, source, event, message, **values):
        super().event(level, source, event, message, **values)
        self.values = getattr(self, "values", []) + [(event, values)]
        if event == "exhibit_presented" and self.leaves:
            self.gone, self.leaves = True, False

    def latest(self, role):
        return (None, -1.0) if role == "faces" and self.gone else super().latest(role)

    def names(self):
        return [e for _, e, _ in self.events]


def _messages(host, event):
    return [m for _, e, m in host.events if e == event]


def test_first_tour_a_willing_visitor_gets_every_exhibit_a_question_and_the_goodbye():
    count = len(KnowledgeManager.load(TOUR / "dec_environment.yaml", TOUR / "dec_culture.yaml").exhibits())
    host = FirstTourHost(Clock(), ["yes please"] + [""] * count + ["what powers this kiosk"])   # silent after each
    status, k = run_mission(host, "first_tour.xml")
    assert status == S
    assert _messages(host, "exhibit_presented") == [e.description for e in k.exhibits()]
    assert _messages(host, "visitor_intent") == ["AFFIRMATIVE"]
    said = host.said()
    assert k.phrase("goodbye") in said and "That was our last exhibit." in said
    assert "You asked: what powers this kiosk" in said
    assert "visitor_lost" not in host.names() and host.names()[-1] == "tour_finished"
    modes = [values.get("mode") for event, values in host.values if event == "attention_mode"]
    assert modes[:2] == ["scanning", "social"] and "location" in modes
    located = [values for event, values in host.values if event == "attention_mode" and "x" in values]
    assert located and all(v["mode"] == "location" for v in located)


def test_first_tour_a_declining_visitor_gets_a_polite_goodbye_without_the_end_of_tour():
    for answer in ("no thank you", "stop"):
        host = FirstTourHost(Clock(), [answer])
        status, k = run_mission(host, "first_tour.xml")
        assert status == S, answer
        said = host.said()
        assert not [r for r, _ in host.calls if r == "navigate"], answer
        assert any(t.startswith("No problem") and "Goodbye" in t for t in said), said
        assert "That was our last exhibit." not in said and "Do you have a question for me?" not in said
        assert k.phrase("goodbye") not in said and host.names()[-1] == "tour_finished"


def test_first_tour_stop_after_an_exhibit_ends_the_tour_politely():
    host = FirstTourHost(Clock(), ["yes please", "stop please, I have to go"])
    status, k = run_mission(host, "first_tour.xml")
    assert status == S
    assert _messages(host, "exhibit_presented") == [k.exhibits()[0].description]
    assert _messages(host, "visitor_intent") == ["AFFIRMATIVE", "STOP"]
    said = host.said()
    assert any("stop here" in t and "Goodbye" in t for t in said), said
    assert "That was our last exhibit." not in said and "Do you have a question for me?" not in said
    goals = [(c.request.pose.pose.position.x, c.request.pose.pose.position.y) for r, c in host.calls
             if r == "navigate"]
    assert goals[-1] == (k.start().x, k.start().y) and len(goals) == 2       # the exhibit, then home
    assert host.names()[-1] == "tour_finished"


def test_first_tour_a_visitor_who_leaves_is_sought_once_then_the_tour_ends():
    host = FirstTourHost(Clock(), ["yes please"], leaves=True)
    status, k = run_mission(host, "first_tour.xml")
    assert status == S
    assert _messages(host, "exhibit_presented") == [k.exhibits()[0].description]
    names = host.names()
    assert names.index("visitor_lost") < names.index("visitor_reengagement") < names.index("visitor_gone")
    assert ("warn", "visitor_lost", "the visitor is no longer seen") in host.events
    said = host.said()
    assert said.count("Are you still with me?") == 1 and any("Goodbye" in t for t in said)
    assert "That was our last exhibit." not in said and names[-1] == "tour_finished"
    asked = [c.request.mode for r, c in host.calls if r == "attention_mode"]
    assert "seeking" in asked


def test_first_tour_a_visitor_won_back_continues_the_tour():
    host = FirstTourHost(Clock(), ["yes please"], leaves=True, comes_back=True)
    status, k = run_mission(host, "first_tour.xml")
    assert status == S
    assert _messages(host, "exhibit_presented") == [e.description for e in k.exhibits()]
    names = host.names()
    assert names.count("visitor_lost") == 1 and "visitor_reengaged" in names and "visitor_gone" not in names
    assert k.phrase("goodbye") in host.said()


def test_is_visitor_present_needs_a_fresh_face(tmp_path):
    clock = Clock()
    m, host = build(tmp_path, '<IsVisitorPresent timeout="2" max_age="1.0"/>', clock=clock)
    host.topics["faces"] = (SimpleNamespace(faces=[SimpleNamespace(mutual_gaze=False)]), clock.t - 0.5)
    assert run(m, 1) == S
    m, host = build(tmp_path, '<IsVisitorPresent timeout="2" require_gaze="true"/>', clock=clock)
    host.topics["faces"] = (SimpleNamespace(faces=[SimpleNamespace(mutual_gaze=False)]), clock.t)
    assert run(m, 1) == R                        # seen, but not looking at the robot
    host.topics["faces"] = (SimpleNamespace(faces=[]), clock.t)
    clock.t += 2.5
    assert run(m, 1) == F                        # nobody there any more
