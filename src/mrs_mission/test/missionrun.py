"""Running run_mission from a test: in its own process group, so that a timeout (or any
end of the test) stops every process the runner started, never leaving a mission behind."""

import os
import signal
import subprocess


def run_mission(cmd, timeout, cwd):
    """`subprocess.run(cmd)` with output captured; on timeout the whole process group gets
    SIGINT (the runner's ordered stop), then SIGKILL; returns the CompletedProcess (return
    code -9 or the runner's after a timeout, with the output so far)."""
    p = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         start_new_session=True)
    try:
        out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGINT)
        try:
            out, err = p.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            out, err = p.communicate()
        err += f"\n(run_mission stopped after the test's timeout of {timeout:.0f} s)"
    finally:
        try:
            os.killpg(p.pid, signal.SIGKILL)    # anything left of the group
        except ProcessLookupError:
            pass
    return subprocess.CompletedProcess(cmd, p.returncode, out, err)
