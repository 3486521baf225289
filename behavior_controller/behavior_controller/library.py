"""The DEC mission node library: leaves with the DEC IDs and ports. They talk to the system through the
tree's host (the behaviour controller's ROS facade, or a fake in tests): ``host.send_goal(role, goal)``,
``host.call_service(role, request)`` return polled calls; ``host.latest(role)`` is the newest message of
a topic with its arrival time; ``host.event(...)`` reports a TourEvent. Leaves never block."""
from __future__ import annotations

import re
from typing import Any, Optional

from py_trees.common import Status

from dec_common.geometry import yaw_of, yaw_quaternion

from .bt_node import BtNode, StatefulAction, in_port, out_port

S, F, R = Status.SUCCESS, Status.FAILURE, Status.RUNNING
_DONE = ("succeeded", "failed", "canceled", "unavailable", "timeout")


class Condition(BtNode):
    CATEGORY = "condition"


class ActionLeaf(StatefulAction):
    """Sends one goal to the server of ``ROLE`` and polls it; halting cancels the goal."""
    ROLE = ""

    def make_goal(self) -> Any:
        raise NotImplementedError

    def on_result(self, result: Any) -> Status:
        if hasattr(result, "success") and not result.success:
            self.context.host.event("warn", self.path, "goal_failed", getattr(result, "message", "") or
                                    f"{self.ROLE} reported failure")
            return F
        return S

    def on_start(self) -> Status:
        self.call = self.context.host.send_goal(self.ROLE, self.make_goal())
        return self.on_running()

    def on_running(self) -> Status:
        state = self.call.poll()
        name = getattr(state, "value", str(state))
        if name not in _DONE:
            self.on_feedback(self.call.feedback)
            return R
        if name == "succeeded":
            return self.on_result(self.call.result)
        if name == "failed" and self.call.result is not None:
            return self.on_result(self.call.result)
        self.context.host.event("warn", self.path, "server_problem", self.call.error or f"{self.ROLE}: {name}")
        return F

    def on_feedback(self, feedback: Any) -> None:
        pass

    def on_halted(self) -> None:
        call = getattr(self, "call", None)
        if call is not None:
            call.cancel()


class ServiceLeaf(StatefulAction):
    """Calls the service of ``ROLE`` once and polls the answer."""
    ROLE = ""

    def make_request(self) -> Any:
        raise NotImplementedError

    def on_response(self, response: Any) -> Status:
        if hasattr(response, "message") and self.attributes.get("message"):
            self.set_output("message", response.message)
        if hasattr(response, "success") and not response.success:
            self.context.host.event("warn", self.path, "service_failed", getattr(response, "message", ""))
            return F
        return S

    def on_start(self) -> Status:
        self.call = self.context.host.call_service(self.ROLE, self.make_request())
        return self.on_running()

    def on_running(self) -> Status:
        state = self.call.poll()
        name = getattr(state, "value", str(state))
        if name not in _DONE:
            return R
        if name == "succeeded":
            return self.on_response(self.call.response)
        self.context.host.event("warn", self.path, "server_problem", self.call.error or f"{self.ROLE}: {name}")
        return F


# ---------------------------------------------------------------------- actuators
class AnimateBehavior(ActionLeaf):
    ROLE = "animate"
    PORTS = {"behavior_type": in_port(str, "All"), "selected_range": in_port(float, 0.5),
             "duration_seconds": in_port(int, 0, "0 = until halted"), "message": out_port(str)}

    def make_goal(self):
        from dec_interfaces.action import AnimateBehavior as A
        return A.Goal(behavior_type=self.get_input("behavior_type"), selected_range=self.get_input("selected_range"),
                      duration_seconds=self.get_input("duration_seconds"))

    def on_result(self, result):
        if "message" in self.attributes:
            self.set_output("message", result.message)
        return super().on_result(result)


class StopAnimateBehavior(ServiceLeaf):
    ROLE = "animate_stop"
    PORTS = {}

    def make_request(self):
        from std_srvs.srv import Trigger
        return Trigger.Request()


class SetOvertAttention(ServiceLeaf):
    ROLE = "attention_enabled"
    PORTS = {"enabled": in_port(bool, "true"), "message": out_port(str)}

    def make_request(self):
        from std_srvs.srv import SetBool
        return SetBool.Request(data=self.get_input("enabled"))


