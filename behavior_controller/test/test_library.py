"""The DEC leaves against a fake host: goals and requests built from ports, success, failure, a server
that is not up (the leaf fails with an event naming it), cancel on halt, perception conditions, the
exhibit list leaves and blackboard leaves; and the tour mission (config/tour/dec_tour.xml) run to the end
against a scripted visitor, conversation manager and navigation stack."""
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


# ---------------------------------------------------------------------- the tour mission (dec_tour.xml)
class TourHost(FakeHost):
    """A visitor who looks at the robot and answers from ``answers`` (one per listening goal; "" is silence),
    a conversation manager whose intent follows the words (stop, no, yes, anything else a question it
    answers), a navigation stack that fails the goals whose (x, y) is in ``unreachable``, an animation that
    runs until it is cancelled. The visitor can vanish from view once an exhibit has been presented
    (``leaves``), coming back when asked whether they are still there (``comes_back``)."""

    def __init__(self, clock, answers, unreachable=(), leaves=False, comes_back=False):
        super().__init__()
        self.clock, self.answers, self.unreachable = clock, list(answers), set(unreachable)
        self.leaves, self.comes_back, self.gone = leaves, comes_back, False
        self.script["animate"] = (["pending"], None, "")
        self.values, self.listened = [], 0
        self.conversation_down = False

    def send_goal(self, role, goal):
        if role == "speech_recognition":
            self.listened += 1
            text = self.answers.pop(0) if self.answers else ""
            self.script[role] = (["pending", "succeeded"], SimpleNamespace(transcription=text), "")
        elif role == "conversation":
            low = goal.prompt.lower()
            intent = "STOP" if "stop" in low else "NEGATIVE" if low.startswith("no") else \
                "AFFIRMATIVE" if "yes" in low else "ASK_EXHIBIT_QUESTION"
            self.script[role] = (["pending", "succeeded"], SimpleNamespace(
                success=True, response=f"You asked: {goal.prompt}", intent=intent), "")
            if self.conversation_down:
                self.script[role] = (["waiting", "unavailable"], None,
                                     "action server /conversation_manager not available within 5.0 s")
        elif role == "navigate":
            where = (goal.pose.pose.position.x, goal.pose.pose.position.y)
            code = 1 if where in self.unreachable else 0
            self.script[role] = (["pending", "succeeded"], SimpleNamespace(error_code=code, error_msg="blocked"), "")
        elif role == "tts" and self.comes_back and goal.text == KNOWLEDGE.phrase("still_there"):
            self.gone = False
        return super().send_goal(role, goal)

    def event(self, level, source, event, message, **values):
        super().event(level, source, event, message, **values)
        self.values.append((event, values))
        if event == "exhibit_presented" and self.leaves:
            self.gone, self.leaves = True, False

    def latest(self, role):
        if role == "faces" and not self.gone:
            return SimpleNamespace(faces=[SimpleNamespace(mutual_gaze=True)]), self.clock.t
        return None, -1.0

    def said(self):
        return [call.request.text for role, call in self.calls if role == "tts"]

    def names(self):
        return [e for _, e, _ in self.events]

    def goals(self):
        return [(c.request.pose.pose.position.x, c.request.pose.pose.position.y) for r, c in self.calls
                if r == "navigate"]


KNOWLEDGE = KnowledgeManager.load(TOUR / "dec_environment.yaml", TOUR / "dec_culture.yaml")


def _tour(main_tree, host, clock=None):
    """dec_tour.xml (or one of its trees) on the fake host, the knowledge base's entries on the blackboard."""
    mission = MissionLoader(Registry(DEC_LIBRARY), TreeContext(host=host, knowledge=KNOWLEDGE,
                                                               clock=clock or Clock())).load(
        TOUR / "dec_tour.xml", main_tree=main_tree)
    for key, value in KNOWLEDGE.blackboard_entries("english").items():
        mission.blackboard.set(key, value)
    return mission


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


def run_tour(host, clock, main_tree="", outcome="", max_ticks=30000):
    """Tick the mission (or one of its trees, with tour_outcome set) on a clock 20 ms a tick."""
    m = _tour(main_tree, host, clock)
    if outcome:
        m.blackboard.set("tour_outcome", outcome)
    for _ in range(max_ticks):
        m.root.tick_once()
        clock.t += 0.02
        if m.root.status != R:
            break
    return m.root.status


