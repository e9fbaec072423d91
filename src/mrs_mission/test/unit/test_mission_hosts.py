"""Hosts files (`run_mission --hosts`): reading and validation, the commands that start and
signal a process on a host (a remote one through a stand-in for ssh), the traffic figures
from the slave API, and the namespace testbed's pure parts. No roscore, no root."""

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
import xmlrpc.server

import pytest

from mrs_mission import traffic
from mrs_mission.hosts import (
    REMOTE_PGID,
    Host,
    kill_command,
    launch_argv,
    load_hosts,
    place,
    remote_command,
    remote_pgid,
)
from mrs_mission.procs import ProcessGroup, ProcessSpec
from mrs_mission.testbed import Testbed as Bed
from mrs_mission.testbed import parse_net_dev, parse_snmp
from mrs_sim_bridge.yaml_marks import YamlFileError

GOOD = """\
hosts:
  - name: base
    address: 10.213.0.1
  - name: r1
    address: 10.213.0.11
    run: ip netns exec mrs_r1
  - name: r2
    address: 192.168.1.12
    run: ssh -o BatchMode=yes robot2
    setup: /opt/mrs/env.sh
robots:
  R1: r1
  R2: r2
  R3: base
"""


def write(tmp_path, text, name="hosts.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_a_good_file_places_each_robot_and_knows_local_from_remote(tmp_path):
    plan = load_hosts(write(tmp_path, GOOD))
    assert [h.name for h in plan.hosts] == ["base", "r1", "r2"]
    assert plan.first == Host("base", "10.213.0.1")
    assert plan.host_of("R1") == Host("r1", "10.213.0.11", ("ip", "netns", "exec", "mrs_r1"))
    r2 = plan.host_of("R2")
    assert (r2.remote, r2.setup, r2.run) == (True, "/opt/mrs/env.sh",
                                             ("ssh", "-o", "BatchMode=yes", "robot2"))
    assert plan.host_of("R3") == plan.first
    assert plan.addresses() == ["10.213.0.1", "10.213.0.11", "192.168.1.12"]
    plan.check_robots(["R1", "R2", "R3"])          # no error


# (file text, message fragment, line, col)
BAD = [
    ("hosts: []\nrobots: {R1: a}\n", "hosts: must be a list of hosts", 1, 8),
    ("robots: {R1: a}\n", "error: missing key 'hosts'", 1, 1),
    ("hosts:\n  - {name: a, address: 10.0.0.1, user: x}\nrobots: {R1: a}\n",
     "hosts[0].user: unknown key; valid keys: name, address, run, remote, setup", 2, 34),
    ("hosts:\n  - {name: a, address: r1.local}\nrobots: {R1: a}\n",
     "hosts[0].address: must be an IPv4 address (the host's ROS_IP), got 'r1.local'", 2, 24),
    ("hosts:\n  - {name: a, address: 0.0.0.0}\nrobots: {R1: a}\n",
     "hosts[0].address: 0.0.0.0 is not the address of one host", 2, 24),
    ("hosts:\n  - {name: a, address: 10.0.0.1}\n  - {name: a, address: 10.0.0.2, run: x}\n"
     "robots: {R1: a}\n", "hosts[1].name: host a is named twice", 3, 12),
    ("hosts:\n  - {name: a, address: 10.0.0.1}\n  - {name: b, address: 10.0.0.1, run: x}\n"
     "robots: {R1: b}\n", "hosts[1].address: 10.0.0.1 is the address of host a too", 3, 24),
    ("hosts:\n  - {name: a, address: 10.0.0.1, run: ssh a}\nrobots: {R1: a}\n",
     "hosts[0].run: the first host (a) is the machine run_mission runs on", 2, 39),
    ("hosts:\n  - {name: a, address: 10.0.0.1}\n  - {name: b, address: 10.0.0.2, run: ''}\n"
     "robots: {R1: b}\n", "hosts[1].run: must be a command prefix", 3, 39),
    ("hosts:\n  - {name: a, address: 10.0.0.1}\n  - {name: b, address: 10.0.0.2, remote: true}\n"
     "robots: {R1: b}\n", "hosts[1].remote: a remote host needs 'run'", 3, 42),
    ("hosts:\n  - {name: a, address: 10.0.0.1}\n"
     "  - {name: b, address: 10.0.0.2, run: ip netns exec b, setup: /x}\nrobots: {R1: b}\n",
     "hosts[1].setup: only a remote host sources a setup file", 3, 56),
    ("hosts:\n  - {name: a, address: 10.0.0.1}\nrobots: {R1: b}\n",
     "robots.R1: no host 'b'; hosts: a", 3, 14),
    ("hosts:\n  - {name: a, address: 127.0.0.1}\n  - {name: b, address: 10.0.0.2, run: ssh b}\n"
     "robots: {R1: b}\n", "hosts[0].address: 127.0.0.1 is a loopback address: the other hosts "
     "of the mission cannot reach host a", 2, 24),
    ("hosts:\n  - {name: 1a, address: 10.0.0.1}\nrobots: {R1: 1a}\n",
     "hosts[0].name: must be a host name", 2, 12),
    ("hosts: [\n", "not valid YAML", 2, 1),                       # YAML syntax: at the line it breaks
]


@pytest.mark.parametrize("text, fragment, line, col", BAD)
def test_a_bad_file_is_one_error_at_its_place(tmp_path, text, fragment, line, col):
    path = write(tmp_path, text)
    with pytest.raises(YamlFileError) as err:
        load_hosts(path)
    message = str(err.value)
    assert "\n" not in message, message
    assert message.startswith(f"{path}:{line}:{col}: error: "), message
    assert fragment in message, message


def test_a_missing_file_is_named():
    with pytest.raises(YamlFileError) as err:
        load_hosts("/nonexistent/hosts.yaml")
    assert str(err.value) == "/nonexistent/hosts.yaml: error: no such file"


def test_the_robots_must_be_the_specifications(tmp_path):
    path = write(tmp_path, GOOD)
    plan = load_hosts(path)
    with pytest.raises(YamlFileError) as err:
        plan.check_robots(["R1", "R2"])
    assert str(err.value) == (f"{path}:14:3: error: robots.R3: robot R3 is not a robot of the "
                              "specification (its robots: R1, R2)")
    with pytest.raises(YamlFileError) as err:
        plan.check_robots(["R1", "R2", "R3", "R4", "R5"])
    assert str(err.value) == (f"{path}:12:3: error: robots: robots R4, R5 of the specification "
                              "have no host (each robot must be placed on a host)")


def test_commands_on_each_kind_of_host():
    argv = ("rosrun", "mrs_executor", "navigator", "_max_vel_x:=0.4")
    env = (("ROS_IP", "10.0.0.2"), ("ROS_LOG_DIR", "/o/logs/r1"))
    assert launch_argv(Host("base", "10.0.0.1"), argv, env) == argv
    netns = Host("r1", "10.0.0.2", ("ip", "netns", "exec", "ns1"))
    assert launch_argv(netns, argv, env) == ("ip", "netns", "exec", "ns1") + argv
    ssh = Host("r2", "10.0.0.3", ("ssh", "robot2"), remote=True, setup="/my dir/env.sh")
    got = launch_argv(ssh, argv, env)
    assert got[:2] == ("ssh", "robot2") and len(got) == 3, got
    assert got[2].startswith(". '/my dir/env.sh' && exec setsid -w sh -c "), got[2]
    assert kill_command(ssh.run, 4242, signal.SIGINT) == ("ssh", "robot2", "kill -INT -4242")


def test_a_placed_spec_carries_its_host_and_environment():
    spec = ProcessSpec("R1_navigator", ("rosrun", "x", "y"), "navigator", "R1", "/R1/navigator",
                       env=(("A", "1"),))
    env = (("ROS_IP", "10.0.0.3"),)
    ssh = Host("r2", "10.0.0.3", ("ssh", "robot2"), remote=True)
    placed = place(spec, ssh, env)
    assert placed.env == (("ROS_IP", "10.0.0.3"), ("A", "1"))
    assert (placed.host, placed.remote_kill, placed.stage) == ("r2", ("ssh", "robot2"),
                                                                "navigator")
    netns = place(spec, Host("r1", "10.0.0.2", ("ip", "netns", "exec", "n")), env)
    assert netns.remote_kill == () and netns.argv[:4] == ("ip", "netns", "exec", "n")


def test_the_remote_line_keeps_every_argument_and_value_intact(tmp_path):
    # what a remote shell does with the line: run it with sh -c, as ssh's remote side does
    argv = (sys.executable, "-c", "import os, sys; print(sys.argv[1:], os.environ['X'])",
            "a b", "it's", "$HOME", "")
    line = remote_command(Host("h", "10.0.0.2", ("ssh", "h"), remote=True), argv,
                          (("X", "v w'$y"),))
    out = subprocess.run(["sh", "-c", line], capture_output=True, text=True, timeout=30)
    first, second = out.stdout.splitlines()
    assert first.split()[0] == REMOTE_PGID and first.split()[1].isdigit(), out.stdout
    assert second == "['a b', \"it's\", '$HOME', ''] v w'$y", out.stdout


# A stand-in for ssh: drops the host name and gives the rest to a shell, as ssh hands the
# words, joined by spaces, to the remote user's shell. The process it starts there is not
# its child's group: ending this "ssh" leaves it running, as with a real remote host.
FAKE_SSH = """#!/bin/sh
shift
exec sh -c "$*"
"""

POLITE = """
import signal, sys, time
def stop(signum, frame):
    with open(sys.argv[1], "a") as f:
        f.write(signal.Signals(signum).name + "\\n")
    sys.exit(0)
signal.signal(signal.SIGINT, stop)
print("ready", flush=True)
while True:
    time.sleep(0.01)
"""


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


def wait_for(predicate, timeout=10.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.02)
    return False


def remote_setup(tmp_path):
    ssh = tmp_path / "fake_ssh"
    ssh.write_text(FAKE_SSH)
    ssh.chmod(0o755)
    host = Host("far", "10.0.0.9", (str(ssh), "far"), remote=True)
    order = tmp_path / "order.txt"
    spec = ProcessSpec("R1_navigator", (sys.executable, "-c", POLITE, str(order)), "navigator",
                       "R1", stop_timeout=3.0)
    return place(spec, host, (("ROS_IP", host.address),)), order


def test_a_remote_process_is_stopped_on_its_host_and_its_death_is_seen(tmp_path):
    spec, order = remote_setup(tmp_path)
    group = ProcessGroup(str(tmp_path / "logs"))
    child = group.start(spec)
    assert wait_for(lambda: "ready" in open(child.log_path).read().splitlines())
    pgid = remote_pgid(child.log_path)
    assert pgid is not None and pgid != child.popen.pid
    assert os.getpgid(pgid) == pgid                 # the remote node leads its own group
    stopped = group.stop()
    assert [(s.name, s.how, s.returncode) for s in stopped] == [("R1_navigator", "SIGINT", 0)]
    assert order.read_text() == "SIGINT\n"          # the node itself got the stop signal
    assert wait_for(lambda: not alive(pgid), 5.0)   # nothing left on the "remote host"
    assert child.remote_problems == []


def test_a_remote_process_that_dies_is_reported_by_poll(tmp_path):
    spec, _ = remote_setup(tmp_path)
    group = ProcessGroup(str(tmp_path / "logs"))
    child = group.start(spec)
    assert wait_for(lambda: "ready" in open(child.log_path).read().splitlines())
    os.killpg(remote_pgid(child.log_path), signal.SIGKILL)      # it dies over there
    assert wait_for(lambda: child.popen.poll() is not None, 5.0)
    dead = group.poll()
    assert [c.spec.name for c in dead] == ["R1_navigator"]
    assert dead[0].returncode not in (None, 0)
    group.stop()


def test_the_watchdog_stops_a_remote_process_when_the_runner_is_killed(tmp_path):
    spec, order = remote_setup(tmp_path)
    runner = textwrap.dedent(f"""
        import pickle, sys, time
        from mrs_mission.procs import ProcessGroup
        spec = pickle.loads({__import__('pickle').dumps(spec)!r})
        group = ProcessGroup({str(tmp_path / 'logs')!r})
        child = group.start(spec)
        print(child.log_path, flush=True)
        time.sleep(600)
    """)
    p = subprocess.Popen([sys.executable, "-c", runner], stdout=subprocess.PIPE, text=True)
    log_path = p.stdout.readline().strip()
    assert wait_for(lambda: "ready" in open(log_path).read().splitlines())
    pgid = remote_pgid(log_path)
    p.kill()
    p.wait()
    assert wait_for(lambda: not alive(pgid), 15.0)
    assert order.read_text() == "SIGINT\n"
    watchdog = open(tmp_path / "logs" / "watchdog.log").read()
    assert "stopping 1 process groups" in watchdog, watchdog


# -- traffic ---------------------------------------------------------------------------

def serve(functions):
    server = xmlrpc.server.SimpleXMLRPCServer(("127.0.0.1", 0), logRequests=False,
                                              allow_none=True)
    for name, f in functions.items():
        server.register_function(f, name)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server, f"http://127.0.0.1:{server.server_address[1]}/"


def test_publications_join_the_bus_info_and_stats_of_a_node():
    info = [[1, "/R1/localizer", "o", "TCPROS", "/R1/scan", True, "x"],
            [2, "/recorder", "o", "TCPROS", "/R1/scan", True, "x"],
            [3, "http://10.0.0.2:4000/", "i", "TCPROS", "/R1/cmd_vel", True, "x"]]
    stats = [[["/R1/scan", 9000, [[1, 6000, 10, True], [2, 3000, 5, True]]]],
             [["/R1/cmd_vel", [[3, 500, 50, -1, True]]]], []]
    server, uri = serve({"getBusInfo": lambda c: [1, "", info],
                         "getBusStats": lambda c: [1, "", stats]})
    try:
        got = traffic.publications(uri)
    finally:
        server.shutdown()
    assert got == [("/R1/scan", "/R1/localizer", 6000, 10), ("/R1/scan", "/recorder", 3000, 5)]


def test_summarize_counts_only_what_crosses_hosts():
    C = traffic.Connection
    conns = [C("/R1/scan", "/sim_bridge", "/R1/localizer", 6000, 10, "base", "r1"),
             C("/R1/scan", "/sim_bridge", "/recorder", 3000, 5, "base", "base"),
             C("/R1/props", "/R1/executor", "/R2/executor", 1000, 4, "r1", "r2"),
             C("/R1/props", "/R1/executor", "/recorder", 1000, 4, "r1", "base")]
    s = traffic.summarize(conns, 10.0, (("R1", "r1"), ("R2", "r2")))
    assert s["crossing_bytes"] == 8000 and s["crossing_bytes_per_s"] == 800.0
    assert [(t["topic"], t["bytes_per_s"], t["connections"]) for t in s["topics"]] == [
        ("/R1/scan", 600.0, 1), ("/R1/props", 200.0, 2)]
    assert {h["host"]: (h["sent_per_s"], h["received_per_s"]) for h in s["hosts"]} == {
        "base": (600.0, 100.0), "r1": (200.0, 600.0), "r2": (0.0, 100.0)}
    assert s["robots"] == {"R1": "r1", "R2": "r2"}


# -- the testbed -----------------------------------------------------------------------

NET_DEV = "\n".join([  # /proc/net/dev as the kernel writes it
    "Inter-|   Receive                                                |  Transmit",
    " face |bytes    packets errs drop fifo frame compressed multicast|bytes    packets errs drop fifo colls carrier compressed",  # noqa: E501
    "    lo:    1200      12    0    0    0     0          0         0     1200      12    0    0    0     0       0          0",  # noqa: E501
    "  eth0: 5329104   41020    0    0    0     0          0         0 90210377   62417    0    0    0     0       0          0",  # noqa: E501
    "",
])


def test_interface_counters_are_read_from_proc_net_dev():
    assert parse_net_dev(NET_DEV) == {"lo": (1200, 1200, 12, 12),
                                      "eth0": (5329104, 90210377, 41020, 62417)}


def test_the_testbed_hosts_file_is_a_valid_hosts_file(tmp_path):
    bed = Bed("u1", ("base", "r1", "r2"))
    assert [h.address for h in bed.hosts] == ["10.213.0.1", "10.213.0.2", "10.213.0.3"]
    plan = load_hosts(write(tmp_path, bed.hosts_file({"R1": "r1", "R2": "r2", "R3": "base"})))
    assert plan.host_of("R2").run == ("ip", "netns", "exec", "mrshu1_r2")
    assert not plan.host_of("R2").remote and plan.first.run == ()


# -- the runner's command line (nothing starts: every error comes before any process) -----

DATA = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "data", "mission"))


