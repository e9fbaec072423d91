"""What the mission benchmarks share: one run_mission process, its output read for the
moments simulated time starts and the mission ends, and every process it starts sampled
with psutil (bench/mission.py, bench/fleet.py).

`run_sampled(cmd)` returns a `Run`: wall time, the marks ("start" at "== recording",
"end" and "sim_end" at the runner's first "end:" line), the output, the exit status and
the `Sampler`, whose `cpu(group, start, end)` sums CPU seconds per process label or kind
(`label`, `kind`) over the whole run or between two marks.
"""

import os
import subprocess
import threading
import time
from dataclasses import dataclass

import psutil

KINDS = ("bridge", "executor", "localizer", "navigator", "robot", "recorder", "roscore",
         "runner")


def label(proc):
    """A node name for a process of the mission (R1/localizer, roscore/rosmaster, ...)."""
    try:
        cmd = proc.cmdline()
    except (psutil.NoSuchProcess, psutil.AccessDenied):
        return None
    text = " ".join(cmd)
    if "catkin_find" in text or "rospack" in text or (cmd and cmd[0] == "find"):
        return "rosrun (finding executables)"
    name = ns = None
    for arg in cmd:
        if arg.startswith("__name:="):
            name = arg.split(":=", 1)[1]
        elif arg.startswith("__ns:="):
            ns = arg.split(":=", 1)[1].strip("/")
    if name:
        return f"{ns}/{name}" if ns else name
    for key in ("rosmaster", "rosout", "roscore"):
        if key in text:
            return f"roscore/{key}" if key != "roscore" else "roscore"
    if "run_mission" in text:
        return "run_mission"
    return os.path.basename(cmd[0]) if cmd else None


def kind(lab):
    """The process kind of a `label` (`R1/localizer` -> localizer, `sim_bridge` -> bridge)."""
    lab = lab or ""
    for k in ("executor", "localizer", "navigator", "robot"):     # robot: parts in one process
        if lab.endswith("/" + k) or lab == k:
            return k
    if "bridge" in lab:
        return "bridge"
    if "record" in lab:
        return "recorder"
    if lab.startswith("roscore"):
        return "roscore"
    if lab == "run_mission":
        return "runner"
    return "other"


class Sampler:
    """CPU seconds and resident memory of a process and every descendant, sampled until
    they are gone (the last sample of a process is what it used); `mark(name)` keeps the
    CPU seconds of every process at that moment."""

    def __init__(self, root_pid):
        self.root = psutil.Process(root_pid)
        self.labels, self.kinds, self.cpu_s = {}, {}, {}   # per pid
        self.marks = {}                                     # name -> cpu_s at that moment
        self.peak_rss, self.peak_by_kind = 0, {}
        self.lock = threading.Lock()          # `mark` runs in the output reader's thread

    def sample(self):
        try:
            procs = [self.root] + self.root.children(recursive=True)
        except psutil.NoSuchProcess:
            return
        rss, by_kind = 0, {}
        with self.lock:
            for p in procs:
                try:
                    t, mem = p.cpu_times(), p.memory_info().rss
                    if self.labels.get(p.pid) is None:
                        self.labels[p.pid] = lab = label(p)
                        self.kinds[p.pid] = kind(lab)
                except (psutil.NoSuchProcess, psutil.AccessDenied):
                    continue
                self.cpu_s[p.pid] = t.user + t.system        # children's are their own rows
                rss += mem
                k = self.kinds[p.pid]
                by_kind[k] = by_kind.get(k, 0) + mem
            self.peak_rss = max(self.peak_rss, rss)
            for k, v in by_kind.items():
                self.peak_by_kind[k] = max(self.peak_by_kind.get(k, 0), v)

    def mark(self, name):
        self.sample()
        with self.lock:
            self.marks[name] = dict(self.cpu_s)

    def cpu(self, group=label, start=None, end=None):
        """{group(label): (CPU seconds, processes)} over the run, or between two marks."""
        a = self.marks.get(start, {}) if start else {}
        b = self.marks.get(end, self.cpu_s) if end else self.cpu_s
        out = {}
        for pid, seconds in b.items():
            key = group(self.labels.get(pid))
            sec, count = out.get(key, (0.0, 0))
            out[key] = (sec + seconds - a.get(pid, 0.0), count + 1)
        return out


@dataclass
class Run:
    wall: float          # [s] the whole process
    marks: dict          # "start", "end": time.monotonic(); "sim_end": simulated [s]
    lines: list
    returncode: int
    sampler: Sampler


def run_sampled(cmd, cwd, every=0.5):
    """Run `cmd` (a run_mission command), sampling its processes every `every` seconds."""
    marks, lines = {}, []
    t0 = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            cwd=cwd)
    sampler = Sampler(proc.pid)

    def reader():
        for text in proc.stdout:
            lines.append(text)
            if text.startswith("== recording"):
                marks["start"] = time.monotonic()
                sampler.mark("start")
            elif " end: " in text and "end" not in marks:
                marks["end"] = time.monotonic()
                marks["sim_end"] = float(text.split()[0])
                sampler.mark("end")

    thread = threading.Thread(target=reader, daemon=True)
    thread.start()
    while proc.poll() is None:
        sampler.sample()
        time.sleep(every)
    thread.join(10)
    return Run(time.monotonic() - t0, marks, lines, proc.returncode, sampler)
