"""What a mission sends between hosts: bytes per topic and connection, from TCPROS's own
statistics.

Every ROS 1 node answers two calls of the slave API (ROS wiki, "Slave API") over XML-RPC:
`getBusInfo` lists its connections (``[id, destination, direction, transport, topic,
connected, info]``; for a publication, direction ``o`` and the subscriber's node name as
destination) and `getBusStats` their counters (publications: ``[topic, bytes,
[[id, bytes, messages, connected], ...]]``). Joined on the connection id, the publishers'
side gives, for every topic, the message bytes sent to each subscriber; with the host of
every node (`run_mission --hosts`), those that cross hosts. The bytes are TCPROS message
data (each message with its 4-byte length); the IP, TCP and XML-RPC overhead is not in
them (the interface counters of `bench/hosts.py` have it).

`collect(master, node_hosts)` asks every node the master knows; `summarize(connections,
seconds, hosts_of_robots)` turns the connections into per-topic and per-host rates.
"""

from __future__ import annotations

import socket
import xmlrpc.client
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .master import Master

from .master import MasterError

CALLER = "/mission_runner"


@dataclass(frozen=True)
class Connection:
    """One publisher -> subscriber connection of a topic and what it carried."""
    topic: str
    publisher: str
    subscriber: str
    bytes: int
    messages: int
    publisher_host: str
    subscriber_host: str

    @property
    def crosses(self) -> bool:
        return self.publisher_host != self.subscriber_host


def _call(uri: str, method: str, timeout: float) -> Any:
    old = socket.getdefaulttimeout()
    socket.setdefaulttimeout(timeout)
    try:
        reply = getattr(xmlrpc.client.ServerProxy(uri), method)(CALLER)
    finally:
        socket.setdefaulttimeout(old)
    # [code, status message, value]; roscpp's getBusStats answers the value alone
    # ([publish stats, subscribe stats]), without code and message
    if method == "getBusStats" and isinstance(reply, list) and reply and isinstance(reply[0], list):
        return reply
    if not isinstance(reply, (list, tuple)) or len(reply) != 3 or reply[0] != 1:
        raise OSError(f"{uri}: {method}: {reply!r:.200}")
    return reply[2]


def publications(uri: str, timeout: float = 5.0) -> list[tuple[str, str, int, int]]:
    """[(topic, subscriber node, bytes, messages)] of the node at XML-RPC `uri`."""
    info = _call(uri, "getBusInfo", timeout)
    stats = _call(uri, "getBusStats", timeout)
    destination: dict[tuple[str, int], str] = {}
    for row in info:
        conn_id, dest, direction, _transport, topic = row[:5]
        if direction == "o":
            destination[(topic, conn_id)] = dest
    out: list[tuple[str, str, int, int]] = []
    for entry in stats[0]:           # rospy: [topic, bytes, conns]; roscpp: [topic, conns]
        topic, conns = entry[0], entry[-1]
        for row in conns:
            conn_id, nbytes, messages = row[:3]
            dest = destination.get((topic, conn_id))
            if dest is not None:
                out.append((topic, dest, int(nbytes), int(messages)))
    return out


def collect(master: Master, node_hosts: Mapping[str, str], default_host: str,
            timeout: float = 5.0) -> tuple[list[Connection], list[str]]:
    """Every publication connection of every node `master` (a `master.Master`) knows, as
    `Connection`s; `node_hosts` maps node name -> host (others: `default_host`). Returns
    (connections, problems): a node that does not answer is a problem, not an exception."""
    state = master.system_state()
    connections: list[Connection] = []
    problems: list[str] = []
    for node in sorted(state.nodes()):
        try:
            uri = master.lookup_node(node)
            rows = publications(uri, timeout)
        except (OSError, xmlrpc.client.Error, MasterError) as exc:
            problems.append(f"{node}: {exc}")
            continue
        for topic, dest, nbytes, messages in rows:
            connections.append(Connection(topic, node, dest, nbytes, messages,
                                          node_hosts.get(node, default_host),
                                          node_hosts.get(dest, default_host)))
    return connections, problems


def summarize(connections: Sequence[Connection], seconds: float,
              robot_hosts: Iterable[tuple[str, str]] = ()) -> dict[str, Any]:
    """The traffic as plain values: per topic the bytes per second that cross hosts (summed
    over its connections), per host the bytes per second it sends and receives across
    hosts, and per robot those of its host; `seconds` is the time the counters ran
    (simulated seconds: the rate a real-time team needs). `robot_hosts` ((robot, host),
    ...)."""
    seconds = max(float(seconds), 1e-9)
    per_topic: dict[str, dict[str, Any]] = {}
    per_host: dict[str, dict[str, Any]] = {}
    for c in connections:
        if not c.crosses:
            continue
        t = per_topic.setdefault(c.topic, {"topic": c.topic, "bytes": 0, "messages": 0,
                                           "connections": 0})
        t["bytes"] += c.bytes
        t["messages"] += c.messages
        t["connections"] += 1
        for host, key in ((c.publisher_host, "sent"), (c.subscriber_host, "received")):
            h = per_host.setdefault(host, {"host": host, "sent": 0, "received": 0})
            h[key] += c.bytes
    topics = sorted(per_topic.values(), key=lambda t: -t["bytes"])
    for t in topics:
        t["bytes_per_s"] = t["bytes"] / seconds
    hosts = sorted(per_host.values(), key=lambda h: h["host"])
    for h in hosts:
        h["sent_per_s"] = h["sent"] / seconds
        h["received_per_s"] = h["received"] / seconds
    total = sum(t["bytes"] for t in topics)
    return {"seconds": seconds, "crossing_bytes": total, "crossing_bytes_per_s": total / seconds,
            "topics": topics, "hosts": hosts, "robots": dict(robot_hosts),
            "connections": [asdict(c) for c in connections]}
