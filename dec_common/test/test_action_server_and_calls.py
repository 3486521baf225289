"""DecActionServer (validation with a message, pre-emption, cancel, feedback) and the polled calls."""
import gc
import threading
import time
import weakref

import pytest
from action_msgs.msg import GoalStatus
from rclpy.callback_groups import ReentrantCallbackGroup
from std_srvs.srv import Trigger

from dec_common.action_server import DecActionServer
from dec_common.calls import ActionCall, CallState, DecActionClient, ServiceCall
from dec_common.testing import RosHarness, wait_for
from dec_interfaces.action import Gesture


def validate(goal):
    if goal.gesture_duration < 0:
        return "gesture_duration must not be negative"
    return None


def execute(ctx):
    seconds = ctx.goal.gesture_duration / 1000.0
    while ctx.elapsed < seconds:
        ctx.feedback(elapsed_seconds=ctx.elapsed)
        if not ctx.wait(0.01):
            return False, "stopped", {"actual_duration_seconds": ctx.elapsed}
    return True, "done", {"actual_duration_seconds": ctx.elapsed}


@pytest.fixture
def setup():
    with RosHarness() as harness:
        server_node = harness.make_node("server")
        server = DecActionServer(server_node, Gesture, "/test_gesture", execute, validate=validate,
                                 feedback_period=0.02)
        client_node = harness.make_node("client")
        client = DecActionClient(client_node, Gesture, "/test_gesture")
        yield harness, server, client_node, client


def goal(ms):
    return Gesture.Goal(gesture_type="iconic", gesture_name="wave", gesture_duration=ms)


def test_success_with_feedback(setup):
    _, _, _, client = setup
    feedback = []
    call = ActionCall(client, goal(300), server_timeout=10.0, on_feedback=feedback.append)
    assert call.wait() is CallState.SUCCEEDED
    assert call.result.success and call.result.message == "done"
    assert call.result.actual_duration_seconds >= 0.3
    assert len(feedback) >= 3


def test_goals_sent_and_forgotten_are_freed_once_they_end(setup):
    """A goal sent with one poll and never looked at again (as animate_behavior's LED fades) leaves nothing
    behind in the client once the server has ended it."""
    _, _, _, client = setup
    assert wait_for(client.server_is_ready, 10.0)
    refs = []
    for _ in range(30):
        call = ActionCall(client, goal(10), server_timeout=5.0)
        assert call.poll() is CallState.PENDING
        refs.append(weakref.ref(call))
        del call
        time.sleep(0.02)

    def freed() -> bool:
        gc.collect()
        return not any(ref() is not None for ref in refs)

    assert wait_for(freed, 20.0, period=0.2), f"{sum(ref() is not None for ref in refs)} of 30 calls still held"


def test_finished_goals_are_kept_only_for_the_result_timeout():
    """A server holds a finished goal's result for result_timeout (its client has long had it), not rclpy's
    15 minutes: a server taking many short goals does not hold them all."""
    with RosHarness() as harness:
        server_node = harness.make_node("server")
        DecActionServer(server_node, Gesture, "/kept_gesture", execute, result_timeout=1.0)
        client = DecActionClient(harness.make_node("client"), Gesture, "/kept_gesture")
        call = ActionCall(client, goal(10), server_timeout=10.0)
        assert call.wait() is CallState.SUCCEEDED
        first = call._goal_handle.get_result_async()
        assert wait_for(first.done, 5.0) and first.result().status == GoalStatus.STATUS_SUCCEEDED

        def forgotten() -> bool:
            again = call._goal_handle.get_result_async()
            return wait_for(again.done, 2.0) and again.result().status == GoalStatus.STATUS_UNKNOWN

        assert wait_for(forgotten, 10.0, period=0.5)


def test_invalid_goal_is_aborted_with_the_reason(setup):
    _, _, _, client = setup
    call = ActionCall(client, goal(-5), server_timeout=10.0)
    assert call.wait() is CallState.FAILED
    assert call.result.success is False
    assert call.error == "gesture_duration must not be negative"


def test_new_goal_preempts_the_running_one(setup):
    _, _, _, client = setup
    first = ActionCall(client, goal(5000), server_timeout=10.0)
    assert wait_for(lambda: first.poll() is CallState.PENDING and first._goal_handle is not None, 10.0)
    second = ActionCall(client, goal(100), server_timeout=10.0)
    assert second.wait() is CallState.SUCCEEDED
    assert first.wait() is CallState.FAILED and first.result.message == "stopped"


def test_cancel(setup):
    _, _, _, client = setup
    call = ActionCall(client, goal(5000), server_timeout=10.0)
    assert wait_for(lambda: call.poll() is CallState.PENDING and call._goal_handle is not None, 10.0)
    call.cancel()
    assert call.wait() is CallState.CANCELED


