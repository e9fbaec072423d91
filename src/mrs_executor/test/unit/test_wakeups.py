"""Sleepers on a ticking clock (`mrs_executor.wakeups`): a tick wakes only those due."""

import threading

from mrs_executor.wakeups import Wakeups


def test_a_tick_wakes_only_the_sleepers_it_reached_in_deadline_order():
    w = Wakeups()
    woken = []
    for deadline in (0.3, 0.1, 0.2, 0.1):
        w.add(deadline, lambda d=deadline: woken.append(d))
    assert w.tick(0.05) == 0 and woken == []
    assert w.tick(0.15) == 2 and woken == [0.1, 0.1]
    assert w.tick(0.3) == 2 and woken == [0.1, 0.1, 0.2, 0.3]
    assert len(w) == 0 and w.now == 0.3


def test_a_periodic_sleeper_is_woken_once_per_period_not_once_per_tick():
    """100 ticks of 10 ms; a sleeper that waits 0.1 s each time is woken 10 times."""
    w = Wakeups()
    wakes = []

    def sleep_again():
        wakes.append(round(w.now, 2))
        w.add(w.now + 0.1 - 1e-9, sleep_again)

    w.add(0.1 - 1e-9, sleep_again)
    total = sum(w.tick(k / 100) for k in range(1, 101))
    assert total == 10 and wakes == [round(0.1 * k, 2) for k in range(1, 11)], wakes


def test_a_deadline_already_reached_wakes_at_once():
    w = Wakeups()
    w.tick(2.0)
    woken = []
    w.add(1.5, lambda: woken.append("late"))
    w.add(2.0, lambda: woken.append("now"))
    assert woken == ["late", "now"] and len(w) == 0


def test_a_clock_that_goes_back_wakes_everyone_and_wake_all_too():
    w = Wakeups()
    w.tick(5.0)
    woken = []
    w.add(6.0, lambda: woken.append(6.0))
    w.add(9.0, lambda: woken.append(9.0))
    assert w.tick(1.0) == 2 and sorted(woken) == [6.0, 9.0] and w.now == 1.0
    w.add(3.0, lambda: woken.append("shutdown"))
    w.wake_all()
    assert woken[-1] == "shutdown" and len(w) == 0


def test_sleepers_on_other_threads_are_released_by_the_ticking_thread():
    w = Wakeups()
    events = [threading.Event() for _ in range(4)]
    for k, ev in enumerate(events):
        threading.Thread(target=w.add, args=(0.1 * (k + 1), ev.set)).start()
    while len(w) < 4:
        threading.Event().wait(0.001)
    w.tick(0.25)
    assert [ev.wait(1.0) for ev in events[:2]] == [True, True]
    assert [ev.is_set() for ev in events[2:]] == [False, False]
