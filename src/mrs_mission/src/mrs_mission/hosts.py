"""Hosts files (`run_mission --hosts FILE`): which machine each robot's nodes run on.

    hosts:
      - name: base                      # the first host: run_mission runs here, and the
        address: 10.213.0.1             # master, the simulator bridge and the recorder
      - name: r1
        address: 10.213.0.11            # its ROS_IP and ROS_HOSTNAME
        run: ip netns exec mrs_r1       # the command prefix that starts a process there
      - name: r2
        address: 192.168.1.12
        run: ssh -o BatchMode=yes robot2
        remote: true                    # the default when `run` starts with ssh
        setup: /home/me/mrs/env.sh      # sourced there before each command (remote only)
    robots:
      R1: r1
      R2: r2
      R3: base

Every process a host runs gets ROS_MASTER_URI (the master on the first host), ROS_IP,
ROS_HOSTNAME and MRS_BIND_ADDRESS (`master.master_env`: it listens on that address only)
and ROS_LOG_DIR `OUT/logs/HOST`. A *local* host (no `run`, or a prefix such as
`ip netns exec NS` that execs the command in place) runs its processes as children of the
runner: they inherit the runner's environment with those entries replaced. A *remote*
host (`remote: true`, e.g. ssh) is a machine of its own: the runner's child is the ssh
client; the command it runs there (`remote_command`) sources `setup`, starts the node as
the leader of a new session (`setsid -w`, so ssh returns when the node ends and its exit
status comes back) and prints that session's id first (`REMOTE_PGID`), which the runner
reads from the process's log to signal the remote group (`kill_command`: `RUN kill -SIG
-PGID`) when it stops the mission, since ending the ssh client would leave the node
running there. Paths (the automata, the regions, the scenario, libmrs_bind.so, the log
folder) are passed as they are on this machine: a remote host must see the same paths
(a shared file system, or the same checkout at the same place).

`load_hosts(path)` reads and validates a file; each problem is one `YamlFileError` line
naming the file, the line and column, and the key (`h.yaml:4:14: error: hosts[1].address:
must be an IPv4 address, got 'r1.local'`). `HostsPlan.check_robots(names)` checks the
robots against a spec's.
"""

from __future__ import annotations

import ipaddress
import os
import re
import shlex
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NoReturn

from mrs_sim_bridge import yaml_marks
from mrs_synthesis.files import shown

if TYPE_CHECKING:
    from .procs import ProcessSpec

KeyPath = tuple[Any, ...]
Mark = tuple[int, int] | None          # (line, col) in the file, when known

HOST_NAME_RE = re.compile(r"[A-Za-z][A-Za-z0-9_-]*\Z")
TOP_KEYS = ("hosts", "robots")
HOST_KEYS = ("name", "address", "run", "remote", "setup")
REMOTE_PGID = "mrs-remote-pgid"        # the first line a remote process prints: its group
REMOTE_KILL_TIMEOUT = 15.0             # [s] of wall time for a remote `kill`


@dataclass(frozen=True)
class Host:
    """One machine: its `name`, `address` (ROS_IP), the command prefix `run` (() for the
    runner's machine), whether it is `remote` (its processes are not the runner's
    children) and the `setup` file a remote host sources before each command."""
    name: str
    address: str
    run: tuple[str, ...] = ()
    remote: bool = False
    setup: str = ""

    @property
    def local(self) -> bool:
        return not self.remote


