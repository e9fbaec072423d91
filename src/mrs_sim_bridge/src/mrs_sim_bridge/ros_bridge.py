"""Node `sim_bridge`: the simulated world behind the topics of real robot bases.

    rosrun mrs_sim_bridge sim_bridge _scenario:=specs/home.scenario.yaml [_real_time_factor:=1]

Names. The bridge serves every robot of the scenario, so it cannot live in one robot's
namespace: a robot R's topics are the relative names R/cmd_vel, R/odom, ..., resolved in
the bridge's namespace (/R/cmd_vel when it runs in /, as below; /sim/R/cmd_vel with
__ns:=/sim), each remappable on its own (`R1/cmd_vel:=/robot1/velocity`). The map's names
are map_server's, relative too (map, map_metadata, static_map), and so is sim/events.
/clock, /tf and /tf_static stay absolute (rospy's clock and tf2's listeners read those
names; they remap by their full name, `/tf:=/sim_tf`).

Per robot R of the scenario (frames R/odom, R/base_link, R/base_scan):
  subscribes  /R/cmd_vel       geometry_msgs/Twist (linear.x, angular.z; stale after 0.5 s);
                               a non-finite one is rejected with a warning (the robot then
                               stops once the last good command goes stale)
              /R/props         mrs_msgs/Propositions (R's actions -> scenario effects); one
                               whose `robot` is another robot, or whose names and values
                               differ in length, is rejected with a warning
  publishes   /R/odom          nav_msgs/Odometry, noisy and drifting, at ~odom_rate
              /R/scan          sensor_msgs/LaserScan at ~scan_rate (miss: +inf)
              /R/ground_truth  nav_msgs/Odometry in `map`, at ~ground_truth_rate
              /R/sensors       mrs_msgs/Propositions, on change and at ~sensor_rate
              /R/tf            with ~robot_tf_topic:=tf, tf2_msgs/TFMessage: R's
                               odom -> base_link alone, with odometry (each robot's
                               nodes can then listen to their own transforms only)
Shared:       /clock (rosgraph_msgs/Clock, every 1 / ~clock_rate s of simulated time),
              /tf (R/odom -> R/base_link, every robot in one message, with odometry),
              /tf_static (R/base_link -> R/base_scan, latched), /map (latched),
              /map_metadata (nav_msgs/MapMetaData, latched),
              /sim/events (mrs_msgs/SimEvent, every change of an object).
  serves      /static_map (nav_msgs/GetMap): the map, as map_server serves it.
It does not publish map -> R/odom (the localizer does).

Params: ~scenario (required), ~map (override), ~real_time_factor (0 = as fast as the
CPU allows), ~duration [s] (0 = forever), ~seed, ~gui, ~wait_for (topics that need a
subscriber before time starts), ~wait_for_node (that subscriber must be this node),
~startup_status (executors' mrs_msgs/ExecutorStatus topics: until each has chosen its
initial state or halted, time runs at most at ~startup_real_time_factor, 1.0, or at the
cap when that is lower; run_mission gives every robot's /R/status),
~queue_size (0 = synchronous publishing), ~robot_tf_topic ("" = none), the rates
~physics_rate ~clock_rate ~odom_rate ~ground_truth_rate ~scan_rate ~sensor_rate
~scenario_rate [Hz], the laser ~scan_beams ~scan_range_min ~scan_range_max ~scan_noise
~scan_height ~scan_angle_min ~scan_fov, and the odometry errors ~odom_scale_error
~odom_rot_scale_error ~odom_yaw_drift ~odom_sigma_trans ~odom_sigma_rot
~odom_sigma_rot_per_m (see docs/simulation.md, "Simulator bridge").

Simulated time is the bridge's own: it stamps every message with it and never reads
rospy's clock. Exit status 2 on a bad scenario or parameter (the error on stderr, one line);
an unknown parameter is warned about once at start-up, naming the nearest known one.
"""

