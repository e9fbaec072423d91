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

from mrs_mission.master import (
    Master,
    MasterError,
    bind_library,
    free_port,
    is_loopback,
    master_env,
    roscore_spec,
)
from mrs_mission.procs import STOP_ORDER, ProcessGroup, ProcessSpec, tail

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
    assert stopped[0] == "nav" and stopped[3:] == ["loc", "bridge", "rec"], stopped
    assert sorted(stopped[1:3]) == ["ex1", "ex2"], stopped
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


# roscpp's console in the log files: no colour codes, line by line
LOGS = {"NO_COLOR": "1", "ROSCONSOLE_STDOUT_LINE_BUFFERED": "1"}


def test_free_port_is_free_and_roscore_binds_to_loopback():
    port = free_port()
    with socket.socket() as s:
        s.bind(("127.0.0.1", port))       # nothing holds it
    core = roscore_spec(port, "/tmp/logs")
    assert core.argv == ("roscore", "-p", str(port))
    assert core.stage == "master"
    assert dict(core.env) == {"ROS_MASTER_URI": f"http://127.0.0.1:{port}/", "ROS_IP": "127.0.0.1",
                              "ROS_HOSTNAME": "127.0.0.1", "MRS_BIND_ADDRESS": "127.0.0.1",
                              "ROS_LOG_DIR": "/tmp/logs", **LOGS}
    assert dict(master_env("http://127.0.0.1:1/")) == {
        "ROS_MASTER_URI": "http://127.0.0.1:1/", "ROS_IP": "127.0.0.1",
        "ROS_HOSTNAME": "127.0.0.1", "MRS_BIND_ADDRESS": "127.0.0.1", **LOGS}


def test_every_process_binds_the_address_asked_for_and_roscpp_gets_the_library(monkeypatch):
    # someone else's master: the mission's processes still bind loopback unless asked
    monkeypatch.delenv("LD_PRELOAD", raising=False)
    assert dict(master_env("http://robot:11311/", preload="/x/libmrs_bind.so")) == {
        "ROS_MASTER_URI": "http://robot:11311/", "ROS_IP": "127.0.0.1",
        "ROS_HOSTNAME": "127.0.0.1", "MRS_BIND_ADDRESS": "127.0.0.1",
        "LD_PRELOAD": "/x/libmrs_bind.so", **LOGS}
    monkeypatch.setenv("LD_PRELOAD", "/y/other.so")
    env = dict(master_env("http://10.0.0.5:11311/", bind="10.0.0.7", preload="/x/libmrs_bind.so"))
    assert (env["ROS_IP"], env["MRS_BIND_ADDRESS"], env["LD_PRELOAD"]) == \
        ("10.0.0.7", "10.0.0.7", "/x/libmrs_bind.so:/y/other.so")
    core = roscore_spec(11999, bind="10.0.0.7")
    assert dict(core.env)["ROS_MASTER_URI"] == "http://10.0.0.7:11999/"
    assert [is_loopback(a) for a in ("127.0.0.1", "127.3.0.1", "localhost", "::1", "10.0.0.7",
                                     "robot")] == [True, True, True, True, False, False]


def test_the_bind_library_is_found_on_the_library_path(tmp_path):
    lib = tmp_path / "lib"
    lib.mkdir()
    assert bind_library(f"/nonexistent{os.pathsep}{lib}") is None
    (lib / "libmrs_bind.so").write_bytes(b"")
    assert bind_library(f"/nonexistent{os.pathsep}{lib}") == str(lib / "libmrs_bind.so")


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


# A runner that starts a navigator and a recorder (POLITE children), prints their pids and
# waits to be killed.
RUNNER = """
import sys, time
from mrs_mission.procs import ProcessGroup, ProcessSpec
logs, code, order = sys.argv[1:4]
group = ProcessGroup(logs)
for name, stage in (("rec", "recorder"), ("nav", "navigator")):
    group.start(ProcessSpec(name, (sys.executable, "-c", code, name, order), stage, stop_timeout=2.0))
print(" ".join(str(c.pid) for c in group.children), flush=True)
time.sleep(600)
"""


def test_a_killed_runner_leaves_nothing_behind_and_stops_motion_first(tmp_path):
    import subprocess

    import psutil
    order, logs = str(tmp_path / "order"), str(tmp_path / "logs")
    runner = subprocess.Popen([sys.executable, "-c", RUNNER, logs, POLITE, order],
                              stdout=subprocess.PIPE, text=True)
    pids = [int(p) for p in runner.stdout.readline().split()]
    for name in ("rec", "nav"):
        wait_for_line(os.path.join(logs, f"{name}.log"), "ready")
    runner.kill()                                   # SIGKILL: the runner stops nothing itself
    runner.wait(10)
    deadline = time.monotonic() + 15.0
    while time.monotonic() < deadline and any(psutil.pid_exists(p) and
                                              psutil.Process(p).status() != psutil.STATUS_ZOMBIE
                                              for p in pids):
        time.sleep(0.05)
    assert [p for p in pids if psutil.pid_exists(p)
            and psutil.Process(p).status() != psutil.STATUS_ZOMBIE] == []
    assert open(order).read().split() == ["nav", "rec"]      # the stop order, navigators first
    assert "stopping 2 process groups" in open(os.path.join(logs, "watchdog.log")).read()


def test_a_group_stopped_by_the_runner_leaves_the_watchdog_nothing_to_do(tmp_path):
    group = ProcessGroup(str(tmp_path / "logs"))
    group.start(spec("nav", "navigator", POLITE, "nav", str(tmp_path / "order")))
    wait_for_line(str(tmp_path / "logs" / "nav.log"), "ready")
    watchdog = group.watchdog.proc
    group.stop()
    assert watchdog.wait(5) == 0 and group.watchdog is None
    assert open(tmp_path / "logs" / "watchdog.log").read() == ""


# `rosbag reindex --output-dir DIR FILE` stand-in: copies FILE into DIR, or fails on "bad".
REINDEX = """
import os, shutil, sys
out, src = sys.argv[2], sys.argv[3]
if "bad" in src:
    sys.exit("ERROR: not a bag")
shutil.copyfile(src, os.path.join(out, os.path.basename(src)))
"""


def test_an_unclosed_bag_is_reindexed_beside_itself(tmp_path):
    from mrs_mission.recovery import reindex
    command = (sys.executable, "-c", REINDEX)
    active, bag = tmp_path / "m.bag.active", tmp_path / "m.bag"
    active.write_bytes(b"chunks")
    result = reindex(str(active), str(bag), command=command)
    assert (result.ok, result.bag, bag.read_bytes(), active.exists()) == (True, str(bag), b"chunks", False)
    assert result.message == f"reindexed {active} into {bag}"
    bad = tmp_path / "bad.bag.active"
    bad.write_bytes(b"junk")
    failed = reindex(str(bad), str(tmp_path / "bad.bag"), command=command)
    assert (failed.ok, bad.exists(), (tmp_path / "bad.bag").exists()) == (False, True, False)
    assert failed.message == f"rosbag reindex {bad} failed: ERROR: not a bag"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.bag.active", "m.bag"]   # no scratch left
