"""ROS graph names of a robot's nodes, ROS-free: which robot a namespace stands for, and
where another robot's topics are (its namespace is a sibling of this node's).

    robot_of_namespace("/R1/") -> "R1"        robot_of_namespace("/") -> ""
    sibling_topic("/R1/", "R2", "props") -> "/R2/props"
    sibling_topic("/team/R1/", "R2", "props") -> "/team/R2/props"
    sibling_topic("/", "R2", "props") -> "/R2/props"   (a node in the root namespace)
"""


def robot_of_namespace(namespace: str) -> str:
    """The last name of `namespace` (the robot a node in it serves); "" for the root."""
    return namespace.strip("/").rsplit("/", 1)[-1]


def sibling_topic(namespace: str, robot: str, topic: str) -> str:
    """The absolute name of `topic` of `robot`, whose namespace is a sibling of
    `namespace` (the parent of `namespace` joined with `robot`)."""
    inner = namespace.strip("/")
    parent = inner.rsplit("/", 1)[0] if "/" in inner else ""
    return "/" + "/".join(p for p in (parent, robot, topic) if p)
