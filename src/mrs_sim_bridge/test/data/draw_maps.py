#!/usr/bin/env python3
"""Draws the test maps of this directory (run it to regenerate the .pgm files).

box:   8 m x 4 m, walls 0.1 m thick on the border; the inner faces are at x = 0.1, 7.9 and
       y = 0.1, 3.9 [m] (resolution 0.05 m, origin (0, 0)).
rooms: 12 m x 8 m, a house (x < 6) with a partition wall and a yard (x > 6), joined by a
       door at y 3.5..4.5; its regions are in rooms.regions.yaml.
"""

import os

import numpy as np
from PIL import Image

HERE = os.path.dirname(os.path.abspath(__file__))
RES = 0.05


def cells(metres):
    return int(round(metres / RES))


def save(name, occ):
    """occ[row, col] with row 0 at the bottom; written top row first (map_server)."""
    img = np.where(np.flipud(occ), 0, 254).astype(np.uint8)
    Image.fromarray(img, mode="L").save(os.path.join(HERE, f"{name}.pgm"))
    with open(os.path.join(HERE, f"{name}.yaml"), "w") as f:
        f.write(f"image: {name}.pgm\nresolution: {RES}\norigin: [0.0, 0.0, 0.0]\n"
                "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")


def border(w, h, t=0.1):
    occ = np.zeros((cells(h), cells(w)), dtype=bool)
    k = cells(t)
    occ[:k, :] = occ[-k:, :] = True
    occ[:, :k] = occ[:, -k:] = True
    return occ


def wall(occ, x0, y0, x1, y1):
    occ[cells(y0):cells(y1), cells(x0):cells(x1)] = True


def main():
    save("box", border(8.0, 4.0))
    rooms = border(12.0, 8.0)
    wall(rooms, 5.95, 0.0, 6.05, 3.5)          # house | yard, door at y 3.5..4.5
    wall(rooms, 5.95, 4.5, 6.05, 8.0)
    wall(rooms, 0.0, 4.95, 2.0, 5.05)          # partition inside the house, door x 2..3
    wall(rooms, 3.0, 4.95, 5.95, 5.05)
    wall(rooms, 8.5, 6.0, 9.5, 6.5)            # a shed in the yard
    save("rooms", rooms)


if __name__ == "__main__":
    main()
