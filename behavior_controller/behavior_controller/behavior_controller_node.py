"""behavior_controller (lifecycle): loads the mission and the knowledge bases on configure, ticks the tree
at tick_rate while active, halts it on deactivate, and reports every status change and LogEvent as a
TourEvent (registry name tour_events)."""
from __future__ import annotations

import os
import sys
import threading
import time
from collections import deque
from pathlib import Path
from typing import Any, Optional, Sequence

from py_trees.common import Status
from rclpy.callback_groups import ReentrantCallbackGroup
from std_msgs.msg import String
from std_srvs.srv import SetBool, Trigger

from dec_common.calls import ActionCall, DecActionClient, ServiceCall
from dec_common.lifecycle_node import DecLifecycleNode, spin_node
from dec_common.log_levels import LEVELS, log_at
from dec_common.messages import get_interface
from dec_common.parameters import ParamSpec
from dec_common.paths import resolve_config_path
from dec_common.periodic import PeriodicThread
from dec_interfaces.action import TTS, AnimateBehavior, ConversationManager, Gesture, SpeechRecognition
from dec_interfaces.msg import FaceDetection, PersonDetection, TourEvent
from dec_interfaces.srv import SetAttentionMode
from naoqi_bridge_msgs.action import SpeechWithFeedback

from .bt_node import BtNode, TreeContext
from .knowledge import KnowledgeManager
from .library import DEC_LIBRARY
from .mission_loader import MissionLoader, Registry
from .tour_record import TourRecord
from .tree_view import render_ascii

ACTIONS = {  # role: (registry name, type)
    "animate": ("animate_behavior_action", AnimateBehavior),
    "gesture": ("gesture_action", Gesture),
    "tts": ("tts_action", TTS),
    "speech_with_feedback": ("speech_with_feedback", SpeechWithFeedback),
    "speech_recognition": ("speech_recognition_action", SpeechRecognition),
    "conversation": ("conversation_action", ConversationManager),
}
SERVICES = {
    "animate_stop": ("animate_stop", Trigger),
    "attention_enabled": ("attention_set_enabled", SetBool),
    "attention_mode": ("attention_set_mode", SetAttentionMode),
    "speech_listening": ("speech_set_enabled", SetBool),
}
TOPICS = {
    "faces": ("faces", FaceDetection),
    "persons": ("persons", PersonDetection),
    "speech_text": ("speech_text", String),
}
TICKS_KEPT = 20000          # tick statistics cover the last 400 s at 50 Hz


