"""Every dec CLI verb against a running test node (in-process calls of main(), plus two processes)."""
import os
import signal
import sys
from pathlib import Path

import pytest
from std_msgs.msg import String

from dec_common.testing import NodeProcess, RosHarness, wait_for
from dec_launch import cli

FIXTURE = str(Path(__file__).with_name("fixture_node.py"))


@pytest.fixture(scope="module")
def module_domain():
    base = int(os.environ.get("ROS_DOMAIN_ID", "42"))
    return 10 + (base + 45) % 90


@pytest.fixture(autouse=True)
def isolated_ros_domain(monkeypatch, module_domain):
    """All tests of this module share one domain with the module's fixture node."""
    monkeypatch.setenv("ROS_DOMAIN_ID", str(module_domain))


@pytest.fixture(scope="module")
def fixture_node(module_domain):
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("ROS_DOMAIN_ID", str(module_domain))
        with NodeProcess([sys.executable, FIXTURE, "--ros-args", "-p", "rate_hz:=10.0"]) as proc:
            yield proc


def run(capsys, *argv):
    code = cli.main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_01_lifecycle_verbs(fixture_node, capsys):
    code, out, _ = run(capsys, "lifecycle", "nodes")
    assert code == 0 and "/fixture" in out.split(), fixture_node.output()
    assert run(capsys, "lifecycle", "get", "/fixture")[1].strip() == "unconfigured"
    code, out, _ = run(capsys, "lifecycle", "list", "/fixture")
    assert "- configure [1]\n\tStart: unconfigured\n\tGoal: configuring" in out
    code, out, err = run(capsys, "lifecycle", "set", "/fixture", "activate")
    assert code == 1 and "unknown transition 'activate' from state unconfigured" in err
    assert run(capsys, "lifecycle", "set", "/fixture", "configure")[1].strip() == "Transitioning successful"
    assert run(capsys, "lifecycle", "set", "/fixture", "activate")[0] == 0
    assert run(capsys, "lifecycle", "get", "/fixture")[1].strip() == "active"


def test_02_node_verbs(fixture_node, capsys):
    code, out, _ = run(capsys, "node", "list", "--spin-time", "10")
    assert code == 0 and "/fixture" in out.split()
    code, out, _ = run(capsys, "node", "info", "/fixture", "--spin-time", "10")
    assert "/fixture/chatter: std_msgs/msg/String" in out
    assert "/fixture/set_enabled: std_srvs/srv/SetBool" in out
    assert "Action Servers:\n    /fixture/animate: dec_interfaces/action/AnimateBehavior" in out
    assert run(capsys, "node", "info", "/nobody")[0] == 1


def test_03_topic_verbs(fixture_node, capsys):
    code, out, _ = run(capsys, "topic", "list", "-t", "--spin-time", "10")
    assert "/fixture/chatter [std_msgs/msg/String]" in out
    code, out, _ = run(capsys, "topic", "info", "/fixture/chatter", "-v")
    assert "Type: std_msgs/msg/String" in out and "Publisher count: 1" in out and "Node name: fixture" in out
    code, out, _ = run(capsys, "topic", "echo", "/fixture/chatter", "--once")
    assert code == 0 and "data: hello\n---" in out
    code, out, _ = run(capsys, "topic", "echo", "/fixture/chatter", "std_msgs/msg/String", "--times", "2",
                       "--field", "data")
    assert out.count("hello") == 2
    code, out, _ = run(capsys, "topic", "hz", "/fixture/chatter", "--duration", "2.5")
    rates = [float(line.split(":")[1]) for line in out.splitlines() if line.startswith("average rate")]
    assert rates and 7.0 < rates[-1] < 13.0, out

    with RosHarness() as harness:
        got = []
        harness.make_node("listener").create_subscription(String, "/cli_test", lambda m: got.append(m.data), 10)
        code, out, _ = run(capsys, "topic", "pub", "/cli_test", "std_msgs/msg/String", "{data: hi there}",
                           "--once")
        assert code == 0 and "publishing #1" in out
        assert wait_for(lambda: got == ["hi there"], 5.0), got
        code, out, _ = run(capsys, "topic", "pub", "/cli_test", "std_msgs/msg/String", "{data: r}",
                           "--rate", "20", "--times", "3")
        assert wait_for(lambda: got.count("r") == 3, 5.0)
    code, _, err = run(capsys, "topic", "pub", "/cli_test", "std_msgs/msg/String", "{daat: x}", "--once")
    assert code == 1 and "unknown field 'daat' in std_msgs/msg/String (fields: data)" in err
    code, _, err = run(capsys, "topic", "pub", "/cli_test", "std_msgs/msg/Nope", "{}", "--once")
    assert code == 1 and "no msg named 'Nope'" in err


def test_04_service_verbs(fixture_node, capsys):
    code, out, _ = run(capsys, "service", "list", "-t", "--spin-time", "10")
    assert "/fixture/set_enabled [std_srvs/srv/SetBool]" in out and "/fixture/change_state" in out
    assert run(capsys, "service", "type", "/fixture/set_enabled")[1].strip() == "std_srvs/srv/SetBool"
    code, out, _ = run(capsys, "service", "call", "/fixture/set_enabled", "std_srvs/srv/SetBool", "{data: true}")
    assert code == 0 and "response:\nsuccess: true\nmessage: enabled=True" in out
    code, _, err = run(capsys, "service", "call", "/fixture/set_enabled", "std_srvs/srv/SetBool", "{data: 7}")
    assert code == 1 and "field 'data' expects a boolean" in err


