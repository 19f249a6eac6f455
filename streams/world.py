"""A headless PyBullet world that owns its physics client.

Bodies have names; movable bodies are dynamic (so the collision pipeline
checks them against the fixed scene), fixed bodies are static. Regions are
named rectangles on the top face of a surface body. The world records how it
was built, so :meth:`World.clone` makes an independent copy (used to replay a
plan in a fresh world). Two worlds in one process never interfere.
"""
from __future__ import annotations

import os
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Iterator

import numpy as np
import pybullet as p
import pybullet_data

from tamp.errors import TampError
from tamp.streams.geometry import Pose

IDENTITY = Pose()


@dataclass(frozen=True)
class Region:
    """An axis-aligned rectangle ``[lower, upper]`` (x, y) on ``surface`` at height ``z``; ``level``
    is False when parts of the surface inside the rectangle stand higher (a tray's walls), and then
    placements must keep clear of the surface too."""

    name: str
    surface: str
    lower: tuple[float, float]
    upper: tuple[float, float]
    z: float
    level: bool = True

    def contains(self, footprint: np.ndarray) -> bool:
        """True when every (x, y) corner of ``footprint`` lies inside the rectangle."""
        return bool(np.all(footprint[:, 0] >= self.lower[0]) and np.all(footprint[:, 0] <= self.upper[0])
                    and np.all(footprint[:, 1] >= self.lower[1]) and np.all(footprint[:, 1] <= self.upper[1]))

    def overlaps(self, footprint: np.ndarray) -> bool:
        """True when the axis-aligned bounds of ``footprint`` meet the rectangle (conservative: a
        turned footprint's corner region counts)."""
        return bool(footprint[:, 0].min() < self.upper[0] and footprint[:, 0].max() > self.lower[0]
                    and footprint[:, 1].min() < self.upper[1] and footprint[:, 1].max() > self.lower[1])


@dataclass(frozen=True)
class BodyInfo:
    """What the world knows about a body: its id, whether it can move, its box size if it is a box."""

    name: str
    uid: int
    movable: bool
    size: tuple[float, float, float] | None = None
    color: tuple[float, float, float, float] = (0.6, 0.6, 0.6, 1.0)
    shape: str = "urdf"  # "box", "cylinder", "mesh" or "urdf": how it was added
    centre: Pose = IDENTITY
    """Where the body's pose frame sits in its base link frame: the identity, except for a movable
    URDF, whose pose is that of its bounding box's centre (so it is placed and grasped like a box
    of its size, as a mesh is)."""
    shape_frame: Pose = IDENTITY
    """For a mesh: where its files' frame sits in the body's pose frame (the standing mesh's
    bounding box's centre, upright; exported by :meth:`World.describe` as ``frame``)."""


@dataclass(frozen=True)
class WorldState:
    """Saved poses of the bodies and joint positions of articulated bodies."""

    poses: tuple[tuple[str, Pose], ...]
    joints: tuple[tuple[str, tuple[float, ...]], ...]


REGION_RAYS = 11  # downward rays along each side of a region, to find the surface it lies on
LEVEL = 0.002  # metres: a surface no higher than this above a region's height within it is level
BOXLIKE = 1.3  # a one-box URDF whose bounding box is at most this much bigger is grasped as a box
# (the Lego brick's box is turned a little in its file: 1.23; a box turned by 45 degrees: 2)


def data_path(relative: str) -> str:
    """A file shipped with ``pybullet_data`` (e.g. ``franka_panda/panda.urdf``)."""
    return os.path.join(pybullet_data.getDataPath(), relative)


def mesh_bounds(client: int, path: str, scale: list[float],
                turn: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)) -> tuple[np.ndarray, np.ndarray]:
    """The bounding box of a mesh file's collision shape, at ``scale``, turned by ``turn``."""
    shape = p.createCollisionShape(p.GEOM_MESH, fileName=path, meshScale=scale, physicsClientId=client)
    probe = p.createMultiBody(0.0, shape, baseOrientation=turn, physicsClientId=client)
    lo, hi = (np.asarray(v) for v in p.getAABB(probe, physicsClientId=client))
    p.removeBody(probe, physicsClientId=client)
    return lo, hi


