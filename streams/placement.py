"""Stable placements: a box resting inside a region, at a random position and yaw."""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from tamp.streams.geometry import Pose
from tamp.streams.world import World

GAP = 0.001  # placed bodies float this far above the surface, so resting is not contact


def resting_pose(world: World, body: str, region: str, x: float, y: float, yaw: float) -> Pose:
    """The pose of ``body`` standing on ``region``'s surface at (x, y) turned by ``yaw``."""
    return Pose.from_xyz_yaw(x, y, world.regions[region].z + world.size(body)[2] / 2 + GAP, yaw)


def contained(world: World, body: str, pose: Pose, region: str) -> bool:
    """The footprint of ``body`` at ``pose`` lies in ``region`` and the body rests on its surface."""
    r = world.regions[region]
    on_top = abs(pose.position[2] - (r.z + world.size(body)[2] / 2 + GAP)) < 1e-6
    return on_top and r.contains(world.footprint(body, pose))


def sample_placements(world: World, body: str, region: str, rng: np.random.Generator,
                      fixed: list[str] | None = None, tries: int = 50, avoid: Sequence[str] = ()):
    """An infinite generator of (pose,) of ``body`` in ``region`` clear of the fixed bodies and
    outside the regions ``avoid`` (other than ``region`` itself).

    Yields None after ``tries`` rejected samples, so a caller can come back later.
    """
    r = world.regions[region]
    keep_out = [world.regions[a] for a in avoid if a != region]
    obstacles = [n for n in (fixed if fixed is not None else world.fixed()) if n != r.surface]
    while True:
        found = None
        with world.saved():
            for _ in range(tries):
                x = rng.uniform(r.lower[0], r.upper[0])
                y = rng.uniform(r.lower[1], r.upper[1])
                pose = resting_pose(world, body, region, x, y, rng.uniform(-math.pi, math.pi))
                footprint = world.footprint(body, pose)
                if not r.contains(footprint) or any(k.overlaps(footprint) for k in keep_out):
                    continue
                world.set_pose(body, pose)
                if any(world.closest_distance_below(body, o, 0.0) for o in obstacles):
                    continue
                found = pose
                break
        yield None if found is None else (found,)
