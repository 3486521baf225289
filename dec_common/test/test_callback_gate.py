"""CallbackGate: closed means nothing runs, close() waits for a callback in flight, and a callback that
closes the gate does not wait for itself."""
import threading
import time

from dec_common.callback_gate import CallbackGate


def test_closed_gate_runs_nothing_and_open_gate_passes_arguments_and_result():
    gate = CallbackGate()
    calls = []
    gated = gate.wrap(lambda x: calls.append(x) or x * 2)
    assert gated(1) is None and calls == []
    gate.open()
    assert gated(3) == 6 and calls == [3]
    assert gate.close() and not gate.is_open
    assert gated(4) is None and calls == [3]


def test_close_waits_for_the_callback_in_flight_then_refuses_new_ones():
    gate = CallbackGate()
    gate.open()
    entered, release, finished = threading.Event(), threading.Event(), []

    def slow():
        entered.set()
        release.wait(5.0)
        finished.append(True)

    worker = threading.Thread(target=gate.run, args=(slow,))
    worker.start()
    assert entered.wait(5.0)
    closer_result = []
    closer = threading.Thread(target=lambda: closer_result.append(gate.close(timeout=10.0)))
    closer.start()
    time.sleep(0.1)
    assert closer.is_alive() and not finished      # still waiting for slow()
    assert gate.run(lambda: finished.append("new")) is None
    release.set()
    closer.join(5.0)
    worker.join(5.0)
    assert closer_result == [True] and finished == [True]


def test_close_times_out_when_a_callback_never_leaves():
    gate = CallbackGate()
    gate.open()
    entered, release = threading.Event(), threading.Event()
    worker = threading.Thread(target=gate.run, args=(lambda: entered.set() or release.wait(5.0),))
    worker.start()
    assert entered.wait(5.0)
    assert gate.close(timeout=0.05) is False
    release.set()
    worker.join(5.0)


def test_a_callback_that_closes_the_gate_does_not_wait_for_itself():
    gate = CallbackGate()
    gate.open()
    assert gate.run(lambda: gate.close(timeout=1.0)) is True
    assert not gate.is_open
