#!/usr/bin/env python3
"""Benchmark `sim`: real-time factor of the simulator bridge with 1, 3 and 10 robots.

Each case runs the real node (`rosrun mrs_sim_bridge sim_bridge`, defaults: physics at
100 Hz, 360-beam scans at 10 Hz, odometry at 50 Hz, ground truth at 10 Hz, /clock at
100 Hz) against its own rosmaster on a free port with /use_sim_time set, as in a
mission, and a separate listener process that
subscribes to every topic the bridge publishes and drives every robot (forward, turning
away when its scan sees a wall within 0.6 m), so messages are serialised, sent and read.
The real-time factor is simulated time over wall time between the listener's first /clock
after 1 s and its last one. The same scenario is also stepped in-process without ROS
(`core_real_time_factor`), which shows what ROS publishing costs.

    bench/run sim [--duration SECONDS] [--robots 1,3,10]

Rows: case `robots=N`; metrics `real_time_factor` (wall clock), `cpu_real_time_factor`
(simulated seconds per CPU second of the bridge process while it steps, which it logs on
exit: what it reaches with a core to itself, whatever else loads the machine),
`core_real_time_factor` (in-process, no ROS, wall clock), and the message rates the
listener received per robot (`odom_hz`, `scan_hz`, in simulated time). The 1-minute load
average is recorded with each case.
"""

import argparse
import json
import math
import os
import re
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))
DATA = ROOT / "src" / "mrs_sim_bridge" / "test" / "data"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def scenario_text(n):
    """A scenario on the rooms test map with n robots on a grid of free start poses."""
    spots = [(x, y) for y in (1.0, 2.5, 6.0, 7.0) for x in (1.0, 2.5, 4.0, 7.0, 8.5, 10.0)]
    robots = "\n".join(f"  R{i + 1}: {{pose: [{x}, {y}, {0.7 * i:.2f}]}}"
                       for i, (x, y) in enumerate(spots[:n]))
    return (f"regions: {DATA / 'rooms.regions.yaml'}\nrobots:\n{robots}\n"
            "objects:\n  - {id: w, type: waste, appear_at: 1.0, region: House}\n"
            "sensors:\n  - {robot: R1, name: Waste, object: {type: waste, within: 1.0}}\n")