class SetOvertAttentionMode(ServiceLeaf):
    ROLE = "attention_mode"
    PORTS = {"mode": in_port(str, "social"), "location_x": in_port(float, "0"), "location_y": in_port(float, "0"),
             "location_z": in_port(float, "0"), "message": out_port(str)}

    def make_request(self):
        from dec_interfaces.srv import SetAttentionMode
        mode = self.get_input("mode")
        values = {}
        if mode.strip().lower() == "location":
            values = {axis: f"{self.get_input('location_' + axis):.3f}" for axis in "xyz"}
        self.context.host.event("info", self.path, "attention_mode", mode, mode=mode, **values)
        return SetAttentionMode.Request(mode=mode, location_x=self.get_input("location_x"),
                                        location_y=self.get_input("location_y"),
                                        location_z=self.get_input("location_z"))


class SetSpeechListening(ServiceLeaf):
    ROLE = "speech_listening"
    PORTS = {"enabled": in_port(bool, "true"), "message": out_port(str)}

    def make_request(self):
        from std_srvs.srv import SetBool
        return SetBool.Request(data=self.get_input("enabled"))


GESTURE_TYPES = ("iconic", "symbolic", "deictic", "point", "bow", "nod", "welcome", "goodbye")


class Gesture(ActionLeaf):
    ROLE = "gesture"
    PORTS = {"gesture_type": in_port(str, None), "gesture_name": in_port(str, ""),
             "gesture_duration": in_port(int, "3000", "ms"), "bow_nod_angle": in_port(int, "0", "degrees"),
             "location_x": in_port(float, "0"), "location_y": in_port(float, "0"), "location_z": in_port(float, "0"),
             "message": out_port(str)}

    def make_goal(self):
        from dec_interfaces.action import Gesture as G
        kind = self.get_input("gesture_type").strip().lower()
        if kind in ("point", "deictic"):
            what = f"points at ({self.get_input('location_x'):.2f}, {self.get_input('location_y'):.2f}, " \
                   f"{self.get_input('location_z'):.2f})"
        else:
            what = " ".join(w for w in (kind, self.get_input("gesture_name")) if w)
        self.context.host.event("info", self.path, "robot_gesture", what)
        return G.Goal(gesture_type=kind, gesture_name=self.get_input("gesture_name"),
                      gesture_duration=self.get_input("gesture_duration"),
                      bow_nod_angle=self.get_input("bow_nod_angle"),
                      location_x=self.get_input("location_x"), location_y=self.get_input("location_y"),
                      location_z=self.get_input("location_z"))

    def on_result(self, result):
        if "message" in self.attributes:
            self.set_output("message", result.message)
        return super().on_result(result)


class TTS(ActionLeaf):
    ROLE = "tts"
    PORTS = {"text": in_port(str, None), "language": in_port(str, "")}

    def make_goal(self):
        from dec_interfaces.action import TTS as T
        text = self.get_input("text")
        self.context.host.event("info", self.path, "robot_speech", text, language=self.get_input("language"))
        return T.Goal(text=text, language=self.get_input("language"))


class SpeechWithFeedback(ActionLeaf):
    """Speech through the bridge's speech_with_feedback when the host is configured so, else the TTS action."""
    PORTS = {"say": in_port(str, None), "started": out_port(bool), "bookmark": out_port(int),
             "current_word": out_port(str)}

    @property
    def ROLE(self):  # noqa: N802 (the host decides)
        return "speech_with_feedback" if self.context.host.uses_speech_with_feedback else "tts"

    def make_goal(self):
        text = self.get_input("say")
        self.context.host.event("info", self.path, "robot_speech", text)
        if self.ROLE == "tts":
            from dec_interfaces.action import TTS as T
            return T.Goal(text=text)
        from naoqi_bridge_msgs.action import SpeechWithFeedback as W
        return W.Goal(say=text)

    def on_feedback(self, feedback):
        if feedback is None:
            return
        for port in ("started", "bookmark", "current_word"):
            if hasattr(feedback, port):
                self.set_output(port, getattr(feedback, port))


