"""The physical world in PyBullet: static walls from an occupancy map, planar robots.

Walls are the occupied cells of the map, merged into few rectangles (`rectangles.py`), each
a static box `WALL_HEIGHT` tall that robots collide with; the faces of the same boxes also
form one static triangle mesh that only rays see (collision filter groups keep the two
apart). Every rectangle grows by `SEAM_OVERLAP` so that neighbours overlap and no ray
slips between two of them. Unknown cells are not walls: the world is exactly the map's
occupied cells, as the planner and the localizer see them.

A robot is a multibody fixed to the world by three joints, a prismatic joint along x, one
along y and a revolute joint about z, carrying a frictionless cylinder. Velocity motors on
the joints (with force and torque limits) realise the commanded planar velocity; contacts
with walls and other robots stop it, so a robot never passes through either. The world
knows nothing of differential drive: `drive.py` turns (v, w) into world-frame velocities.

Rays: the simulation's laser does not use Bullet's (`raycast.ScanCaster` walks the map's
cells in C, five times as fast). `cast_rays` is Bullet's ray test on the same walls, for
the tests that hold the two side by side: Bullet tests a ray against every convex body
whose bounding box the ray enters, by an iterative convex cast (about 1 us per test), and
pays about 0.4 us more per ray that starts inside any body's bounding box, even a
filtered one. So rays meet only the walls' mesh (exact ray-triangle tests, built at the
first `cast_rays`), and robot bodies stay below the laser plane; beams meet robots
analytically (`raycast`).
"""

from __future__ import annotations

import logging
import math
import os
from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from .rectangles import Rect, cover_rectangles

if TYPE_CHECKING:
    from mrs_synthesis.maps.occupancy import OccupancyMap

LOG = logging.getLogger(__name__)

WALL_HEIGHT = 1.0        # [m]
SEAM_OVERLAP = 5e-4      # [m] each box grows by this on every side
ROBOT_MASS = 10.0        # [kg]
MOTOR_FORCE = 400.0      # [N] per linear joint: stops 10 kg at 1 m/s in 25 ms, holds a push
MOTOR_TORQUE = 40.0      # [N m] about z
MAX_RAYS = 16384         # PyBullet's limit for one rayTestBatch
# Collision filter groups. A ray's own group is 1 (PyBullet gives no way to change it) and
# Bullet filters both ways, so the rays' mesh lists 1 in its mask; no body is in group 1,
# so the mesh pairs with nothing (a mesh-box pair would cost ~300 us per step).
RAY_GROUP, ROBOT_GROUP, MESH_GROUP, WALL_GROUP = 1, 2, 4, 8
# the 12 triangles of a box from its 4 bottom corners (0-3, counter-clockwise) and the 4
# above them (4-7), wound outwards
BOX_TRIANGLES = (0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7)


def _pybullet() -> Any:
    import pybullet
    return pybullet


