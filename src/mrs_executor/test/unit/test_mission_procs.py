"""The mission's process group with dummy processes: ordered stop, escalation, deaths,
and the master client against a local XML-RPC server (no roscore)."""

import os
import signal
import socket
import sys
import threading
import time
import xmlrpc.server

import pytest

from mrs_executor.mission.master import Master, MasterError, free_port, master_env, roscore_spec
from mrs_executor.mission.procs import STOP_ORDER, ProcessGroup, ProcessSpec, tail

# A child that writes "NAME" to the order file when SIGINT arrives, then exits 0.
POLITE = """
import signal, sys, time
name, order = sys.argv[1], sys.argv[2]
def stop(signum, frame):
    with open(order, "a") as f:
        f.write(name + "\\n")
    sys.exit(0)
signal.signal(signal.SIGINT, stop)
print("ready", flush=True)
while True:
    time.sleep(0.01)
"""

# A child that ignores SIGINT; SIGTERM ends it (default action).
STUBBORN = """
import signal, time
signal.signal(signal.SIGINT, signal.SIG_IGN)
while True:
    time.sleep(0.01)
"""


def spec(name, stage, code, *args, timeout=2.0):
    return ProcessSpec(name, (sys.executable, "-c", code, *args), stage, stop_timeout=timeout)