@dataclass(frozen=True)
class HostsPlan:
    """A validated hosts file: `hosts` in file order (the first runs the master, the bridge,
    the recorder and the runner), `robots` robot -> host name, `path` the file."""
    path: str
    hosts: tuple[Host, ...]
    robots: tuple[tuple[str, str], ...]          # ((robot, host name), ...) in file order
    robot_marks: tuple[tuple[str, Mark], ...] = ()  # ((robot, (line, col)), ...) for errors

    @property
    def first(self) -> Host:
        return self.hosts[0]

    def host(self, name: str) -> Host:
        for h in self.hosts:
            if h.name == name:
                return h
        raise KeyError(name)

    def host_of(self, robot: str) -> Host:
        """The `Host` that runs `robot`'s nodes."""
        return self.host(dict(self.robots)[robot])

    def addresses(self) -> list[str]:
        """Every address a process of the mission listens on, first host first, once each."""
        used = [self.first.name] + [h for _, h in self.robots]
        out: list[str] = []
        for name in used:
            address = self.host(name).address
            if address not in out:
                out.append(address)
        return out

    def check_robots(self, names: Sequence[str]) -> None:
        """Raise `YamlFileError` unless the file places exactly the robots `names` (a
        specification's, in its order)."""
        placed = dict(self.robots)
        marks = dict(self.robot_marks)
        extra = [r for r in placed if r not in names]
        if extra:
            line, col = marks.get(extra[0]) or (None, None)
            raise yaml_marks.YamlFileError(
                self.path, f"robot {extra[0]} is not a robot of the specification "
                f"(its robots: {', '.join(names)})", f"robots.{extra[0]}", line, col)
        missing = [r for r in names if r not in placed]
        if missing:
            line, col = marks.get("") or (None, None)
            raise yaml_marks.YamlFileError(
                self.path, f"robot{'s' * (len(missing) > 1)} {', '.join(missing)} of the "
                f"specification {'have' if len(missing) > 1 else 'has'} no host (each robot "
                "must be placed on a host)", "robots",
                line, col)


def load_hosts(path: str | os.PathLike[str]) -> HostsPlan:
    """The `HostsPlan` of the hosts file at `path`; `YamlFileError` (one line) when it is
    missing or invalid."""
    doc, marks = yaml_marks.load(path)
    return _Reader(str(path), marks).plan(doc)