import collections
import logging
import math
import sys
import time
import warnings

import rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import MapMetaData, OccupancyGrid, Odometry
from nav_msgs.srv import GetMap, GetMapResponse
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage

from mrs_msgs.msg import ExecutorStatus, Propositions, SimEvent
from mrs_synthesis.errors import MrsError
from mrs_synthesis.node_edge import (
    bug_text,
    drop_rospy_clock,
    parameter_warnings,
    route_to_rosout,
)

from . import ros_messages as rm
from .params import KNOWN, NODE, read_params
from .scenario import load_scenario
from .simulation import Pacer, Simulation, StartGate

LOG = logging.getLogger("mrs_sim_bridge")
REPORT_PERIOD = 10.0     # [s] of wall time between progress lines in the log


class Bridge:
    """Publishers, subscribers and the main loop around one `Simulation`."""

    def __init__(self, config, scenario):
        self.config = config
        self.sim = Simulation(scenario, config.sim)
        self.inbox = collections.deque()      # (kind, robot, payload) from callbacks
        self.names = scenario.robot_names()
        queue = config.queue_size or None
        with warnings.catch_warnings():       # rospy warns about queue_size=None
            warnings.simplefilter("ignore", SyntaxWarning)
            self.pub_clock = rospy.Publisher("/clock", Clock, queue_size=queue)   # absolute: see above
            self.pub_tf = rospy.Publisher("/tf", TFMessage, queue_size=queue)
            self.pub = {n: self._robot_publishers(n, queue) for n in self.names}
        self.pub_tf_static = rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True)
        self.pub_map = rospy.Publisher("map", OccupancyGrid, queue_size=1, latch=True)
        self.pub_map_metadata = rospy.Publisher("map_metadata", MapMetaData, queue_size=1,
                                                latch=True)
        self.map_msg = rm.occupancy_grid(scenario.occupancy)
        self.map_service = rospy.Service("static_map", GetMap, self._on_static_map)
        self.pub_events = rospy.Publisher("sim/events", SimEvent, queue_size=100)
        self.msgs = [rm.RobotMessages(n, config.sim.laser, config.sim.scan_rate)
                     for n in self.names]
        self.tf_msg = TFMessage([m.tf for m in self.msgs])
        self.robot_tf = []           # (publisher, TFMessage of that robot's transform)
        if config.robot_tf_topic:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", SyntaxWarning)
                self.robot_tf = [(rospy.Publisher(f"{n}/{config.robot_tf_topic}", TFMessage,
                                                  queue_size=queue), TFMessage([m.tf]))
                                 for n, m in zip(self.names, self.msgs)]
        self.clock_msg = Clock()
        # the bridge is the source of /clock: with /use_sim_time rospy would subscribe it
        # to its own messages; it sets rospy's time itself instead (`publish`)
        self.sets_rostime = drop_rospy_clock(rospy)
        self.rejected = collections.Counter()     # (topic kind, robot) -> messages rejected
        for n in self.names:
            rospy.Subscriber(f"{n}/cmd_vel", Twist, self._on_cmd_vel, n, queue_size=10)
            rospy.Subscriber(f"{n}/props", Propositions, self._on_props, n, queue_size=10)
        self.start_gate = StartGate([rospy.resolve_name(t) for t in config.startup_status])
        self.status_subs = [rospy.Subscriber(t, ExecutorStatus, self._on_status,
                                             rospy.resolve_name(t), queue_size=10)
                            for t in config.startup_status]

    def startup_factor(self):
        """The real-time factor cap until every executor has started: the start-up cap,
        or the mission's when that is lower."""
        c = self.config
        if c.real_time_factor > 0:
            return min(c.real_time_factor, c.startup_real_time_factor)
        return c.startup_real_time_factor

    def _on_status(self, msg, topic):
        self.start_gate.report(topic, msg.state >= 0 or msg.phase == ExecutorStatus.HALTED)

    def _robot_publishers(self, name, queue):
        return {
            "odom": rospy.Publisher(f"{name}/odom", Odometry, queue_size=queue),
            "truth": rospy.Publisher(f"{name}/ground_truth", Odometry, queue_size=queue),
            "scan": rospy.Publisher(f"{name}/scan", LaserScan, queue_size=queue),
            "sensors": rospy.Publisher(f"{name}/sensors", Propositions, queue_size=10,
                                       latch=True),
        }

    # -- callbacks: convert and queue; the main loop applies them ------------------------

    def _reject(self, topic, name, why):
        key = (topic, name)
        self.rejected[key] += 1
        count = self.rejected[key]
        if count & (count - 1) == 0:          # the 1st, 2nd, 4th, 8th, ... of each kind
            LOG.warning("%s rejected (%d so far): %s", rospy.resolve_name(f"{name}/{topic}"),
                        count, why)

    def _on_cmd_vel(self, msg, name):
        v, w = msg.linear.x, msg.angular.z
        if not (math.isfinite(v) and math.isfinite(w)):
            self._reject("cmd_vel", name, f"linear.x {v} and angular.z {w} must be finite")
            return
        self.inbox.append(("cmd", name, (v, w)))

    def _on_props(self, msg, name):
        if len(msg.names) != len(msg.values):
            self._reject("props", name, f"{len(msg.names)} names but {len(msg.values)} values")
            return
        if msg.robot and msg.robot != name:
            self._reject("props", name, f"the message is of robot {msg.robot!r}, not {name}")
            return
        self.inbox.append(("props", name, dict(zip(msg.names, msg.values))))

    def _on_static_map(self, request):
        return GetMapResponse(self.map_msg)

    def _drain(self):
        sim = self.sim
        while self.inbox:
            kind, name, payload = self.inbox.popleft()
            if kind == "cmd":
                sim.command(name, *payload)
            else:
                sim.set_actions(name, payload)

    # -- publishing ----------------------------------------------------------------------

    def publish_latched(self):
        self.pub_map.publish(self.map_msg)
        self.pub_map_metadata.publish(self.map_msg.info)
        self.pub_tf_static.publish(rm.static_transforms(self.names, self.config.sim.laser.height))

    def publish(self, step):
        t = rm.stamp(step.time_ns)
        sim = self.sim
        if step.clock:
            self.clock_msg.clock = t
            self.pub_clock.publish(self.clock_msg)
            if self.sets_rostime:
                rospy.rostime._set_rostime(t)       # what rospy's /clock callback does
        if step.odom:
            for r, m in zip(sim.robots, self.msgs):
                self.pub[r.name]["odom"].publish(m.fill_odom(t, r.odometry, sim.dt))
            self.pub_tf.publish(self.tf_msg)
            for pub, msg in self.robot_tf:
                pub.publish(msg)
        if step.ground_truth:
            for r, m in zip(sim.robots, self.msgs):
                self.pub[r.name]["truth"].publish(m.fill_truth(t, r))
        for index, ranges in step.scans:
            self.pub[self.names[index]]["scan"].publish(self.msgs[index].fill_scan(t, ranges))
        for index, values in step.sensors:
            r = sim.robots[index]
            region = sim.regions.region_at(r.x, r.y)
            self.pub[r.name]["sensors"].publish(rm.propositions(t, r.name, values, region))
        for event in step.events:
            LOG.info("event %s %s (%s) %s", event.kind, event.object, event.object_type,
                     event.detail)
            self.pub_events.publish(rm.sim_event(event))

    # -- main loop -----------------------------------------------------------------------

    def wait_for_subscribers(self):
        """Hold time at 0 (publishing /clock at 0) until each ~wait_for topic has a
        subscriber (with ~wait_for_node, a connection from that node: a recorder then has
        every one of them from the first instant, not only the first to connect)."""
        if not self.config.wait_for:
            return
        node = self.config.wait_for_node
        LOG.info("waiting for %s on %s", node or "subscribers", ", ".join(self.config.wait_for))
        publishers = [self._publisher(t) for t in self.config.wait_for]
        while not rospy.is_shutdown():
            if node:
                missing = [p for p in publishers if not p.impl.has_connection(node)]
            else:
                missing = [p for p in publishers if p.get_num_connections() == 0]
            if not missing:
                return
            self.pub_clock.publish(rm.clock(0))
            time.sleep(0.1)

    def _publisher(self, topic):
        topic = rospy.resolve_name(topic)
        for pubs in self.pub.values():
            for p in pubs.values():
                if p.resolved_name == topic:
                    return p
        for p in (self.pub_clock, self.pub_tf, self.pub_events, self.pub_map,
                  self.pub_map_metadata, self.pub_tf_static):
            if p.resolved_name == topic:
                return p
        raise MrsError(f"sim_bridge: ~wait_for: {topic} is not a topic the bridge publishes")

    def run(self):
        """Step and publish until shutdown or ~duration; returns the real-time factor and
        the simulated seconds per second of the process's CPU time."""
        sim, config = self.sim, self.config
        starting = not self.start_gate.open
        pacer = Pacer(self.startup_factor() if starting else config.real_time_factor)
        if starting:
            LOG.info("real-time factor cap %s until every executor has started (%s)",
                     self.startup_factor(), ", ".join(sorted(self.start_gate.waiting)))
        start_wall = last_report = time.monotonic()
        start_cpu = time.process_time()
        start_sim = sim.time
        while not rospy.is_shutdown():
            if self.inbox:
                self._drain()
            step = sim.step()
            self.publish(step)
            if config.duration and sim.time >= config.duration:
                break
            if starting and self.start_gate.open:
                starting = False
                pacer.set_factor(config.real_time_factor)
                for sub in self.status_subs:
                    sub.unregister()
                LOG.info("every executor has started at sim time %.2f s: real-time factor "
                         "cap %s from now on", sim.time, config.real_time_factor or "none")
            pacer.wait(sim.time)
            if sim.steps % 500 == 0 and time.monotonic() - last_report > REPORT_PERIOD:
                last_report = time.monotonic()
                LOG.info("sim time %.1f s, real-time factor %.1f", sim.time,
                         (sim.time - start_sim) / (last_report - start_wall))
        wall = time.monotonic() - start_wall
        cpu = time.process_time() - start_cpu
        simulated = sim.time - start_sim
        return simulated / wall if wall > 0 else 0.0, simulated / cpu if cpu > 0 else 0.0


