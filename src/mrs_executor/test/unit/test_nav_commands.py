"""The navigator's command gate: the last command is a stop, even while another thread is
still driving, and nothing non-finite or non-zero passes after it (issue 14)."""

import threading

from mrs_executor.navigation.commands import CommandGate


def test_close_publishes_one_stop_and_nothing_passes_after_it():
    sent = []
    gate = CommandGate(lambda v, w: sent.append((v, w)))
    assert gate.send(0.3, -0.5) and gate.send(float("nan"), 1.0)
    gate.close()
    gate.close()
    assert not gate.send(0.3, 0.0)
    assert sent == [(0.3, -0.5), (0.0, 0.0), (0.0, 0.0)], sent


def test_a_thread_still_driving_cannot_follow_the_last_stop():
    sent = []
    gate = CommandGate(lambda v, w: sent.append((v, w)))
    started = threading.Event()

    def drive():
        started.set()
        while gate.send(0.2, 0.1):
            pass
    thread = threading.Thread(target=drive)
    thread.start()
    started.wait(5)
    while len(sent) < 1000:
        pass
    gate.close()
    thread.join(5)
    assert not thread.is_alive()
    assert sent[-1] == (0.0, 0.0) and sent.count((0.0, 0.0)) == 1, sent[-3:]
    assert set(sent[:-1]) == {(0.2, 0.1)}