class World:
    """A PyBullet physics client with the map's walls; robots are added with `add_robot`.

    `dt` [s] is the physics step. With `gui=True` PyBullet's viewer opens when a display
    exists (else the world runs headless and says so in the log).
    """

    def __init__(self, occupancy: OccupancyMap | None, dt: float, gui: bool = False) -> None:
        self.p = p = _pybullet()
        self.dt = float(dt)
        self.gui = bool(gui) and bool(os.environ.get("DISPLAY"))
        if gui and not self.gui:
            LOG.warning("gui requested but no DISPLAY is set; running headless")
        self.client = p.connect(p.GUI if self.gui else p.DIRECT)
        self._kw = {"physicsClientId": self.client}
        p.setGravity(0, 0, 0, **self._kw)
        p.setTimeStep(self.dt, **self._kw)
        if self.gui:
            p.configureDebugVisualizer(p.COV_ENABLE_GUI, 0, **self._kw)
        self.robots: list[int] = []          # body ids
        self.radii: list[float] = []
        self.wall_ids: list[int] = []
        self.rectangles: list[Rect] = (cover_rectangles(occupancy.occupied)
                                       if occupancy is not None else [])
        self.mesh_id: int | None = None      # the rays' mesh, built at the first cast_rays
        self._occupancy = occupancy
        if occupancy is not None and self.rectangles:
            self._build_walls(occupancy)

    # -- construction ------------------------------------------------------------------

    def _build_walls(self, occupancy: OccupancyMap) -> None:
        """One static box per rectangle of occupied cells, in the map frame."""
        p = self.p
        res = occupancy.resolution
        ox, oy, oyaw = occupancy.origin
        c, s = math.cos(oyaw), math.sin(oyaw)
        orn = p.getQuaternionFromEuler((0, 0, oyaw))
        for row, col, n_rows, n_cols in self.rectangles:
            half = [n_cols * res / 2 + SEAM_OVERLAP, n_rows * res / 2 + SEAM_OVERLAP,
                    WALL_HEIGHT / 2]
            lx, ly = (col + n_cols / 2) * res, (row + n_rows / 2) * res
            pos = [ox + c * lx - s * ly, oy + s * lx + c * ly, WALL_HEIGHT / 2]
            shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, **self._kw)
            visual = -1
            if self.gui:
                visual = p.createVisualShape(p.GEOM_BOX, halfExtents=half,
                                             rgbaColor=[0.55, 0.55, 0.6, 1], **self._kw)
            body = p.createMultiBody(0, shape, visual, pos, orn, **self._kw)
            p.setCollisionFilterGroupMask(body, -1, WALL_GROUP, ROBOT_GROUP, **self._kw)
            self.wall_ids.append(body)

    def _rectangle_corners(self, occupancy: OccupancyMap) -> Iterator[list[tuple[float, float]]]:
        """The four map-frame corners of each wall rectangle, grown by SEAM_OVERLAP."""
        res = occupancy.resolution
        ox, oy, oyaw = occupancy.origin
        c, s = math.cos(oyaw), math.sin(oyaw)
        e = SEAM_OVERLAP
        for row, col, n_rows, n_cols in self.rectangles:
            x0, y0 = col * res - e, row * res - e
            x1, y1 = (col + n_cols) * res + e, (row + n_rows) * res + e
            yield [(ox + c * x - s * y, oy + s * x + c * y)
                   for x, y in ((x0, y0), (x1, y0), (x1, y1), (x0, y1))]

    def _build_mesh(self, occupancy: OccupancyMap) -> None:
        """The faces of all wall boxes as one static triangle mesh that only rays see:
        Bullet intersects a ray with triangles exactly, about 2.5 times as fast as with
        boxes (whose test is iterative). It takes part in no contact: a hollow mesh would
        let a pushing robot through."""
        p = self.p
        vertices: list[list[float]] = []
        indices: list[int] = []
        for corners in self._rectangle_corners(occupancy):
            base = len(vertices)
            vertices += [[x, y, 0.0] for x, y in corners]
            vertices += [[x, y, WALL_HEIGHT] for x, y in corners]
            indices += [base + i for i in BOX_TRIANGLES]
        shape = p.createCollisionShape(p.GEOM_MESH, vertices=vertices, indices=indices,
                                       flags=p.GEOM_FORCE_CONCAVE_TRIMESH, **self._kw)
        self.mesh_id = p.createMultiBody(0, shape, -1, [0, 0, 0], **self._kw)
        p.setCollisionFilterGroupMask(self.mesh_id, -1, MESH_GROUP, RAY_GROUP, **self._kw)

    def add_robot(self, x: float, y: float, yaw: float, radius: float, height: float,
                  body_height: float | None = None,
                  color: Sequence[float] = (0.2, 0.4, 0.9, 1)) -> int:
        """Add a cylindrical robot at (x, y, yaw) [m, m, rad]; returns its index.

        Its collision cylinder is `body_height` tall (default `height`) from the floor; the
        viewer draws it `height` tall."""
        p = self.p
        body_height = height if body_height is None else body_height
        cyl = p.createCollisionShape(p.GEOM_CYLINDER, radius=radius, height=body_height,
                                     **self._kw)
        visual = -1
        if self.gui:
            visual = p.createVisualShape(p.GEOM_CYLINDER, radius=radius, length=height,
                                         visualFramePosition=[0, 0, (height - body_height) / 2],
                                         rgbaColor=list(color), **self._kw)
        body = p.createMultiBody(
            baseMass=0, baseCollisionShapeIndex=-1, baseVisualShapeIndex=-1,
            basePosition=[0, 0, 0],
            linkMasses=[0.1, 0.1, ROBOT_MASS], linkCollisionShapeIndices=[-1, -1, cyl],
            linkVisualShapeIndices=[-1, -1, visual],
            linkPositions=[[0, 0, 0], [0, 0, 0], [0, 0, body_height / 2]],
            linkOrientations=[[0, 0, 0, 1]] * 3,
            linkInertialFramePositions=[[0, 0, 0]] * 3,
            linkInertialFrameOrientations=[[0, 0, 0, 1]] * 3,
            linkParentIndices=[0, 1, 2],
            linkJointTypes=[p.JOINT_PRISMATIC, p.JOINT_PRISMATIC, p.JOINT_REVOLUTE],
            linkJointAxis=[[1, 0, 0], [0, 1, 0], [0, 0, 1]], **self._kw)
        for j in range(3):
            p.changeDynamics(body, j, linearDamping=0, angularDamping=0, jointDamping=0,
                             lateralFriction=0, spinningFriction=0, rollingFriction=0,
                             restitution=0, **self._kw)
        p.setCollisionFilterGroupMask(body, 2, ROBOT_GROUP, WALL_GROUP | ROBOT_GROUP, **self._kw)
        for j, value in enumerate((x, y, yaw)):
            p.resetJointState(body, j, value, 0.0, **self._kw)
        self.robots.append(body)
        self.radii.append(float(radius))
        return len(self.robots) - 1

    # -- simulation --------------------------------------------------------------------

    def set_velocity(self, index: int, vx: float, vy: float, wz: float) -> None:
        """Command robot `index` to move at (vx, vy) [m/s] in the map frame, turning at wz
        [rad/s]; the motors hold this until the next command."""
        self.p.setJointMotorControlArray(
            self.robots[index], (0, 1, 2), self.p.VELOCITY_CONTROL,
            targetVelocities=(vx, vy, wz), forces=(MOTOR_FORCE, MOTOR_FORCE, MOTOR_TORQUE),
            **self._kw)

    def step(self) -> None:
        """Advance the physics by one step of `dt`."""
        self.p.stepSimulation(**self._kw)

    def state(self, index: int) -> tuple[float, float, float, float, float, float]:
        """(x, y, yaw, vx, vy, wz) of robot `index`: pose in the map frame [m, m, rad] with
        yaw in (-pi, pi], velocity in the map frame [m/s, m/s, rad/s]."""
        (x, vx, *_), (y, vy, *_), (yaw, wz, *_) = self.p.getJointStates(
            self.robots[index], (0, 1, 2), **self._kw)
        return x, y, math.atan2(math.sin(yaw), math.cos(yaw)), vx, vy, wz

    def teleport(self, index: int, x: float, y: float, yaw: float) -> None:
        """Put robot `index` at (x, y, yaw), at rest."""
        for j, value in enumerate((x, y, yaw)):
            self.p.resetJointState(self.robots[index], j, value, 0.0, **self._kw)

    def cast_rays(self, origins: npt.NDArray[np.float64],
                  ends: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """Fractions in [0, 1] along each ray from `origins` to `ends` (N x 3 arrays, map
        frame) where it first hits a wall; 1.0 where it hits none. One `rayTestBatch` call
        against the walls' mesh (robots are not seen: see the module docstring)."""
        n = len(origins)
        if n > MAX_RAYS:
            raise ValueError(f"{n} rays in one batch; PyBullet allows at most {MAX_RAYS}")
        if self.mesh_id is None and self._occupancy is not None and self.rectangles:
            self._build_mesh(self._occupancy)
        if self.mesh_id is None:
            return np.ones(n)
        hits = self.p.rayTestBatch(origins, ends, numThreads=1, collisionFilterMask=MESH_GROUP,
                                   **self._kw)
        return np.fromiter((h[2] for h in hits), dtype=np.float64, count=n)

    # -- markers (objects, drawn in the viewer only) ------------------------------------

    def add_marker(self, radius: float, color: Sequence[float]) -> int | None:
        """A visual-only sphere for the viewer; returns an id (or None when headless)."""
        if not self.gui:
            return None
        shape = self.p.createVisualShape(self.p.GEOM_SPHERE, radius=radius,
                                         rgbaColor=list(color), **self._kw)
        return self.p.createMultiBody(0, -1, shape, [0, 0, -10], **self._kw)

    def move_marker(self, marker: int | None, x: float, y: float, z: float) -> None:
        if marker is not None:
            self.p.resetBasePositionAndOrientation(marker, [x, y, z], [0, 0, 0, 1], **self._kw)

    def close(self) -> None:
        if self.client is not None:
            self.p.disconnect(**self._kw)
            self.client = None
