"""Sleepers on a clock that advances in ticks, woken only when their deadline comes.

rospy sleeps on simulated time by waiting on one condition that every `/clock` message
notifies, so each sleeping thread of a process (a `rospy.Timer`, a `rospy.Rate` loop,
actionlib's status timer) wakes at every tick of the clock, finds that its time has not
come and sleeps again: about 50 us of CPU per sleeper per tick, at 100 ticks a simulated
second (docs/missions.md, "Mission speed"). `Wakeups` keeps the deadlines in a heap
instead: a tick wakes only the sleepers whose deadline it has reached, and all of them
when the clock moved backwards (a restarted simulator), so that they start over from the
new time. The ROS binding is `ros_clock`; this module is pure.
"""

from __future__ import annotations

import heapq
import itertools
import threading
from collections.abc import Callable


class Wakeups:
    """Deadlines on the clock (in its unit: `ros_clock` gives integer nanoseconds, so
    that periods add up exactly) with the function that wakes each sleeper.

    `add(deadline, wake)` calls `wake()` once: at the first `tick(now)` with `now >=
    deadline`, at a tick that moves the clock backwards, at `wake_all()`, or at once
    when the last tick has already reached the deadline. The wake functions run on the
    thread that ticks, outside the lock, and must be quick (setting an event)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._heap: list[tuple[float, int, Callable[[], None]]] = []
        self._order = itertools.count()
        self.now: float | None = None        # the time of the last tick

    def __len__(self) -> int:
        with self._lock:
            return len(self._heap)

    def add(self, deadline: float, wake: Callable[[], None]) -> None:
        """Wake the caller through `wake` when the clock reaches `deadline`."""
        with self._lock:
            if self.now is None or deadline > self.now:
                heapq.heappush(self._heap, (deadline, next(self._order), wake))
                return
        wake()

    def tick(self, now: float) -> int:
        """The clock reads `now`: wake the sleepers that are due (every one if the
        clock went back). Returns how many were woken."""
        with self._lock:
            went_back = self.now is not None and now < self.now
            self.now = now
            if went_back:
                due = [entry[2] for entry in self._heap]
                self._heap.clear()
            else:
                due = []
                while self._heap and self._heap[0][0] <= now:
                    due.append(heapq.heappop(self._heap)[2])
        for wake in due:
            wake()
        return len(due)

    def wake_all(self) -> None:
        """Wake every sleeper (at shutdown)."""
        with self._lock:
            due = [entry[2] for entry in self._heap]
            self._heap.clear()
        for wake in due:
            wake()
