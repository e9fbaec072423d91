"""`run_mission`: synthesize a spec, run the team in the simulator, record a bag.

    rosrun mrs_mission run_mission SPEC --scenario FILE [--bag FILE] [--duration S]
        [--until-done] [--master URI] [--bind ADDRESS] [--hosts FILE] [--strict]
        [--out DIR] [--real-time-factor F] [--record-particles] [--record-scans] [--rviz]
        [--processes-per-robot N | --one-process-per-robot] [--localizer cpp|python]
    rosrun mrs_mission run_mission SPEC --no-sim --robots FILE [--master URI] [--duration S]

With --no-sim the robots already exist (`mrs_mission.robots`): no roscore, no bridge, the
nodes of each robot remapped onto its topics (docs/missions.md "Robots without the
simulator"). With --processes-per-robot 2 each robot's navigator and executor are one
process, with 1 (--one-process-per-robot) all three of its nodes
(`plan.processes_per_robot`, docs/missions.md "Mission speed"). Each robot's localizer is
the C++ node `localizer_cpp` (docs/navigation.md, "The C++ localizer"), or with --localizer
python, and by default with one process per robot, the Python node `localizer`.

1. Synthesizes every robot of SPEC into OUT/automata (`mrs_mission.synth`: automata whose
   robot's game did not change are reused); an unrealizable robot stops here (exit 1)
   with its diagnosis. Runs the team check (`mrs_synthesis.team`: a warning; fatal
   with --strict).
2. Starts roscore on a free port bound to 127.0.0.1 (unless --master); every process
   binds 127.0.0.1 (roscpp's too, `mrs_mission.master`), or another loopback address given
   with --bind. With --hosts FILE (`mrs_mission.hosts`) each robot's nodes run on its host
   (through the host's command prefix, e.g. `ip netns exec NS` or `ssh HOST`) and every
   process binds its host's address, with a warning (ROS 1 has no authentication); the
   master, the bridge, the recorder and this runner run on the first host. Before the
   stop, the TCPROS statistics of every node go to OUT/traffic.json (`mrs_mission.traffic`).
   Sets /use_sim_time (after its roscore's rosout started: rosout stays on the wall
   clock), publishes /mission/info
   (latched std_msgs/String, JSON: spec, scenario, automata, ...), then starts with
   rosrun the simulator bridge and per robot a localizer, a navigator and an executor
   (`mrs_mission.plan`), waits until the master shows them ready, then the recorder
   (`mrs_mission record`; simulated time starts once it listens). The bag has no /clock:
   replay it with `rosbag play --clock`, which publishes the clock from the record times.
   With --rviz, also mission_viz, a robot_state_publisher per robot and rviz on $DISPLAY
   (`mrs_mission.rviz`); one of those that exits is noted, and the mission goes on.
3. Prints one line per event (`mrs_mission.monitor`) until --duration simulated seconds have
   passed, or with --until-done every scenario object is handled, or a robot halts, or a
   node dies, or Ctrl-C.
4. Stops every process in order (navigators, executors, localizers, bridge, rosbag with
   SIGINT so the bag is closed and indexed, roscore) and prints where the bag is. A bag
   the recorder left unclosed (it died) is reindexed (`mrs_mission.recovery`). A watchdog
   process stops everything in the same order if the runner itself is killed.

Exit status: 0; 1 when a robot is unrealizable, halted or a node died (named), or the
team check failed under --strict; 2 on a usage, spec or scenario error, or a bug of the
runner (one line, no traceback); 130 on Ctrl-C.

The monitor is this process's rospy node `/mission_runner`. It subscribes /R/status,
/R/navigate/goal, /R/navigate/result, /sim/events, /clock, never /R/ground_truth (the
recorder's subscription to it starts the clock).
"""

import argparse
import collections
import dataclasses
import ipaddress
import json
import math
import os
import signal
import sys
import threading
import time
import urllib.parse

from mrs_synthesis.errors import FileError, MrsError, internal_error, report
from mrs_synthesis.maps.world import regions_path_for
from mrs_synthesis.node_edge import drop_rospy_clock

from . import plan as mplan
from . import preflight
from . import robots as mission_robots
from . import ros_report as convert
from .hosts import load_hosts, place
from .master import (
    LOOPBACK,
    Master,
    MasterError,
    bind_library,
    free_port,
    is_loopback,
    master_env,
    master_uri,
    roscore_spec,
)
from .monitor import MissionMonitor, automaton_table, line
from .procs import STOP_ORDER, ProcessGroup, tail
from .progress import ObjectTracker
from .recovery import reindex
from .robots import load_robots
from .synth import synthesize
from .team import team_check
from .traffic import collect as collect_traffic
from .traffic import summarize as summarize_traffic