def run_mission(*args):
    code = "import sys; from mrs_mission.ros_mission import main; sys.exit(main())"
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True,
                          timeout=120)


def test_a_bad_hosts_file_is_one_line_and_exit_2(tmp_path):
    path = write(tmp_path, "hosts:\n  - {name: a, address: r1.local}\nrobots: {R1: a}\n")
    p = run_mission(os.path.join(DATA, "tiny.mrs"), "--scenario", os.path.join(DATA, "tiny.scenario.yaml"),
                    "--hosts", path, "--out", str(tmp_path / "out"))
    assert p.returncode == 2, p.stderr
    assert p.stderr.strip().splitlines() == [
        f"{path}:2:24: error: hosts[0].address: must be an IPv4 address (the host's ROS_IP), "
        "got 'r1.local'"], p.stderr
    assert not (tmp_path / "out").exists()


def test_a_hosts_file_must_place_the_specifications_robots(tmp_path):
    path = write(tmp_path, "hosts:\n  - {name: a, address: 10.0.0.1}\nrobots: {R1: a, R7: a}\n")
    p = run_mission(os.path.join(DATA, "tiny.mrs"), "--scenario", os.path.join(DATA, "tiny.scenario.yaml"),
                    "--hosts", path, "--out", str(tmp_path / "out"))
    assert p.returncode == 2, p.stderr
    assert p.stderr.strip().splitlines() == [
        f"{path}:3:17: error: robots.R7: robot R7 is not a robot of the specification (its "
        "robots: R1, R2)"], p.stderr


