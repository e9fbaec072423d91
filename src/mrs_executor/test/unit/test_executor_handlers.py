"""The action-handler interface: parsing ~actions, dispatching changed actions."""

import threading

import pytest

from mrs_executor.handlers import ActionBinding, BindingError, BindingSpec, Dispatcher, parse_bindings

ACTIONS = ("Pick", "Drop", "Alarm")


def test_bindings_parse_with_defaults():
    got = parse_bindings({"Pick": {"service": "/R1/gripper/set", "timeout": 3},
                          "Alarm": {"topic": "/R1/alarm"}}, ACTIONS)
    assert got == {"Pick": BindingSpec("Pick", "service", "/R1/gripper/set", 3.0),
                   "Alarm": BindingSpec("Alarm", "topic", "/R1/alarm", 5.0)}, got
    assert parse_bindings(None, ACTIONS) == {}
    assert parse_bindings({}, ACTIONS) == {}


@pytest.mark.parametrize("doc,fragment", [
    ([1], "~actions must map action names"),
    ({"Fly": {"topic": "/x"}}, "'Fly' is not an action of the robot; actions: Pick, Drop, Alarm"),
    ({"Pick": "/x"}, "Pick: expected {service: NAME} or {topic: NAME}"),
    ({"Pick": {"service": "/a", "topic": "/b"}}, "give exactly one of service, topic"),
    ({"Pick": {"serivce": "/a"}}, "give exactly one of service, topic"),
    ({"Pick": {"service": ""}}, "Pick: service must be a ROS name"),
    ({"Pick": {"service": "/a", "timeout": 0}}, "timeout must be seconds > 0, got 0"),
    ({"Pick": {"topic": "/a", "timeout": 1}}, "timeout applies to services only"),
])
def test_bad_bindings_name_the_action(doc, fragment):
    with pytest.raises(BindingError) as info:
        parse_bindings(doc, ACTIONS)
    assert fragment in str(info.value), str(info.value)


class Recorder(ActionBinding):
    """Answers later, from another thread, as a service binding would."""

    def __init__(self, name, ok=True, message=""):
        super().__init__(BindingSpec(name, "service", "/" + name, 1.0))
        self.ok, self.message, self.calls, self.pending = ok, message, [], []

    def set(self, value, done):
        self.calls.append(value)
        self.pending.append(done)

    def answer(self):
        t = threading.Thread(target=self.pending.pop(0), args=(self.ok, self.message))
        t.start()
        t.join()


class Broken(ActionBinding):
    def set(self, value, done):
        raise RuntimeError("no such device")


def test_dispatcher_answers_once_after_every_bound_action():
    pick, drop = Recorder("Pick"), Recorder("Drop", ok=False, message="jammed")
    d = Dispatcher({"Pick": pick, "Drop": drop})
    answers = []
    d.execute({"Pick": True, "Drop": False, "Alarm": True}, lambda ok, m: answers.append((ok, m)))
    assert (pick.calls, drop.calls, answers) == ([True], [False], []), (pick.calls, answers)
    pick.answer()
    assert answers == [], answers
    drop.answer()
    assert answers == [(False, "Drop: jammed")], answers


def test_unbound_actions_are_done_at_once_and_handler_bugs_are_failures():
    answers = []
    Dispatcher({}).execute({"Pick": True}, lambda ok, m: answers.append((ok, m)))
    broken = Broken(BindingSpec("Pick", "topic", "/p", 5.0))
    Dispatcher({"Pick": broken}).execute({"Pick": True}, lambda ok, m: answers.append((ok, m)))
    assert answers == [(True, ""), (False, "Pick: RuntimeError: no such device")], answers