class Navigate(ActionLeaf):
    """Drives to (goal_x, goal_y, goal_theta in radians) in ``frame_id``; reports the goal
    (``navigation_goal``) and, on success, the pose the navigator last reported (``navigation_succeeded``)."""
    ROLE = "navigate"
    PORTS = {"goal_x": in_port(float, None), "goal_y": in_port(float, None), "goal_theta": in_port(float, "0"),
             "frame_id": in_port(str, "map"), "distance_remaining": out_port(float), "recoveries": out_port(int)}

    def make_goal(self):
        goal = self.context.host.navigate_goal()
        pose = goal.pose
        pose.header.frame_id = self.get_input("frame_id")
        x, y, theta = self.get_input("goal_x"), self.get_input("goal_y"), self.get_input("goal_theta")
        pose.pose.position.x, pose.pose.position.y = x, y
        o = pose.pose.orientation
        o.x, o.y, o.z, o.w = yaw_quaternion(theta)
        self._last_pose = None
        self._recoveries = 0
        self.context.host.event("info", self.path, "navigation_goal", f"to ({x:.2f}, {y:.2f}, {theta:.3f} rad)",
                                goal_x=f"{x:.3f}", goal_y=f"{y:.3f}", goal_theta=f"{theta:.4f}")
        return goal

    def on_feedback(self, feedback):
        if feedback is not None and hasattr(feedback, "distance_remaining"):
            self.set_output("distance_remaining", float(feedback.distance_remaining))
            self._recoveries = int(getattr(feedback, "number_of_recoveries", 0))
            self.set_output("recoveries", self._recoveries)
            current = getattr(feedback, "current_pose", None)
            if current is not None:
                self._last_pose = current.pose

    def on_result(self, result):
        code = getattr(result, "error_code", 0)
        if code:
            self.context.host.event("warn", self.path, "navigation_failed",
                                    getattr(result, "error_msg", "") or f"error code {code}")
            return F
        call = getattr(self, "call", None)
        if call is not None:
            self.on_feedback(call.feedback)          # the newest feedback, which may have come with the result
        pose = getattr(self, "_last_pose", None)
        values = {"recoveries": str(getattr(self, "_recoveries", 0))}
        if pose is not None:
            values.update(x=f"{pose.position.x:.3f}", y=f"{pose.position.y:.3f}",
                          theta=f"{yaw_of(pose.orientation):.4f}")
        self.context.host.event("info", self.path, "navigation_succeeded",
                                f"at ({values['x']}, {values['y']})" if pose is not None else "goal reached",
                                **values)
        return S


# ---------------------------------------------------------------------- listening and conversation
class SpeechRecognition(ActionLeaf):
    ROLE = "speech_recognition"
    WAIT_PORT, TEXT_PORT = "wait", "transcription"
    PORTS = {"wait": in_port(float, "10.0", "seconds to wait for speech"), "transcription": out_port(str)}

    def make_goal(self):
        from dec_interfaces.action import SpeechRecognition as A
        return A.Goal(wait=self.get_input(self.WAIT_PORT))

    def on_result(self, result):
        self.set_output(self.TEXT_PORT, result.transcription)
        if not result.transcription.strip():
            return F
        self.context.host.event("info", self.path, "visitor_speech", result.transcription)
        return S


class GetVisitorResponse(SpeechRecognition):
    WAIT_PORT, TEXT_PORT = "timeout", "visitor_response"
    PORTS = {"timeout": in_port(float, "10.0"), "visitor_response": out_port(str)}


class ListenForSpeech(StatefulAction):
    """Waits up to ``timeout`` s for the next /speech_event/text message."""
    PORTS = {"timeout": in_port(float, "10.0"), "speech_text": out_port(str)}

    def on_start(self):
        self.since = self.context.clock()
        return self.on_running()

    def on_running(self):
        msg, stamp = self.context.host.latest("speech_text")
        if msg is not None and stamp >= self.since:
            self.set_output("speech_text", msg.data)
            return S
        return F if self.context.clock() - self.since > self.get_input("timeout") else R