class _Reader:
    def __init__(self, path: str, marks: yaml_marks.Marks) -> None:
        self.path = path
        self.marks = marks

    def fail(self, keypath: KeyPath, problem: str, at_key: bool = False) -> NoReturn:
        raise self.marks.error(keypath, problem, at_key)

    def mapping(self, value: Any, keypath: KeyPath, keys: Sequence[str],
                required: Sequence[str]) -> None:
        if not isinstance(value, dict):
            self.fail(keypath, f"must be a mapping with the keys {', '.join(keys)}")
        for key in value:
            if key not in keys:
                self.fail(tuple(keypath) + (key,), f"unknown key; valid keys: {', '.join(keys)}",
                          at_key=True)
        for key in required:
            if key not in value:
                self.fail(keypath, f"missing key '{key}'")

    def plan(self, doc: Any) -> HostsPlan:
        self.mapping(doc, (), TOP_KEYS, TOP_KEYS)
        items = doc["hosts"]
        if not isinstance(items, list) or not items:
            self.fail(("hosts",), "must be a list of hosts (name, address, run), the first "
                      "being the machine run_mission runs on")
        hosts: list[Host] = []
        for i, item in enumerate(items):
            hosts.append(self.host(item, ("hosts", i), hosts))
        if hosts[0].run:
            self.fail(("hosts", 0, "run"), f"the first host ({hosts[0].name}) is the machine "
                      "run_mission runs on (the master, the bridge, the recorder and the runner "
                      "run there): it takes no 'run'; run run_mission there instead")
        robots, robot_marks = self.robots(doc["robots"], hosts)
        self.reachable(hosts, robots)
        return HostsPlan(self.path, tuple(hosts), robots, robot_marks)

    def host(self, item: Any, kp: KeyPath, earlier: Sequence[Host]) -> Host:
        self.mapping(item, kp, HOST_KEYS, ("name", "address"))
        name = item["name"]
        if not isinstance(name, str) or not HOST_NAME_RE.match(name):
            self.fail(kp + ("name",), "must be a host name (a letter, then letters, digits, _ "
                      f"or -), got {shown(name)}")
        if name in [h.name for h in earlier]:
            self.fail(kp + ("name",), f"host {name} is named twice")
        address = self.address(item["address"], kp + ("address",))
        for h in earlier:
            if h.address == address and not ipaddress.ip_address(address).is_loopback:
                self.fail(kp + ("address",), f"{address} is the address of host {h.name} too")
        run = self.command(item.get("run"), kp + ("run",))
        remote = item.get("remote", bool(run) and os.path.basename(run[0]) == "ssh")
        if not isinstance(remote, bool):
            self.fail(kp + ("remote",), f"must be true or false, got {shown(remote)}")
        if remote and not run:
            self.fail(kp + ("remote",), "a remote host needs 'run' (how to start a process "
                      "there, e.g. ssh HOST)")
        setup = item.get("setup", "")
        if setup != "" and (not isinstance(setup, str) or not setup.strip()):
            self.fail(kp + ("setup",), f"must be the path of a file to source, got {shown(setup)}")
        if setup and not remote:
            self.fail(kp + ("setup",), "only a remote host sources a setup file (a local one's "
                      "processes inherit the runner's environment)", at_key=True)
        return Host(name, address, run, remote, setup)

    def address(self, value: Any, kp: KeyPath) -> str:
        try:
            address = ipaddress.IPv4Address(value) if isinstance(value, str) else None
        except ValueError:
            address = None
        if address is None:
            self.fail(kp, f"must be an IPv4 address (the host's ROS_IP), got {shown(value)}")
        if address.is_unspecified or address.is_multicast or str(address) == "255.255.255.255":
            self.fail(kp, f"{address} is not the address of one host")
        return str(address)

    def command(self, value: Any, kp: KeyPath) -> tuple[str, ...]:
        if value is None:
            return ()
        if isinstance(value, str):
            try:
                words = shlex.split(value)
            except ValueError as exc:
                self.fail(kp, f"cannot be split into words: {exc}")
        elif isinstance(value, list) and all(isinstance(w, str) for w in value):
            words = list(value)
        else:
            words = None
        if not words or not all(words):
            self.fail(kp, "must be a command prefix (a string such as 'ssh robot1' or "
                      f"'ip netns exec ns1', or a list of words), got {shown(value)}")
        return tuple(words)

    def robots(self, value: Any, hosts: Sequence[Host]) -> tuple[tuple[tuple[str, str], ...],
                                                                  tuple[tuple[str, Mark], ...]]:
        names = [h.name for h in hosts]
        if not isinstance(value, dict) or not value:
            self.fail(("robots",), "must map each robot to the name of its host (hosts: "
                      f"{', '.join(names)})")
        out: list[tuple[str, str]] = []
        marks: list[tuple[str, Mark]] = [("", self.marks.at(("robots",)))]
        for robot, host in value.items():
            kp = ("robots", robot)
            if not isinstance(robot, str) or not re.match(r"[A-Za-z][A-Za-z0-9_]*\Z", robot):
                self.fail(kp, f"{shown(robot)} is not a robot name", at_key=True)
            if host not in names:
                self.fail(kp, f"no host {shown(host)}; hosts: {', '.join(names)}")
            out.append((robot, host))
            marks.append((robot, self.marks.keys.get(kp)))
        return tuple(out), tuple(marks)

    def reachable(self, hosts: Sequence[Host], robots: Iterable[tuple[str, str]]) -> None:
        """With hosts of their own, a loopback address cannot be reached by the others."""
        used = [hosts[0]] + [h for h in hosts if h.name in {n for _, n in robots}]
        if len({h.name for h in used}) < 2:
            return
        for i, h in enumerate(hosts):
            if h in used and ipaddress.ip_address(h.address).is_loopback:
                self.fail(("hosts", i, "address"), f"{h.address} is a loopback address: the "
                          "other hosts of the mission cannot reach host " + h.name)