def _seconds(text):
    """An argparse type: a finite number of seconds >= 0."""
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"must be a number of seconds >= 0, got {text!r}")
    return value


def build_parser():
    p = argparse.ArgumentParser(prog="run_mission", description=__doc__.split("\n\n")[0])
    p.add_argument("spec", help="the .mrs specification")
    p.add_argument("--scenario", help="the *.scenario.yaml file (required unless --no-sim)")
    p.add_argument("--no-sim", action="store_true",
                   help="no simulator: run the executors (and, where --robots says, our "
                   "localizers and navigators) against robots that already exist on the master "
                   "(--master or ROS_MASTER_URI; docs/missions.md, 'Robots without the simulator')")
    p.add_argument("--robots", metavar="FILE",
                   help="with --no-sim: each robot's topics, frames, localization, navigation "
                   "and action handlers")
    p.add_argument("--bag", help="rosbag to write (default OUT/mission.bag)")
    p.add_argument("--out", help="directory for automata, logs, bag (default out/missions/NAME)")
    p.add_argument("--duration", type=float, default=0.0, help="stop after S simulated seconds")
    p.add_argument("--until-done", action="store_true",
                   help="stop when every scenario object is handled")
    p.add_argument("--master", help="use this ROS master instead of starting roscore")
    p.add_argument("--bind", default=LOOPBACK, metavar="ADDRESS",
                   help="the loopback address every process listens on (default 127.0.0.1; "
                   "other addresses only through --hosts)")
    p.add_argument("--hosts", metavar="FILE",
                   help="a hosts file: which host runs each robot's nodes, how to start a "
                   "process there (docs/missions.md, 'Several hosts')")
    p.add_argument("--strict", action="store_true", help="a failed team check is fatal")
    p.add_argument("--team-check-timeout", type=_seconds, default=120.0, metavar="S",
                   help="stop the team check after S s of wall time and report it unsettled "
                        "(a failure: fatal with --strict); 0: no bound (default 120)")
    p.add_argument("--semantics", choices=("fastslow", "sync"), default="fastslow",
                   help="how motion is modelled: fastslow (the default: a commanded and a sensed "
                   "region, the robots react while they move) or sync (the paper's: a move is one "
                   "step, inputs are read on arrival)")
    p.add_argument("--init", choices=("robotics", "default"), default="robotics",
                   help="initial semantics of synthesis (default robotics)")
    p.add_argument("--resynthesize", action="store_true", help="do not reuse automata")
    p.add_argument("--real-time-factor", type=float, default=3.0,
                   help="cap on simulated/wall time (0: as fast as possible; default 3)")
    p.add_argument("--policy", choices=("halt", "wait", "resync"), default="halt",
                   help="the executors' policy on invalid input (default halt)")
    p.add_argument("--seed", type=int, default=1, help="simulator and localizer seed")
    p.add_argument("--max-vel", type=float, default=0.4, help="navigators' speed [m/s]")
    p.add_argument("--record-particles", action="store_true", help="also record particle clouds")
    p.add_argument("--record-scans", action="store_true", help="also record the laser scans")
    p.add_argument("--processes-per-robot", type=int, choices=(1, 2, 3), default=None,
                   metavar="N",
                   help="3 (default): a process per node; 2: each robot's navigator and "
                   "executor in one process (mrs_executor robot), its localizer apart; 1: "
                   "all three in one, which needs a capped clock (docs/missions.md, "
                   "'Mission speed')")
    p.add_argument("--one-process-per-robot", action="store_true",
                   help="the same as --processes-per-robot 1")
    p.add_argument("--localizer", choices=tuple(mplan.LOCALIZERS), default=None,
                   help="cpp (the default): localizer_cpp, the localizer in C++; python: "
                   "the localizer node, the default with --processes-per-robot 1 "
                   "(docs/navigation.md, 'The C++ localizer')")
    p.add_argument("--rviz", action="store_true",
                   help="open rviz on $DISPLAY with the mission's markers "
                        "(docs/missions.md, 'Visualization (rviz)')")
    p.add_argument("--startup-timeout", type=float, default=120.0,
                   help="wall seconds for the nodes to come up (default 120)")
    p.add_argument("--wall-timeout", type=float, default=0.0,
                   help="stop after this many wall seconds (0: no limit)")
    return p