@pytest.mark.parametrize("args, fragment", [
    (["--bind", "192.168.1.5"], "--bind 192.168.1.5: not a loopback address; a mission listens "
     "on another address only through --hosts FILE"),
    (["--hosts", "h.yaml", "--master", "http://127.0.0.1:11311/"], "give neither --master nor "
     "--bind with it"),
])
def test_a_non_loopback_address_only_through_a_hosts_file(tmp_path, args, fragment):
    p = run_mission(os.path.join(DATA, "tiny.mrs"), "--scenario", os.path.join(DATA, "tiny.scenario.yaml"),
                    "--out", str(tmp_path / "out"), *args)
    assert p.returncode == 2, p.stderr
    assert fragment in p.stderr.strip().splitlines()[-1], p.stderr


def test_a_first_host_that_is_not_this_machine_is_refused_before_any_process(tmp_path):
    # 192.0.2.1 (TEST-NET-1, RFC 5737) is no address of this machine: nothing can bind it
    path = write(tmp_path, "hosts:\n  - {name: a, address: 192.0.2.1}\nrobots: {R1: a, R2: a}\n")
    p = run_mission(os.path.join(DATA, "tiny.mrs"), "--scenario", os.path.join(DATA, "tiny.scenario.yaml"),
                    "--hosts", path, "--out", str(tmp_path / "out"))
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert lines[0].startswith(f"run_mission: warning: --hosts {path}: the mission's processes "
                               "listen on 192.0.2.1; ROS 1 has no authentication"), lines
    assert lines[-1].startswith(f"{path}: error: the first host's address 192.0.2.1 is not an "
                                "address of this machine"), lines
    assert lines[-1].endswith("run_mission runs on the first host"), lines
    assert "Traceback" not in p.stderr
    logs = tmp_path / "out" / "logs" / "latest"         # this run's folder
    assert sorted(os.listdir(logs)) == ["watchdog.log"], os.listdir(logs)    # nothing started


