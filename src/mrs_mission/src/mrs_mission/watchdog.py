"""The watchdog of a mission's processes: when the runner dies, its children die too.

Each child of the runner leads a process group of its own (so a Ctrl-C at the terminal
reaches only the runner), so nothing would stop them if the runner were killed (SIGKILL,
the OOM killer, a crash): roscore, the bridge, the nodes and the recorder would keep
running, unsupervised, robots included. `Watchdog` starts this module as a process of its
own session, holding the reading end of a pipe; the runner writes a line per child
(`add PGID SIGNAL TIMEOUT RANK`, and for a child on a remote host the JSON
`{"run": PREFIX, "log": LOG}` after it) and `done` after it stopped them itself. When the pipe
closes without `done` (the runner died), the watchdog stops every group in the order of
their ranks (`procs.STOP_ORDER`: motion first) as the runner would: the child's stop
signal to the whole group, SIGTERM after its timeout, then SIGKILL; a remote child's
signals go to its group on the remote host (`hosts.signal_remote`), as the runner sends
them. A recorder stopped so closes its bag (SIGINT).

    python -m mrs_mission.watchdog      # reads the lines on stdin
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterable, Sequence
from typing import IO, Any

# a watched group: (pgid, signal, timeout [s], rank[, remote {"run": prefix, "log": path}])
Group = tuple[int, int, float, int] | tuple[int, int, float, int, dict[str, Any] | None]


class Watchdog:
    """The runner's end: `add(child)` for each child started, `done()` when all stopped."""

    def __init__(self, log_path: str | None = None) -> None:
        out: IO[bytes] | int = open(log_path, "ab") if log_path else subprocess.DEVNULL
        try:
            self.proc = subprocess.Popen([sys.executable, "-m", __name__], stdin=subprocess.PIPE,
                                         stdout=out, stderr=subprocess.STDOUT,
                                         start_new_session=True, env=dict(os.environ))
        finally:
            if log_path and not isinstance(out, int):
                out.close()

    def _send(self, line: str) -> None:
        try:
            self._stdin().write(f"{line}\n".encode())
            self._stdin().flush()
        except (BrokenPipeError, ValueError, OSError):
            pass

    def _stdin(self) -> IO[bytes]:
        if self.proc.stdin is None:
            raise AssertionError("the watchdog is started with stdin=PIPE")
        return self.proc.stdin

    def add(self, pgid: int, stop_signal: int, timeout: float, rank: int,
            remote: tuple[Sequence[str], str] | None = None) -> None:
        """Watch group `pgid`; `remote` = (command prefix, log path) for a child on a
        remote host."""
        line = f"add {pgid} {int(stop_signal)} {float(timeout)} {int(rank)}"
        if remote is not None:
            line += " " + json.dumps({"run": list(remote[0]), "log": remote[1]})
        self._send(line)

    def done(self) -> None:
        """Every child was stopped by the runner: the watchdog exits without acting."""
        self._send("done")
        try:
            self._stdin().close()
        except OSError:
            pass
        try:
            self.proc.wait(5.0)
        except subprocess.TimeoutExpired:
            self.proc.kill()


def alive(pgid: int) -> bool:
    """Whether process group `pgid` still has a member."""
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def send(group: Group, sig: int) -> None:
    """Signal one watched group (pgid, signal, timeout, rank[, remote]); a remote one on
    its host (the local ssh client too on SIGKILL, or when the remote signal failed)."""
    pgid, remote = group[0], (group[4] if len(group) > 4 else None)
    if remote is not None:
        from .hosts import signal_remote
        problem = signal_remote(remote["run"], remote["log"], sig)
        if problem:
            print(f"watchdog: {problem}", flush=True)
        elif sig != signal.SIGKILL:
            return
    try:
        os.killpg(pgid, sig)
    except ProcessLookupError:
        pass


def stop_groups(groups: Sequence[Group], poll: float = 0.05) -> None:
    """Stop `groups` ((pgid, signal, timeout, rank[, remote]), ...) rank by rank: the
    signal, then SIGTERM after the timeout, then SIGKILL after as long again."""
    for rank in sorted({g[3] for g in groups}):
        members = [g for g in groups if g[3] == rank]
        for escalation in (None, signal.SIGTERM, signal.SIGKILL):
            pending = [g for g in members if alive(g[0])]
            if not pending:
                break
            for g in pending:
                send(g, g[1] if escalation is None else escalation)
            deadline = time.monotonic() + max(g[2] for g in pending)
            while time.monotonic() < deadline and any(alive(g[0]) for g in pending):
                time.sleep(poll)


def main(stream: Iterable[str] | None = None) -> int:
    stream = stream or sys.stdin
    signal.signal(signal.SIGINT, signal.SIG_IGN)      # only the pipe tells it to act
    groups: list[Group] = []
    for line in stream:
        parts = line.split(None, 5)
        if parts[:1] == ["done"]:
            return 0
        if parts[:1] == ["add"] and len(parts) in (5, 6):
            remote = json.loads(parts[5]) if len(parts) == 6 else None
            groups.append((int(parts[1]), int(parts[2]), float(parts[3]), int(parts[4]), remote))
    if groups:
        print(f"watchdog: the mission runner is gone; stopping {len(groups)} process groups",
              flush=True)
        stop_groups(groups)
    return 0


if __name__ == "__main__":
    sys.exit(main())