class World:
    """A PyBullet DIRECT client with named bodies, regions, and save/restore."""

    def __init__(self) -> None:
        self.client = p.connect(p.DIRECT)
        if self.client < 0:  # pragma: no cover
            raise TampError("PyBullet could not start a DIRECT client")
        self.bodies: dict[str, BodyInfo] = {}
        self.regions: dict[str, Region] = {}
        self._names: dict[int, str] = {}
        self._recipe: list[tuple[str, tuple, dict]] = []

    # --- building ---------------------------------------------------------
    def _record(self, method: str, args: tuple, kwargs: dict) -> None:
        self._recipe.append((method, args, kwargs))

    def _register(self, name: str, uid: int, movable: bool, size=None, color=(0.6, 0.6, 0.6, 1.0),
                  shape: str = "urdf", centre: Pose = IDENTITY, shape_frame: Pose = IDENTITY) -> int:
        if name in self.bodies:
            raise TampError(f"the world already has a body named '{name}'")
        self.bodies[name] = BodyInfo(name, uid, movable, size, tuple(color), shape, centre, shape_frame)
        self._names[uid] = name
        return uid

    def add_box(self, name: str, size: tuple[float, float, float], pose: Pose,
                color: tuple[float, float, float, float] = (0.6, 0.6, 0.6, 1.0), movable: bool = True) -> int:
        """A box of full extents ``size`` centred at ``pose``. Movable boxes get mass 1."""
        self._record("add_box", (name, size, pose), {"color": color, "movable": movable})
        half = [s / 2 for s in size]
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=self.client)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=color, physicsClientId=self.client)
        uid = p.createMultiBody(baseMass=1.0 if movable else 0.0, baseCollisionShapeIndex=col,
                                baseVisualShapeIndex=vis, basePosition=pose.position,
                                baseOrientation=pose.quaternion, physicsClientId=self.client)
        return self._register(name, uid, movable, tuple(size), color, "box")

    def add_cylinder(self, name: str, radius: float, height: float, pose: Pose,
                     color: tuple[float, float, float, float] = (0.6, 0.6, 0.6, 1.0), movable: bool = True) -> int:
        """An upright cylinder centred at ``pose``."""
        self._record("add_cylinder", (name, radius, height, pose), {"color": color, "movable": movable})
        col = p.createCollisionShape(p.GEOM_CYLINDER, radius=radius, height=height, physicsClientId=self.client)
        vis = p.createVisualShape(p.GEOM_CYLINDER, radius=radius, length=height, rgbaColor=color,
                                  physicsClientId=self.client)
        uid = p.createMultiBody(baseMass=1.0 if movable else 0.0, baseCollisionShapeIndex=col,
                                baseVisualShapeIndex=vis, basePosition=pose.position,
                                baseOrientation=pose.quaternion, physicsClientId=self.client)
        return self._register(name, uid, movable, (2 * radius, 2 * radius, height), color, "cylinder")

    def add_mesh(self, name: str, visual: str, pose: Pose, collision: str | None = None, scale: float = 1.0,
                 color: tuple[float, float, float, float] = (0.6, 0.6, 0.6, 1.0), movable: bool = True) -> int:
        """A body from mesh files (``visual``, and ``collision``, default the same; paths, or files
        relative to ``pybullet_data`` such as ``objects/mug.obj``), scaled by ``scale``. ``pose``'s
        rotation says how the mesh stands (as for :meth:`load_urdf`): the body's frame is upright, at
        the centre of the standing mesh's bounding box, so it is placed like a box of that size;
        the collision shape of a movable mesh is its convex hull (PyBullet's rule)."""
        self._record("add_mesh", (name, visual, pose), {"collision": collision, "scale": scale, "color": color,
                                                        "movable": movable})
        files = [v if os.path.isabs(v) else data_path(v) for v in (visual, collision or visual)]
        for f in files:
            if not os.path.exists(f):
                raise TampError(f"mesh file not found: {f}")
        scales = [scale] * 3
        turn = pose.quaternion
        lo, hi = mesh_bounds(self.client, files[1], scales, turn)
        offset = (-(lo + hi) / 2).tolist()
        col = p.createCollisionShape(p.GEOM_MESH, fileName=files[1], meshScale=scales, collisionFramePosition=offset,
                                     collisionFrameOrientation=turn, physicsClientId=self.client)
        vis = p.createVisualShape(p.GEOM_MESH, fileName=files[0], meshScale=scales, rgbaColor=color,
                                  visualFramePosition=offset, visualFrameOrientation=turn,
                                  physicsClientId=self.client)
        uid = p.createMultiBody(baseMass=1.0 if movable else 0.0, baseCollisionShapeIndex=col,
                                baseVisualShapeIndex=vis, basePosition=pose.position, physicsClientId=self.client)
        return self._register(name, uid, movable, tuple(float(v) for v in hi - lo), color, "mesh",
                              shape_frame=Pose.of(offset, turn))

    def load_urdf(self, name: str, path: str, pose: Pose = Pose(), fixed: bool = True,
                  self_collision: bool = False, scale: float = 1.0) -> int:
        """Load a URDF (a path, or a file relative to ``pybullet_data``) with its base link frame at
        ``pose``, scaled by ``scale``.

        A movable one (``fixed=False``: an object to pick, such as ``cube_small.urdf`` or
        ``duck_vhacd.urdf``) is an upright object from then on: ``pose``'s rotation says how it
        stands (the duck lies on its side in its file: ``quat_from_euler(roll=math.pi / 2)``
        stands it up), its size is its bounding box in that orientation, and its pose
        (:meth:`pose`, :meth:`set_pose`) is that of the box's centre, unrotated, as for a mesh;
        placements turn it about the vertical."""
        self._record("load_urdf", (name, path, pose), {"fixed": fixed, "self_collision": self_collision,
                                                       "scale": scale})
        full = path if os.path.isabs(path) else data_path(path)
        if not os.path.exists(full):
            raise TampError(f"URDF not found: {full}")
        flags = p.URDF_USE_SELF_COLLISION if self_collision else 0
        uid = p.loadURDF(full, basePosition=pose.position, baseOrientation=pose.quaternion,
                         useFixedBase=fixed, flags=flags, globalScaling=scale, physicsClientId=self.client)
        if fixed:
            return self._register(name, uid, False)
        inertial = self._inertial(uid)
        # the base link frame at the origin, turned as it stands (PyBullet places the base's centre
        # of mass): the bounding box in the world's axes
        standing = Pose.of((0.0, 0.0, 0.0), pose.quaternion)
        at = standing * inertial
        p.resetBasePositionAndOrientation(uid, at.position, at.quaternion, physicsClientId=self.client)
        lo, hi = self._bounds(uid)
        at = pose * inertial
        p.resetBasePositionAndOrientation(uid, at.position, at.quaternion, physicsClientId=self.client)
        centre = standing.inverse() * Pose.of(((lo + hi) / 2).tolist())  # the upright box's frame in the link's
        return self._register(name, uid, True, tuple(float(v) for v in hi - lo), shape="urdf", centre=centre)

    def add_region(self, name: str, surface: str, lower: tuple[float, float], upper: tuple[float, float],
                   color: tuple[float, float, float, float] | None = None) -> Region:
        """A placement region: the rectangle ``[lower, upper]`` (x, y) on the surface of body
        ``surface`` below it, drawn as a thin coloured patch if ``color``.

        The region's height is where downward rays over the rectangle meet ``surface`` (any of
        its links; the median, so a table's lip or a tray's walls do not count): the top of a box
        or of ``table/table.urdf``, the floor of ``tray/traybox.urdf``. Add regions before the
        objects that stand on them (an object in the way of a ray hides the surface there)."""
        self._record("add_region", (name, surface, lower, upper), {"color": color})
        z, level = self._surface_height(name, surface, lower, upper)
        region = Region(name, surface, tuple(map(float, lower)), tuple(map(float, upper)), z, level)
        if color is not None:  # visual only: no collision shape
            half = [(upper[0] - lower[0]) / 2, (upper[1] - lower[1]) / 2, 0.0005]
            vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=color, physicsClientId=self.client)
            centre = [(upper[0] + lower[0]) / 2, (upper[1] + lower[1]) / 2, z + 0.0005]
            p.createMultiBody(baseMass=0.0, baseVisualShapeIndex=vis, basePosition=centre,
                              physicsClientId=self.client)
        self.regions[name] = region
        return region

    def _surface_height(self, name: str, surface: str, lower: tuple[float, float],
                        upper: tuple[float, float]) -> tuple[float, bool]:
        """(height, level) of body ``surface`` under the rectangle, from a grid of downward rays."""
        uid = self.uid(surface)
        if not (lower[0] < upper[0] and lower[1] < upper[1]):
            raise TampError(f"region '{name}': lower corner {tuple(lower)} is not below and left of "
                            f"upper corner {tuple(upper)}")
        if self.bodies[surface].movable:
            raise TampError(f"region '{name}' is on '{surface}', which can move: regions lie on fixed bodies "
                            "(add it with movable=False, or fixed=True for a URDF)")
        lo, hi = self._bounds(uid)
        xs = np.linspace(lower[0], upper[0], REGION_RAYS + 2)[1:-1]
        ys = np.linspace(lower[1], upper[1], REGION_RAYS + 2)[1:-1]
        starts = [(x, y, hi[2] + 0.05) for x in xs for y in ys]
        ends = [(x, y, lo[2] - 0.05) for x in xs for y in ys]
        results = p.rayTestBatch(starts, ends, physicsClientId=self.client)
        off = [start for start, h in zip(starts, results) if h[0] < 0]
        if off and len(off) < len(starts):
            raise TampError(f"region '{name}' from {tuple(lower)} to {tuple(upper)} reaches past the edge of "
                            f"'{surface}': nothing is under it at (x, y) = ({off[0][0]:.3f}, {off[0][1]:.3f})")
        hits = [h[3][2] for h in results if h[0] == uid]
        if not hits:
            raise TampError(f"region '{name}' from {tuple(lower)} to {tuple(upper)} is not over body "
                            f"'{surface}', which spans x {lo[0]:.3f}..{hi[0]:.3f}, y {lo[1]:.3f}..{hi[1]:.3f} "
                            "(or other bodies hide it: add regions before the objects on them)")
        z = round(float(np.median(hits)), 6)  # to a micrometre: a ray meets a box's top at 1e-17, not 0
        return z, max(hits) <= z + LEVEL

    def bounds(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """The axis-aligned bounding box (lower, upper corners) of body ``name`` where it stands."""
        return self._bounds(self.uid(name))

    def _bounds(self, uid: int) -> tuple[np.ndarray, np.ndarray]:
        """The bounding box (lower, upper corners) of every link of body ``uid`` together."""
        boxes = [p.getAABB(uid, link, physicsClientId=self.client)
                 for link in range(-1, p.getNumJoints(uid, physicsClientId=self.client))]
        return np.min([b[0] for b in boxes], axis=0), np.max([b[1] for b in boxes], axis=0)

    def clone(self) -> "World":
        """A fresh, independent world built the same way, in this world's current state."""
        other = World()
        for method, args, kwargs in self._recipe:
            getattr(other, method)(*args, **kwargs)
        other.restore(self.save())
        return other

    # --- queries ----------------------------------------------------------
    def uid(self, name: str) -> int:
        """The PyBullet id of a named body."""
        try:
            return self.bodies[name].uid
        except KeyError:
            raise TampError(f"the world has no body named '{name}'") from None

    def name_of(self, uid: int, default: str | None = None) -> str:
        """The name of a PyBullet body id (``default``, if given, for a body with no name, such as a
        region's patch)."""
        if default is not None:
            return self._names.get(uid, default)
        return self._names[uid]

    def named(self, uid: int) -> bool:
        """True when the PyBullet body ``uid`` has a name in this world."""
        return uid in self._names

    def movable(self) -> list[str]:
        """Names of the movable bodies, in insertion order."""
        return [n for n, b in self.bodies.items() if b.movable]

    def fixed(self) -> list[str]:
        """Names of the fixed bodies, in insertion order."""
        return [n for n, b in self.bodies.items() if not b.movable]

    def pose(self, name: str) -> Pose:
        """The pose of a named body: its base link frame (for a URDF, the frame it was loaded at;
        PyBullet itself reports the base's centre of mass, which for the Panda sits 5 cm above its
        base), or for a movable URDF its bounding box's centre (see :meth:`load_urdf`)."""
        uid = self.uid(name)
        pos, quat = p.getBasePositionAndOrientation(uid, physicsClientId=self.client)
        return Pose.of(pos, quat) * self.inertial(uid).inverse()

    def set_pose(self, name: str, pose: Pose) -> None:
        """Teleport a named body to ``pose`` (in the frame :meth:`pose` reports; no physics)."""
        uid = self.uid(name)
        inertial = pose * self.inertial(uid)
        p.resetBasePositionAndOrientation(uid, inertial.position, inertial.quaternion, physicsClientId=self.client)

    def inertial(self, uid: int) -> Pose:
        """PyBullet's base frame (the base's centre of mass) in the body's pose frame: in its base
        link frame (the identity for boxes and cylinders), or for a movable URDF, from its
        bounding box's centre."""
        info = self.bodies.get(self._names.get(uid, ""))
        if info is None or info.centre is IDENTITY:
            return self._inertial(uid)
        return info.centre.inverse() * self._inertial(uid)

    def _inertial(self, uid: int) -> Pose:
        """The base's centre-of-mass frame in its link frame."""
        info = p.getDynamicsInfo(uid, -1, physicsClientId=self.client)
        return Pose.of(info[3], info[4])

    def describe(self) -> dict:
        """The scene as data, for any other tool to rebuild it: every body (a box with its size, a
        cylinder with radius and height, a mesh or a URDF with its files), where it is now, whether
        it is movable, its colour; every region (its surface, bounds and height); robots' joint
        positions. A body's ``pose`` is the frame plans' poses and grasps refer to, except for a
        URDF, whose ``pose`` is its base link frame (where a URDF loader puts it); a mesh's or a
        URDF's ``frame`` is where its files' frame (the mesh's, the base link's) sits in the frame
        plans use (``examples/replay_json.py`` rebuilds a scene from this alone)."""
        bodies = []
        for method, args, kwargs in self._recipe:
            if method == "add_region":
                continue
            name = args[0]
            entry: dict = {"name": name, "pose": self.pose(name).to_json(), "movable": self.bodies[name].movable}
            if method == "add_box":
                entry.update(kind="box", size=list(args[1]), color=list(kwargs["color"]))
            elif method == "add_cylinder":
                entry.update(kind="cylinder", radius=args[1], height=args[2], color=list(kwargs["color"]))
            elif method == "add_mesh":
                entry.update(kind="mesh", visual=args[1], collision=kwargs["collision"] or args[1],
                             scale=kwargs["scale"], size=list(self.size(name)), color=list(kwargs["color"]),
                             pybullet_data=not os.path.isabs(args[1]), turn=list(args[2].quaternion),
                             frame=self.bodies[name].shape_frame.to_json())
            else:
                path = args[1]  # as given: absolute, or relative to pybullet_data
                info = self.bodies[name]
                # the base link frame, where a URDF loader puts it (a movable one's pose is its centre)
                entry.update(kind="urdf", path=path, pybullet_data=not os.path.isabs(path),
                             pose=(self.pose(name) * info.centre.inverse()).to_json(),
                             frame=info.centre.inverse().to_json(), scale=kwargs.get("scale", 1.0))
                if info.size is not None:
                    entry["size"] = list(info.size)
                count = p.getNumJoints(self.uid(name), physicsClientId=self.client)
                if count:
                    entry["joints"] = [s[0] for s in p.getJointStates(self.uid(name), range(count),
                                                                       physicsClientId=self.client)]
            bodies.append(entry)
        regions = [{"name": r.name, "surface": r.surface, "lower": list(r.lower), "upper": list(r.upper),
                    "height": r.z} for r in self.regions.values()]
        return {"bodies": bodies, "regions": regions}

    def boxlike(self, name: str) -> bool:
        """Whether a body is a box (``add_box``), or a URDF whose collision shape is one box nearly
        filling its bounding box (``cube_small.urdf``, ``jenga/jenga.urdf``): grasped as its box,
        where a mesh's grasps are probed on its shape."""
        info = self.bodies[name]
        if info.shape == "box":
            return True
        if info.shape != "urdf" or info.size is None or p.getNumJoints(info.uid, physicsClientId=self.client):
            return False
        shapes = p.getCollisionShapeData(info.uid, -1, physicsClientId=self.client)
        if len(shapes) != 1 or shapes[0][2] != p.GEOM_BOX:
            return False
        return float(np.prod(info.size)) <= BOXLIKE * float(np.prod(shapes[0][3]))

    def size(self, name: str) -> tuple[float, float, float]:
        """Full extents of a box, cylinder or mesh body (a mesh's bounding box)."""
        size = self.bodies[name].size
        if size is None:
            raise TampError(f"body '{name}' has no primitive size")
        return size

    def footprint(self, name: str, pose: Pose) -> np.ndarray:
        """The four (x, y) corners of a box body's base at ``pose``."""
        sx, sy, _ = self.size(name)
        corners = np.array([[sx, sy], [sx, -sy], [-sx, sy], [-sx, -sy]]) / 2
        yaw = pose.yaw()
        c, s = np.cos(yaw), np.sin(yaw)
        rot = np.array([[c, -s], [s, c]])
        return corners @ rot.T + np.asarray(pose.position[:2])

    def closest_distance_below(self, a: str, b: str, threshold: float = 0.0) -> bool:
        """True when bodies ``a`` and ``b`` are closer than ``threshold`` (penetration counts)."""
        points = p.getClosestPoints(self.uid(a), self.uid(b), distance=threshold, physicsClientId=self.client)
        return any(pt[8] < threshold for pt in points)

    # --- state ------------------------------------------------------------
    def save(self) -> WorldState:
        """Poses of every movable body and joint positions of every articulated body."""
        poses = tuple((n, self.pose(n)) for n in self.movable())
        joints = []
        for name, info in self.bodies.items():
            count = p.getNumJoints(info.uid, physicsClientId=self.client)
            if count:
                states = p.getJointStates(info.uid, range(count), physicsClientId=self.client)
                joints.append((name, tuple(s[0] for s in states)))
        return WorldState(poses, tuple(joints))

    def restore(self, state: WorldState) -> None:
        """Put every body and joint back as ``state`` recorded."""
        for name, pose in state.poses:
            self.set_pose(name, pose)
        for name, values in state.joints:
            uid = self.uid(name)
            for j, v in enumerate(values):
                p.resetJointState(uid, j, v, physicsClientId=self.client)

    @contextmanager
    def saved(self) -> Iterator["World"]:
        """Restore the world's state when the block ends."""
        state = self.save()
        try:
            yield self
        finally:
            self.restore(state)

    def close(self) -> None:
        """Disconnect the client (idempotent)."""
        if self.client is not None and self.client >= 0:
            try:
                p.disconnect(physicsClientId=self.client)
            except p.error:  # pragma: no cover - already gone
                pass
            self.client = -1

    def __del__(self) -> None:  # pragma: no cover - interpreter shutdown order varies
        try:
            self.close()
        except Exception:
            pass
