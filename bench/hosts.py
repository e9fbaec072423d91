#!/usr/bin/env python3
"""Benchmark `hosts`: what the home-service mission sends between hosts, per robot and per
topic, and what the --record-* options add.

Runs (root only) the mission of `make demo` (specs/home_service.mrs, specs/home.scenario.yaml,
--until-done) across four hosts made of network namespaces (`mrs_mission.testbed`:
the master, the simulator bridge, the recorder and the runner on `base`, R1, R2 and R3 each
on a host of its own), once per case:

- `record=default`: the bag as run_mission records it;
- `record=scans+particles`: with --record-scans and --record-particles.

    bench/run hosts [--cases default,scans+particles] [--scenario FILE] [--rtf 3]
                    [--keep DIR]

Two measurements, both divided by the simulated seconds of the mission (the rate a team
running in real time needs; the bridge publishes by simulated time):
- from the kernel: the bytes each host's only link (`eth0` of its namespace,
  /proc/net/dev) received and sent over the whole run (start-up and stop included):
  everything, TCP/IP headers, acknowledgements, XML-RPC, retransmissions; rows
  `link_rx_Bps`, `link_tx_Bps` per `host=`;
- from TCPROS (`mission.traffic`, the runner's OUT/traffic.json, read just before it
  stops the mission): the message bytes of each publisher -> subscriber connection whose
  ends are on different hosts; rows `tcpros_Bps` per `topic=` (summed over the robots
  for per-robot topics: `/R*/scan`, and per robot `robot=R1,topic=/R1/scan`), and per
  `host=` `tcpros_sent_Bps`, `tcpros_received_Bps`.
Also per case: `bag_bytes`, `bag_Bps`, `sim_s`, `wall_s`, `real_time_factor`, the
1-minute load at the end (`load1`); per topic `recorded_Bps`, the message bytes the recorder
received (on whatever host they were published): what each topic adds to the bag.

The simulator runs on the first host, so the laser scans, odometry, tf and cmd_vel that a
real robot keeps on board cross the network here; the `source` column says which topics
are the simulator's (`simulator`), the team's own (`team`) and the runner's or recorder's
(`runner`).
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

from common import Results  # noqa: E402

from mrs_mission.testbed import INTERFACE, Testbed  # noqa: E402

SPEC = ROOT / "specs" / "home_service.mrs"
SCENARIO = ROOT / "specs" / "home.scenario.yaml"
HOSTS = ("base", "r1", "r2", "r3")
ROBOTS = {"R1": "r1", "R2": "r2", "R3": "r3"}
CASES = {"default": [], "scans+particles": ["--record-scans", "--record-particles"]}
# topics a real robot keeps on board (the simulator's side of this mission)
SIMULATOR = ("scan", "odom", "tf", "tf_static", "cmd_vel", "clock", "ground_truth", "sensors")


def source(topic):
    """simulator / team / runner, for the table (see the module docstring)."""
    leaf = topic.rsplit("/", 1)[-1]
    if leaf in SIMULATOR:
        return "simulator"
    if topic in ("/rosout", "/rosout_agg", "/mission/info", "/map") or leaf == "particlecloud":
        return "runner"
    return "team"


def generic(name):
    """/R1/scan -> /R*/scan (topics and node names)."""
    return re.sub(r"^/(R[0-9]+)/", "/R*/", name)


def run_case(name, extra, scenario, rtf, workdir):
    bed = Testbed("b", HOSTS)
    out = Path(workdir) / name
    out.mkdir(parents=True)
    bag = out / "mission.bag"
    try:
        bed.up()
        hosts_file = out / "hosts.yaml"
        hosts_file.write_text(bed.hosts_file(ROBOTS))
        before = {h: bed.counters(h)[INTERFACE] for h in HOSTS}
        cmd = [*bed.prefix_of("base"), "rosrun", "mrs_mission", "run_mission", str(SPEC),
               "--scenario", str(scenario), "--until-done", "--duration", "600", "--out",
               str(out), "--bag", str(bag), "--hosts", str(hosts_file),
               "--real-time-factor", str(rtf), *extra]
        t0 = time.monotonic()
        proc = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, timeout=900)
        wall = time.monotonic() - t0
        after = {h: bed.counters(h)[INTERFACE] for h in HOSTS}
    finally:
        bed.down()
    ends = re.findall(r"^\s*([0-9.]+)\s+mission\s+end:", proc.stdout, re.M)
    reason = re.findall(r"^\s*[0-9.]+\s+mission\s+end: (.*)$", proc.stdout, re.M)
    outcome = reason[-1] if reason else "?"      # "every scenario object is handled", ...
    if proc.returncode != 0 or not ends:
        # a mission that failed (a robot halted, a node died) still measured its traffic
        # until then: kept, with what ended it in every row (`outcome`)
        why = [line for line in proc.stderr.splitlines() if line.startswith("run_mission: ")
               and "warning" not in line]
        outcome = f"failed (exit status {proc.returncode}): " + (why[-1][13:] if why else "?")
        print(f"bench/run hosts: case {name}: {outcome}", flush=True)
    if not (out / "traffic.json").is_file():
        sys.stdout.write(proc.stdout[-4000:] + proc.stderr[-2000:])
        raise SystemExit(f"run_mission wrote no traffic figures in case {name}")
    with open(out / "traffic.json") as f:
        traffic = json.load(f)
    link = {h: [a - b for a, b in zip(after[h], before[h])] for h in HOSTS}
    sim = float(ends[-1]) if ends else traffic["sim_seconds"]
    return {"wall": wall, "sim": sim, "link": link, "traffic": traffic,
            "bag_bytes": os.path.getsize(bag) if bag.is_file() else 0, "outcome": outcome}


def add_case(results, name, r):
    load = round(os.getloadavg()[0], 2)
    case = f"record={name}"
    sim = r["sim"]
    results.add(case, "sim_s", sim, "s", load1=load, outcome=r["outcome"])
    results.add(case, "wall_s", round(r["wall"], 1), "s", load1=load)
    results.add(case, "real_time_factor", round(sim / r["wall"], 2), "x", load1=load)
    results.add(case, "bag_bytes", r["bag_bytes"], "B", load1=load)
    results.add(case, "bag_Bps", round(r["bag_bytes"] / sim), "B/s", load1=load)
    for h in HOSTS:
        rx, tx = r["link"][h][:2]
        results.add(f"{case},host={h}", "link_rx_Bps", round(rx / sim), "B/s")
        results.add(f"{case},host={h}", "link_tx_Bps", round(tx / sim), "B/s")
    t = r["traffic"]
    seconds = t["seconds"]       # the simulated seconds the runner's counters ran
    for h in t["hosts"]:
        results.add(f"{case},host={h['host']}", "tcpros_sent_Bps", round(h["sent_per_s"]), "B/s")
        results.add(f"{case},host={h['host']}", "tcpros_received_Bps",
                    round(h["received_per_s"]), "B/s")
    results.add(case, "tcpros_crossing_Bps", round(t["crossing_bytes_per_s"]), "B/s")
    by_generic = {}
    for topic in t["topics"]:
        g = generic(topic["topic"])
        by_generic[g] = by_generic.get(g, 0) + topic["bytes"]
        m = re.match(r"^/(R[0-9]+)/", topic["topic"])
        if m:
            results.add(f"{case},robot={m.group(1)},topic={topic['topic']}", "tcpros_Bps",
                        round(topic["bytes_per_s"]), "B/s", source=source(topic["topic"]))
    links, ends = {}, {}
    for c in t["connections"]:
        if c["publisher_host"] != c["subscriber_host"]:
            g = generic(c["topic"])
            links[g] = links.get(g, 0) + 1
            ends.setdefault(g, set()).add(f"{generic(c['publisher'])}->{generic(c['subscriber'])}")
    for g, nbytes in sorted(by_generic.items(), key=lambda kv: -kv[1]):
        results.add(f"{case},topic={g}", "tcpros_Bps", round(nbytes / seconds), "B/s",
                    source=source(g), crossing_connections=links[g],
                    ends=" ".join(sorted(ends[g])))
    # what the recorder receives per topic, on any host: the bag's growth, topic by topic
    # (not /clock, which the recorder reads for its time but does not record)
    recorded = {}
    for c in t["connections"]:
        if c["subscriber"] == "/recorder" and c["topic"] != "/clock":
            g = generic(c["topic"])
            recorded[g] = recorded.get(g, 0) + c["bytes"]
    for g, nbytes in sorted(recorded.items(), key=lambda kv: -kv[1]):
        results.add(f"{case},topic={g}", "recorded_Bps", round(nbytes / seconds), "B/s",
                    source=source(g))


def main(argv=None):
    p = argparse.ArgumentParser(prog="bench/run hosts", description=__doc__.split("\n\n")[0])
    p.add_argument("--cases", default=",".join(CASES), help="comma separated: " + ", ".join(CASES))
    p.add_argument("--scenario", default=str(SCENARIO), help="the scenario (default that of "
                   "make demo)")
    p.add_argument("--rtf", type=float, default=3.0, help="--real-time-factor (default 3)")
    p.add_argument("--keep", metavar="DIR", help="write each case's mission folder (logs, "
                   "bag, report, traffic.json) into DIR/CASE and keep it (default: a "
                   "scratch folder, removed)")
    args = p.parse_args(argv)
    if os.geteuid() != 0:
        print("bench/run hosts: needs root (network namespaces)", file=sys.stderr)
        return 2
    results = Results("hosts")
    if args.keep and any((Path(args.keep) / name).exists() for name in args.cases.split(",")):
        print(f"bench/run hosts: {args.keep} already holds a case folder; give an empty "
              "--keep", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory(prefix="bench_hosts_") as scratch:
        workdir = args.keep or scratch
        for name in args.cases.split(","):
            print(f"== record={name}", flush=True)
            add_case(results, name, run_case(name, CASES[name], args.scenario, args.rtf, workdir))
    results.write()
    return 0


if __name__ == "__main__":
    sys.exit(main())
