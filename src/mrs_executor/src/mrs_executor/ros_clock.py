"""Timers and rates that sleep on the simulated clock without waking at every tick.

    from mrs_executor import ros_clock
    ros_clock.timer(0.1, callback)          # like rospy.Timer(rospy.Duration(0.1), callback)
    rate = ros_clock.Rate(10.0)             # like rospy.Rate(10.0)
    rate.sleep()
    ros_clock.status_on_clock(server)       # an actionlib server's status timer, the same
    ros_clock.follow_tf("tf", "R1/base_link")   # the process's time from odometry, not /clock

Under `/use_sim_time`, rospy wakes every thread sleeping on ROS time at every `/clock`
message, about 50 us of CPU per sleeper per tick: the navigator had four such threads
(its control loop, its costmap timer and the status timers of its two action servers)
and the executor two, each woken 100 times a simulated second (docs/missions.md,
"Mission speed"). Here the process's sleepers share one callback on rospy's own
`/clock` subscription (one connection, each message deserialized once), which wakes a
sleeper only when its deadline has come (`wakeups.Wakeups`); a clock that moves
backwards wakes them all and they start over from the new time (rospy's `Timer` would
raise in its thread). On the wall clock these are rospy's own `Timer` and `Rate`.

Callbacks get a `rospy.timer.TimerEvent` and run on the timer's own thread, as with
rospy. The process has one clock (`/clock` is one per process), made at the first use
after `rospy.init_node`.

`follow_tf` makes the process take its simulated time from the stamps of the robot's
odometry transform (`R1/odom -> R1/base_link`, which the simulator bridge publishes at
its `~odom_rate` with the simulated time of the step) on a tf topic the process reads
anyway, instead of `/clock`: rospy's `/clock` subscription is dropped, and each such
transform sets ROS time (as rospy's `/clock` callback does) and wakes the sleepers that
are due. A robot's navigator and executor then get no `/clock` message at all, 100 a
simulated second, for time in steps of the odometry's period (20 ms at 50 Hz) instead of
the clock's (10 ms); the C++ localizer does the same (docs/missions.md, "Mission speed").
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import Any

import rospy
from rosgraph_msgs.msg import Clock
from tf2_msgs.msg import TFMessage

from mrs_synthesis.node_edge import drop_rospy_clock

from .wakeups import Wakeups

_POLL = 0.5         # [s of wall time] how often a sleeper looks for a shutdown


class SimClock:
    """The process's sleepers on `/clock`, woken by deadline (`Wakeups`); or, after
    `follow_tf`, on the stamps of one frame's transforms on a tf topic."""

    def __init__(self) -> None:
        self.wakeups = Wakeups()
        # the same topic as rospy's time subscription, so the same connection; rospy's
        # callback (registered at init_node) has set ROS time when this one runs
        self._sub: rospy.Subscriber | None = rospy.Subscriber(
            "/clock", Clock, self._on_clock, queue_size=1)
        self.source: tuple[str, str] | None = None     # follow_tf's (topic, frame)
        self._closing = False
        rospy.on_shutdown(self._close)

    def _close(self, _reason: str = "") -> None:
        # rospy runs this hook before is_shutdown() turns true and before it closes the
        # topics: the sleepers woken here must see the shutdown, not call back
        self._closing = True
        self.wakeups.wake_all()

    def _on_clock(self, msg: Clock) -> None:
        self.wakeups.tick(msg.clock.to_nsec())

    def follow(self, topic: str, frame: str) -> None:
        """From now on take ROS time from the stamps of the transforms to `frame` on
        `topic` (a resolved name), not from `/clock` (`follow_tf`)."""
        drop_rospy_clock(rospy)
        if self._sub is not None:
            self._sub.unregister()
            self._sub = None
        self.source = (topic, frame)
        # on the topic's one connection in this process, after the tf listener that the
        # caller made first: a transform is in the buffer before time reaches its stamp
        rospy.Subscriber(topic, TFMessage, self._on_tf)

    def _on_tf(self, msg: TFMessage) -> None:
        latest, frame = None, self.source[1] if self.source else ""
        for transform in msg.transforms:
            if transform.child_frame_id.lstrip("/") == frame:
                stamp = transform.header.stamp.to_nsec()
                latest = stamp if latest is None else max(latest, stamp)
        if latest is None or latest == self.wakeups.now:
            return
        rospy.rostime._set_rostime(rospy.Time(nsecs=latest))   # what rospy's /clock callback does
        self.wakeups.tick(latest)

    def sleep_until(self, deadline: int) -> int | None:
        """Block until ROS time reaches `deadline` [ns]. Returns ROS time then [ns]
        (below `deadline` when the clock went back meanwhile), None at shutdown."""
        done = threading.Event()
        self.wakeups.add(deadline, done.set)
        while not done.wait(_POLL):
            if self._closing or rospy.is_shutdown():
                return None
        if self._closing or rospy.is_shutdown():
            return None
        return rospy.Time.now().to_nsec()


_lock = threading.Lock()
_clock: SimClock | None = None


def sim_clock() -> SimClock | None:
    """The process's `SimClock` under `/use_sim_time`, None on the wall clock."""
    global _clock
    if rospy.rostime.is_wallclock():
        return None
    with _lock:
        if _clock is None:
            _clock = SimClock()
        return _clock


