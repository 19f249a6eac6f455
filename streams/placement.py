"""Stable placements: a box resting inside a region, at a random position and yaw."""
from __future__ import annotations

import math
from typing import Callable, Sequence

import numpy as np

from tamp.streams.geometry import Pose
from tamp.streams.world import World

GAP = 0.001  # placed bodies float this far above the surface, so resting is not contact


def resting_pose(world: World, body: str, region: str, x: float, y: float, yaw: float) -> Pose:
    """The pose of ``body`` standing on ``region``'s surface at (x, y) turned by ``yaw``."""
    return Pose.from_xyz_yaw(x, y, world.regions[region].z + world.size(body)[2] / 2 + GAP, yaw)


def contained(world: World, body: str, pose: Pose, region: str) -> bool:
    """The footprint of ``body`` at ``pose`` lies in ``region`` and the body rests on its surface:
    ``GAP`` above it, as placements put it, or on it (a problem may stand an object at exactly
    half its height)."""
    r = world.regions[region]
    above = pose.position[2] - (r.z + world.size(body)[2] / 2)
    on_top = -1e-6 < above < GAP + 1e-6
    return on_top and r.contains(world.footprint(body, pose))


# In a region small for the body (its diagonal over a third of the region's shorter side), half the
# placements are square to the region and against its sides (:func:`packed_pose`): three uniform
# placements of a duck, a bear and a ball in a 20 cm basket mostly overlap one another, and the
# search went through hundreds of bindings. Over seeds 0-9 of the bundled Panda problems, 37,970
# stream calls instead of 66,833 (nursery 3,273 instead of 23,066; toys 3,654 instead of 8,011);
# with the sides nearer the robot taken three times in four (a far corner may be out of reach),
# 36,178 (mug 923 instead of 1,670, toys 4,903).
PACK_RATIO = 3.0
PACKED = 0.5  # the share of packed placements in such a region
PACK_GAP = 0.005  # metres between a packed body and the region's side
NEAR_SIDE = 0.75  # with the robot's base known, the share of packed placements on the sides nearer it


WALL_REACH = 0.1  # metres beyond a region's side in which a fixed body keeps a hand from it (the Panda's hand is 20 cm long)


def walled_sides(world: World, body: str, region: str, walls: Sequence[str]) -> tuple[tuple[bool, bool], ...]:
    """For each axis (x, y), whether ``region``'s lower and upper sides have one of the fixed
    bodies ``walls`` (not the region's surface) standing within :data:`WALL_REACH` beyond them
    and rising beside ``body`` standing in the region, from below its top to above its middle (a
    cupboard's side board, not its roof): a body pressed against such a side leaves no room for a
    hand on that side."""
    r = world.regions[region]
    height = world.size(body)[2]
    rise, top = r.z + height / 2, r.z + height
    lower, upper = np.asarray(r.lower), np.asarray(r.upper)
    sides = [[False, False], [False, False]]
    for name in walls:
        if name == r.surface:
            continue
        lo, hi = world.bounds(name)
        if hi[2] <= rise or lo[2] >= top:
            continue
        for axis in range(2):
            other = 1 - axis
            if hi[other] <= lower[other] or lo[other] >= upper[other]:
                continue  # not alongside this axis's sides
            if hi[axis] > lower[axis] - WALL_REACH and lo[axis] <= lower[axis]:
                sides[axis][0] = True
            if lo[axis] < upper[axis] + WALL_REACH and hi[axis] >= upper[axis]:
                sides[axis][1] = True
    return tuple(tuple(pair) for pair in sides)


def packed_pose(world: World, body: str, region: str, rng: np.random.Generator,
                near: tuple[float, float] | None = None,
                walled: tuple[tuple[bool, bool], ...] = ((False, False), (False, False))) -> Pose:
    """``body`` square to ``region``'s sides (a quarter turn 0-3 times) and against one or two of
    them (a side, or a corner): the room left in the region stays in one piece for others. With
    ``near`` (the robot's base), the sides nearer it are taken three times in four. Along an
    axis whose two sides are ``walled`` (see :func:`walled_sides`: the region is a slot between
    two boards), the body is pressed against neither but stands anywhere along it: against a
    board it had no grasp the arm reaches. One walled side is pressed against as an open one
    (it keeps the object out of the way; avoiding a wall behind the counter cost the bundled
    ``crossing`` 6,495 stream calls over seeds 0-9 against 5,029). Along other axes the poses and
    random draws are those of before walls were looked at."""
    r = world.regions[region]
    turns = int(rng.integers(4))
    half = np.asarray(world.size(body)[:2]) / 2 + PACK_GAP
    if turns % 2:
        half = half[::-1]
    pressed = [[True, False], [False, True], [True, True]][int(rng.integers(3))]
    xy = []
    for axis in range(2):
        lo, hi = r.lower[axis] + half[axis], r.upper[axis] - half[axis]
        if hi < lo:  # wider than the region: no placement square to it fits
            lo = hi = (r.lower[axis] + r.upper[axis]) / 2
        low_side = rng.integers(2) == 0
        if near is not None:  # the side nearer the base, three times in four
            nearer_low = abs(near[axis] - r.lower[axis]) <= abs(near[axis] - r.upper[axis])
            low_side = nearer_low if rng.random() < NEAR_SIDE else not nearer_low
        if walled[axis][0] and walled[axis][1]:  # a slot between two walls: along it, anywhere
            xy.append(rng.uniform(lo, hi))
            continue
        xy.append((lo if low_side else hi) if pressed[axis] else rng.uniform(lo, hi))
    return resting_pose(world, body, region, xy[0], xy[1], turns * math.pi / 2)


