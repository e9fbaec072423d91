"""Hosts on one machine: network namespaces joined by a bridge, for a mission across hosts.

`Testbed(tag, hosts)` makes, with iproute2 (root only), one network namespace per host
(`NAME_PREFIX + tag + "_" + host`), each with its loopback and one interface `eth0`, the
end of a veth pair whose other end sits on a Linux bridge in a namespace of its own
(`..._br`). Host i gets the address `SUBNET.(i + 1)/24`; no namespace has a route outside
that /24, so nothing the mission sends can leave the namespaces (a packet to any other
address fails with "network unreachable"). The root namespace is not touched: no
interface, address or route is added there.

    bed = Testbed("t1", ("base", "r1", "r2", "r3"))
    bed.up()              # removes the leftovers of a crashed run by name prefix first
    try:
        text = bed.hosts_file({"R1": "r1", ...})   # a run_mission --hosts file
        bed.run("base", [...])                     # a command inside a namespace
        bed.impair(delay_ms=20, loss=0.01)         # tc netem on every eth0
        bed.counters("r1")                          # /proc/net/dev of that namespace
    finally:
        bed.down()

Run as a script it removes every namespace of a prefix: `python -m
mrs_mission.testbed down [TAG]`.
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from mrs_synthesis.errors import MrsError

NAME_PREFIX = "mrsh"
SUBNET = "10.213.0"         # /24, used only inside the namespaces
INTERFACE = "eth0"
NetDev = dict[str, tuple[int, int, int, int]]   # interface -> (rx_bytes, tx_bytes, rx_packets, tx_packets)


class TestbedError(MrsError):
    """An `ip` or `tc` command failed (the message has the command and its error)."""


def ip_command(*args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
    """Run a command (`ip ...`, `tc ...`); TestbedError with its stderr when it fails."""
    proc = subprocess.run(list(args), capture_output=True, text=True, stdin=subprocess.DEVNULL,
                          timeout=30)
    if check and proc.returncode != 0:
        raise TestbedError(f"{' '.join(args)}: {proc.stderr.strip() or proc.returncode}")
    return proc


def namespaces() -> list[str]:
    """The names of every network namespace `ip netns` knows."""
    out = ip_command("ip", "netns", "list").stdout
    return [line.split()[0] for line in out.splitlines() if line.strip()]


def remove_leftovers(prefix: str) -> list[str]:
    """Delete every namespace whose name starts with `prefix` (the veth ends and the bridge
    in them go with it), after SIGKILL to each process still in one (`ip netns pids`: a
    crashed run's, which would keep its namespace alive); returns their names."""
    gone = [n for n in namespaces() if n.startswith(prefix)]
    for name in gone:
        pids = ip_command("ip", "netns", "pids", name, check=False).stdout.split()
        for pid in pids:
            try:
                os.kill(int(pid), signal.SIGKILL)
            except (ProcessLookupError, ValueError):
                pass
        ip_command("ip", "netns", "delete", name, check=False)
    return gone


def parse_net_dev(text: str) -> NetDev:
    """{interface: (rx_bytes, tx_bytes, rx_packets, tx_packets)} from /proc/net/dev."""
    out: NetDev = {}
    for line in text.splitlines()[2:]:
        if ":" not in line:
            continue
        name, rest = line.split(":", 1)
        f = rest.split()
        out[name.strip()] = (int(f[0]), int(f[8]), int(f[1]), int(f[9]))
    return out


def parse_snmp(text: str) -> dict[str, dict[str, int]]:
    """{"Tcp": {"RetransSegs": n, ...}, ...} from /proc/net/snmp (pairs of lines: the
    field names, then the values)."""
    out: dict[str, dict[str, int]] = {}
    lines = [line.split() for line in text.splitlines() if line.strip()]
    for names, values in zip(lines[::2], lines[1::2]):
        proto = names[0].rstrip(":")
        out[proto] = {k: int(v) for k, v in zip(names[1:], values[1:])}
    return out


@dataclass(frozen=True)
class NetHost:
    name: str            # the host's name in the hosts file
    netns: str           # its namespace
    address: str


class Testbed:
    """Namespaces `hosts` (names; the first runs the master) on a bridge (module docstring)."""

    def __init__(self, tag: str, hosts: Iterable[str], subnet: str = SUBNET) -> None:
        self.prefix = f"{NAME_PREFIX}{tag}_"
        self.bridge_ns = self.prefix + "br"
        self.hosts = tuple(NetHost(h, self.prefix + h, f"{subnet}.{i + 1}")
                           for i, h in enumerate(hosts))
        self.subnet = subnet
        self.impaired = ""

    def host(self, name: str) -> NetHost:
        for h in self.hosts:
            if h.name == name:
                return h
        raise KeyError(name)

    def up(self) -> None:
        """Create the namespaces, the bridge and the links (after removing leftovers)."""
        remove_leftovers(self.prefix)
        br = self.bridge_ns
        ip_command("ip", "netns", "add", br)
        ip_command("ip", "netns", "exec", br, "sh", "-c",
                   "echo 1 > /proc/sys/net/ipv6/conf/default/disable_ipv6 && "
                   "echo 1 > /proc/sys/net/ipv6/conf/all/disable_ipv6")
        ip_command("ip", "-n", br, "link", "add", "br0", "type", "bridge")
        ip_command("ip", "-n", br, "link", "set", "br0", "up")
        for i, h in enumerate(self.hosts):
            ip_command("ip", "netns", "add", h.netns)
            # IPv4 only: no IPv6 link-local chatter (router solicitations) in the counters
            ip_command("ip", "netns", "exec", h.netns, "sh", "-c",
                       "echo 1 > /proc/sys/net/ipv6/conf/default/disable_ipv6 && "
                       "echo 1 > /proc/sys/net/ipv6/conf/all/disable_ipv6")
            ip_command("ip", "-n", h.netns, "link", "set", "lo", "up")
            end = f"v{i}"
            ip_command("ip", "-n", br, "link", "add", end, "type", "veth", "peer", "name",
                       INTERFACE, "netns", h.netns)
            ip_command("ip", "-n", br, "link", "set", end, "master", "br0", "up")
            ip_command("ip", "-n", h.netns, "addr", "add", f"{h.address}/24", "dev", INTERFACE)
            ip_command("ip", "-n", h.netns, "link", "set", INTERFACE, "up")

    def down(self) -> list[str]:
        """Remove every namespace of this testbed (and of a crashed run of the same tag)."""
        return remove_leftovers(self.prefix)

    def routes(self, name: str) -> list[str]:
        """The IPv4 routing table of host `name`'s namespace (lines of `ip route`)."""
        out = ip_command("ip", "-n", self.host(name).netns, "route", "show", "table", "all")
        return [line.strip() for line in out.stdout.splitlines() if line.strip()]

    def prefix_of(self, name: str) -> tuple[str, ...]:
        """The command prefix that runs a process in host `name`'s namespace."""
        return ("ip", "netns", "exec", self.host(name).netns)

    def run(self, name: str, argv: Sequence[str], **kwargs: Any) -> subprocess.CompletedProcess[Any]:
        """`subprocess.run` of `argv` in host `name`'s namespace (`kwargs` as there)."""
        return subprocess.run([*self.prefix_of(name), *argv], **kwargs)

    def counters(self, name: str) -> NetDev:
        """/proc/net/dev of host `name`'s namespace, parsed (`parse_net_dev`)."""
        proc = ip_command(*self.prefix_of(name), "cat", "/proc/net/dev")
        return parse_net_dev(proc.stdout)

    def tcp_retransmits(self, name: str) -> int:
        """TCP segments host `name`'s namespace sent again (`RetransSegs` of /proc/net/snmp)."""
        text = ip_command(*self.prefix_of(name), "cat", "/proc/net/snmp").stdout
        return parse_snmp(text)["Tcp"]["RetransSegs"]

    def dropped(self, name: str) -> int:
        """Packets the impairment dropped on host `name`'s link so far: the netem qdisc's
        `dropped` (egress), or the iptables rule's packet counter (ingress); 0 without."""
        netns = self.host(name).netns
        if self.impaired.startswith("netem"):
            out = ip_command("tc", "-n", netns, "-s", "qdisc", "show", "dev", INTERFACE).stdout
            m = re.search(r"dropped (\d+)", out)
            return int(m.group(1)) if m else 0
        if self.impaired.startswith("iptables"):
            out = ip_command("ip", "netns", "exec", netns, "iptables", "-L", "INPUT", "-v",
                             "-n", "-x").stdout
            return sum(int(line.split()[0]) for line in out.splitlines()
                       if "DROP" in line and "statistic" in line)
        return 0

    def impair(self, delay_ms: float = 20, loss: float = 0.01) -> None:
        """`tc netem` delay and loss on the egress of every host's eth0 (a packet between
        two hosts is delayed once). TestbedError when the kernel has no netem."""
        for h in self.hosts:
            ip_command("tc", "-n", h.netns, "qdisc", "add", "dev", INTERFACE, "root", "netem",
                       "delay", f"{delay_ms:g}ms", "loss", f"{loss * 100:g}%")
        self.impaired = f"netem delay {delay_ms:g} ms, loss {loss * 100:g} %"

    def drop(self, loss: float = 0.01) -> None:
        """Random loss without netem: iptables' `statistic` match drops `loss` of the packets
        each host receives on its link (INPUT: the sender does not learn of it, as on a
        lossy wire; a drop in OUTPUT would be reported to the sending socket). TestbedError
        when it cannot."""
        for h in self.hosts:
            ip_command("ip", "netns", "exec", h.netns, "iptables", "-A", "INPUT", "-i",
                       INTERFACE, "-m", "statistic", "--mode", "random", "--probability",
                       f"{loss:g}", "-j", "DROP")
        self.impaired = f"iptables loss {loss * 100:g} % (no delay)"

    def hosts_file(self, robots: Mapping[str, str]) -> str:
        """The text of a `run_mission --hosts` file: the first host without a prefix (the
        runner runs in its namespace), the others through `ip netns exec`; `robots`
        maps robot -> host name."""
        lines = ["# made by mrs_mission.testbed", "hosts:"]
        for i, h in enumerate(self.hosts):
            lines.append(f"  - name: {h.name}")
            lines.append(f"    address: {h.address}")
            if i:
                lines.append(f"    run: ip netns exec {h.netns}")
        lines.append("robots:")
        lines += [f"  {r}: {h}" for r, h in robots.items()]
        return "\n".join(lines) + "\n"


def netem_available() -> tuple[bool, str]:
    """Whether the kernel has the netem qdisc (CONFIG_NET_SCH_NETEM), tried in a scratch
    namespace; (bool, why not)."""
    name = f"{NAME_PREFIX}probe_netem"
    remove_leftovers(name)
    try:
        ip_command("ip", "netns", "add", name)
        proc = ip_command("tc", "-n", name, "qdisc", "add", "dev", "lo", "root", "netem",
                          "delay", "1ms", check=False)
        return proc.returncode == 0, proc.stderr.strip()
    finally:
        remove_leftovers(name)


def main(argv: Sequence[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) not in (1, 2) or argv[0] != "down":
        print("usage: python -m mrs_mission.testbed down [TAG]", file=sys.stderr)
        return 2
    gone = remove_leftovers(NAME_PREFIX + (argv[1] + "_" if len(argv) == 2 else ""))
    print(f"removed {len(gone)} namespaces: {' '.join(gone)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
