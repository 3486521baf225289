"""animate_behavior: lifelike idle motion of arms, hands, legs and base, and the eye LED cascade."""
from __future__ import annotations

import threading
import time
from typing import Any, Optional

from builtin_interfaces.msg import Duration
from geometry_msgs.msg import Twist
from rclpy.callback_groups import ReentrantCallbackGroup
from sensor_msgs.msg import JointState
from std_msgs.msg import ColorRGBA
from std_srvs.srv import Trigger

from dec_common.action_server import DecActionServer
from dec_common.calls import ActionCall, DecActionClient
from dec_common.lifecycle_node import DecLifecycleNode, spin_node
from dec_common.on_demand import OnDemandSubscription
from dec_common.parameters import ParamSpec
from dec_common.paths import package_data_file
from dec_common.pepper import LED_GROUPS, led_target
from dec_common.periodic import PeriodicThread
from dec_interfaces.action import AnimateBehavior
from naoqi_bridge_msgs.action import RunLed
from naoqi_bridge_msgs.msg import FadeRGB, JointAnglesWithSpeed

from .animator import Animator, AnimatorSettings, led_cycle
from .limbs import MODES, load_limbs


class AnimateBehaviorNode(DecLifecycleNode):
    """/animate_behavior action, /animate_behavior/stop service, LED cascade through /naoqi_driver/fade_rgb."""

    PARAMETERS = (
        ParamSpec("led_enabled", True, "Run the eye LED cascade while animating."),
        ParamSpec("led_white_step", 0.06, "Delay between LED layers while brightening (s).", minimum=0.0, maximum=2.0),
        ParamSpec("led_dark_step", 0.04, "Delay between LED layers while darkening (s).", minimum=0.0, maximum=2.0),
        ParamSpec("led_fade_duration", 0.10, "Fade time of each LED layer (s).", minimum=0.0, maximum=2.0),
        ParamSpec("led_white_hold", 2.0, "Time all white before darkening (s).", minimum=0.0, maximum=30.0),
        ParamSpec("led_dark_pause", 0.2, "Time fully dark before the next cascade (s).", minimum=0.0, maximum=30.0),
        ParamSpec("gesture_update_rate", 30.0, "Animation loop rate (Hz).", minimum=1.0, maximum=100.0),
        ParamSpec("gesture_smoothing_factor", 0.15, "Exponential smoothing per tick toward the target.",
                  minimum=0.001, maximum=1.0),
        ParamSpec("gesture_motion_speed", 0.08, "ALMotion speed of the published joint commands.",
                  minimum=0.01, maximum=1.0),
        ParamSpec("gesture_interval_min", 2.5, "Shortest time between new random gestures (s).",
                  minimum=0.1, maximum=60.0),
        ParamSpec("gesture_interval_max", 4.5, "Longest time between new random gestures (s).",
                  minimum=0.1, maximum=60.0),
        ParamSpec("gesture_rotation_interval", 5.0, "Time between alternating base turns (s).",
                  minimum=0.5, maximum=120.0),
        ParamSpec("rotation_speed", 0.3, "Base turn speed (rad/s).", minimum=0.05, maximum=1.0),
        ParamSpec("rotation_angle_deg", 45.0, "Size of one base turn (degrees).", minimum=1.0, maximum=180.0),
        ParamSpec("base_command_interval", 0.2, "Time between velocity commands while a base turn runs (s); "
                  "nothing goes to the base between turns but one stop at each turn's end.",
                  minimum=0.02, maximum=0.9),
        ParamSpec("home_speed", 0.2, "Speed of the return to the home pose.", minimum=0.01, maximum=1.0),
        ParamSpec("feedback_rate", 2.0, "Action feedback rate (Hz).", minimum=0.1, maximum=30.0),
        ParamSpec("limbs_file", "", "Limb definitions (empty: the package's data/limbs.yaml)."),
        ParamSpec("seed", -1, "Random seed (-1: a new one every goal).", minimum=-1),
    )

    def __init__(self, **kwargs: Any):
        super().__init__("animate_behavior", **kwargs)
        self.joint_pub = self.cmd_pub = self.led_pub = self.server = self.stop_srv = self.led_client = None
        self.joint_sub = None
        self.loop: Optional[PeriodicThread] = None
        self.animator: Optional[Animator] = None
        self.current: dict[str, float] = {}
        self._lock = threading.Lock()
        self._led_stop = threading.Event()
        self._led_thread: Optional[threading.Thread] = None
        self._leds_wanted = False
        self._base_moving = False   # this node's last base command was a turn

    # ------------------------------------------------------------------ lifecycle
    def acquire(self, params: dict[str, Any]) -> None:
        if params["gesture_interval_min"] > params["gesture_interval_max"]:
            raise ValueError("gesture_interval_min must not exceed gesture_interval_max")
        self.data = load_limbs(params["limbs_file"] or package_data_file("animate_behavior", "data/limbs.yaml",
                                                                          __file__))
        self.joint_pub = self.create_lifecycle_publisher(JointAnglesWithSpeed, self.interface("joint_angles"),
                                                         self.interface_qos("joint_angles"))
        self.cmd_pub = self.create_lifecycle_publisher(Twist, self.interface("cmd_vel"), self.interface_qos("cmd_vel"))
        group = ReentrantCallbackGroup()
        self.server = DecActionServer(self, AnimateBehavior, self.interface("animate_behavior_action"),
                                      self._execute, validate=self._validate, preempt=True,
                                      feedback_period=1.0 / params["feedback_rate"], callback_group=group)
        self.stop_srv = self.create_service(Trigger, self.interface("animate_stop"), self._on_stop,
                                            callback_group=group)
        self.led_client = DecActionClient(self, RunLed, self.interface("run_led"), callback_group=group)
        self.led_pub = self.create_lifecycle_publisher(FadeRGB, self.interface("led_fade"),
                                                       self.interface_qos("led_fade"))
        self.settings = AnimatorSettings(
            update_rate=params["gesture_update_rate"], smoothing=params["gesture_smoothing_factor"],
            interval_min=params["gesture_interval_min"], interval_max=params["gesture_interval_max"],
            rotation_interval=params["gesture_rotation_interval"], rotation_speed=params["rotation_speed"],
            rotation_angle=params["rotation_angle_deg"] * 3.141592653589793 / 180.0,
            base_command_interval=params["base_command_interval"])

    def start(self) -> None:
        # the joints only while a goal runs (the animator starts from them): an idle 50 Hz subscription
        # costs more than the node
        self.joint_sub = OnDemandSubscription(self, JointState, self.interface("joint_states"), self._on_joints,
                                              self.interface_qos("joint_states"))
        self.loop = PeriodicThread(self.params["gesture_update_rate"], self._tick, "animate_behavior",
                                   on_error=lambda e: self.get_logger().error(f"animation tick: {e}")).start()
        if self.params["led_enabled"]:
            self._start_leds()   # the eye cascade runs from activate, whatever the body does

    def stop(self) -> None:
        self.server.stop_active()
        self._halt(go_home=False)
        self._stop_leds()
        if self.loop is not None:
            self.loop.stop()
            self.loop = None
        if self.joint_sub is not None:
            self.joint_sub.close()
            self.joint_sub = None

    def release(self) -> None:
        if self.server is not None:
            self.server.destroy()
        if self.stop_srv is not None:
            self.destroy_service(self.stop_srv)
        if self.led_client is not None:
            self.led_client.destroy()
        for pub in (self.joint_pub, self.cmd_pub, self.led_pub):
            if pub is not None:
                self.destroy_lifecycle_publisher(pub)
        self.joint_pub = self.cmd_pub = self.led_pub = self.server = self.stop_srv = self.led_client = None

    # ------------------------------------------------------------------ inputs
    def _on_joints(self, msg: JointState) -> None:
        self.current = dict(zip(msg.name, msg.position))

    @staticmethod
    def _validate(goal) -> Optional[str]:
        mode = goal.behavior_type.strip().lower() or "all"
        if mode not in MODES:
            return f"behavior_type '{goal.behavior_type}' is not one of {', '.join(MODES)}"
        if not 0.0 <= goal.selected_range <= 1.0:
            return f"selected_range {goal.selected_range} must be in 0..1"
        if goal.duration_seconds < 0:
            return f"duration_seconds {goal.duration_seconds} must be >= 0 (0 = until cancelled)"
        return None

    # ------------------------------------------------------------------ animation
    def _execute(self, ctx):
        joints = self.joint_sub
        if joints is None:
            return self._execute_goal(ctx)
        with joints.held(first_within=0.5):
            return self._execute_goal(ctx)

    def _execute_goal(self, ctx):
        goal = ctx.goal
        mode = goal.behavior_type.strip().lower() or "all"    # empty: everything
        seed = self.params["seed"] if self.params["seed"] >= 0 else None
        animator = Animator(self.data, mode, goal.selected_range, self.settings, time.monotonic(),
                            self.current, seed)
        with self._lock:
            self.animator = animator
        self.get_logger().info(f"animating '{mode}' (range {goal.selected_range:.2f}, "
                               f"{goal.duration_seconds or 'until cancelled'} s)")
        try:
            while not ctx.stop_requested:
                if mode == "home" and animator.at_home():
                    break
                if goal.duration_seconds and ctx.elapsed >= goal.duration_seconds:
                    break
                ctx.feedback(current_limb=animator.current_limb, gestures_completed=animator.gestures,
                             elapsed_time=float(ctx.elapsed), is_running=True)
                ctx.wait(0.05)
        finally:
            stopped = ctx.stop_requested
            with self._lock:
                if self.animator is animator:
                    self.animator = None
                    self._halt(go_home=False)
        ctx.feedback(force=True, current_limb=animator.current_limb, gestures_completed=animator.gestures,
                     elapsed_time=float(ctx.elapsed), is_running=False)
        message = "stopped" if stopped else ("home" if mode == "home" else "finished")
        return not stopped or mode == "home", message, {"total_duration": float(ctx.elapsed)}

    def _tick(self) -> None:
        with self._lock:
            animator = self.animator
            if animator is None or self.joint_pub is None:
                return
            names, angles, wz = animator.tick(time.monotonic())
        if names:
            self.joint_pub.publish(JointAnglesWithSpeed(joint_names=names, joint_angles=[float(a) for a in angles],
                                                        speed=float(self.params["gesture_motion_speed"])))
        if wz is not None:
            twist = Twist()
            twist.angular.z = float(wz)
            self.cmd_pub.publish(twist)
            self._base_moving = wz != 0.0

    def _halt(self, go_home: bool) -> None:
        """Stop motion now: stop the base if this node turned it, optionally send the home pose (the LED
        cascade is independent of the body and runs until deactivate)."""
        if self._base_moving and self.cmd_pub is not None and self.cmd_pub.is_activated:
            self.cmd_pub.publish(Twist())
        self._base_moving = False
        if go_home and self.joint_pub is not None and self.joint_pub.is_activated:
            names, angles = [], []
            for limb in self.data.limbs.values():
                names += list(limb.joints)
                angles += list(limb.home)
            self.joint_pub.publish(JointAnglesWithSpeed(joint_names=names, joint_angles=angles,
                                                        speed=float(self.params["home_speed"])))

    def _on_stop(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        active = self.server.active is not None
        self.server.stop_active()
        with self._lock:
            self.animator = None
        self._halt(go_home=True)
        response.success = True
        response.message = "animation stopped, returning home" if active else "no animation was running; sent home"
        return response

    # ------------------------------------------------------------------ LEDs
    def _start_leds(self) -> None:
        if self._led_thread is not None and self._led_thread.is_alive():
            return
        self._led_stop.clear()
        self._led_thread = threading.Thread(target=self._led_loop, daemon=True)
        self._led_thread.start()

    def _stop_leds(self) -> None:
        if self._led_thread is None:
            return
        self._led_stop.set()
        if self._led_thread is not threading.current_thread():
            self._led_thread.join(timeout=2.0)
        self._led_thread = None
        time.sleep(self.params["led_fade_duration"])   # the last fades sent end before the eyes go dark
        call = self._send_leds(LED_GROUPS["FaceLeds"], 0.0, 0.0)
        end = time.monotonic() + 1.0
        while call is not None and time.monotonic() < end and not call.poll().done:
            time.sleep(0.01)

    def _send_leds(self, leds, intensity: float, fade: float) -> Optional[ActionCall]:
        """One RunLed goal for a set of LEDs (a group name or their names joined by commas), for the final
        darkening that is waited for; the call, None when the server is not there."""
        if self.led_client is None or not self.led_client.server_is_ready():
            return None
        goal = RunLed.Goal(target=led_target(leds),
                           mode=RunLed.Goal.MODE_RGB_FADE if fade > 0 else RunLed.Goal.MODE_RGB,
                           color=ColorRGBA(r=intensity, g=intensity, b=intensity, a=1.0), duration=float(fade))
        call = ActionCall(self.led_client, goal, server_timeout=0.5)
        call.poll()   # sent now
        return call

    def _fade_leds(self, leds, intensity: float, fade: float) -> None:
        """One cascade step: a single fade message for all its LEDs, nothing waited for (a goal per step
        would cost the node and the bridge the goal, its status updates and result traffic)."""
        pub = self.led_pub
        if pub is None or not pub.is_activated:
            return
        seconds = int(fade)
        duration = Duration(sec=seconds, nanosec=min(999_999_999, int(round((fade - seconds) * 1e9))))
        pub.publish(FadeRGB(led_name=led_target(leds), color=ColorRGBA(r=intensity, g=intensity, b=intensity, a=1.0),
                            fade_duration=duration))

    def _led_loop(self) -> None:
        p = self.params
        steps, length = led_cycle(self.data.led_layers, p["led_white_step"], p["led_dark_step"],
                                  p["led_fade_duration"], p["led_white_hold"], p["led_dark_pause"])
        told = False
        while self.led_pub.get_subscription_count() == 0:
            if not told:
                self.get_logger().warning(f"nobody subscribes to {self.interface('led_fade')} yet (the bridge): "
                                          f"the LED cascade starts when it does")
                told = True
            if self._led_stop.wait(1.0):
                return
        while not self._led_stop.is_set():
            t0 = time.monotonic()
            for step in steps:
                if self._led_stop.wait(max(0.0, t0 + step.at - time.monotonic())):
                    return
                self._fade_leds(step.leds, step.intensity, step.fade)
            self._led_stop.wait(max(0.0, t0 + length - time.monotonic()))


def main(args: Optional[list[str]] = None) -> None:
    spin_node(AnimateBehaviorNode, args, threads=4)


if __name__ == "__main__":
    main()
