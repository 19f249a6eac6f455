"""Grasps of a mesh or URDF object found by probing its collision shape, not its bounding box.

A duck (``duck_vhacd.urdf``) is 9 cm by 8.5 cm: no box grasp of it fits the Panda's 8 cm
opening, but its head and neck are 4 cm across. :func:`probed_grasps` finds such grasps
on the object's real shape:

1. Candidate tool poses: from above at a grid of points over the footprint (the tool
   point ``depth`` or twice that below the surface found there by a downward ray), and from the side in
   eight directions at three heights (``depth`` past the surface found by a horizontal
   ray), each in two hand orientations.
2. Where the fingers close: rays from each open finger pad towards the other, at 3 x 3
   points over the pad. The grasp needs contact on both sides at 4 or more of the 9
   points. What each flat pad touches (the contacts nearest it) must reach across the pad
   horizontally, not be one vertical edge (a cube held across its diagonal turns), and
   face the pad within a friction cone. The tool is moved across to the middle of the two contacts (a
   parallel gripper centres what it grips).
3. The open hand (:class:`~tamp.streams.hand.HandProbe`) must not touch the object at the
   grasp, nor on its way down from the approach pose, nor reach the surface the object
   stands on.

The object is probed alone, moved for the time of the probe to a place far from the
scene, so other bodies do not count; whether they block a grasp is for the streams'
collision tests, as for any grasp.
"""
from __future__ import annotations

import math

import numpy as np
import pybullet as p

from tamp.streams.geometry import Pose
from tamp.streams.grasps import CLEARANCE, FINGERTIP_REACH, SURFACE_GAP, Grasp, grasp_from_axes
from tamp.streams.hand import HandProbe
from tamp.streams.robot import MAX_OPENING
from tamp.streams.world import World

SCRATCH = (0.0, 100.0, 0.0)  # metres: where the object is probed, far from the scene, the hand's parking and slab
PAD_REACH = 0.038  # metres from the tool axis to an open finger's pad (measured: 38.9-39.5 mm)
PAD_X = (-0.007, 0.0, 0.007)  # metres: ray rows across a pad (a pad is 18 mm wide)...
PAD_Z = (-0.015, -0.005, 0.005)  # ...and along the tool axis (the pad ends 8 mm past the tool point)
MIN_CONTACTS = 4  # ray pairs of the 9 that must meet the object on both sides
PATCH = 0.0025  # metres: contacts this close to a pad's outermost one touch the pad
FRICTION_COS = 0.85  # a contact's surface faces the finger within 32 degrees (a friction cone, mu = 0.6)
GRID = 7  # top-grasp candidate points along each side of the footprint
SIDES = 2  # of the grasps kept, side grasps when there are top grasps too
SPACING = 0.02  # metres: two kept grasps of one hand orientation are at least this far apart


def probed_grasps(world: World, hand: HandProbe, body: str, kinds: tuple[str, ...] = ("top", "side"),
                  depth: float = 0.02, lift: float = 0.1, limit: int = 8) -> list[Grasp]:
    """Up to ``limit`` grasps of ``body`` (a movable mesh or URDF) of the given ``kinds``, found
    on its collision shape (see the module's text): the best top grasps and the best
    :data:`SIDES` side grasps, each kind best first (the closer the grip to the middle of the
    object's bounding box, the better). Deterministic. Fewer grasps, fewer branches: 8 (at
    most 2 from the side) instead of 12 made 865 stream calls instead of 1,294 on the mug
    problem over seeds 0-9, and 23,066 instead of 32,581 on nursery (before placements were
    packed)."""
    uid = world.uid(body)
    size = np.asarray(world.size(body))
    with world.saved():
        world.set_pose(body, Pose.of(SCRATCH))
        origin = np.asarray(SCRATCH)
        candidates = (_top_candidates(world.client, uid, origin, size, depth) if "top" in kinds else []) + \
                     (_side_candidates(world.client, uid, origin, size, depth) if "side" in kinds else [])
        gripped = _grip(world.client, uid, origin, candidates)
        found: list[tuple[float, Grasp]] = []
        for kind, point, y_axis, z_axis in gripped:
            x_axis = np.cross(y_axis, z_axis)
            grasp = grasp_from_axes(body, kind, x_axis, y_axis, z_axis, point, lift)
            tool = Pose.of(SCRATCH) * grasp.tool_from_object.inverse()
            if hand.touches_support(grasp.tool_from_object, float(size[2])):
                continue
            if hand.sweep_touches(Pose.of((0.0, 0.0, lift)) * tool, tool, uid):
                continue
            found.append((float(np.linalg.norm(point[:2])) + 0.5 * abs(float(point[2])), grasp))
    found.sort(key=lambda entry: entry[0])
    best: dict[str, list[Grasp]] = {}
    for _, grasp in found:
        same = best.setdefault(grasp.kind, [])
        if all(not _near(grasp, other) for other in same):
            same.append(grasp)
    # mostly top grasps (fewer of their IK solutions fail), and the best few side grasps
    tops, sides = best.get("top", []), best.get("side", [])
    chosen = tops[:limit - min(len(sides), SIDES)]
    return chosen + sides[:limit - len(chosen)]


def _near(a: Grasp, b: Grasp) -> bool:
    """Two grasps in the same hand orientation within :data:`SPACING` of each other."""
    same = np.allclose(a.tool_from_object.quaternion, b.tool_from_object.quaternion, atol=1e-6)
    gap = np.linalg.norm(np.asarray(a.tool_from_object.position) - np.asarray(b.tool_from_object.position))
    return bool(same and gap < SPACING)