class ConversationManager(ActionLeaf):
    ROLE = "conversation"
    PORTS = {"prompt": in_port(str, None), "response": out_port(str), "intent": out_port(str)}

    def make_goal(self):
        from dec_interfaces.action import ConversationManager as C
        return C.Goal(prompt=self.get_input("prompt"))

    def on_result(self, result):
        self.set_output("response", result.response)
        self.set_output("intent", result.intent)
        return super().on_result(result)


YES = re.compile(r"\b(yes|yeah|yep|sure|ok|okay|of course|please|certainly|alright|i would|let's|ndiyo|sawa|yego)\b")
NO = re.compile(r"\b(no|nope|not|don't|later|hapana|oya)\b")


def is_affirmative(text: str) -> bool:
    """A yes that is not a no ("yes please" yes, "no thank you" no, "not now" no)."""
    t = text.lower()
    return bool(YES.search(t)) and not NO.search(t)


class IsVisitorResponseYes(Condition):
    PORTS = {"visitor_response": in_port(str, None)}

    def update(self):
        return S if is_affirmative(self.get_input("visitor_response")) else F


# ---------------------------------------------------------------------- perception conditions
class CheckFaceDetected(Condition):
    PORTS = {"max_age": in_port(float, "1.0", "seconds a detection stays valid")}

    def update(self):
        msg, stamp = self.context.host.latest("faces")
        fresh = msg is not None and self.context.clock() - stamp <= self.get_input("max_age")
        return S if fresh and len(msg.faces) > 0 else F


class IsVisitorDiscovered(StatefulAction):
    """RUNNING until someone is seen (a face, or a person when person_detection runs), FAILURE after timeout."""
    CATEGORY = "condition"
    PORTS = {"timeout": in_port(float, "30.0")}

    def on_start(self):
        self.since = self.context.clock()
        return self.on_running()

    def on_running(self):
        for role, field in (("faces", "faces"), ("persons", "persons")):
            msg, stamp = self.context.host.latest(role)
            if msg is not None and stamp >= self.since - 0.5 and len(getattr(msg, field)) > 0:
                self.context.host.event("info", self.path, "visitor_discovered", f"{field[:-1]} seen")
                return S
        return F if self.context.clock() - self.since > self.get_input("timeout") else R


class IsMutualGazeDiscovered(StatefulAction):
    """RUNNING until a face looks at the robot for min_duration, FAILURE after timeout."""
    CATEGORY = "condition"
    PORTS = {"timeout": in_port(float, "10.0"), "min_duration": in_port(float, "0.5")}

    def on_start(self):
        self.since = self.context.clock()
        self.gaze_since: Optional[float] = None
        return self.on_running()

    def on_running(self):
        now = self.context.clock()
        msg, stamp = self.context.host.latest("faces")
        gaze = msg is not None and now - stamp < 1.0 and any(f.mutual_gaze for f in msg.faces)
        if gaze:
            self.gaze_since = self.gaze_since if self.gaze_since is not None else now
            if now - self.gaze_since >= self.get_input("min_duration"):
                self.context.host.event("info", self.path, "mutual_gaze", "the visitor looks at the robot")
                return S
        else:
            self.gaze_since = None
        return F if now - self.since > self.get_input("timeout") else R


class IsVisitorPresent(StatefulAction):
    """SUCCESS as soon as a face (with mutual gaze when ``require_gaze``) has been seen within the last
    ``max_age`` s; FAILURE when none is seen within ``timeout`` s (the visitor has gone or looks away)."""
    CATEGORY = "condition"
    PORTS = {"timeout": in_port(float, "3.0", "seconds to wait for a face"),
             "max_age": in_port(float, "1.0", "seconds a detection stays valid"),
             "require_gaze": in_port(bool, "false", "only a face looking at the robot counts")}

    def on_start(self):
        self.since = self.context.clock()
        return self.on_running()

    def on_running(self):
        now = self.context.clock()
        msg, stamp = self.context.host.latest("faces")
        if msg is not None and now - stamp <= self.get_input("max_age"):
            gaze = self.get_input("require_gaze")
            if any(f.mutual_gaze for f in msg.faces) if gaze else len(msg.faces) > 0:
                return S
        return F if now - self.since > self.get_input("timeout") else R