def _messages(host, event):
    return [m for _, e, m in host.events if e == event]


def test_the_tour_drives_to_each_exhibit_with_attention_off():
    clock = Clock()
    host = TourHost(clock, [])
    assert run_tour(host, clock, "VisitExhibits", "completed") == S
    asked = _requests(host)
    navigated = [(i, value) for i, (role, value) in enumerate(asked) if role == "navigate"]
    # after each exhibit but the last the robot turns round on the spot (to see the visitor who followed)
    turns = [(i, g) for n, (i, g) in enumerate(navigated) if n and g[:2] == navigated[n - 1][1][:2]]
    goals = [g for i, g in navigated if (i, g) not in turns]
    exhibits = KNOWLEDGE.exhibits()
    # each exhibit's pose, theta from the knowledge base's degrees in radians
    assert goals == [(loc.x, loc.y, round(loc.theta, 4)) for loc in exhibits]
    assert [g for _, g in turns] == [(loc.x, loc.y, round(loc.theta + 3.14159, 4)) for loc in exhibits[:-1]]
    drives = {i for i, g in navigated if (i, g) not in turns}
    for i in sorted(drives):                 # attention off before every drive, back on after it
        assert asked[i - 1] == ("attention_enabled", False) and asked[i + 1] == ("attention_mode", "social")
        assert asked[i + 2] == ("attention_mode", "location")
    reached = _messages(host, "exhibit_reached")
    assert reached == [loc.description for loc in exhibits]
    assert _messages(host, "exhibit_presented") == reached


def test_the_tour_skips_an_exhibit_it_cannot_reach_and_returns_to_the_start():
    exhibits = KNOWLEDGE.exhibits()
    clock = Clock()
    host = TourHost(clock, [], unreachable=[(e.x, e.y) for e in exhibits])
    assert run_tour(host, clock, "VisitExhibits", "completed") == S
    assert len(host.goals()) == 2 * len(exhibits)                     # two tries each, no turning round
    assert _messages(host, "exhibit_skipped") == [loc.description for loc in exhibits]
    assert "exhibit_presented" not in host.names()
    assert _requests(host)[-1] == ("attention_mode", "social")        # attention back after the last try
    clock = Clock()
    host = TourHost(clock, ["No thanks"])
    assert run_tour(host, clock, "EndTour", "completed") == S
    start = KNOWLEDGE.start()
    assert [v for r, v in _requests(host) if r == "navigate"] == [(start.x, start.y, round(start.theta, 4))]
    assert ("info", "returned_to_start", "back at the start") in host.events
    assert "question_answered" not in host.names()                    # a no is not a question


def test_a_willing_visitor_gets_every_exhibit_questions_answered_the_goodbye_and_the_way_back():
    clock = Clock()
    exhibits = KNOWLEDGE.exhibits()
    # the offer; per exhibit the 3 s listen, then (more to come) the question asked; the last: the listen;
    # the end of the tour: the last question
    answers = ["yes please", "", "what powers this kiosk"] + [""] * (2 * (len(exhibits) - 2)) + \
        ["", "how does mobile money work"]
    host = TourHost(clock, answers)
    assert run_tour(host, clock) == S
    assert host.listened == len(answers) == 1 + 2 * (len(exhibits) - 1) + 1 + 1
    start = KNOWLEDGE.start()
    expected = []
    for n, e in enumerate(exhibits):
        expected += [(e.x, e.y)] * (2 if n < len(exhibits) - 1 else 1)        # there, then turn round
    assert host.goals() == expected + [(start.x, start.y)]
    points = [(c.request.location_x, c.request.location_y) for r, c in host.calls
              if r == "gesture" and c.request.gesture_type == "point"]
    assert points == [pytest.approx(e.target[:2]) for e in exhibits]
    said = host.said()
    speeches = [e.message() for e in exhibits]
    assert [t for t in said if t in speeches] == speeches
    assert said[:3] == [KNOWLEDGE.phrase("greeting"), KNOWLEDGE.phrase("offer_tour"), KNOWLEDGE.phrase("tour_start")]
    # the question after the first exhibit is answered before the walk to the second
    first_answer = said.index("You asked: what powers this kiosk")
    assert said.index(speeches[0]) < first_answer < said.index(speeches[1])
    assert said.count(KNOWLEDGE.utility_phrase(5)) == len(exhibits) - 1
    end = said.index(KNOWLEDGE.utility_phrase(4))
    assert said[end:] == [KNOWLEDGE.utility_phrase(4), KNOWLEDGE.phrase("last_question"),
                          "You asked: how does mobile money work", KNOWLEDGE.phrase("goodbye")]
    assert _messages(host, "question_answered") == ["what powers this kiosk", "how does mobile money work"]
    assert _messages(host, "visitor_intent") == ["AFFIRMATIVE"]
    names = host.names()
    assert "visitor_lost" not in names and names[-1] == "tour_finished"
    assert names.index("returned_to_start") > names.index("question_answered")
    assert host.calls[0][0] == "attention_enabled" and host.calls[0][1].request.data is True
    assert [c for r, c in host.calls if r == "animate"][0].cancelled               # animation halted on sight
    modes = [values.get("mode") for event, values in host.values if event == "attention_mode"]
    assert modes[:3] == ["scanning", "seeking", "social"] and "location" in modes
    located = [values for event, values in host.values if event == "attention_mode" and "x" in values]
    assert len(located) == len(exhibits) and all(v["mode"] == "location" for v in located)


