#!/usr/bin/env python3
"""rostest: the bridge speaks map_server's interface. A consumer as amcl is with its default
settings (use_map_topic false: it calls `static_map`), and one that subscribes the latched
`map` and `map_metadata`, both get the map file's map, read here independently of the
bridge (map_server's trinary mode)."""

import os
import sys
import time
import unittest

import numpy as np
import rospy
import rostest
import yaml
from nav_msgs.msg import MapMetaData, OccupancyGrid
from nav_msgs.srv import GetMap
from PIL import Image

WAIT = 20.0           # [s] wall time for the bridge to come up


def read_map_file(path):
    """(resolution, width, height, origin, data) of a map_server YAML file, trinary mode:
    p = (255 - value) / 255 (negate 0); occupied (100) above occupied_thresh, free (0) below
    free_thresh, unknown (-1) between; the image's bottom row is the grid's row 0."""
    with open(path) as f:
        meta = yaml.safe_load(f)
    image = np.array(Image.open(os.path.join(os.path.dirname(path), meta["image"])),
                     dtype=float)
    p = image / 255.0 if meta["negate"] else (255.0 - image) / 255.0
    data = np.full(image.shape, -1, dtype=int)
    data[p > meta["occupied_thresh"]] = 100
    data[p < meta["free_thresh"]] = 0
    data = data[::-1]
    height, width = image.shape
    return meta["resolution"], width, height, meta["origin"], data.ravel().tolist()


class TestMapServer(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.want = read_map_file(rospy.get_param("~map_file"))
        cls.topic = {}
        rospy.Subscriber("map", OccupancyGrid, lambda m: cls.topic.__setitem__("map", m))
        rospy.Subscriber("map_metadata", MapMetaData,
                         lambda m: cls.topic.__setitem__("map_metadata", m))
        rospy.wait_for_service("static_map", timeout=WAIT)
        cls.served = rospy.ServiceProxy("static_map", GetMap)().map

    def check_info(self, info):
        resolution, width, height, origin, _ = self.want
        self.assertAlmostEqual(info.resolution, resolution, places=6)
        self.assertEqual((info.width, info.height), (width, height))
        self.assertAlmostEqual(info.origin.position.x, origin[0], places=6)
        self.assertAlmostEqual(info.origin.position.y, origin[1], places=6)
        q = info.origin.orientation
        self.assertAlmostEqual(q.w, 1.0, places=6)     # origin yaw 0 in the file
        self.assertAlmostEqual(q.z, 0.0, places=6)

    def check_grid(self, grid):
        self.assertEqual(grid.header.frame_id, "map")
        self.check_info(grid.info)
        got = list(grid.data)
        want = self.want[4]
        self.assertEqual(len(got), len(want))
        bad = [i for i, (g, w) in enumerate(zip(got, want)) if g != w]
        self.assertEqual(bad, [], f"{len(bad)} cells differ, the first at {bad[:5]}")

    def wait_topic(self, name):
        end = time.monotonic() + WAIT
        while name not in self.topic and time.monotonic() < end:
            time.sleep(0.05)
        self.assertIn(name, self.topic, f"nothing on the latched {name} after {WAIT} s")
        return self.topic[name]

    def test_static_map_service_gives_the_file_map(self):
        self.check_grid(self.served)
        self.assertIn(100, self.served.data)      # the box's walls are there
        self.assertIn(0, self.served.data)

    def test_latched_map_topic_gives_the_file_map(self):
        self.check_grid(self.wait_topic("map"))

    def test_latched_map_metadata_is_the_map_info(self):
        meta = self.wait_topic("map_metadata")
        self.check_info(meta)
        self.assertEqual(meta, self.served.info)


if __name__ == "__main__":
    rospy.init_node("amcl_style_consumer")
    rostest.rosrun("mrs_sim_bridge", "map_server", TestMapServer, sys.argv)