class BehaviorControllerNode(DecLifecycleNode):
    PARAMETERS = (
        ParamSpec("scenario_specification", "dec_tour", "Mission XML: a path, or a name under config/tour/."),
        ParamSpec("environment_knowledge_base", "dec_environment", "Environment knowledge base: path or name."),
        ParamSpec("culture_knowledge_base", "dec_culture", "Culture knowledge base: path or name."),
        ParamSpec("main_tree", "", "Tree to run (empty: main_tree_to_execute)."),
        ParamSpec("language", "english", "Language of exhibit speech and phrases put on the blackboard."),
        ParamSpec("tick_rate", 50.0, "Tree ticks per second.", minimum=1.0, maximum=200.0),
        ParamSpec("server_timeout", 5.0, "Longest wait for an action or service server (s).", minimum=0.1,
                  maximum=120.0),
        ParamSpec("navigate_action_type", "dec_interfaces/action/NavigateToPose",
                  "Navigation action type (nav2_msgs/action/NavigateToPose works too)."),
        ParamSpec("use_speech_with_feedback", False, "SpeechWithFeedback uses the bridge's action, not TTS."),
        ParamSpec("tick_thread_priority", 0, "SCHED_FIFO priority of the tick thread (1-99; 0 = normal "
                  "scheduling). Needs CAP_SYS_NICE or an rtprio limit; without it the thread runs normally.",
                  minimum=0, maximum=99),
        ParamSpec("print_tree", False, "Print the tree with statuses whenever a status changes (always in "
                  "verbose mode)."),
        ParamSpec("restart_when_done", False, "Start the mission again from the root after it ends."),
        ParamSpec("exit_when_done", False, "End the process when the mission ends (exit 0 on success, 3 on "
                  "failure), so a launch profile can end with the tour."),
        ParamSpec("output_dir", "", "Where tour_events.jsonl, transcript.txt and summary.txt go (empty: "
                  "$DEC_RUN_DIR; neither: not written)."),
    )

    def __init__(self, **kwargs: Any):
        super().__init__("behavior_controller", **kwargs)
        self.mission = None
        self.knowledge: Optional[KnowledgeManager] = None
        self.events_pub = None
        self.action_clients: dict[str, DecActionClient] = {}
        self.service_clients: dict[str, Any] = {}
        self.subs: list = []
        self.latest_msgs: dict[str, tuple[Any, float]] = {}
        self.loop: Optional[PeriodicThread] = None
        self.outcome: Optional[Status] = None
        self._changed = False
        self._lock = threading.Lock()
        self.tick_times: deque[float] = deque(maxlen=TICKS_KEPT)
        self.tick_durations: deque[float] = deque(maxlen=TICKS_KEPT)
        self.record: Optional[TourRecord] = None
        self.exit_code = 0

    # ------------------------------------------------------------------ lifecycle
    def acquire(self, params: dict[str, Any]) -> None:
        mission_path = resolve_config_path(params["scenario_specification"], "tour", (".xml",))
        env = resolve_config_path(params["environment_knowledge_base"], "tour", (".yaml",))
        culture = resolve_config_path(params["culture_knowledge_base"], "tour", (".yaml",))
        out = params["output_dir"] or os.environ.get("DEC_RUN_DIR", "")
        self.record = TourRecord(Path(out) if out else None)
        self.knowledge = KnowledgeManager.load(env, culture)
        for warning in self.knowledge.warnings:
            self.get_logger().warning(warning)
        context = TreeContext(observer=self._on_status, host=self, knowledge=self.knowledge)
        t0 = time.perf_counter()
        self.mission = MissionLoader(Registry(DEC_LIBRARY), context).load(mission_path, params["main_tree"])
        self.get_logger().info(f"mission {mission_path} ({len(self.mission.nodes())} nodes, tree "
                               f"'{self.mission.main_tree}') loaded in {(time.perf_counter() - t0) * 1000:.0f} ms")
        self._fill_blackboard(params["language"])
        self.events_pub = self.create_lifecycle_publisher(TourEvent, self.interface("tour_events"),
                                                          self.interface_qos("tour_events"))
        group = ReentrantCallbackGroup()
        for role, (logical, kind) in ACTIONS.items():
            self.action_clients[role] = DecActionClient(self, kind, self.interface(logical), callback_group=group)
        nav_type = get_interface(params["navigate_action_type"])
        self.navigate_type = nav_type
        self.action_clients["navigate"] = DecActionClient(self, nav_type, self.interface("navigate_action"),
                                                          callback_group=group)
        for role, (logical, kind) in SERVICES.items():
            self.service_clients[role] = self.create_client(kind, self.interface(logical), callback_group=group)

    def _fill_blackboard(self, language: str) -> None:
        """Phrases of the culture knowledge base as entries the mission can speak ({phrase_greeting},
        {utility_phrase_1}, ...) in the configured language."""
        for key, value in self.knowledge.blackboard_entries(language).items():
            self.mission.blackboard.set(key, value)

    def start(self) -> None:
        for role, (logical, kind) in TOPICS.items():
            self.subs.append(self.create_subscription(
                kind, self.interface(logical),
                lambda m, r=role: self.latest_msgs.__setitem__(r, (m, time.monotonic())),
                self.interface_qos(logical)))
        self.outcome = None
        self._priority_tried = False
        self.event("info", "behavior_controller", "mission_started", f"mission '{self.mission.main_tree}' started")
        self.loop = PeriodicThread(self.params["tick_rate"], self._tick, "behavior_tree",
                                   on_error=lambda e: self.get_logger().error(f"tick: {e}")).start()

    def stop(self) -> None:
        if self.loop is not None:
            self.loop.stop()
            self.loop = None
        if self.mission is not None:
            with self._lock:
                self.mission.root.halt()       # every running action is cancelled
        for sub in self.subs:
            self.destroy_subscription(sub)
        self.subs = []

    def release(self) -> None:
        for client in self.action_clients.values():
            client.destroy()
        for client in self.service_clients.values():
            self.destroy_client(client)
        self.action_clients, self.service_clients = {}, {}
        if self.events_pub is not None:
            self.destroy_lifecycle_publisher(self.events_pub)
            self.events_pub = None
        if self.record is not None:
            self.record.close()
            self.record = None
        self.mission = None

    # ------------------------------------------------------------------ ticking
    def _raise_tick_priority(self) -> None:
        """Real-time scheduling for the tick thread only (Linux: pid 0 is the calling thread), so a busy
        machine does not make the tree miss periods; refused without the privilege, which is fine."""
        priority = self.params["tick_thread_priority"]
        self._priority_tried = True
        if priority <= 0 or not hasattr(os, "sched_setscheduler"):
            return
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
            self.debug(f"tick thread at SCHED_FIFO priority {priority}")
        except (PermissionError, OSError) as exc:
            self.get_logger().info(f"tick thread keeps normal scheduling ({exc.strerror or exc}); grant an "
                                   f"rtprio limit for steadier ticks")

    def _tick(self) -> None:
        if not getattr(self, "_priority_tried", False):
            self._raise_tick_priority()
        with self._lock:
            if self.mission is None or self.outcome is not None:
                return
            started = time.monotonic()
            self.tick_times.append(started)
            status = self.mission.tick_once()        # re-ticks at once while a node asked for a wake-up
            self.tick_durations.append(time.monotonic() - started)
            if self._changed and (self.params["print_tree"] or self.verbose):
                self.get_logger().info("\n" + render_ascii(self.mission.root))
            self._changed = False
            if status in (Status.SUCCESS, Status.FAILURE):
                self.event("info" if status == Status.SUCCESS else "error", "behavior_controller",
                           "mission_finished", f"mission '{self.mission.main_tree}' ended with {status.name}",
                           status=status.name)
                if self.params["restart_when_done"]:
                    self.mission.root.halt()
                else:
                    self.outcome = status
                    if self.record is not None:
                        stats = tick_statistics(self.tick_times, self.tick_durations)
                        self.record.tick_stats = stats
                        for line in self.record.summary(status.name).splitlines():
                            self.get_logger().info(line)
                    if self.params["exit_when_done"]:
                        self.exit_code = 0 if status == Status.SUCCESS else 3
                        threading.Thread(target=self._exit, daemon=True).start()

    def _on_status(self, node: BtNode, old: Status, new: Status) -> None:
        self._changed = True
        self.event("debug", node.path, "status", f"{old.name} -> {new.name}", node_id=getattr(node, "node_id", ""),
                   old=old.name, new=new.name)

    # ------------------------------------------------------------------ the host the leaves use
    def _exit(self) -> None:
        time.sleep(0.2)              # let the last TourEvents go out
        self.context.try_shutdown()

    def event(self, level: str, source: str, event: str, message: str, **values: str) -> None:
        level = level if level in LEVELS else "info"
        line = self.record.add(level, source, event, message, values) if self.record is not None else None
        if line is None and (level != "debug" or self.verbose):
            line = f"[{event}] {source}: {message}"
        if line is not None:
            log_at(self.get_logger(), "info" if level == "debug" else level, line)   # debug shows as info
        if self.events_pub is None:
            return
        msg = TourEvent(level=level, source=source, event=event, message=message,
                        keys=list(values), values=[str(v) for v in values.values()])
        msg.header.stamp = self.get_clock().now().to_msg()
        try:
            self.events_pub.publish(msg)
        except Exception:        # the context is gone (shutting down): the record above still has it
            pass

    def send_goal(self, role: str, goal: Any) -> ActionCall:
        return ActionCall(self.action_clients[role], goal, server_timeout=self.params["server_timeout"])

    def call_service(self, role: str, request: Any) -> ServiceCall:
        # every service the mission calls is idempotent (set a mode, enable, stop): a request whose reply
        # was lost is sent again (dec_common.calls.ServiceCall resend_after)
        timeout = self.params["server_timeout"]
        return ServiceCall(self.service_clients[role], request, server_timeout=timeout, response_timeout=timeout,
                           resend_after=max(0.5, timeout / 4.0))

    def latest(self, role: str) -> tuple[Any, float]:
        return self.latest_msgs.get(role, (None, -1.0))

    def navigate_goal(self) -> Any:
        return self.navigate_type.Goal()

    @property
    def uses_speech_with_feedback(self) -> bool:
        return bool(self.params["use_speech_with_feedback"])


def tick_statistics(times: Sequence[float], durations: Sequence[float]) -> dict[str, Any]:
    """Tick period p50 / p99 / max and jitter (standard deviation), and tick duration p99, milliseconds;
    ``window_monotonic_s`` is the first and last tick's time.monotonic()."""
    import numpy as np
    if len(times) < 3:
        return {}
    periods = np.diff(np.asarray(times)) * 1000.0
    return {"ticks": len(times), "p50_ms": float(np.percentile(periods, 50)),
            "p99_ms": float(np.percentile(periods, 99)), "max_ms": float(periods.max()),
            "jitter_ms": float(periods.std()),
            "duration_p99_ms": float(np.percentile(np.asarray(durations) * 1000.0, 99)) if durations else 0.0,
            "window_monotonic_s": [times[0], times[-1]]}


def main(args: Optional[list[str]] = None) -> None:
    node = spin_node(BehaviorControllerNode, args, threads=4)
    sys.exit(getattr(node, "exit_code", 0))


if __name__ == "__main__":
    main()
