"""A group of child processes started in order and stopped in stages.

Each child runs in its own session (its own process group), so a Ctrl-C at the terminal
reaches only the runner, which then stops the children itself, in the order of their
`stage` (`STOP_ORDER`): motion first, the navigators (whose last word is a zero command;
an executor stopped first would leave its navigator driving), then the executors, the
localizers, the simulator bridge, the recorder (SIGINT, so that rosbag closes and indexes
the bag) and the master last. A child that does not exit within its `stop_timeout` after
its signal gets SIGTERM, then SIGKILL. Output of each child goes to `LOG_DIR/NAME.log`.

A `watchdog.Watchdog` knows every child's group: if the runner dies without stopping
them (SIGKILL), it stops them in the same order, so nothing is left behind.
"""

from __future__ import annotations

import logging
import os
import signal
import subprocess
import time
from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass, field
from typing import cast

log = logging.getLogger(__name__)

# The order in which stages are stopped; stages not listed stop after these, in start order.
STOP_ORDER = ("navigator", "executor", "localizer", "bridge", "recorder", "monitor", "master")


@dataclass(frozen=True)
class ProcessSpec:
    """One child: `argv`, `stage` (see STOP_ORDER), the `robot` it belongs to ("" for none).

    `env` entries are added to the runner's environment; `node` is the ROS node name it
    registers (for readiness checks), `stop_signal` what asks it to stop.
    """

    name: str
    argv: tuple[str, ...]
    stage: str
    robot: str = ""
    node: str = ""
    env: tuple[tuple[str, str], ...] = ()    # ((key, value), ...)
    stop_signal: int = signal.SIGINT
    stop_timeout: float = 10.0       # [s] of wall time before SIGTERM, then as long before SIGKILL
    host: str = ""                   # the host it runs on ("" for the runner's machine)
    remote_kill: tuple[str, ...] = ()  # a remote host's command prefix: signals go there

    def command_line(self) -> str:
        """The command as one shell-readable line (for logs and the report)."""
        import shlex
        return " ".join(shlex.quote(a) for a in self.argv)


@dataclass
class Child:
    spec: ProcessSpec
    popen: subprocess.Popen[bytes]
    log_path: str
    started: float                   # time.monotonic() at start
    returncode: int | None = None
    stopped_by: str = ""             # "" (exited on its own), or the signal that ended it
    reported: bool = field(default=False)
    remote_problems: list[str] = field(default_factory=list)   # remote signals that failed

    @property
    def pid(self) -> int:
        return self.popen.pid


@dataclass(frozen=True)
class Stopped:
    """How one child ended: its name, exit status and what it took (`how`)."""
    name: str
    stage: str
    returncode: int
    how: str        # "exited" (before the stop), "SIGINT", "SIGTERM", "SIGKILL"