def test_tcp_counters_are_read_from_proc_net_snmp():
    text = ("Ip: Forwarding DefaultTTL\nIp: 2 64\n"
            "Tcp: RtoAlgorithm ActiveOpens RetransSegs\nTcp: 1 40 17\n")
    assert parse_snmp(text) == {"Ip": {"Forwarding": 2, "DefaultTTL": 64},
                                "Tcp": {"RtoAlgorithm": 1, "ActiveOpens": 40, "RetransSegs": 17}}


README = os.path.join(os.path.dirname(__file__), "..", "..", "..", "..", "docs", "missions.md")


def test_the_readme_example_is_a_valid_hosts_file_and_its_error_example_is_exact(tmp_path):
    import re
    text = open(README, encoding="utf-8").read()
    section = text[text.index("\n## Several hosts\n"):]
    block = re.search(r"```yaml\n(.*?)```", section, re.S).group(1)
    plan = load_hosts(write(tmp_path, block))
    assert [(r, plan.host_of(r).name) for r in ("R1", "R2", "R3")] == [
        ("R1", "r1"), ("R2", "r2"), ("R3", "base")]
    assert plan.host_of("R2").remote and not plan.host_of("R1").remote
    bad = write(tmp_path, block.replace("10.213.0.2 ", "r1.local   "), "bad.yaml")
    with pytest.raises(YamlFileError) as err:
        load_hosts(bad)
    shown_in_readme = re.search(r"`hosts\.yaml:(\d+:\d+: error: [^`]*)`", section.replace("\n", " "))
    assert str(err.value) == f"{bad}:{shown_in_readme.group(1)}", (str(err.value), shown_in_readme)