def test_cancel_before_acceptance_reaches_the_server_without_more_polling(setup):
    """A behaviour-tree halt cancels a goal whose acceptance has not arrived yet and never polls again."""
    _, server, _, client = setup
    call = ActionCall(client, goal(5000), server_timeout=10.0)
    assert wait_for(lambda: client.server_is_ready(), 10.0)
    call.poll()                                   # sent; the goal response is still on its way
    assert call._goal_handle is None
    call.cancel()
    time.sleep(1.5)                               # nobody polls: the cancel must go out by itself
    assert not server._running                    # the 5 s goal is not executing any more
    assert call.wait() is CallState.CANCELED


def test_result_timeout_cancels(setup):
    _, _, _, client = setup
    call = ActionCall(client, goal(5000), server_timeout=10.0, result_timeout=0.3)
    assert call.wait() is CallState.TIMEOUT and "no result within" in call.error


def test_missing_servers_fail_fast_with_their_name(setup):
    harness, _, client_node, _ = setup
    missing_action = ActionCall(DecActionClient(client_node, Gesture, "/nobody_home"), goal(1), server_timeout=0.3)
    assert missing_action.wait() is CallState.UNAVAILABLE and "/nobody_home" in missing_action.error
    missing_service = ServiceCall(client_node.create_client(Trigger, "/no_service"), Trigger.Request(),
                                  server_timeout=0.3)
    assert missing_service.wait() is CallState.UNAVAILABLE and "/no_service" in missing_service.error


def test_service_call_succeeds(setup):
    harness, _, client_node, _ = setup
    server = harness.make_node("trigger_server")
    server.create_service(Trigger, "/poke", lambda req, resp: Trigger.Response(success=True, message="ok"))
    call = ServiceCall(client_node.create_client(Trigger, "/poke"), Trigger.Request(), server_timeout=10.0)
    assert call.wait() is CallState.SUCCEEDED and call.response.message == "ok"


def test_an_idempotent_service_call_is_sent_again_when_its_answer_is_late(setup):
    """resend_after: the first copy's answer is held back (as a reply lost to an unmatched reader would
    never come); the copy sent again answers and the call succeeds with it, within the response timeout."""
    harness, _, client_node, _ = setup
    server = harness.make_node("late_server")
    release, requests = threading.Event(), []

    def answer(_req, resp):
        requests.append(time.monotonic())
        if len(requests) == 1:
            release.wait(20.0)
            return Trigger.Response(success=True, message="first")
        return Trigger.Response(success=True, message="again")
    server.create_service(Trigger, "/late", answer, callback_group=ReentrantCallbackGroup())
    call = ServiceCall(client_node.create_client(Trigger, "/late"), Trigger.Request(), server_timeout=10.0,
                       response_timeout=20.0, resend_after=0.5)
    try:
        assert call.wait() is CallState.SUCCEEDED, call.error
    finally:
        release.set()
    assert call.response.message == "again" and call.sent == 2 and len(requests) == 2


def test_a_goal_lost_in_a_server_restart_fails_naming_the_server():
    """A server that is replaced while a goal runs (a crashed, respawned node) does not know the goal: the
    call notices within a few liveness periods instead of waiting for ever."""
    with RosHarness() as harness:
        server_node = harness.make_node("server")
        server = DecActionServer(server_node, Gesture, "/restarting", execute, feedback_period=0.02)
        client = DecActionClient(harness.make_node("client"), Gesture, "/restarting")
        call = ActionCall(client, goal(60_000), server_timeout=10.0, liveness_period=0.3)
        assert wait_for(lambda: call.poll() is CallState.PENDING and call._goal_handle is not None, 10.0)
        server.destroy()                                   # the old process's server is gone ...
        restarted_node = harness.make_node("server_again")
        DecActionServer(restarted_node, Gesture, "/restarting", execute)   # ... and a new one came up
        t0 = time.monotonic()
        assert wait_for(lambda: call.poll().done, 15.0), call.state
        assert call.state is CallState.FAILED
        assert "/restarting" in call.error and "lost the goal" in call.error
        assert time.monotonic() - t0 < 10.0


def test_a_goal_nobody_answers_fails_after_the_accept_timeout():
    with RosHarness() as harness:
        node = harness.make_node("client")
        client = DecActionClient(node, Gesture, "/silent")
        client.server_is_ready = lambda: True               # a server that is listed but never answers
        call = ActionCall(client, goal(100), server_timeout=1.0, accept_timeout=0.5)
        assert call.wait() is CallState.FAILED
        assert "/silent did not answer the goal" in call.error