def wait_for_line(path, text, timeout=10.0):
    """Wait until a line of the log is `text` (the command line the log starts with
    contains it too, but not as a line of its own)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if os.path.exists(path) and text in open(path).read().splitlines():
            return
        time.sleep(0.02)
    raise AssertionError(f"{text!r} never appeared in {path}")


def test_stop_follows_the_stage_order_whatever_the_start_order(tmp_path):
    order = str(tmp_path / "order")
    group = ProcessGroup(str(tmp_path / "logs"))
    started = [("rec", "recorder"), ("ex1", "executor"), ("bridge", "bridge"),
               ("nav", "navigator"), ("loc", "localizer"), ("ex2", "executor")]
    for name, stage in started:
        group.start(spec(name, stage, POLITE, name, order))
    for name, _ in started:
        wait_for_line(str(tmp_path / "logs" / f"{name}.log"), "ready")
    results = group.stop()
    stopped = open(order).read().split()
    assert stopped[2:] == ["nav", "loc", "bridge", "rec"], stopped
    assert sorted(stopped[:2]) == ["ex1", "ex2"], stopped
    assert [(r.name, r.returncode, r.how) for r in results] == \
        [(name, 0, "SIGINT") for name, _ in started]
    assert group.running() == []


def test_stop_escalates_to_sigterm_and_keeps_stages(tmp_path):
    group = ProcessGroup(str(tmp_path / "logs"))
    group.start(spec("stubborn", "executor", STUBBORN, timeout=0.3))
    group.start(spec("core", "master", STUBBORN, timeout=0.3))
    time.sleep(0.3)
    first = group.stop(STOP_ORDER, keep=("master",))
    assert [(r.name, r.how, r.returncode) for r in first] == \
        [("stubborn", "SIGTERM", -signal.SIGTERM)], first
    assert [c.spec.name for c in group.running()] == ["core"]
    second = group.stop()
    assert [(r.name, r.how) for r in second] == [("stubborn", "exited"), ("core", "SIGTERM")]


def test_poll_reports_each_death_once_with_its_status(tmp_path):
    group = ProcessGroup(str(tmp_path / "logs"))
    child = group.start(spec("dies", "navigator", "import sys; print('bye'); sys.exit(3)"))
    deadline = time.monotonic() + 10
    died = []
    while not died and time.monotonic() < deadline:
        died = group.poll()
        time.sleep(0.02)
    assert [(c.spec.name, c.returncode) for c in died] == [("dies", 3)]
    assert group.poll() == []
    assert tail(child.log_path).splitlines()[-1] == "bye"
    assert group.stop()[0].how == "exited"


def test_unknown_process_name_lists_the_known_ones(tmp_path):
    group = ProcessGroup(str(tmp_path / "logs"))
    group.start(spec("a", "bridge", "pass"))
    with pytest.raises(KeyError, match="no process 'b'; processes: a"):
        group.get("b")
    group.stop()


def test_children_get_the_group_environment_and_their_own(tmp_path):
    group = ProcessGroup(str(tmp_path / "logs"), env={"PATH": os.environ["PATH"], "A": "1"})
    code = "import os; print(os.environ['A'], os.environ['B'])"
    child = group.start(ProcessSpec("env", (sys.executable, "-c", code), "bridge",
                                    env=(("B", "2"),)))
    child.popen.wait(10)
    assert tail(child.log_path).splitlines()[-1] == "1 2"


def test_free_port_is_free_and_roscore_binds_to_loopback():
    port = free_port()
    with socket.socket() as s:
        s.bind(("127.0.0.1", port))       # nothing holds it
    core = roscore_spec(port, "/tmp/logs")
    assert core.argv == ("roscore", "-p", str(port))
    assert core.stage == "master"
    assert dict(core.env) == {"ROS_MASTER_URI": f"http://127.0.0.1:{port}/", "ROS_IP": "127.0.0.1",
                              "ROS_HOSTNAME": "127.0.0.1", "ROS_LOG_DIR": "/tmp/logs"}
    assert dict(master_env("http://127.0.0.1:1/")) == {
        "ROS_MASTER_URI": "http://127.0.0.1:1/", "ROS_IP": "127.0.0.1",
        "ROS_HOSTNAME": "127.0.0.1"}
    assert master_env("http://robot:11311/", loopback=False) == \
        (("ROS_MASTER_URI", "http://robot:11311/"),)      # someone else's master: no rebinding


class FakeMaster:
    """The part of the ROS master API the runner uses, over real XML-RPC."""

    def __init__(self):
        self.params = {}
        self.server = xmlrpc.server.SimpleXMLRPCServer(("127.0.0.1", 0), logRequests=False,
                                                       allow_none=True)
        self.server.register_function(lambda caller: [1, "", "http://127.0.0.1:1/"], "getUri")
        self.server.register_function(self.set_param, "setParam")
        self.server.register_function(self.get_param, "getParam")
        self.server.register_function(self.state, "getSystemState")
        self.uri = f"http://127.0.0.1:{self.server.server_address[1]}/"
        threading.Thread(target=self.server.serve_forever, daemon=True).start()

    def set_param(self, caller, name, value):
        self.params[name] = value
        return [1, "", 0]

    def get_param(self, caller, name):
        if name not in self.params:
            return [-1, f"Parameter [{name}] is not set", 0]
        return [1, "", self.params[name]]

    @staticmethod
    def state(caller):
        pubs = [["/clock", ["/sim_bridge"]], ["/R1/props", ["/R1/executor"]]]
        subs = [["/R1/sensors", ["/R1/executor", "/recorder"]]]
        return [1, "", [pubs, subs, [["/R1/localizer/global_localization", ["/R1/localizer"]]]]]


def test_master_client_reads_state_and_sets_params():
    fake = FakeMaster()
    try:
        m = Master(fake.uri)
        m.wait_up(5.0)
        m.set_param("/use_sim_time", True)
        assert fake.params == {"/use_sim_time": True}
        assert m.get_param("/use_sim_time") is True
        with pytest.raises(MasterError, match="getParam: Parameter \\[/nope\\] is not set"):
            m.get_param("/nope")
        state = m.system_state()
        assert state.publishes("/sim_bridge", "/clock")
        assert not state.publishes("/sim_bridge", "/R1/props")
        assert state.subscribes("/recorder", "/R1/sensors")
        assert state.nodes() == {"/sim_bridge", "/R1/executor", "/recorder", "/R1/localizer"}
    finally:
        fake.server.shutdown()


def test_master_that_is_not_there_fails_with_its_uri():
    uri = f"http://127.0.0.1:{free_port()}/"
    m = Master(uri, timeout=1.0)
    assert not m.is_up()
    with pytest.raises(MasterError, match=f"master {uri} did not answer within 0.3 s"):
        m.wait_up(0.3)
    with pytest.raises(MasterError, match="exited before it answered"):
        m.wait_up(5.0, alive=lambda: False)