def run_case(n, duration, workdir, scenario=None):
    """The listener's figures for n robots: on `scenario` (a path; its robots must be
    R1..Rn) or on the generated one."""
    path = Path(scenario) if scenario else Path(workdir) / f"bench{n}.scenario.yaml"
    if not scenario:
        path.write_text(scenario_text(n))
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}")
    procs = []
    try:
        procs.append(subprocess.Popen(["rosmaster", "--core", "-p", str(port)], env=env,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        deadline = time.monotonic() + 120.0      # rosmaster is slow to start on a loaded machine
        while subprocess.run(["rosparam", "set", "/use_sim_time", "true"], env=env,
                             stderr=subprocess.DEVNULL).returncode != 0:
            if time.monotonic() > deadline:
                raise SystemExit("bench/sim: rosmaster did not answer within 120 s")
            time.sleep(1.0)
        out = Path(workdir) / f"listen{n}.{port}.json"
        listener = subprocess.Popen([sys.executable, __file__, "--listen", str(n), str(out)],
                                    env=env)
        procs.append(listener)
        time.sleep(2.0)
        bridge = subprocess.Popen(
            ["rosrun", "mrs_sim_bridge", "sim_bridge", f"_scenario:={path}",
             f"_duration:={duration}", "_wait_for:=[/clock, /R1/scan]"],
            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        procs.append(bridge)
        log, err = bridge.communicate(timeout=duration + 600)
        if bridge.returncode != 0:
            raise RuntimeError(f"sim_bridge failed: {err.strip()}")
        listener.wait(timeout=30)
        got = json.loads(out.read_text())
        # the bridge's last line: "... real-time factor F, C simulated s per CPU s"
        found = re.search(r"([0-9.]+) simulated s per CPU s", log)
        got["per_cpu"] = float(found.group(1)) if found else float("nan")
        return got
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                p.terminate()
                p.wait(timeout=10)


def core_factor(n, duration, workdir):
    """Real-time factor of the ROS-free Simulation on the same scenario, robots circling."""
    from mrs_sim_bridge.scenario import load_scenario
    from mrs_sim_bridge.simulation import Simulation
    path = Path(workdir) / f"bench{n}.scenario.yaml"
    sim = Simulation(load_scenario(path))
    names = sim.scenario.robot_names()
    start = time.perf_counter()
    try:
        while sim.time < duration:
            if sim.steps % 10 == 0:
                for name in names:
                    sim.command(name, 0.4, 0.5)
            sim.step()
        return sim.time / (time.perf_counter() - start)
    finally:
        sim.close()


def listen(n, out_path):
    """The listener process: subscribe to everything, drive the robots, time /clock."""
    import rospy
    from geometry_msgs.msg import Twist
    from nav_msgs.msg import OccupancyGrid, Odometry
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import LaserScan
    from tf2_msgs.msg import TFMessage

    from mrs_msgs.msg import Propositions, SimEvent

    rospy.init_node("bench_listener", disable_signals=True)
    names = [f"R{i + 1}" for i in range(n)]
    counts = {"odom": 0, "scan": 0, "truth": 0, "tf": 0, "sensors": 0, "events": 0}
    clock = {"first": None, "last": None}
    cmd = {name: rospy.Publisher(f"/{name}/cmd_vel", Twist, queue_size=1) for name in names}
    ahead, turn = Twist(), Twist()
    ahead.linear.x = 0.4
    turn.angular.z = 1.0

    def on_clock(msg):
        t = msg.clock.to_sec()
        if t >= 1.0:
            now = time.monotonic()
            if clock["first"] is None:
                clock["first"] = (t, now)
            clock["last"] = (t, now)

    def counter(key):
        def callback(msg):
            counts[key] += 1
        return callback

    def on_scan(msg, name):
        counts["scan"] += 1
        k = len(msg.ranges)
        front = msg.ranges[k // 2 - k // 12: k // 2 + k // 12]
        blocked = min((r for r in front if math.isfinite(r) and r > 0), default=99.0) < 0.6
        cmd[name].publish(turn if blocked else ahead)

    rospy.Subscriber("/clock", Clock, on_clock, queue_size=1000)
    rospy.Subscriber("/tf", TFMessage, counter("tf"), queue_size=1000)
    rospy.Subscriber("/map", OccupancyGrid, counter("events"), queue_size=1)
    rospy.Subscriber("/sim/events", SimEvent, counter("events"), queue_size=100)
    for name in names:
        rospy.Subscriber(f"/{name}/odom", Odometry, counter("odom"), queue_size=1000)
        rospy.Subscriber(f"/{name}/ground_truth", Odometry, counter("truth"), queue_size=1000)
        rospy.Subscriber(f"/{name}/scan", LaserScan, on_scan, name, queue_size=100)
        rospy.Subscriber(f"/{name}/sensors", Propositions, counter("sensors"), queue_size=100)
    # the bridge exits after its duration: stop when /clock has been silent for 3 s
    while clock["last"] is None or time.monotonic() - clock["last"][1] < 3.0:
        time.sleep(0.2)
    (t0, w0), (t1, w1) = clock["first"], clock["last"]
    result = {"real_time_factor": (t1 - t0) / (w1 - w0), "sim_s": t1, "counts": counts}
    Path(out_path).write_text(json.dumps(result))
    rospy.signal_shutdown("done")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=120.0, help="simulated seconds")
    parser.add_argument("--robots", default="1,3,10")
    parser.add_argument("--listen", nargs=2, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.listen:
        listen(int(args.listen[0]), args.listen[1])
        return
    from common import Results
    results = Results("sim")
    with tempfile.TemporaryDirectory() as workdir:
        for n in [int(v) for v in args.robots.split(",")]:
            case = f"robots={n}"
            got = run_case(n, args.duration, workdir)
            load = round(os.getloadavg()[0], 2)
            results.add(case, "real_time_factor", round(got["real_time_factor"], 2), "x",
                        load1=load)
            sim_s = got["sim_s"]
            results.add(case, "cpu_real_time_factor", round(got["per_cpu"], 2), "x",
                        load1=load)
            c = got["counts"]
            results.add(case, "odom_hz", round(c["odom"] / sim_s / n, 2), "Hz", load1=load)
            results.add(case, "scan_hz", round(c["scan"] / sim_s / n, 2), "Hz", load1=load)
            core = core_factor(n, min(args.duration, 60.0), workdir)
            results.add(case, "core_real_time_factor", round(core, 2), "x",
                        load1=round(os.getloadavg()[0], 2))
    results.write()


if __name__ == "__main__":
    main()
