"""A ROS master for one mission: a free port, roscore bound to loopback, the master API.

The master API is XML-RPC (ROS wiki, "Master API"): `getSystemState`, `setParam`,
`getParam`, `getUri`, each answering ``[code, status message, value]`` with code 1 on
success. Talking to it through `xmlrpc.client` keeps this module free of rospy, so the
runner can watch nodes register without being a node itself.

Binding (ROS 1 has no authentication, so where a process listens is the protection):
`master_env` gives every process of a mission ROS_IP and ROS_HOSTNAME, which rosmaster,
rospy (XML-RPC and TCPROS) and roscpp's TCPROS server bind to, and for roscpp's XML-RPC
server, which binds every address whatever ROS_IP says, MRS_BIND_ADDRESS with
LD_PRELOAD of `libmrs_bind.so` (cpp/bind_address.c), which makes it bind that address.
The address is loopback unless the user asks for another (`run_mission --bind`).
"""

from __future__ import annotations

import ipaddress
import os
import socket
import time
import xmlrpc.client
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from mrs_synthesis.errors import MrsError

from .procs import ProcessSpec

LOOPBACK = "127.0.0.1"
CALLER = "/mission_runner"
Env = tuple[tuple[str, str], ...]      # ((key, value), ...), as `ProcessSpec.env`


class MasterError(MrsError):
    """The master did not answer, or answered with an error."""


def free_port(host: str = LOOPBACK) -> int:
    """A TCP port that nothing listens on at `host` right now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind((host, 0))
        return s.getsockname()[1]


def master_uri(port: int, host: str = LOOPBACK) -> str:
    return f"http://{host}:{port}/"


BIND_LIBRARY = "libmrs_bind.so"


def is_loopback(address: str) -> bool:
    """Whether `address` (an IP address or a host name) is a loopback address."""
    if address == "localhost":
        return True
    try:
        return ipaddress.ip_address(address).is_loopback
    except ValueError:
        return False


def bind_library(search: str | None = None) -> str | None:
    """The path of libmrs_bind.so on LD_LIBRARY_PATH (catkin's devel or install `lib`),
    or None when it is not built."""
    path = os.environ.get("LD_LIBRARY_PATH", "") if search is None else search
    for directory in filter(None, path.split(os.pathsep)):
        candidate = os.path.join(directory, BIND_LIBRARY)
        if os.path.isfile(candidate):
            return candidate
    return None


# The C++ nodes' (roscpp's) console output as the log files of a mission want it: no
# colour codes (rosconsole honours NO_COLOR) and each line written at once, as rospy's
# are, where stdout to a file was block-buffered (and lost on a kill)
LOG_ENV = (("NO_COLOR", "1"), ("ROSCONSOLE_STDOUT_LINE_BUFFERED", "1"))


def master_env(uri: str, log_dir: str | None = None, bind: str = LOOPBACK,
               preload: str | None = None) -> Env:
    """The environment entries every process of a mission gets (a tuple of pairs): the
    master, and the address every process binds to and advertises (`bind`; with
    `preload`, the path of libmrs_bind.so, roscpp's XML-RPC servers bind it too); and
    `LOG_ENV`."""
    env = [("ROS_MASTER_URI", uri), ("ROS_IP", bind), ("ROS_HOSTNAME", bind),
           ("MRS_BIND_ADDRESS", bind), *LOG_ENV]
    if preload:
        others = [p for p in os.environ.get("LD_PRELOAD", "").split(":") if p and p != preload]
        env.append(("LD_PRELOAD", ":".join([preload] + others)))
    if log_dir:
        env.append(("ROS_LOG_DIR", log_dir))
    return tuple(env)


def roscore_spec(port: int, log_dir: str | None = None, bind: str = LOOPBACK,
                 preload: str | None = None) -> ProcessSpec:
    """roscore on `port` of `bind` (loopback), stopped last (with SIGINT, then SIGTERM)."""
    uri = master_uri(port, bind)
    return ProcessSpec("roscore", ("roscore", "-p", str(port)), "master",
                       env=master_env(uri, log_dir, bind, preload), stop_timeout=10.0)


@dataclass(frozen=True)
class SystemState:
    """Who publishes and subscribes what: topic -> frozenset of node names."""
    publishers: dict[str, frozenset[str]]
    subscribers: dict[str, frozenset[str]]
    services: dict[str, frozenset[str]]      # service -> the nodes that provide it

    def publishes(self, node: str, topic: str) -> bool:
        return node in self.publishers.get(topic, ())

    def subscribes(self, node: str, topic: str) -> bool:
        return node in self.subscribers.get(topic, ())

    def nodes(self) -> set[str]:
        out: set[str] = set()
        for table in (self.publishers, self.subscribers, self.services):
            for names in table.values():
                out.update(names)
        return out


class Master:
    """A client of the master at `uri`."""

    def __init__(self, uri: str, timeout: float = 5.0) -> None:
        self.uri = uri
        self.timeout = timeout

    def _call(self, method: str, *args: object) -> Any:
        """The value of the master's answer to `method` (XML-RPC: any type)."""
        proxy = xmlrpc.client.ServerProxy(self.uri)
        old = socket.getdefaulttimeout()
        socket.setdefaulttimeout(self.timeout)
        try:
            code, message, value = getattr(proxy, method)(CALLER, *args)
        except (OSError, xmlrpc.client.Error) as exc:
            raise MasterError(f"master {self.uri}: {method}: {exc}") from None
        finally:
            socket.setdefaulttimeout(old)
        if code != 1:
            raise MasterError(f"master {self.uri}: {method}: {message}")
        return value

    def is_up(self) -> bool:
        try:
            self._call("getUri")
        except MasterError:
            return False
        return True

    def wait_up(self, timeout: float = 30.0, alive: Callable[[], bool] = lambda: True) -> None:
        """Wait until the master answers; MasterError after `timeout` [s] or when `alive()`
        (e.g. "roscore is still running") turns false."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.is_up():
                return
            if not alive():
                raise MasterError(f"master {self.uri} exited before it answered")
            time.sleep(0.1)
        raise MasterError(f"master {self.uri} did not answer within {timeout:g} s")

    def set_param(self, name: str, value: object) -> None:
        self._call("setParam", name, value)

    def get_param(self, name: str) -> Any:
        return self._call("getParam", name)

    def lookup_node(self, name: str) -> str:
        """The XML-RPC URI of node `name`."""
        return self._call("lookupNode", name)

    def system_state(self) -> SystemState:
        pubs, subs, srvs = self._call("getSystemState")
        table = lambda rows: {name: frozenset(nodes) for name, nodes in rows}  # noqa: E731
        return SystemState(table(pubs), table(subs), table(srvs))