class MonitorNode:
    """This process as the rospy node /mission_runner: publishes /mission/info, queues the
    records the monitor reads (`drain`)."""

    def __init__(self, robots, info_json, simulated=True):
        import rospy
        from std_msgs.msg import String

        from mrs_msgs.msg import ExecutorStatus, NavigateActionGoal, NavigateActionResult, SimEvent
        self.rospy = rospy
        rospy.init_node("mission_runner", disable_signals=True)
        self.queue = collections.deque()
        self.sim_time = 0.0
        self.info = rospy.Publisher(mplan.INFO_TOPIC, String, queue_size=1, latch=True)
        self.info.publish(String(info_json))
        put = self.queue.append
        for r in robots:
            rospy.Subscriber(f"/{r}/status", ExecutorStatus,
                             lambda m: put(("status", convert.status(m))), queue_size=100)
            rospy.Subscriber(f"/{r}/navigate/goal", NavigateActionGoal,
                             lambda m, r=r: put(("goal", convert.nav_goal(m, r))), queue_size=20)
            rospy.Subscriber(f"/{r}/navigate/result", NavigateActionResult,
                             lambda m, r=r: put(("result", convert.nav_result(m, r))),
                             queue_size=20)
        rospy.Subscriber("/sim/events", SimEvent, lambda m: put(("event", convert.event(m))),
                         queue_size=200)
        self.simulated = simulated
        self.start = None           # without the simulator: the ROS time the mission began
        if simulated:
            # time from the stamps of the first robot's ground truth (the bridge's 10 Hz)
            # instead of /clock (100 Hz, which cost this process 6 to 10 ms of CPU per
            # simulated second uncapped): ROS time here too, for rosout's stamps
            from nav_msgs.msg import Odometry
            drop_rospy_clock(rospy)
            rospy.Subscriber(f"/{robots[0]}/ground_truth", Odometry, self._on_truth,
                             queue_size=1)
        else:
            self.tick = threading.Thread(target=self._ros_clock, daemon=True)
            self.tick.start()

    def _ros_clock(self):
        """Without the simulator: the mission's time is ROS time (wall time, or the robots'
        /clock when their master has /use_sim_time) since the mission started."""
        while not self.rospy.is_shutdown():
            now = self.rospy.get_time()
            if now > 0:
                if self.start is None:
                    self.start = now
                self.sim_time = now - self.start
                self.queue.append(("clock", self.sim_time))
            time.sleep(0.1)

    def _on_truth(self, msg):
        self.rospy.rostime._set_rostime(msg.header.stamp)
        self.sim_time = msg.header.stamp.to_sec()
        self.queue.append(("clock", self.sim_time))

    def drain(self):
        if not self.simulated and self.start is None:    # no ROS time yet: hold the records
            return []
        out = []
        while self.queue:
            kind, record = self.queue.popleft()
            if self.start is not None and kind != "clock":   # times since the mission began
                record = dataclasses.replace(record, t=record.t - self.start)
            out.append((kind, record))
        return out

    def sleep_sim(self, seconds, wall_limit=5.0):
        """Wait until `seconds` of simulated time have passed (at most `wall_limit` [s])."""
        until = self.sim_time + seconds
        deadline = time.monotonic() + wall_limit
        while self.sim_time < until and time.monotonic() < deadline:
            time.sleep(0.05)

    def close(self):
        self.rospy.signal_shutdown("mission over")


NO_BIND_LIBRARY = ("libmrs_bind.so is not on LD_LIBRARY_PATH (catkin_make builds it): the "
                   "XML-RPC servers of roscpp processes (the recorder, rosout) will listen on "
                   "every address")


class Interrupted(Exception):
    pass


class Failure(MrsError):
    """The mission failed: a robot halted or a node died (the message names it)."""


def without_ros_args(argv):
    """`argv` without the special arguments roslaunch adds (`__name:=mission`,
    `__log:=...`), so that run_mission can be a node of a launch file."""
    return [a for a in argv if not (a.startswith("__") and ":=" in a)]