def _top_candidates(client: int, uid: int, origin: np.ndarray, size: np.ndarray, depth: float) -> list[tuple]:
    """(kind, tool point, closing axis, approach axis) from above: the grid's points where a
    downward ray meets the object, ``depth`` and twice ``depth`` below that surface (and high
    enough that the fingertips clear what the object stands on), in four closing directions."""
    half = size / 2
    us = np.linspace(-half[0], half[0], GRID + 2)[1:-1]
    vs = np.linspace(-half[1], half[1], GRID + 2)[1:-1]
    starts = [origin + (u, v, half[2] + 0.05) for u in us for v in vs]
    ends = [origin + (u, v, -half[2] - 0.01) for u in us for v in vs]
    down = np.array([0.0, 0.0, -1.0])
    lowest = -half[2] + FINGERTIP_REACH + SURFACE_GAP
    out = []
    for start, hit in zip(starts, p.rayTestBatch(starts, ends, physicsClientId=client)):
        if hit[0] != uid:
            continue
        top = hit[3][2] - origin[2]
        for z in sorted({max(top - d, lowest) for d in (depth, 2 * depth)}):
            if z > top:  # too thin here for the fingers to reach below its surface
                continue
            point = np.array([start[0] - origin[0], start[1] - origin[1], z])
            for k in range(4):
                angle = k * math.pi / 4
                out.append(("top", point, np.array([math.cos(angle), math.sin(angle), 0.0]), down))
    return out


def _side_candidates(client: int, uid: int, origin: np.ndarray, size: np.ndarray, depth: float) -> list[tuple]:
    """(kind, tool point, closing axis, approach axis) from eight horizontal directions at three
    heights: ``depth`` past the surface a ray from outside meets, through the box's centre line."""
    half = size / 2
    reach = float(np.linalg.norm(half[:2])) + 0.05
    rays = []
    for k in range(8):
        towards = np.array([math.cos(k * math.pi / 4), math.sin(k * math.pi / 4), 0.0])
        for height in (-half[2] / 2, 0.0, half[2] / 2):
            level = np.array([0.0, 0.0, height])
            rays.append((towards, origin + level - towards * reach, origin + level))
    hits = p.rayTestBatch([r[1] for r in rays], [r[2] for r in rays], physicsClientId=client)
    out = []
    for (towards, start, _), hit in zip(rays, hits):
        if hit[0] != uid:
            continue
        point = np.asarray(hit[3]) - origin + towards * depth
        closing = np.array([-towards[1], towards[0], 0.0])
        out.append(("side", point, closing, towards))
    return out


def _grip(client: int, uid: int, origin: np.ndarray, candidates: list[tuple]) -> list[tuple]:
    """The candidates the closing fingers would grip, each moved across to the middle of its
    contacts, in both hand orientations (the closing axis and its reverse)."""
    if not candidates:
        return []
    starts, ends = [], []
    for _, point, y_axis, z_axis in candidates:
        x_axis = np.cross(y_axis, z_axis)
        for px in PAD_X:
            for pz in PAD_Z:
                pad = origin + point + px * x_axis + pz * z_axis
                starts += [pad + PAD_REACH * y_axis, pad - PAD_REACH * y_axis]
                ends += [pad - PAD_REACH * y_axis, pad + PAD_REACH * y_axis]
    hits = p.rayTestBatch(starts, ends, physicsClientId=client)
    per = 2 * len(PAD_X) * len(PAD_Z)
    out = []
    for i, (kind, point, y_axis, z_axis) in enumerate(candidates):
        group = hits[i * per:(i + 1) * per]
        if any(hit[0] == uid and hit[2] <= 0.0 for hit in group):  # a pad would start inside the object
            continue
        rows = [(j, a, b) for j, (a, b) in enumerate(zip(group[0::2], group[1::2])) if a[0] == uid and b[0] == uid]
        if len(rows) < MIN_CONTACTS:
            continue
        plus = [(float(np.dot(np.asarray(a[3]) - origin - point, y_axis)), j, np.asarray(a[4])) for j, a, _ in rows]
        minus = [(-float(np.dot(np.asarray(b[3]) - origin - point, y_axis)), j, -np.asarray(b[4])) for j, _, b in rows]
        high, low = max(c[0] for c in plus), -max(c[0] for c in minus)
        if high - low > MAX_OPENING - CLEARANCE or high <= low:
            continue
        if not (_held(plus, y_axis, kind) and _held(minus, y_axis, kind)):
            continue
        centred = point + (high + low) / 2 * y_axis
        out += [(kind, centred, y_axis, z_axis), (kind, centred, -y_axis, z_axis)]
    return out


def _held(contacts: list[tuple[float, int, np.ndarray]], axis: np.ndarray, kind: str) -> bool:
    """Whether a flat pad closing along ``-axis`` onto these contacts (how far each reaches out
    along ``axis``, its ray's index, its surface normal turned to face ``axis``) holds them:
    the contacts within :data:`PATCH` of the outermost span two of the pad's horizontal ray
    lines (across the pad in a top grasp, along the approach in a side grasp: not a vertical
    edge, about which a box held across its diagonal turns), and each of their surfaces faces
    the pad within the friction cone (not two faces meeting at an edge)."""
    outermost = max(c[0] for c in contacts)
    near = [c for c in contacts if c[0] >= outermost - PATCH]
    lines = {divmod(c[1], len(PAD_Z))[0 if kind == "top" else 1] for c in near}
    return len(lines) >= 2 and all(float(np.dot(c[2], axis)) >= FRICTION_COS for c in near)