def test_a_question_in_the_listen_after_a_description_is_answered_at_once():
    clock = Clock()
    host = TourHost(clock, ["yes", "how far can the drone fly"])
    assert run_tour(host, clock) == S
    said = host.said()
    speeches = [e.message() for e in KNOWLEDGE.exhibits()]
    answer = said.index("You asked: how far can the drone fly")
    assert said.index(speeches[0]) < answer < said.index(speeches[1])
    assert KNOWLEDGE.utility_phrase(5) not in said[:said.index(speeches[1])]     # not asked again
    assert _messages(host, "question_answered") == ["how far can the drone fly"]


def test_a_bare_yes_to_the_question_gets_a_go_ahead():
    clock = Clock()
    host = TourHost(clock, ["yes", "", "yes I do", "what is mobile money"])
    assert run_tour(host, clock) == S
    said = host.said()
    go = said.index(KNOWLEDGE.phrase("go_ahead"))
    assert said[go + 1] == "You asked: what is mobile money"
    assert _messages(host, "question_answered") == ["what is mobile money"]


def test_a_declining_visitor_gets_the_decline_and_a_bow():
    for answer, intent in (("no thank you", "NEGATIVE"), ("stop", "STOP")):
        clock = Clock()
        host = TourHost(clock, [answer])
        assert run_tour(host, clock) == S, answer
        said = host.said()
        assert not host.goals(), answer
        assert said[-1] == KNOWLEDGE.phrase("decline"), said
        assert any(r == "gesture" and c.request.gesture_type == "bow" for r, c in host.calls)
        assert KNOWLEDGE.utility_phrase(4) not in said and KNOWLEDGE.phrase("goodbye") not in said
        assert _messages(host, "visitor_intent") == [intent] and host.names()[-1] == "tour_finished"


def test_silence_is_asked_again_then_taken_as_a_yes():
    clock = Clock()
    host = TourHost(clock, ["", "sure, yes"])
    assert run_tour(host, clock) == S
    said = host.said()
    assert said[1:4] == [KNOWLEDGE.phrase("offer_tour"), KNOWLEDGE.utility_phrase(6), KNOWLEDGE.phrase("offer_tour")]
    assert _messages(host, "visitor_intent") == ["AFFIRMATIVE"]
    clock = Clock()
    host = TourHost(clock, [])                      # never a word
    assert run_tour(host, clock) == S
    assert "visitor_intent" not in host.names() and "question_answered" not in host.names()
    assert _messages(host, "exhibit_presented") == [e.description for e in KNOWLEDGE.exhibits()]
    assert host.said()[-1] == KNOWLEDGE.phrase("goodbye")


def test_without_the_conversation_manager_the_yes_words_decide():
    for answer, presented in (("yes please", True), ("no thanks", False)):
        clock = Clock()
        host = TourHost(clock, [answer, "what is this"])
        host.conversation_down = True
        assert run_tour(host, clock) == S, answer
        assert _messages(host, "visitor_intent") == ["AFFIRMATIVE" if presented else "NEGATIVE"]
        assert bool(_messages(host, "exhibit_presented")) is presented
        assert "question_answered" not in host.names()                # nothing to answer with
        assert ("warn", "server_problem", "action server /conversation_manager not available within 5.0 s") \
            in host.events