def no_sim_problem(parser, args):
    """The options that do not go with --no-sim, or that it needs (argparse's error, exit 2)."""
    if not args.no_sim:
        if args.robots:
            parser.error("--robots FILE describes robots that already exist: it goes with --no-sim")
        if not args.scenario:
            parser.error("the following arguments are required: --scenario (or --no-sim "
                         "--robots FILE for robots that already exist)")
        return
    if not args.robots:
        parser.error("--no-sim needs --robots FILE: each robot's topics and frames")
    clashes = [o for o, given in (("--scenario", args.scenario), ("--until-done", args.until_done),
                                  ("--rviz", args.rviz), ("--hosts", args.hosts),
                                  ("--record-particles", args.record_particles)) if given]
    if clashes:
        parser.error(f"--no-sim: {', '.join(clashes)} belong{'s' * (len(clashes) == 1)} to a "
                     "simulated mission (a scenario's objects and the simulator's world); "
                     "end a mission of existing robots with --duration or Ctrl-C")
    if not (args.master or os.environ.get("ROS_MASTER_URI")):
        parser.error("--no-sim: the robots' master is needed: --master URI or ROS_MASTER_URI")


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(without_ros_args(sys.argv[1:] if argv is None else argv))
    try:
        ipaddress.IPv4Address(args.bind)
    except ValueError:
        parser.error(f"--bind {args.bind}: not an IPv4 address")
    if not is_loopback(args.bind):
        parser.error(f"--bind {args.bind}: not a loopback address; a mission listens on "
                     "another address only through --hosts FILE (docs/missions.md, 'Several hosts')")
    if args.hosts and (args.master or args.bind != LOOPBACK):
        parser.error("--hosts: the hosts file says where the master runs and where every "
                     "process listens; give neither --master nor --bind with it")
    no_sim_problem(parser, args)
    if args.one_process_per_robot:
        if args.processes_per_robot not in (None, 1):
            parser.error(f"--one-process-per-robot and --processes-per-robot "
                         f"{args.processes_per_robot}: choose one")
        args.processes_per_robot = 1
    if args.processes_per_robot is None:
        args.processes_per_robot = 3
    if args.localizer is None:
        args.localizer = mplan.default_localizer(args.processes_per_robot)
    if args.processes_per_robot == 1 and args.localizer != "python":
        parser.error(f"--processes-per-robot 1 and --localizer {args.localizer}: one process "
                     "per robot is a Python process with the Python localizer in it; "
                     "--processes-per-robot 2 keeps the localizer apart")
    if args.processes_per_robot == 1 and not args.no_sim and args.real_time_factor <= 0:
        parser.error("one process per robot needs a capped --real-time-factor: uncapped, a "
                     "robot's one process falls behind the simulated clock (its localization "
                     "was lost in the home mission; docs/missions.md, 'Mission speed'); "
                     "--processes-per-robot 2 keeps the localizer apart")
    try:
        return Runner(args).run()
    except MrsError as exc:
        print(report(exc), file=sys.stderr)
        return 2
    except KeyboardInterrupt:            # before any process was started
        print("run_mission: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:             # a bug: one line, exit 2 (the processes are stopped)
        print(internal_error(exc, "running the mission"), file=sys.stderr)
        return 2


def run_log_folder(out):
    """A log folder of this run's own, `OUT/logs/<date>T<time>` (a suffix when two runs
    start in the same second), and `OUT/logs/latest` pointing at it; earlier runs' logs
    stay beside it."""
    base = os.path.abspath(os.path.join(out, "logs"))
    os.makedirs(base, exist_ok=True)
    stamp = time.strftime("%Y%m%dT%H%M%S")
    for n in range(1000):
        folder = os.path.join(base, stamp if n == 0 else f"{stamp}-{n}")
        try:
            os.mkdir(folder)
            break
        except FileExistsError:
            continue
    latest = os.path.join(base, "latest")
    tmp = f"{latest}.tmp{os.getpid()}"
    try:
        os.symlink(os.path.basename(folder), tmp)
        os.replace(tmp, latest)
    except OSError:
        pass                      # a file system without symlinks: the folder is printed
    return folder


def catch_signals():
    """From now on SIGINT and SIGTERM only set a flag: the runner stops its processes in
    order itself. Returns the flag (a dict)."""
    stop = {"signal": None}

    def on_signal(signum, frame):
        stop["signal"] = signum

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    return stop


class Runner:
    def __init__(self, args):
        self.args = args
        self.stop_flag = {"signal": None}
        name = os.path.splitext(os.path.basename(args.spec))[0]
        self.out = args.out or os.path.join("out", "missions", name)
        self.bag = os.path.abspath(args.bag or os.path.join(self.out, "mission.bag"))
        self.group = None
        self.node = None
        self.bind, self.preload = args.bind, None
        self.hosts = None
        self.master = None
        self.placed = {}             # node name -> host name, for the traffic figures
        self.recording_since = None  # time.monotonic() when the recorder was ready
        self.existing = {}           # --no-sim: robot -> robots.ExistingRobot

    # -- before any process --------------------------------------------------------------

    def prepare(self):
        """Scenario, synthesis, team check, plan; returns (config, tables) or an exit code."""
        from mrs_sim_bridge.scenario import load_scenario
        from mrs_synthesis.spec import load_mrs
        args = self.args
        if args.rviz and not os.environ.get("DISPLAY"):
            print("run_mission: --rviz needs a display and DISPLAY is not set (run the mission "
                  "under xvfb-run for a headless one)", file=sys.stderr)
            return 2
        if args.hosts:
            self.hosts = load_hosts(args.hosts)
        t0 = time.perf_counter()
        if args.no_sim:
            scenario, spec = None, load_mrs(args.spec, semantics=args.semantics)
            self.existing = load_robots(args.robots, [g.name for g in spec.games])
        else:
            scenario, spec = self.load_inputs(load_scenario, load_mrs)
            if not self.preflight(spec, scenario):
                return 2
        if self.hosts is not None:
            self.hosts.check_robots([g.name for g in spec.games])
        t1 = time.perf_counter()
        print(f"== synthesize {args.spec} ({args.semantics} semantics, {args.init} initial "
              "semantics)", flush=True)
        automata_dir = os.path.join(self.out, "automata")
        synth = synthesize(args.spec, automata_dir, init=args.init,
                           force=args.resynthesize, log=lambda s: print(s, flush=True),
                           spec=spec)
        for text in synth.lines():
            print(text, flush=True)
        reused = [r.robot for r in synth.robots if r.reused]
        if reused:
            print(f"reused the cached automata of {', '.join(reused)} ({automata_dir}: their "
                  "games are unchanged)", flush=True)
        if not synth.realizable:
            for r in synth.robots:
                if not r.realizable:
                    print(r.diagnosis, file=sys.stderr)
            bad = ", ".join(r.robot for r in synth.robots if not r.realizable)
            print(f"run_mission: not starting: {bad} unrealizable", file=sys.stderr)
            return 1
        t2 = time.perf_counter()
        ok, report = self.team(spec, synth, automata_dir)
        print(report, flush=True)
        self.phases = {"check_s": t1 - t0, "synthesis_s": t2 - t1, "team_s": time.perf_counter() - t2}
        print("== before the mission: inputs and checks %.2f s, synthesis %.2f s, team check %.2f s"
              % tuple(self.phases.values()), flush=True)
        if not ok and args.strict:
            print("run_mission: not starting: the team check failed (--strict)", file=sys.stderr)
            return 1
        config = self.configure(spec, scenario, synth)
        self.scenario = scenario
        self.spec = spec
        self.synthesis = synth
        tables = {r.name: automaton_table(r.automaton) for r in config.robots}
        return config, tables

    def preflight(self, spec, scenario):
        """Whether the spec fits the scenario; prints the notes and the disagreements."""
        args = self.args
        problems, notes = preflight.check_mission(spec, scenario)
        for note in notes:
            print(f"run_mission: note: {note}", file=sys.stderr, flush=True)
        for problem in problems:
            print(f"{args.scenario}: error: {problem}", file=sys.stderr)
        if problems:
            print(f"run_mission: {len(problems)} disagreement{'s' * (len(problems) != 1)} of "
                  f"{args.spec} and {args.scenario}; nothing synthesized or started",
                  file=sys.stderr)
        return not problems

    def configure(self, spec, scenario, synth):
        """The `MissionConfig`: robots from the scenario, or from --robots with --no-sim."""
        args = self.args
        if args.no_sim:
            regions = regions_path_for(spec.map_path) if spec.map_path else ""
            robots = mission_robots.robot_plans(spec.games, self.existing, synth.automata(),
                                                spec.regions)
        else:
            regions = scenario.regions_path
            robots = mplan.robot_plans(spec.games, scenario, synth.automata())
        return mplan.MissionConfig(
            scenario=args.scenario or "", regions=regions, robots=robots, bag=self.bag,
            real_time_factor=args.real_time_factor, seed=args.seed, policy=args.policy,
            max_vel_x=args.max_vel, record_particles=args.record_particles,
            record_scans=args.record_scans, localizer=args.localizer)

    def load_inputs(self, load_scenario, load_mrs):
        """(scenario, spec); the errors of both files when both have some."""
        args = self.args
        errors = []
        scenario = spec = None
        try:
            scenario = load_scenario(args.scenario)
        except MrsError as exc:
            errors.append(exc)
        try:
            spec = load_mrs(args.spec, semantics=args.semantics)
        except MrsError as exc:
            errors.append(exc)
        if len(errors) == 2:
            print(report(errors[0]), file=sys.stderr)
            raise errors[1]
        if errors:
            raise errors[0]
        return scenario, spec

    def team(self, spec, synth, automata_dir):
        """The team check's (ok, report), reused from `automata_dir` when no automaton and no
        game changed since it was made (`preflight.TeamCache`)."""
        automata = synth.automata()
        key = preflight.team_cache_key(spec, automata, self.args.init)
        cache = preflight.TeamCache(automata_dir)
        hit = cache.get(key)
        if hit is not None:
            print(f"team check: reused the verdict of the last run ({cache.path}): no automaton "
                  "and no game changed since", flush=True)
            return hit
        timeout = self.args.team_check_timeout or None
        ok, text, settled = team_check(spec, automata, timeout)
        if not settled:
            return ok, text
        try:
            cache.put(key, ok, text)
        except OSError as exc:
            print(f"run_mission: warning: cannot keep the team check's verdict in {cache.path} "
                  f"({exc.strerror or exc})", file=sys.stderr, flush=True)
        return ok, text

    def info(self, config):
        return {"format": "mrs-mission/1", "spec": os.path.abspath(self.args.spec),
                "scenario": os.path.abspath(self.args.scenario) if self.args.scenario else "",
                "regions": os.path.abspath(config.regions) if config.regions else "",
                "map": os.path.abspath(self.scenario.map_path if self.scenario is not None
                                       else self.spec.map_path or ""),
                "simulated": not self.args.no_sim,
                "init": self.args.init, "semantics": self.args.semantics,
                "robots": [r.name for r in config.robots],
                "automata": {r.name: os.path.abspath(r.automaton) for r in config.robots},
                "start_regions": {r.name: r.region for r in config.robots},
                "bag": self.bag, "duration": self.args.duration,
                "until_done": self.args.until_done,
                "real_time_factor": self.args.real_time_factor,
                "hosts": ({r: self.hosts.host_of(r).name for r in (x.name for x in config.robots)}
                          if self.hosts else {}),
                "started": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "argv": sys.argv}

    # -- the run -------------------------------------------------------------------------

    def run(self):
        prepared = self.prepare()
        if isinstance(prepared, int):
            return prepared
        config, tables = prepared
        os.makedirs(os.path.dirname(self.bag), exist_ok=True)
        logs = run_log_folder(self.out)
        self.stop_flag = catch_signals()
        self.group = ProcessGroup(logs)
        code = 0
        try:
            self.start(config, logs)
            monitor = MissionMonitor([r.name for r in config.robots], tables,
                                     ObjectTracker(self.scenario), self.args.duration,
                                     self.args.until_done)
            code = self.watch(monitor)
        except Interrupted:
            print("run_mission: interrupted; stopping", flush=True)
            code = 130
        except (Failure, MasterError, OSError) as exc:
            print(f"run_mission: {exc}", file=sys.stderr, flush=True)
            code = 1
        finally:
            self.shutdown()
            self.recover_bag()
        return code if code else self.bag_code()

    def check_signal(self):
        if self.stop_flag["signal"] is not None:
            raise Interrupted()

    def binding(self):
        """(address, libmrs_bind.so or None) for every process; warns about what it means."""
        args = self.args
        preload = bind_library()
        if self.hosts is not None:
            exposed = [a for a in self.hosts.addresses() if not is_loopback(a)]
            if exposed:
                print(f"run_mission: warning: --hosts {args.hosts}: the mission's processes "
                      f"listen on {', '.join(exposed)}; ROS 1 has no authentication, so anyone "
                      "who can reach those addresses can command the robots or stop the "
                      "mission", file=sys.stderr, flush=True)
            if preload is None:
                print(f"run_mission: warning: {NO_BIND_LIBRARY}", file=sys.stderr, flush=True)
            return self.hosts.first.address, preload
        if args.master:
            host = urllib.parse.urlparse(args.master).hostname or ""
            if not is_loopback(host):
                print(f"run_mission: note: the master {args.master} is not on this host; its other "
                      f"nodes cannot reach this mission's, which listen on {args.bind} (a mission "
                      "across hosts is run with --hosts FILE)", file=sys.stderr, flush=True)
        if preload is None:
            print(f"run_mission: warning: {NO_BIND_LIBRARY}", file=sys.stderr, flush=True)
        return args.bind, preload

    def start(self, config, logs):
        args = self.args
        self.bind, self.preload = self.binding()
        if args.no_sim:              # the robots' master; its /use_sim_time is theirs
            uri = args.master or os.environ["ROS_MASTER_URI"]
        else:
            uri = args.master or self.start_roscore(logs)
        env = dict(master_env(uri, self.log_dir(logs), self.bind, self.preload))
        self.group.env.update(env)
        os.environ.update({k: v for k, v in env.items() if k != "LD_PRELOAD"})
        master = self.master = Master(uri)
        master.wait_up(10.0)
        if not args.no_sim:
            if not args.master:
                self.rosout_on_wall_time(master)
            master.set_param("/use_sim_time", True)
        print(f"== master {uri}; logs in {logs}", flush=True)
        self.node = MonitorNode([r.name for r in config.robots], json.dumps(self.info(config)),
                                simulated=not args.no_sim)
        nodes = (mission_robots.plan_nodes(config, self.existing) if args.no_sim
                 else mplan.plan_nodes(config))
        nodes = mplan.processes_per_robot(nodes, args.processes_per_robot)
        planned = [self.on_host(p, uri, logs) for p in nodes]
        for p in planned:
            self.group.start(p.spec)
        if args.rviz:
            self.start_viz(config, master)
        self.wait_ready(master, planned)
        rec = (mission_robots.recorder(config, self.existing) if args.no_sim
               else mplan.recorder(config))
        self.group.start(rec.spec)
        self.wait_ready(master, [rec])
        self.recording_since = time.monotonic()
        print(f"== recording {self.bag}", flush=True)

    def start_viz(self, config, master):
        """--rviz: the robots' URDFs, mission_viz, robot_state_publishers and rviz."""
        from .rviz import plan_viz
        viz = plan_viz(config, self.scenario, self.out)
        for name, value in viz.params:
            master.set_param(name, value)
        for spec in viz.processes:
            self.group.start(spec)
        print(f"== rviz with {viz.config_path}", flush=True)

    def log_dir(self, logs, host=None):
        """ROS_LOG_DIR of a host's processes: OUT/logs, or OUT/logs/HOST with --hosts."""
        if self.hosts is None:
            return logs
        return os.path.join(logs, (host or self.hosts.first).name)

    def on_host(self, planned, uri, logs):
        """`planned` with its command run on its robot's host (--hosts); as it is without."""
        if self.hosts is None:
            return planned
        host = self.hosts.host_of(planned.spec.robot) if planned.spec.robot else self.hosts.first
        self.placed[planned.spec.node] = host.name
        if host == self.hosts.first:
            return planned
        env = master_env(uri, self.log_dir(logs, host), host.address, self.preload)
        print(f"== {planned.spec.name} on {host.name} ({host.address})", flush=True)
        return dataclasses.replace(planned, spec=place(planned.spec, host, env))

    @staticmethod
    def rosout_on_wall_time(master, timeout=10.0):
        """Wait until roscore's rosout subscribes to /rosout (it has then read
        /use_sim_time, which a roscpp node reads once, as it starts), so that
        /use_sim_time, set after, leaves it on the wall clock: on simulated time it would
        read /clock (100 Hz; 3 to 5 ms of CPU per simulated second uncapped) for nothing,
        since what it logs and forwards carries its publishers' stamps. After `timeout`
        [s] it goes on without."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                if master.system_state().subscribes("/rosout", "/rosout"):
                    return
            except MasterError:
                pass
            time.sleep(0.05)

    def start_roscore(self, logs, attempts=3):
        """roscore on a free port of 127.0.0.1 (of the first host); another port when one
        was taken meanwhile."""
        for attempt in range(attempts):
            try:
                port = free_port(self.bind)
            except OSError as exc:
                if self.hosts is None:
                    raise
                raise FileError(self.hosts.path, f"the first host's address {self.bind} is not "
                                f"an address of this machine ({exc.strerror}): run_mission runs "
                                "on the first host") from None
            uri = master_uri(port, self.bind)
            core = self.group.start(roscore_spec(port, self.log_dir(logs), self.bind,
                                                 self.preload))
            try:
                Master(uri).wait_up(30.0, alive=lambda c=core: c.popen.poll() is None)
                return uri
            except MasterError:
                if core.popen.poll() is None or attempt + 1 == attempts:
                    raise
                core.reported = True      # a roscore that lost its port is no dead node

    def wait_ready(self, master, planned):
        deadline = time.monotonic() + self.args.startup_timeout
        while True:
            self.check_signal()
            self.check_children()
            state = master.system_state()
            missing = [m for p in planned for m in p.ready.missing(state)]
            if not missing:
                return
            if time.monotonic() > deadline:
                raise Failure(f"nodes not ready after {self.args.startup_timeout:g} s: "
                              + "; ".join(missing))
            time.sleep(0.2)

    def check_children(self):
        for child in self.group.poll():
            if child.spec.stage == "viz":     # rviz closed, say: the mission goes on
                print(f"run_mission: note: {child.spec.name} exited (exit status "
                      f"{child.returncode}); the mission goes on; its log: {child.log_path}",
                      file=sys.stderr, flush=True)
                continue
            what = f" while recording {self.bag}" if child.spec.stage == "recorder" else ""
            raise Failure(f"{child.spec.name} died{what} (exit status {child.returncode}); "
                          f"the end of {child.log_path}:\n{tail(child.log_path)}")

    def watch(self, monitor):
        wall_end = time.monotonic() + self.args.wall_timeout if self.args.wall_timeout else None
        print(line(0.0, "robot", "what"), flush=True)
        while True:
            self.check_signal()
            for text in monitor.feed_batch(self.node.drain()):
                print(text, flush=True)
            if monitor.halted or monitor.finished():
                for text in monitor.flush():
                    print(text, flush=True)
            if monitor.halted:
                robot, status = next(iter(monitor.halted.items()))
                self.node.sleep_sim(1.0)      # let the bag take the halted status
                raise Failure(f"robot {robot} halted: {status.error}")
            self.check_children()
            reason = monitor.finished()
            if reason:
                print(line(monitor.time, "mission", f"end: {reason}"), flush=True)
                return 0
            if wall_end is not None and time.monotonic() > wall_end:
                for text in monitor.flush():
                    print(text, flush=True)
                print(line(monitor.time, "mission", f"end: wall-clock limit "
                           f"{self.args.wall_timeout:g} s"), flush=True)
                return 0
            time.sleep(0.05)

    # -- the end -------------------------------------------------------------------------

    def traffic(self):
        """Before the stop: the TCPROS statistics of every node (--hosts) into
        OUT/traffic.json, and one line on what crossed hosts."""
        if self.hosts is None or self.master is None or self.recording_since is None:
            return
        sim = self.node.sim_time if self.node is not None else 0.0
        wall = time.monotonic() - self.recording_since
        try:
            conns, problems = collect_traffic(self.master, self.placed, self.hosts.first.name)
        except (MasterError, OSError) as exc:
            print(f"run_mission: note: no traffic figures: {exc}", file=sys.stderr, flush=True)
            return
        summary = summarize_traffic(conns, sim or wall, self.hosts.robots)
        summary.update({"sim_seconds": sim, "wall_seconds": wall, "problems": problems})
        path = os.path.join(self.out, "traffic.json")
        with open(path, "w") as f:
            json.dump(summary, f, indent=1)
        print(f"== traffic across hosts: {summary['crossing_bytes_per_s'] / 1000:.1f} kB per "
              f"simulated second of TCPROS message data ({len(summary['topics'])} topics); "
              f"{path}", flush=True)
        for p in problems:
            print(f"run_mission: note: no traffic figures from {p}", file=sys.stderr, flush=True)

    def shutdown(self):
        if self.group is None:
            return
        try:
            self.traffic()
        finally:                      # whatever happened there, the processes stop
            stopped = self.group.stop(STOP_ORDER, keep=("master",))
        if self.node is not None:
            self.node.close()
        stopped += self.group.stop()
        for s in stopped:
            if s.how not in ("exited", "SIGINT"):
                print(f"run_mission: {s.name} needed {s.how} to stop", file=sys.stderr)
        for child in self.group.children:
            for problem in child.remote_problems:
                print(f"run_mission: {child.spec.name} on host {child.spec.host}: {problem}; "
                      "it may still run there", file=sys.stderr)
        self.group = None

    def recover_bag(self):
        """When the recorder left BAG.active (it died, or needed SIGKILL), reindex it into
        BAG so that a report can still be made."""
        active = self.bag + ".active"
        if os.path.isfile(self.bag) or not os.path.isfile(active):
            return
        print(f"run_mission: the recorder left {active} unclosed; reindexing it", file=sys.stderr,
              flush=True)
        result = reindex(active, self.bag)
        print(f"run_mission: {result.message}", file=sys.stderr, flush=True)

    def bag_code(self):
        if os.path.isfile(self.bag):
            print(f"== bag: {self.bag}", flush=True)
            return 0
        active = self.bag + ".active"
        if os.path.isfile(active):
            print(f"run_mission: the recorder left {active} unclosed", file=sys.stderr)
        else:
            print(f"run_mission: no bag was written ({self.bag})", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
