"""animate_behavior against the simulated Pepper: modes move only their limbs, LEDs cascade, stop goes home."""
import time

import pytest
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from dec_common.calls import ActionCall, CallState, DecActionClient, ServiceCall
from dec_common.pepper import GROUPS, REST_POSE
from dec_common.testing import NodeProcess, RosHarness, bring_up, wait_for
from dec_interfaces.action import AnimateBehavior

pytestmark = pytest.mark.process
ARMS = set(GROUPS["LArm"][:5] + GROUPS["RArm"][:5])
HANDS = {"LHand", "RHand"}


def test_animate_behavior_in_the_simulator(tmp_path):
    bridge_args = ["-p", "camera_fps:=0.0", "-p", "laser_rate:=0.0", "-p", f"output_dir:={tmp_path}"]
    with NodeProcess.module("naoqi_bridge.naoqi_bridge_node", ros_args=bridge_args) as bridge, \
            NodeProcess.module("animate_behavior.animate_behavior_node",
                               ros_args=["-p", "gesture_interval_min:=0.5", "-p", "gesture_interval_max:=0.8",
                                         "-p", "led_white_hold:=0.3"]) as animate, \
            RosHarness() as harness:
        node = harness.make_node("animate_probe")
        state = {"joints": None, "pose": None, "leds": None}
        node.create_subscription(JointState, "/joint_states", lambda m: state.__setitem__("joints", m), 10)
        node.create_subscription(Odometry, "/sim/robot_pose", lambda m: state.__setitem__("pose", m), 10)
        node.create_subscription(DiagnosticStatus, "/sim/leds", lambda m: state.__setitem__("leds", m), 10)
        cmd_vel = []
        node.create_subscription(Twist, "/cmd_vel", lambda m: cmd_vel.append(m), 50)
        bring_up(node, "/naoqi_bridge")
        lifecycle = bring_up(node, "/animate_behavior")
        assert wait_for(lambda: state["joints"] is not None and state["pose"] is not None, 20.0)

        def eyes_lit():
            return state["leds"] is not None and any(kv.value != "0.000 0.000 0.000" for kv in state["leds"].values
                                                     if kv.key.startswith("FaceLed"))

        # the eye LED cascade runs from activate, before any goal
        assert wait_for(eyes_lit, 10.0)
        client = DecActionClient(node, AnimateBehavior, "/animate_behavior")

        def angles():
            return dict(zip(state["joints"].name, state["joints"].position))

        def settle():
            """Wait until the last command of a previous goal has been reached: still for 0.8 s (a
            command still on its way under load must not count as stillness)."""
            last, still = angles(), 0
            for _ in range(100):
                time.sleep(0.2)
                now = angles()
                still = still + 1 if all(abs(now[j] - last[j]) < 1e-4 for j in now) else 0
                if still >= 4:
                    return
                last = now

        def moved_joints(goal, seconds):
            settle()
            before = angles()
            call = ActionCall(client, goal, server_timeout=10.0)
            assert wait_for(lambda: call.poll() is CallState.PENDING and call.feedback is not None, 10.0)
            time.sleep(seconds)
            after = angles()
            call.cancel()
            assert call.wait() in (CallState.CANCELED, CallState.FAILED)
            return {j for j in after if abs(after[j] - before[j]) > 0.005}, call

        moved, _ = moved_joints(AnimateBehavior.Goal(behavior_type="Hands", selected_range=1.0), 3.0)
        assert moved and moved <= HANDS, moved

        # a navigator-like publisher drives the base; animate_behavior without rotation leaves it alone,
        # through the goal and its end
        navigator = node.create_publisher(Twist, "/cmd_vel", 10)
        drive = Twist()
        drive.linear.x = 0.05
        timer = node.create_timer(0.1, lambda: navigator.publish(drive))
        cmd_vel.clear()
        call = ActionCall(client, AnimateBehavior.Goal(behavior_type="body", selected_range=1.0), server_timeout=10.0)
        assert wait_for(lambda: call.poll() is CallState.PENDING and call.feedback is not None, 10.0)
        time.sleep(2.0)
        call.cancel()
        assert call.wait() in (CallState.CANCELED, CallState.FAILED)
        time.sleep(0.5)
        node.destroy_timer(timer)
        assert len(cmd_vel) > 15 and all(m.linear.x == 0.05 for m in cmd_vel), \
            [m for m in cmd_vel if m.linear.x != 0.05][:3]
        time.sleep(1.5)    # the bridge's cmd_vel timeout stops the base

        moved, _ = moved_joints(AnimateBehavior.Goal(behavior_type="arms", selected_range=1.0), 3.0)
        assert moved and moved <= ARMS, moved
        assert not moved & set(GROUPS["Head"])

        # all: body and base; the LED cascade lights the eyes; a finite duration ends by itself
        theta0 = state["pose"].pose.pose.orientation.z
        time.sleep(0.3)
        cmd_vel.clear()
        call = ActionCall(client, AnimateBehavior.Goal(behavior_type="all", selected_range=0.8, duration_seconds=7),
                          server_timeout=10.0)
        assert wait_for(lambda: state["leds"] is not None and any(kv.value != "0.000 0.000 0.000"
                                                                  for kv in state["leds"].values), 8.0)
        assert call.wait() is CallState.SUCCEEDED and call.result.total_duration >= 7.0
        assert call.result.message == "finished" and call.feedback.gestures_completed >= 3
        assert abs(state["pose"].pose.pose.orientation.z - theta0) > 0.05   # the base turned
        # velocity only while turning (every base_command_interval), a stop at each turn's end, no zero flood
        turning = [m for m in cmd_vel if m.angular.z != 0.0]
        zeros = [m for m in cmd_vel if m.angular.z == 0.0]
        assert turning and len(turning) < 7.0 / 0.2 and len(zeros) <= 3, (len(turning), len(zeros))

        # stop: motion ends at once and the limbs go home
        call = ActionCall(client, AnimateBehavior.Goal(behavior_type="body", selected_range=1.0), server_timeout=10.0)
        assert wait_for(lambda: call.poll() is CallState.PENDING and call.feedback is not None, 10.0)
        time.sleep(2.0)
        stop = ServiceCall(node.create_client(Trigger, "/animate_behavior/stop"), Trigger.Request(),
                           server_timeout=10.0)
        assert stop.wait() is CallState.SUCCEEDED and stop.response.success
        assert call.wait() is CallState.FAILED and call.result.message == "stopped"
        assert wait_for(lambda: all(abs(angles()[j] - REST_POSE[j]) < 0.01 for j in ARMS | HANDS), 10.0)

        bad = ActionCall(client, AnimateBehavior.Goal(behavior_type="dance"), server_timeout=10.0)
        assert bad.wait() is CallState.FAILED and "is not one of all, body, hands" in bad.error

        # an empty behavior_type means all: the body moves and the base turns
        moved, _ = moved_joints(AnimateBehavior.Goal(behavior_type="", selected_range=1.0), 7.0)
        assert moved & ARMS and moved & {"WheelFL", "WheelFR", "WheelB"}, moved

        # deactivate stops the cascade: the eyes go dark and stay dark
        assert lifecycle.change_state("deactivate")
        assert wait_for(lambda: not eyes_lit(), 5.0)
        time.sleep(2.0)
        assert not eyes_lit()
        assert animate.alive() and bridge.alive()
