"""Two robots in one ROS domain, each in its own namespace (config/launch/two_robots_sim.yaml): a goal to
/pepper1/gesture_execution moves only /pepper1's simulated arm and a goal to /pepper2 only /pepper2's, and
`dec graph check --namespace /pepper1` finds that robot's graph complete."""
import subprocess
import sys
import time

import pytest
from sensor_msgs.msg import JointState

from dec_common.calls import ActionCall, CallState, DecActionClient
from dec_common.qos import RELIABLE_SENSOR_QOS
from dec_common.testing import NodeProcess, RosHarness, ros_env, wait_for
from dec_interfaces.action import Gesture

pytestmark = pytest.mark.process
ROBOTS = ("pepper1", "pepper2")
JOINT = "RShoulderPitch"


def wave():
    return Gesture.Goal(gesture_type="iconic", gesture_name="wave", gesture_duration=2500)


def test_two_namespaced_robots_do_not_cross_talk(tmp_path):
    command = [sys.executable, "-m", "dec_launch.cli", "launch", "two_robots_sim", "--quiet", "--run-dir",
               str(tmp_path / "run")]
    with NodeProcess(command) as launch, RosHarness() as harness:
        assert wait_for(lambda: "all 4 nodes up" in launch.output(), 90.0), launch.output()[-3000:]
        probe = harness.make_node("probe")
        angles = {robot: [] for robot in ROBOTS}
        for robot in ROBOTS:
            probe.create_subscription(
                JointState, f"/{robot}/joint_states",
                lambda m, r=robot: angles[r].append(dict(zip(m.name, m.position)).get(JOINT)), RELIABLE_SENSOR_QOS)
        clients = {robot: DecActionClient(probe, Gesture, f"/{robot}/gesture_execution") for robot in ROBOTS}
        assert wait_for(lambda: all(angles.values()), 20.0), "no joint states from one of the robots"

        for mover, still in (("pepper1", "pepper2"), ("pepper2", "pepper1")):
            for robot in ROBOTS:
                angles[robot].clear()
            call = ActionCall(clients[mover], wave(), server_timeout=20.0)
            assert call.wait() is CallState.SUCCEEDED, call.error
            time.sleep(0.3)
            moved = max(angles[mover]) - min(angles[mover])
            other = max(angles[still]) - min(angles[still])
            assert moved > 0.5, f"{mover}'s arm did not wave ({moved:.2f} rad)"
            assert other < 0.02, f"{still}'s arm moved with {mover}'s goal ({other:.3f} rad)"

        graph = subprocess.run([sys.executable, "-m", "dec_launch.cli", "graph", "check", "--profile",
                                "two_robots_sim", "--namespace", "/pepper1"],
                               capture_output=True, text=True, timeout=90, env=ros_env())
        assert graph.returncode == 0, graph.stdout[-3000:] + graph.stderr[-1000:]
        assert "present" in graph.stdout and "/pepper1/joint_states" in graph.stdout
        assert "/pepper2/" not in graph.stdout       # the other robot is not this one's graph
