"""Recovering the bag of a recorder that did not close it.

The recorder (`mrs_mission record`, as `rosbag record`) writes `BAG.active` and renames it
to `BAG` when it closes the bag (on SIGINT). A recorder that dies (a crash, SIGKILL, the
OOM killer) leaves `BAG.active` without its index, which `rosbag` and `mission_report`
cannot read. `rosbag reindex` rebuilds the index from the chunks written; `reindex(active,
bag)` runs it on a copy in a scratch directory beside the bag and, when it succeeds, moves
the result to `bag` and removes `active`.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass

REINDEX_TIMEOUT = 300.0      # [s] of wall time for `rosbag reindex`


@dataclass(frozen=True)
class Reindexed:
    ok: bool
    bag: str         # the bag written (when ok)
    message: str     # what happened, for the user


def reindex(active: str, bag: str, timeout: float = REINDEX_TIMEOUT,
            command: Sequence[str] = ("rosbag", "reindex")) -> Reindexed:
    """Rebuild the index of `active` into `bag` with `rosbag reindex` (see the module
    docstring). Never raises for a failed reindex: the result says what happened."""
    if not os.path.isfile(active):
        return Reindexed(False, "", f"{active} does not exist")
    scratch = tempfile.mkdtemp(prefix=".reindex_", dir=os.path.dirname(os.path.abspath(bag)))
    try:
        proc = subprocess.run([*command, "--output-dir", scratch, active], capture_output=True,
                              text=True, timeout=timeout, stdin=subprocess.DEVNULL)
        out = os.path.join(scratch, os.path.basename(active))
        if proc.returncode != 0 or not os.path.isfile(out):
            why = (proc.stderr or proc.stdout).strip().splitlines()[-1:] or [f"exit status {proc.returncode}"]
            return Reindexed(False, "", f"rosbag reindex {active} failed: {why[0]}")
        os.replace(out, bag)
        os.remove(active)
        return Reindexed(True, bag, f"reindexed {active} into {bag}")
    except subprocess.TimeoutExpired:
        return Reindexed(False, "", f"rosbag reindex {active} took more than {timeout:g} s")
    except OSError as exc:
        return Reindexed(False, "", f"rosbag reindex {active}: {exc.strerror or exc}")
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