# ---------------------------------------------------------------------- tour content
class RetrieveListOfExhibits(BtNode):
    PORTS = {"exhibit_list": out_port(list)}

    def update(self):
        self.set_output("exhibit_list", [loc.id for loc in self.context.knowledge.exhibits()])
        return S


class IsListWithExhibit(Condition):
    PORTS = {"exhibit_list": in_port(list, None)}

    def update(self):
        return S if self.get_input("exhibit_list") else F


class SelectExhibit(BtNode):
    """The first exhibit of the list: its speech (in the language entry if set), goal pose and target."""
    # the outputs default to the entry of the same name ("{=}"), where the missions read them
    PORTS = {"exhibit_list": in_port(list, None), "language": in_port(str, "english"),
             **{name: out_port(kind, default="{=}") for name, kind in (
                 ("exhibit_speech", str), ("exhibit_name", str), ("exhibit_goal_x", float),
                 ("exhibit_goal_y", float), ("exhibit_goal_theta", float), ("exhibit_location_x", float),
                 ("exhibit_location_y", float), ("exhibit_location_z", float))}}

    def update(self):
        items = self.get_input("exhibit_list")
        if not items:
            return F
        loc = self.context.knowledge.locations.get(int(items[0]))
        if loc is None:
            self.report_error(f"{self.path}: location {items[0]} is not in the environment knowledge base")
            return F
        for port, value in (("exhibit_speech", loc.message(self.get_input("language"))),
                            ("exhibit_name", loc.description), ("exhibit_goal_x", loc.x), ("exhibit_goal_y", loc.y),
                            ("exhibit_goal_theta", loc.theta), ("exhibit_location_x", loc.target[0]),
                            ("exhibit_location_y", loc.target[1]), ("exhibit_location_z", loc.target[2])):
            self.set_output(port, value)
        self.context.host.event("info", self.path, "exhibit_selected", loc.description, location_id=str(loc.id))
        return S


class PopExhibitFromList(BtNode):
    PORTS = {"exhibit_list": in_port(list, None), "remaining_count": out_port(int)}

    def update(self):
        items = list(self.get_input("exhibit_list"))
        if items:
            items.pop(0)
        self.set_output("exhibit_list", items)
        self.set_output("remaining_count", len(items))
        return S

    def set_output(self, name, value):
        if name == "exhibit_list":      # an inout port: write back where the list came from
            from .blackboard import reference
            key = reference(self.attributes.get("exhibit_list", "")) or "exhibit_list"
            self.blackboard.set(key, value)
            return
        super().set_output(name, value)


# ---------------------------------------------------------------------- bookkeeping
class LogEvent(BtNode):
    PORTS = {"level": in_port(str, "info"), "message": in_port(str, None), "event": in_port(str, "log")}

    def update(self):
        level = self.get_input("level").lower()
        if level not in ("debug", "info", "warn", "warning", "error"):
            self.report_error(f"{self.path}: level '{level}' is not debug, info, warn or error")
            return F
        self.context.host.event("warn" if level == "warning" else level, self.path, self.get_input("event"),
                                self.get_input("message"))
        return S


class SetBlackboardValue(BtNode):
    PORTS = {"key": in_port(str, None), "value": in_port(str, None)}

    def update(self):
        self.blackboard.set(self.get_input("key"), self.get_input("value"))
        return S


class CheckBlackboard(Condition):
    PORTS = {"key": in_port(str, None), "expected": in_port(str, None)}

    def update(self):
        key = self.get_input("key")
        if not self.blackboard.has(key):
            return F
        return S if str(self.blackboard.get(key)).strip().lower() == self.get_input("expected").strip().lower() else F


DEC_LIBRARY = {cls.__name__: cls for cls in (
    AnimateBehavior, StopAnimateBehavior, SetOvertAttention, SetOvertAttentionMode, SetSpeechListening, Gesture,
    TTS, SpeechWithFeedback, Navigate, SpeechRecognition, GetVisitorResponse, ListenForSpeech, ConversationManager,
    IsVisitorResponseYes, CheckFaceDetected, IsVisitorDiscovered, IsMutualGazeDiscovered, IsVisitorPresent,
    SelectExhibit, RetrieveListOfExhibits, PopExhibitFromList, IsListWithExhibit, LogEvent, SetBlackboardValue,
    CheckBlackboard)}
