"""The lifecycle base: parameter validation at configure, hook order, resource release, guarded services."""
import pytest
from lifecycle_msgs.msg import Transition
from rclpy.lifecycle import TransitionCallbackReturn
from rclpy.parameter import Parameter
from std_msgs.msg import String

from dec_common.heartbeat_node import HeartbeatNode
from dec_common.lifecycle_node import DecLifecycleNode
from dec_common.parameters import ParamSpec
from dec_common.testing import LifecycleClient, NodeProcess, RosHarness, wait_for


class RecordingNode(DecLifecycleNode):
    PARAMETERS = (
        ParamSpec("speed", 0.5, "Speed fraction.", minimum=0.0, maximum=1.0),
        ParamSpec("engine", "a", "Engine.", choices=("a", "b")),
        ParamSpec("names", [], "Names.", list_of=str),
        ParamSpec("explode", False, "Raise in acquire."),
    )

    def __init__(self, **kwargs):
        super().__init__("recorder", **kwargs)
        self.calls = []

    def acquire(self, params):
        self.calls.append("acquire")
        if params["explode"]:
            raise RuntimeError("boom")

    def start(self):
        self.calls.append("start")

    def stop(self):
        self.calls.append("stop")

    def release(self):
        self.calls.append("release")


@pytest.fixture
def harness():
    with RosHarness() as h:
        yield h


def make(harness, **overrides):
    params = [Parameter(k, value=v) for k, v in overrides.items()]
    return harness.add_node(RecordingNode(context=harness.context, parameter_overrides=params))


def test_declares_every_parameter_with_description(harness):
    node = make(harness)
    assert set(node.param_specs) == {"speed", "engine", "names", "explode", "verbose_mode",
                                   "interfaces_file", "interface_overrides"}
    descriptor = node.describe_parameter("speed")
    assert "Speed fraction." in descriptor.description and "[0.0, 1.0]" in descriptor.description
    assert node.get_parameter("names").type_ == Parameter.Type.STRING_ARRAY


def test_bad_value_fails_configure_naming_key_and_allowed_values(harness, caplog):
    node = make(harness, speed=3.0, engine="c")
    errors = []
    node.get_logger().error = errors.append  # capture what the operator would read
    assert node.trigger_configure() == TransitionCallbackReturn.FAILURE
    assert node.state_label == "unconfigured"
    text = " ".join(errors)
    assert "parameter 'speed'" in text and "in [0.0, 1.0]" in text
    assert "parameter 'engine'" in text and "one of 'a', 'b'" in text
    assert node.calls == []


def test_wrong_type_in_params_file_fails_configure_not_construction(harness):
    node = make(harness, speed="fast")
    assert node.trigger_configure() == TransitionCallbackReturn.FAILURE


def test_full_cycle_runs_hooks_in_order(harness):
    node = make(harness, speed=1)
    assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS
    assert node.params["speed"] == 1.0
    assert node.trigger_activate() == TransitionCallbackReturn.SUCCESS
    assert node.trigger_deactivate() == TransitionCallbackReturn.SUCCESS
    assert node.trigger_cleanup() == TransitionCallbackReturn.SUCCESS
    assert node.calls == ["acquire", "start", "stop", "release"]
    assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS  # configure again after cleanup
    assert node.trigger_shutdown() == TransitionCallbackReturn.SUCCESS
    assert node.calls[-2:] == ["acquire", "release"]


def test_failed_acquire_releases_and_can_retry(harness):
    node = make(harness, explode=True)
    assert node.trigger_configure() == TransitionCallbackReturn.FAILURE
    assert node.calls == ["acquire", "release"] and node.state_label == "unconfigured"
    node.set_parameters([Parameter("explode", value=False)])
    assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS


def test_runtime_parameter_update_is_validated(harness):
    node = make(harness)
    result = node.set_parameters([Parameter("speed", value=7.0)])[0]
    assert not result.successful and "parameter 'speed'" in result.reason
    assert node.set_parameters([Parameter("speed", value=0.25)])[0].successful


def test_in_process_heartbeat_publishes_only_while_active(harness):
    node = harness.add_node(HeartbeatNode(context=harness.context,
                                          parameter_overrides=[Parameter("rate_hz", value=50.0)]))
    probe = harness.make_node("probe")
    received = []
    probe.create_subscription(String, "/heartbeat/beat", lambda m: received.append(m.data), 10)
    assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS
    assert node.trigger_activate() == TransitionCallbackReturn.SUCCESS
    assert wait_for(lambda: len(received) >= 3, 10.0)
    node.trigger_deactivate()
    count = len(received)
    assert not wait_for(lambda: len(received) > count + 1, 0.5)


@pytest.mark.process
def test_heartbeat_process_driven_through_change_state():
    """A node on the base goes through every transition when driven from another process, and an
    invalid transition id does not kill it (rclpy 7.1.6 bug guard)."""
    with NodeProcess.module("dec_common.heartbeat_node",
                            ros_args=["-p", "rate_hz:=20.0", "-p", "message:=tick"]) as proc, \
            RosHarness() as harness:
        probe = harness.make_node("probe")
        beats = []
        probe.create_subscription(String, "/heartbeat/beat", lambda m: beats.append(m.data), 10)
        client = LifecycleClient(probe, "heartbeat")
        assert client.wait_for_services(15.0), proc.output()
        assert client.get_state() == "unconfigured"
        # invalid ids: unknown, and valid-but-not-available-now
        assert client.change_state(250) is False
        assert client.change_state(Transition.TRANSITION_ACTIVATE) is False
        assert proc.alive(), proc.output()
        assert client.change_state("configure")
        assert client.get_state() == "inactive"
        assert client.change_state("activate")
        assert client.get_state() == "active"
        assert wait_for(lambda: any(b.startswith("tick") for b in beats), 10.0), proc.output()
        assert client.change_state(99) is False and proc.alive()
        assert client.change_state("deactivate")
        assert client.change_state("cleanup")
        assert client.get_state() == "unconfigured"
        assert client.change_state("shutdown")
        assert client.get_state() == "finalized"
        assert proc.alive()
    assert proc.proc.returncode is not None


@pytest.mark.process
def test_bad_params_file_fails_configure_in_process(tmp_path):
    params = tmp_path / "params.yaml"
    params.write_text("heartbeat:\n  ros__parameters:\n    rate_hz: 500.0\n    mode: weird\n")
    with NodeProcess.module("dec_common.heartbeat_node", ros_args=["--params-file", str(params)]) as proc, \
            RosHarness() as harness:
        client = LifecycleClient(harness.make_node("probe"), "heartbeat")
        assert client.wait_for_services(15.0), proc.output()
        assert client.change_state("configure") is False
        assert client.get_state() == "unconfigured"
        assert wait_for(lambda: "parameter 'rate_hz'" in proc.output(), 5.0)
        assert "parameter 'mode'" in proc.output() and "one of 'normal', 'fail_configure'" in proc.output()
        assert proc.alive()


def test_assigning_an_rclpy_entity_list_is_refused(harness):
    node = make(harness)
    with pytest.raises(AttributeError, match="'_services' is rclpy's own list"):
        node._services = []
    node.my_services = []  # any other name is fine


def test_empty_list_in_a_params_file_is_an_empty_list(tmp_path):
    params = tmp_path / "p.yaml"
    params.write_text("recorder:\n  ros__parameters:\n    names: []\n")
    with RosHarness(args=["--ros-args", "--params-file", str(params)]) as harness:
        node = harness.add_node(RecordingNode(context=harness.context))
        assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS
        assert node.params["names"] == []