# -- starting and stopping a process on a host -------------------------------------------

def remote_command(host: Host, argv: Iterable[str], env: Iterable[tuple[str, str]]) -> str:
    """The one shell line a remote host runs for `argv` with the environment entries `env`
    ((key, value), ...): source the setup file, then a new session that prints its id
    (`REMOTE_PGID`) and execs the command."""
    inner = f'echo {REMOTE_PGID} $$; exec "$@"'
    words = ["setsid", "-w", "sh", "-c", inner, "sh", "env"]
    words += [f"{k}={v}" for k, v in env] + list(argv)
    line = "exec " + " ".join(shlex.quote(w) for w in words)
    if host.setup:
        line = f". {shlex.quote(host.setup)} && {line}"
    return line


def launch_argv(host: Host, argv: Iterable[str],
                env: Iterable[tuple[str, str]] = ()) -> tuple[str, ...]:
    """The local command that runs `argv` on `host`: `argv` itself on the runner's machine,
    `RUN argv` on a local host with a prefix (the environment comes from the runner), and
    `RUN 'shell line'` on a remote host (the environment `env` in that line)."""
    if not host.run:
        return tuple(argv)
    if not host.remote:
        return tuple(host.run) + tuple(argv)
    return tuple(host.run) + (remote_command(host, argv, env),)


def kill_command(run: Iterable[str], pgid: int, signum: int) -> tuple[str, ...]:
    """The local command that sends signal `signum` to process group `pgid` on the remote
    host started with the prefix `run`."""
    import signal
    name = signal.Signals(signum).name[3:]
    # `kill -SIG -PGID`: dash's kill takes no `--`; bash's and dash's take this form
    return tuple(run) + (f"kill -{name} -{int(pgid)}",)


def remote_pgid(log_path: str) -> int | None:
    """The remote process group a remote process printed first into its log, or None
    when it has not printed it (yet)."""
    try:
        with open(log_path, "rb") as f:
            head = f.read(65536).decode("utf-8", "replace")   # after the command line
    except OSError:
        return None
    for line in head.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[0] == REMOTE_PGID and parts[1].isdigit():
            return int(parts[1])
    return None


def signal_remote(run: Iterable[str], log_path: str, signum: int,
                  timeout: float = REMOTE_KILL_TIMEOUT) -> str:
    """Send `signum` to the remote process group whose id the process logging to
    `log_path` printed, through the host's prefix `run`. Returns "" when sent, else why
    not (the group id not printed yet, the kill command failed)."""
    import subprocess
    pgid = remote_pgid(log_path)
    if pgid is None:
        return f"no '{REMOTE_PGID}' line in {log_path}: the remote process did not start"
    cmd = kill_command(run, pgid, signum)
    try:
        proc = subprocess.run(list(cmd), capture_output=True, text=True, timeout=timeout,
                              stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return f"{' '.join(cmd)} took more than {timeout:g} s"
    except OSError as exc:
        return f"{' '.join(cmd)}: {exc.strerror or exc}"
    if proc.returncode != 0:
        why = (proc.stderr or proc.stdout).strip().splitlines()[-1:] or [
            f"exit status {proc.returncode}"]
        return f"{' '.join(cmd)}: {why[0]}"
    return ""


def place(spec: ProcessSpec, host: Host, env: Iterable[tuple[str, str]]) -> ProcessSpec:
    """`spec` (a `procs.ProcessSpec`) run on `host` with the mission's environment entries
    `env` for that host ((key, value), ...; `master.master_env`): its command through the
    host's prefix, its environment, and for a remote host the prefix its signals take."""
    import dataclasses
    env = tuple(env) + tuple(spec.env)
    return dataclasses.replace(spec, argv=launch_argv(host, spec.argv, env), env=env,
                               host=host.name, remote_kill=host.run if host.remote else ())