class ProcessGroup:
    """Children started with `start`, watched with `poll`, stopped with `stop`; `close()`
    once every child is stopped (`stop()` without `keep` does it)."""

    def __init__(self, log_dir: str, env: Mapping[str, str] | None = None,
                 order: Sequence[str] = STOP_ORDER) -> None:
        from .watchdog import Watchdog
        self.log_dir = log_dir
        self.env = dict(os.environ if env is None else env)
        self.children: list[Child] = []
        self.order = order
        os.makedirs(log_dir, exist_ok=True)
        self.watchdog: Watchdog | None = Watchdog(os.path.join(log_dir, "watchdog.log"))

    def start(self, spec: ProcessSpec) -> Child:
        """Start `spec` now; returns its `Child`. Raises OSError when it cannot be run."""
        env = dict(self.env)
        env.update(dict(spec.env))
        log_path = os.path.join(self.log_dir, f"{spec.name}.log")
        with open(log_path, "ab") as out:
            out.write(f"$ {spec.command_line()}\n".encode())
            out.flush()
            popen = subprocess.Popen(list(spec.argv), stdout=out, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL, env=env, start_new_session=True)
        child = Child(spec, popen, log_path, time.monotonic())
        self.children.append(child)
        rank = self.order.index(spec.stage) if spec.stage in self.order else len(self.order)
        if self.watchdog is not None:
            self.watchdog.add(popen.pid, spec.stop_signal, spec.stop_timeout, rank,
                              remote=(spec.remote_kill, log_path) if spec.remote_kill else None)
        log.debug("started %s (pid %d): %s", spec.name, popen.pid, spec.command_line())
        return child

    def get(self, name: str) -> Child:
        for child in self.children:
            if child.spec.name == name:
                return child
        raise KeyError(f"no process {name!r}; processes: {', '.join(c.spec.name for c in self.children)}")

    def poll(self) -> list[Child]:
        """Children that exited since the last call (each reported once), in start order."""
        out: list[Child] = []
        for child in self.children:
            if child.returncode is None:
                child.returncode = child.popen.poll()
            if child.returncode is not None and not child.reported:
                child.reported = True
                out.append(child)
        return out

    def running(self) -> list[Child]:
        return [c for c in self.children if c.popen.poll() is None]

    def stop(self, order: Sequence[str] | None = None,
             keep: Collection[str] = ()) -> list[Stopped]:
        """Stop every child still running, stage by stage, except the stages in `keep`;
        returns a `Stopped` per child stopped (or found exited), in start order."""
        order = self.order if order is None else order
        ranks = {stage: i for i, stage in enumerate(order)}
        stages: list[str] = []
        for child in self.children:
            stage = child.spec.stage
            if stage not in stages and stage not in keep:
                stages.append(stage)
        stages.sort(key=lambda s: ranks.get(s, len(order)))
        results: dict[str, Stopped | None] = {}
        for stage in stages:
            members = [c for c in self.children if c.spec.stage == stage]
            for child in members:
                results[child.spec.name] = self._stop_stage_member(child)
            self._wait_stage(members, results)
        if not keep:
            self.close()
        # _wait_stage replaced every None (a child signalled) by how it stopped
        return cast("list[Stopped]",
                    [results[c.spec.name] for c in self.children if c.spec.name in results])

    def close(self) -> None:
        """Tell the watchdog that every child is stopped (it then exits, acting on nothing)."""
        if self.watchdog is not None:
            self.watchdog.done()
            self.watchdog = None

    def _stop_stage_member(self, child: Child) -> Stopped | None:
        if child.popen.poll() is not None:
            child.returncode = child.popen.returncode
            return Stopped(child.spec.name, child.spec.stage, child.returncode, "exited")
        _signal(child, child.spec.stop_signal)
        child.stopped_by = signal.Signals(child.spec.stop_signal).name
        return None

    def _wait_stage(self, members: Sequence[Child], results: dict[str, Stopped | None]) -> None:
        """Wait for the signalled members of a stage, escalating to SIGTERM and SIGKILL."""
        pending = [c for c in members if results[c.spec.name] is None]
        for escalation in (None, signal.SIGTERM, signal.SIGKILL):
            if escalation is not None:
                for child in pending:
                    _signal(child, escalation)
                    child.stopped_by = escalation.name
            deadline = time.monotonic() + max((c.spec.stop_timeout for c in pending), default=0)
            while pending and time.monotonic() < deadline:
                pending = [c for c in pending if c.popen.poll() is None]
                if pending:
                    time.sleep(0.05)
            if not pending:
                break
        for child in members:
            if results[child.spec.name] is None:
                child.returncode = child.popen.wait()
                child.reported = True
                results[child.spec.name] = Stopped(child.spec.name, child.spec.stage,
                                                   child.returncode, child.stopped_by)


def _signal(child: Child, sig: int) -> None:
    """Send `sig` to the child's process group (rosrun execs the node, roscore forks). A
    child on a remote host is the ssh client: the signal goes to the remote group
    (`hosts.signal_remote`), and only SIGKILL (or a failed remote signal) ends the client."""
    if child.spec.remote_kill and child.popen.poll() is None:
        from .hosts import signal_remote
        problem = signal_remote(child.spec.remote_kill, child.log_path, sig)
        if not problem and sig != signal.SIGKILL:
            return
        if problem:
            child.remote_problems.append(f"{signal.Signals(sig).name}: {problem}")
            log.warning("%s on host %s: %s", child.spec.name, child.spec.host, problem)
    try:
        os.killpg(child.popen.pid, sig)
    except ProcessLookupError:
        pass


def tail(path: str, lines: int = 15) -> str:
    """The last `lines` lines of a log file ("" when it cannot be read)."""
    try:
        with open(path, "rb") as f:
            f.seek(0, os.SEEK_END)
            size = f.tell()
            f.seek(max(0, size - 8192))
            text = f.read().decode("utf-8", "replace")
    except OSError:
        return ""
    return "\n".join(text.splitlines()[-lines:])
