"""DecExecutor (inline subscriptions, pooled blocking work) and OnDemandSubscription (held while needed)."""
import threading
import time

from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.exceptions import InvalidHandle
from std_msgs.msg import String
from std_srvs.srv import Trigger

from dec_common.calls import CallState, ServiceCall
from dec_common.on_demand import OnDemandSubscription
from dec_common.testing import RosHarness, wait_for


def test_subscriptions_run_inline_and_blocking_services_do_not_stall_them():
    with RosHarness() as harness:
        node = harness.make_node("exec_test")
        got, threads = [], set()
        release = threading.Event()

        def on_msg(msg):
            got.append(msg.data)
            threads.add(threading.current_thread().name)

        def slow(_req, resp):          # blocks a pool thread, never the spinning one
            release.wait(10.0)
            resp.success = True
            return resp

        node.create_subscription(String, "/exec_test/topic", on_msg, 10)
        node.create_service(Trigger, "/exec_test/slow", slow, callback_group=ReentrantCallbackGroup())
        pub = node.create_publisher(String, "/exec_test/topic", 10)
        call = ServiceCall(node.create_client(Trigger, "/exec_test/slow"), Trigger.Request(), server_timeout=10.0)
        assert wait_for(lambda: call.poll() is not None and call.sent == 1, 15.0)
        assert wait_for(lambda: (pub.publish(String(data="x")), len(got) >= 3)[1], 15.0, period=0.05), \
            "subscriptions stalled while a service callback blocked"
        release.set()
        assert wait_for(lambda: call.poll().done, 15.0)
        assert call.response.success
        assert harness.executor.inline_calls >= 3 and harness.executor.pool_calls >= 1
        assert threads == {harness._thread.name}, f"subscription ran in {threads}, not the spinning thread"


def test_the_pool_threads_start_with_the_executor():
    """A node's threads do not grow with use: all pool threads exist before any callback ran, and callbacks
    that overlap as much as the pool allows start no thread."""
    with RosHarness(threads=4) as harness:
        assert len(harness.executor._executor._threads) == 4
        node = harness.make_node("pool_test")
        together = threading.Barrier(4, timeout=30.0)

        def overlapping(_req, resp):   # returns only once four calls run at the same time
            together.wait()
            resp.success = True
            return resp

        node.create_service(Trigger, "/pool_test/overlap", overlapping, callback_group=ReentrantCallbackGroup())
        clients = [node.create_client(Trigger, "/pool_test/overlap") for _ in range(4)]
        threads = {t.ident for t in threading.enumerate()}
        calls = [ServiceCall(client, Trigger.Request(), server_timeout=30.0, response_timeout=60.0)
                 for client in clients]
        assert wait_for(lambda: all([call.poll().done for call in calls]), 60.0)      # sent together
        assert all(call.state is CallState.SUCCEEDED and call.response.success for call in calls), \
            [call.error for call in calls]
        assert {t.ident for t in threading.enumerate()} == threads
        assert len(harness.executor._executor._threads) == 4


def test_on_demand_subscription_exists_only_while_held():
    with RosHarness() as harness:
        node = harness.make_node("on_demand_test")
        pub = node.create_publisher(String, "/on_demand_test/topic", 10)
        latest = {}
        sub = OnDemandSubscription(node, String, "/on_demand_test/topic", lambda m: latest.update(v=m.data), 10)
        assert not sub.subscribed and pub.get_subscription_count() == 0
        stop = threading.Event()

        def publish():
            while not stop.is_set():
                pub.publish(String(data=str(time.monotonic())))
                time.sleep(0.02)

        feeder = threading.Thread(target=publish, daemon=True)
        feeder.start()
        try:
            with sub.held():
                with sub.held(first_within=10.0):       # nested holds share the subscription
                    assert "v" in latest, "no first message within the wait"
                assert sub.subscribed
            assert not sub.subscribed
            assert wait_for(lambda: pub.get_subscription_count() == 0, 10.0)
            sub.acquire()
            sub.close()
            assert not sub.subscribed
        finally:
            stop.set()
            feeder.join(2.0)



def test_a_wait_spoilt_by_a_destroyed_entity_is_built_again():
    """An entity destroyed by another thread while the wait set is built (an on-demand subscription released
    by a goal's thread) makes rclpy raise InvalidHandle there; the executor waits again instead of ending
    the node's spin."""
    with RosHarness() as harness:
        node = harness.make_node("spoilt_wait")
        got = []
        node.create_subscription(String, "/spoilt_wait/topic", got.append, 10)
        pub = node.create_publisher(String, "/spoilt_wait/topic", 10)
        executor = harness.executor
        wait = executor.wait_for_ready_callbacks
        spoilt = []

        def spoil_once(*args, **kwargs):
            if not spoilt:
                spoilt.append(True)
                raise InvalidHandle("cannot use Destroyable because destruction was requested")
            return wait(*args, **kwargs)

        executor.wait_for_ready_callbacks = spoil_once
        assert wait_for(lambda: (pub.publish(String(data="x")), len(got) >= 3)[1], 15.0, period=0.05), \
            "the executor stopped spinning after a wait raised InvalidHandle"
        assert spoilt and executor.rebuilt_waits == 1


def test_a_polled_subscription_wakes_no_callback_and_hands_over_every_message_on_poll():
    from rclpy.qos import QoSProfile

    with RosHarness() as harness:
        node = harness.make_node("polled_test")
        got = []
        polled = OnDemandSubscription(node, String, "/polled_test/topic", lambda m: got.append(m.data),
                                      QoSProfile(depth=2), polled=True, depth=20)
        assert polled.qos.depth == 20 and polled.poll() == 0          # not subscribed: nothing to take
        polled.acquire()
        pub = node.create_publisher(String, "/polled_test/topic", 10)
        assert wait_for(lambda: pub.get_subscription_count() == 1, 15.0)
        for i in range(5):
            pub.publish(String(data=str(i)))
        time.sleep(1.0)
        assert got == [], "the executor ran a polled subscription's callback"
        assert wait_for(lambda: (polled.poll(), len(got) == 5)[1], 10.0), got
        assert got == ["0", "1", "2", "3", "4"] and polled.received
        assert polled.poll() == 0
        polled.close()
        assert not polled.subscribed and polled.poll() == 0
