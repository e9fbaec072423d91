"""The ROS action bindings of `handlers`: an action as a std_srvs/SetBool service or a
std_msgs/Bool topic (see `mrs_executor.handlers` for the `~actions` parameter). A service
call that fails for a reason other than ROS's (a bug) is logged with its traceback and
answers `done(False, ...)`, so the executor halts with it instead of waiting for the
timeout."""

from __future__ import annotations

import threading
from collections.abc import Callable

import rospy
from std_msgs.msg import Bool
from std_srvs.srv import SetBool

from mrs_synthesis.node_edge import bug_text

from .handlers import ActionBinding


class ServiceBinding(ActionBinding):
    """Calls a SetBool service with the action's new value; fails on success=false, on an
    unavailable service and when no answer comes within the binding's timeout."""

    def __init__(self, spec):
        super().__init__(spec)
        self.proxy = rospy.ServiceProxy(spec.target, SetBool)

    def set(self, value, done):
        once = _Once(done)
        timer = threading.Timer(self.spec.timeout, once, args=(
            False, f"{self.spec.target}: no answer within {self.spec.timeout:g} s"))
        timer.daemon = True
        timer.start()
        threading.Thread(target=self._call, args=(value, once, timer), daemon=True).start()

    def _call(self, value: bool, once: Callable[[bool, str], None],
              timer: threading.Timer) -> None:
        try:
            self.proxy.wait_for_service(timeout=self.spec.timeout)
            response = self.proxy(data=bool(value))
        except (rospy.ROSException, rospy.ServiceException) as exc:
            once(False, f"{self.spec.target}: {exc}")
        except Exception as exc:   # a bug: its traceback on rosout, the action failed
            rospy.logfatal(bug_text(f"action binding {self.spec.action}", exc))
            once(False, f"{self.spec.target}: internal error: {type(exc).__name__}: {exc}")
        else:
            once(bool(response.success),
                 "" if response.success else f"{self.spec.target}: {response.message}")
        finally:
            timer.cancel()


class TopicBinding(ActionBinding):
    """Publishes the action's value on a latched Bool topic; done at once."""

    def __init__(self, spec):
        super().__init__(spec)
        self.pub = rospy.Publisher(spec.target, Bool, queue_size=1, latch=True)

    def set(self, value, done):
        self.pub.publish(Bool(data=bool(value)))
        done(True, "")


def make_bindings(specs):
    """{action: ActionBinding} for the checked `specs` ({action: BindingSpec})."""
    kinds = {"service": ServiceBinding, "topic": TopicBinding}
    return {name: kinds[spec.kind](spec) for name, spec in specs.items()}


class _Once:
    """Calls `done` the first time only (the answer and the timeout race)."""

    def __init__(self, done):
        self.done = done
        self.lock = threading.Lock()
        self.called = False

    def __call__(self, ok, message):
        with self.lock:
            if self.called:
                return
            self.called = True
        self.done(ok, message)