def test_05_action_verbs(fixture_node, capsys):
    code, out, _ = run(capsys, "action", "list", "-t", "--spin-time", "10")
    assert "/fixture/animate [dec_interfaces/action/AnimateBehavior]" in out
    code, out, _ = run(capsys, "action", "info", "/fixture/animate", "--spin-time", "10")
    assert "Action servers: 1\n    /fixture" in out
    code, out, _ = run(capsys, "action", "send_goal", "/fixture/animate", "dec_interfaces/action/AnimateBehavior",
                       "{behavior_type: arms, duration_seconds: 1}", "--feedback")
    assert code == 0, out
    assert "Goal accepted with ID" in out and "Feedback:" in out and "current_limb: arms" in out
    assert "message: finished" in out and "Goal finished with status: SUCCEEDED" in out
    code, out, _ = run(capsys, "action", "send_goal", "/fixture/animate", "dec_interfaces/action/AnimateBehavior",
                       "{behavior_type: dance}")
    assert code == 1 and "unknown behavior_type 'dance'" in out and "status: ABORTED" in out


def test_06_param_verbs(fixture_node, capsys):
    code, out, _ = run(capsys, "param", "list", "/fixture")
    assert "  greeting" in out and "  verbose_mode" in out
    assert run(capsys, "param", "get", "/fixture", "rate_hz")[1].strip() == "Double value is: 10.0"
    assert run(capsys, "param", "set", "/fixture", "greeting", "bonjour")[1].strip() == "Set parameter successful"
    code, out, _ = run(capsys, "topic", "echo", "/fixture/chatter", "--once")
    assert "data: bonjour" in out
    code, out, _ = run(capsys, "param", "set", "/fixture", "rate_hz", "500.0")
    assert code == 1 and "parameter 'rate_hz': above the maximum" in out
    code, out, _ = run(capsys, "param", "dump", "/fixture")
    assert out.startswith("/fixture:\n  ros__parameters:\n") and "greeting: bonjour" in out
    assert "limits:\n    - 0.1\n    - 0.2" in out


def test_07_interface_verbs(capsys):
    code, out, _ = run(capsys, "interface", "list")
    assert "    dec_interfaces/action/Gesture" in out and "    std_msgs/msg/String" in out
    code, out, _ = run(capsys, "interface", "show", "dec_interfaces/msg/FaceDetection")
    assert "Face[] faces" in out and "\tstring label_id" in out and "\tbuiltin_interfaces/Time stamp" in out
    assert run(capsys, "interface", "show", "dec_interfaces/msg/Nope")[0] == 1


@pytest.mark.process
def test_08_send_goal_ctrl_c_cancels(fixture_node):
    with NodeProcess([sys.executable, "-m", "dec_launch.cli", "action", "send_goal", "/fixture/animate",
                      "dec_interfaces/action/AnimateBehavior", "{behavior_type: all, duration_seconds: 0}",
                      "-f"]) as proc:
        assert wait_for(lambda: "Goal accepted" in proc.output(), 20.0), proc.output()
        proc.signal(signal.SIGINT)
        assert wait_for(lambda: not proc.alive(), 40.0), proc.output()[-3000:]
        assert proc.proc.returncode == 130
        assert "Goal canceled." in proc.output()


@pytest.mark.process
def test_09_run_verb(capsys):
    with NodeProcess([sys.executable, "-m", "dec_launch.cli", "run", "dec_common", "heartbeat", "--ros-args",
                      "-r", "__node:=runner"]) as proc:
        # a loaded machine may take long to start the node and to discover it: one bounded wait for its
        # lifecycle services (a `lifecycle nodes` begins discovery anew each time and stops as soon as the
        # graph looks settled, which on a loaded machine can be before the new node's services came)
        code, out, err = run(capsys, "lifecycle", "get", "/runner", "--timeout", "90")
        assert code == 0 and out.strip() == "unconfigured", (out, err, proc.output())
    code, _, err = run(capsys, "run", "dec_common", "nope")
    assert code == 1 and "has no executable 'nope'" in err


def test_10_every_verb_module_is_registered_and_in_help(capsys):
    """A verb module and its line in VERBS go together (./dec routes by the module file); --help lists each."""
    verbs_dir = Path(cli.__file__).with_name("verbs")
    modules = sorted(p.stem for p in verbs_dir.glob("*.py") if not p.stem.startswith("_"))
    assert modules == sorted(cli.VERBS)
    with pytest.raises(SystemExit) as exit_info:
        cli.main(["--help"])
    assert exit_info.value.code == 0
    out = capsys.readouterr().out
    for name, module in cli.verb_modules().items():
        assert callable(module.add_arguments) and callable(module.main), name
        assert f"    {name}" in out and module.HELP in out and module.USAGE in out, name
    assert "  dec run PKG EXEC [args]            dec launch PROFILE [--set node.param=value]\n" in out


def test_11_usage_errors_exit_2(capsys):
    for argv in (["topic"], ["nosuchverb"], ["bag", "play"]):
        with pytest.raises(SystemExit) as exit_info:
            cli.main(argv)
        assert exit_info.value.code == 2, argv
    assert "invalid choice: 'nosuchverb'" in capsys.readouterr().err


def test_12_launch_refuses_a_transition_timeout_that_is_not_positive(capsys):
    assert cli.main(["launch", "heartbeat_trio", "--transition-timeout", "0"]) == 1
    assert "--transition-timeout must be positive, got 0.0" in capsys.readouterr().err