def test_stop_after_an_exhibit_ends_the_tour_politely():
    for answers in (["yes please", "stop please, I have to go"],      # in the listen after the description
                    ["yes please", "", "stop"]):                       # as the answer to "do you have a question"
        clock = Clock()
        host = TourHost(clock, answers)
        assert run_tour(host, clock) == S
        first = KNOWLEDGE.exhibits()[0]
        assert _messages(host, "exhibit_presented") == [first.description]
        assert _messages(host, "visitor_intent") == ["AFFIRMATIVE", "STOP"]
        said = host.said()
        assert said[-1] == KNOWLEDGE.phrase("stopped"), said
        assert KNOWLEDGE.utility_phrase(4) not in said and KNOWLEDGE.phrase("last_question") not in said
        start = KNOWLEDGE.start()
        assert host.goals() == [(first.x, first.y), (start.x, start.y)]    # the exhibit, then home
        assert host.names()[-2:] == ["returned_to_start", "tour_finished"]


def test_a_visitor_who_leaves_is_sought_once_then_the_tour_ends():
    clock = Clock()
    host = TourHost(clock, ["yes please"], leaves=True)
    assert run_tour(host, clock) == S
    assert _messages(host, "exhibit_presented") == [KNOWLEDGE.exhibits()[0].description]
    names = host.names()
    assert names.index("visitor_lost") < names.index("visitor_reengagement") < names.index("visitor_gone")
    assert ("warn", "visitor_lost", "the visitor is no longer seen") in host.events
    said = host.said()
    assert said.count(KNOWLEDGE.phrase("still_there")) == 1 and said[-1] == KNOWLEDGE.phrase("visitor_gone")
    assert KNOWLEDGE.utility_phrase(4) not in said and names[-2:] == ["returned_to_start", "tour_finished"]
    asked = [c.request.mode for r, c in host.calls if r == "attention_mode"]
    assert asked[asked.index("seeking", 2):][:2] == ["seeking", "social"]


def test_a_visitor_won_back_continues_the_tour():
    clock = Clock()
    host = TourHost(clock, ["yes please"], leaves=True, comes_back=True)
    assert run_tour(host, clock) == S
    assert _messages(host, "exhibit_presented") == [e.description for e in KNOWLEDGE.exhibits()]
    names = host.names()
    assert names.count("visitor_lost") == 1 and "visitor_reengaged" in names and "visitor_gone" not in names
    assert KNOWLEDGE.phrase("goodbye") in host.said()


def test_an_unreachable_exhibit_is_skipped_and_the_tour_goes_on():
    clock = Clock()
    exhibits = KNOWLEDGE.exhibits()
    host = TourHost(clock, ["yes"], unreachable=[(exhibits[1].x, exhibits[1].y)])
    assert run_tour(host, clock) == S
    goals = host.goals()
    first, second, third = ((e.x, e.y) for e in exhibits[:3])
    assert goals[:5] == [first, first, second, second, third]       # there, turn; two tries; the next one
    assert sum(1 for _, event, _ in host.events if event == "navigation_failed") == 2
    assert _messages(host, "exhibit_skipped") == [exhibits[1].description]
    assert _messages(host, "exhibit_presented") == [e.description for e in exhibits if e is not exhibits[1]]
    assert KNOWLEDGE.phrase("goodbye") in host.said()


def test_after_a_skipped_exhibit_the_visitor_check_waits_for_the_next_presentation():
    class Host(TourHost):           # out of view from the skip until the robot asks them to follow again
        def event(self, level, source, event, message, **values):
            super().event(level, source, event, message, **values)
            self.gone = self.gone or event == "exhibit_skipped"

        def send_goal(self, role, goal):
            if role == "tts" and goal.text == KNOWLEDGE.utility_phrase(1):
                self.gone = False
            return super().send_goal(role, goal)

    clock = Clock()
    exhibits = KNOWLEDGE.exhibits()
    host = Host(clock, ["yes"], unreachable=[(exhibits[1].x, exhibits[1].y)])
    assert run_tour(host, clock) == S
    assert "visitor_lost" not in host.names()
    assert _messages(host, "exhibit_presented") == [e.description for e in exhibits if e is not exhibits[1]]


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