def follow_tf(topic: str, frame: str) -> bool:
    """Under `/use_sim_time`, take this process's simulated time from the stamps of the
    transforms to `frame` (a robot's base frame, `R1/base_link`: its odometry) on the tf
    topic `topic` instead of from `/clock`. Make the process's tf listener on `topic`
    first (`ros_nav_common.shared_tf_buffer`): the transform is then in its buffer by the
    time ROS time reaches its stamp. Time then moves only with those transforms: at
    most as often as they come, and not at all while none come. Process-wide, like
    `/clock`: a second call with the same topic and frame changes nothing, one with
    another raises ValueError. Returns whether the process follows tf (False on the wall
    clock, where nothing changes)."""
    clock = sim_clock()
    if clock is None:
        return False
    source = (rospy.resolve_name(topic), frame.lstrip("/"))
    with _lock:
        if clock.source is None:
            clock.follow(*source)
        elif clock.source != source:
            raise ValueError(f"this process already takes its time from {clock.source[1]} "
                             f"on {clock.source[0]}, not {source[1]} on {source[0]}")
    return True


def _stamp(t: int | None) -> rospy.Time | None:
    return None if t is None else rospy.Time(nsecs=t)


def _nsec(seconds: float) -> int:
    return round(seconds * 1e9)


class Timer(threading.Thread):
    """`rospy.Timer` on a `SimClock`: `callback(TimerEvent)` every `period` [s] of ROS
    time, on this thread, until `shutdown()` or ROS shuts down. A callback that runs
    longer than a period is followed at once by the next, as with rospy; a wake-up more
    than a period late (the clock jumped ahead) skips the calls missed; a clock that went
    back starts the timer over from the new time."""

    def __init__(self, clock: SimClock, period: float,
                 callback: Callable[[rospy.timer.TimerEvent], Any]) -> None:
        super().__init__(daemon=True, name=f"ros_clock.Timer({period:g} s)")
        if not period > 0:
            raise ValueError(f"timer period must be positive, got {period!r}")
        self._clock = clock
        self._period = _nsec(period)      # [ns], as rospy.Duration counts
        self._callback = callback
        self._shutdown = False
        self.start()

    def shutdown(self) -> None:
        """Stop calling back (the thread ends at its next deadline)."""
        self._shutdown = True

    def run(self) -> None:
        expected = rospy.Time.now().to_nsec() + self._period
        last_expected = last_real = last_duration = None
        while not self._shutdown:
            now = self._clock.sleep_until(expected)
            if now is None or self._shutdown:
                return
            if now < expected:              # the clock went back: start over
                expected = now + self._period
                last_expected = last_real = last_duration = None
                continue
            started = time.time()
            self._callback(rospy.timer.TimerEvent(
                _stamp(last_expected), _stamp(last_real), _stamp(expected), _stamp(now),
                last_duration))
            last_duration = time.time() - started
            last_expected, last_real = expected, now
            expected += self._period
            if expected <= now:             # woken a period late or more: skip to the next
                expected = now + self._period


def timer(period: float, callback: Callable[[rospy.timer.TimerEvent], Any]
          ) -> Timer | rospy.Timer:
    """A timer calling `callback` every `period` [s] of ROS time: a `Timer` on the
    simulated clock, `rospy.Timer` on the wall clock. Both have `shutdown()`."""
    clock = sim_clock()
    if clock is None:
        return rospy.Timer(rospy.Duration(period), callback)
    return Timer(clock, period, callback)


class Rate:
    """`rospy.Rate(hz)`: `sleep()` until a period [ROS time] after the last wake-up,
    raising `rospy.ROSInterruptException` at shutdown. A loop more than two periods late
    starts over from now, as rospy's does; so does one whose clock went back."""

    def __init__(self, hz: float) -> None:
        if not hz > 0:
            raise ValueError(f"rate must be positive, got {hz!r}")
        self._clock = sim_clock()
        self._rospy = rospy.Rate(hz)       # used on the wall clock
        self._period = _nsec(1.0 / hz)      # [ns]
        self._last = rospy.Time.now().to_nsec()

    def sleep(self) -> None:
        if self._clock is None:
            self._rospy.sleep()
            return
        deadline = self._last + self._period
        now = rospy.Time.now().to_nsec()
        if now < deadline and now >= self._last:
            got = self._clock.sleep_until(deadline)
            if got is None:
                raise rospy.ROSInterruptException("ROS shutdown request")
            if got < deadline:              # the clock went back meanwhile: start over
                self._last = got
                return
            now = got
        if now < self._last or now - deadline > 2 * self._period:
            self._last = now                # went back, or far behind: start over
        else:
            self._last = deadline


def status_on_clock(server: Any) -> None:
    """Move an actionlib server's status timer (a `rospy.Timer` made at `start()`) onto
    the simulated clock: the same status at the same frequency, without a wake-up at
    every tick. `server` is a started `SimpleActionServer` or `ActionServer`; nothing
    changes on the wall clock or when it has no status timer."""
    inner = getattr(server, "action_server", server)
    old = getattr(inner, "status_timer", None)
    clock = sim_clock()
    if clock is None or old is None or not isinstance(old, rospy.Timer):
        return
    old.shutdown()
    inner.status_timer = Timer(clock, 1.0 / inner.status_frequency,
                               inner.publish_status_async)