def main(argv: list[str] | None = None) -> None:
    rospy.init_node(NODE, argv=argv)
    route_to_rosout(rospy, "mrs_sim_bridge")
    try:
        given = rospy.get_param("~", {})
        for line in parameter_warnings(NODE, given, KNOWN):
            rospy.logwarn(line)
        config, _ = read_params(given)
        scenario = load_scenario(config.scenario, config.map or None)
        bridge = Bridge(config, scenario)
    except MrsError as exc:
        print(exc, file=sys.stderr, flush=True)
        raise SystemExit(2) from None
    try:
        bridge.publish_latched()
        bridge.wait_for_subscribers()
        LOG.info("%d robots on %s (%d wall boxes), real-time factor cap %s",
                 len(bridge.names), scenario.map_path, len(bridge.sim.world.rectangles),
                 config.real_time_factor or "none")
        factor, per_cpu = bridge.run()
        LOG.info("stopped at sim time %.2f s: real-time factor %.2f, %.2f simulated s per "
                 "CPU s", bridge.sim.time, factor, per_cpu)
    except MrsError as exc:
        print(exc, file=sys.stderr, flush=True)
        raise SystemExit(2) from None
    except Exception as exc:   # a bug: its traceback on rosout, exit 1 (time stops)
        rospy.logfatal(bug_text(NODE, exc))
        raise SystemExit(1) from None
    finally:
        bridge.sim.close()