def fits(size: tuple[float, float, float], region) -> bool:
    """Whether a footprint ``size[0]`` by ``size[1]`` fits inside ``region`` at some yaw (tried
    every half degree of a quarter turn)."""
    width, depth = region.upper[0] - region.lower[0], region.upper[1] - region.lower[1]
    for k in range(181):
        c, s = abs(math.cos(math.radians(k / 2))), abs(math.sin(math.radians(k / 2)))
        if size[0] * c + size[1] * s <= width and size[0] * s + size[1] * c <= depth:
            return True
    return False


SPREAD_TRIES = 10  # valid placements looked at for one clear of the others' recent ones


def footprints_overlap(a: np.ndarray, b: np.ndarray, gap: float = 0.0) -> bool:
    """Whether two rectangular footprints (four (x, y) corners each, as :meth:`World.footprint`
    gives) come within ``gap`` of each other: no side of either separates them (the separating
    axis test)."""
    for corners in (a, b):
        for edge in (corners[1] - corners[0], corners[2] - corners[0]):
            length = float(np.hypot(edge[0], edge[1]))
            if length == 0.0:
                continue
            axis = np.array([-edge[1], edge[0]]) / length
            pa, pb = a @ axis, b @ axis
            if pa.max() + gap <= pb.min() or pb.max() + gap <= pa.min():
                return False
    return True


def sample_placements(world: World, body: str, region: str, rng: np.random.Generator,
                      fixed: list[str] | None = None, tries: int = 50, avoid: Sequence[str] = (),
                      near: tuple[float, float] | None = None,
                      crowd: Callable[[], Sequence[np.ndarray]] | None = None,
                      walls: Sequence[str] = ()):
    """An infinite generator of (pose,) of ``body`` in ``region`` clear of the fixed bodies and
    outside the regions ``avoid`` (other than ``region`` itself): uniform in position and yaw,
    and in a region small for the body, half of them packed (:func:`packed_pose`).

    ``crowd`` gives footprints that other bodies' placements in the region took lately: of up to
    :data:`SPREAD_TRIES` valid placements, the first clear of them all is given (else the first of
    those that meet the fewest). A plan that puts several objects into one region takes the
    latest placement of each; sampled apart, they fit together more often.

    ``walls``: fixed bodies that may stand beside the region's sides (not the robot); between
    two of them, a packed placement is pressed against neither (:func:`packed_pose`): in a
    cupboard, a box against a side board had no grasp an arm reaches.

    Yields None after ``tries`` rejected samples, so a caller can come back later; ends at once
    (the stream is out of outputs, for good) when the body's footprint fits the region at no yaw.
    """
    r = world.regions[region]
    size = world.size(body)
    if not fits(size, r):
        return
    pack = math.hypot(size[0], size[1]) > min(r.upper[0] - r.lower[0], r.upper[1] - r.lower[1]) / PACK_RATIO
    keep_out = [world.regions[a] for a in avoid if a != region]
    walled = walled_sides(world, body, region, walls) if pack else ((False, False), (False, False))
    obstacles = [n for n in (fixed if fixed is not None else world.fixed()) if n != r.surface or not r.level]
    while True:
        found = None
        taken = list(crowd()) if crowd is not None else []
        fallback, valid = None, 0
        with world.saved():
            for _ in range(tries):
                if pack and rng.random() < PACKED:
                    pose = packed_pose(world, body, region, rng, near, walled)
                else:
                    x = rng.uniform(r.lower[0], r.upper[0])
                    y = rng.uniform(r.lower[1], r.upper[1])
                    pose = resting_pose(world, body, region, x, y, rng.uniform(-math.pi, math.pi))
                footprint = world.footprint(body, pose)
                if not r.contains(footprint) or any(k.overlaps(footprint) for k in keep_out):
                    continue
                world.set_pose(body, pose)
                if any(world.closest_distance_below(body, o, 0.0) for o in obstacles):
                    continue
                overlaps = sum(footprints_overlap(footprint, other, PACK_GAP) for other in taken)
                if not overlaps:
                    found = pose
                    break
                if fallback is None or overlaps < fallback[0]:
                    fallback = (overlaps, pose)
                valid += 1
                if valid >= SPREAD_TRIES:
                    break
        if found is None and fallback is not None:
            found = fallback[1]
        yield None if found is None else (found,)
