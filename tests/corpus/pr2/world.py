"""A PR2 seen from above, for PDDLStream's ``pybullet/tamp`` and ``pybullet/pr2`` domains: the
geometry and the streams both problem files use.

The plane holds tables (rectangles the base may not enter), surfaces on them (a table, a plate,
a sink, a stove: rectangles objects stand on), walls standing on tables, and square blocks. The
base is a disc (a conf is ``(x, y, heading)``); the arm reaches from the base's centre to the
hand. A grasp is ``("side", dx, dy)`` (the hand comes along the table from that side of the
block) or ``("top", axis)`` (from above, the two fingers on either side along ``axis``, x or y).
Everything that moves is checked as convex polygons (separating axes):

- a pose: the block's square inside its surface, clear of walls;
- an arm trajectory (``("atraj", polygons)``): for a side grasp, the band from the base to the
  pre-grasp point and the hand's band from there to the block's face; for a top grasp, the two
  finger pads beside the block; it must miss walls (IK) and the blocks where they stand (the
  domain's ``CFreeTrajPose``);
- an approach (``CFreeApproachPose``): the block's square swept out along a side grasp, or the
  finger pads of a top grasp, must miss the other block;
- a base motion (``("btraj", points)``): the base's disc swept along a polyline must miss every
  table (straight, or through one or two sampled waypoints).
"""
from __future__ import annotations

import math
import random
from dataclasses import dataclass, field

Point = tuple[float, float]
Polygon = tuple[Point, ...]

BASE_RADIUS = 0.3
REACH = (0.35, 0.8)        # base centre to the pre-grasp point (side) or the block (top)
ARM_HALF = 0.045           # half the width of the arm's band (it carries a 7 cm block)
HAND_HALF = 0.03
GAP = 0.005                # the hand stops this short of the block's face
APPROACH = 0.12            # a side grasp's pre-grasp point lies this far out
FINGER = (0.012, 0.025)    # a top grasp's finger pad: thickness along the axis, half-length across
MARGIN = 0.002             # shapes closer than this touch
TRIES = 40
SIDES = ((-1, 0), (1, 0), (0, -1), (0, 1))


def rect(x0: float, y0: float, x1: float, y1: float) -> Polygon:
    return ((x0, y0), (x1, y0), (x1, y1), (x0, y1))


def square(p: Point, half: float) -> Polygon:
    return rect(p[0] - half, p[1] - half, p[0] + half, p[1] + half)


def band(a: Point, b: Point, half: float) -> Polygon:
    """The rectangle swept by a segment of width ``2 * half`` moved from a to b (no end caps)."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    n = math.hypot(dx, dy) or 1.0
    nx, ny = -dy / n * half, dx / n * half
    return ((a[0] + nx, a[1] + ny), (b[0] + nx, b[1] + ny), (b[0] - nx, b[1] - ny), (a[0] - nx, a[1] - ny))


def disc(c: Point, r: float, sides: int = 12) -> Polygon:
    """A polygon around the disc (circumscribed)."""
    R = r / math.cos(math.pi / sides)
    return tuple((c[0] + R * math.cos(2 * math.pi * k / sides), c[1] + R * math.sin(2 * math.pi * k / sides))
                 for k in range(sides))


def overlap(a: Polygon, b: Polygon, margin: float = MARGIN) -> bool:
    """Whether two convex polygons come closer than ``margin`` (no separating axis among their
    edges' normals; conservative at corners)."""
    for poly in (a, b):
        for i in range(len(poly)):
            (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % len(poly)]
            nx, ny = y1 - y0, x0 - x1
            n = math.hypot(nx, ny)
            if n == 0.0:
                continue
            pa = [(nx * x + ny * y) / n for x, y in a]
            pb = [(nx * x + ny * y) / n for x, y in b]
            if max(pa) + margin <= min(pb) or max(pb) + margin <= min(pa):
                return False
    return True


def inside(shape: Polygon, region: tuple[float, float, float, float]) -> bool:
    x0, y0, x1, y1 = region
    return all(x0 - 1e-9 <= x <= x1 + 1e-9 and y0 - 1e-9 <= y <= y1 + 1e-9 for x, y in shape)


def rnd(v: float) -> float:
    return round(v, 4)


@dataclass(frozen=True)
class Scene:
    """One problem's layout: rectangles as (x0, y0, x1, y1)."""
    tables: dict[str, tuple[float, float, float, float]]
    surfaces: dict[str, tuple[float, float, float, float]]
    walls: tuple[tuple[float, float, float, float], ...]
    blocks: dict[str, float]            # block -> half width
    start: dict[str, Point]             # block -> initial pose
    base: tuple[float, float, float]    # the base's initial conf
    limits: tuple[float, float, float, float]
    grasp: str                          # "side" or "top"
    wall_shapes: tuple[Polygon, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "wall_shapes", tuple(rect(*w) for w in self.walls))

    # -- shapes -----------------------------------------------------------------------------
    def footprint(self, o: str, p: Point) -> Polygon:
        return square(p, self.blocks[o])

    def grasp_point(self, o: str, p: Point, g: tuple) -> tuple[Point, Point]:
        """(pre-grasp point, hand point) of a side grasp."""
        _, dx, dy = g
        h = self.blocks[o] + GAP
        return (p[0] + dx * (h + APPROACH), p[1] + dy * (h + APPROACH)), (p[0] + dx * h, p[1] + dy * h)

    def fingers(self, o: str, p: Point, g: tuple) -> tuple[Polygon, ...]:
        ax = (1.0, 0.0) if g[1] == "x" else (0.0, 1.0)
        h = self.blocks[o] + GAP + FINGER[0] / 2
        pads = []
        for s in (-1, 1):
            c = (p[0] + s * ax[0] * h, p[1] + s * ax[1] * h)
            hx, hy = (FINGER[0] / 2, FINGER[1]) if g[1] == "x" else (FINGER[1], FINGER[0] / 2)
            pads.append(rect(c[0] - hx, c[1] - hy, c[0] + hx, c[1] + hy))
        return tuple(pads)

    def approach(self, o: str, p: Point, g: tuple) -> tuple[Polygon, ...]:
        if g[0] == "top":
            return self.fingers(o, p, g)
        (px, py), _ = self.grasp_point(o, p, g)
        h = self.blocks[o]
        xs, ys = (p[0], px), (p[1], py)
        return (rect(min(xs) - h, min(ys) - h, max(xs) + h, max(ys) + h),)

    def base_free(self, q: Point) -> bool:
        x0, y0, x1, y1 = self.limits
        if not (x0 <= q[0] <= x1 and y0 <= q[1] <= y1):
            return False
        body = disc(q, BASE_RADIUS)
        return not any(overlap(body, rect(*t)) for t in self.tables.values())

    def sweep_free(self, a: Point, b: Point) -> bool:
        if not (self.base_free(a) and self.base_free(b)):
            return False
        swept = band(a, b, BASE_RADIUS)
        return not any(overlap(swept, rect(*t)) for t in self.tables.values())

    def hits_walls(self, shapes) -> bool:
        return any(overlap(s, w) for s in shapes for w in self.wall_shapes)

    # -- streams ----------------------------------------------------------------------------
    def sample_pose(self, o: str, r: str):
        x0, y0, x1, y1 = self.surfaces[r]
        h = self.blocks[o]
        while True:
            for _ in range(TRIES):
                p = (rnd(random.uniform(x0 + h, x1 - h)), rnd(random.uniform(y0 + h, y1 - h)))
                if not self.hits_walls([self.footprint(o, p)]):
                    yield (p,)
                    break
            else:
                return

    def sample_grasp(self, o: str):
        if self.grasp == "top":
            for axis in ("x", "y"):
                yield (("top", axis),)
        else:
            for dx, dy in SIDES:
                yield (("side", dx, dy),)

    def inverse_kinematics(self, a: str, o: str, p: Point, g: tuple):
        """Base confs within reach of the grasp, with the arm's trajectory; no output when the
        grasp itself meets a wall."""
        if self.hits_walls(self.approach(o, p, g)):
            return
        while True:
            for _ in range(TRIES):
                r = random.uniform(*REACH)
                if g[0] == "side":
                    pre, hand = self.grasp_point(o, p, g)
                    phi = math.atan2(g[2], g[1]) + random.uniform(-0.6, 0.6)
                    target = pre
                else:
                    phi = random.uniform(-math.pi, math.pi)
                    target = p
                base = (rnd(target[0] + r * math.cos(phi)), rnd(target[1] + r * math.sin(phi)))
                if not self.base_free(base):
                    continue
                if g[0] == "side":
                    shapes = (band(base, pre, ARM_HALF), band(pre, hand, HAND_HALF))
                    if self.hits_walls(shapes):
                        continue
                else:
                    shapes = self.fingers(o, p, g)
                heading = rnd(math.atan2(target[1] - base[1], target[0] - base[0]))
                yield ((base[0], base[1], heading), ("atraj", shapes))
                break
            else:
                return

    def plan_base_motion(self, q1: tuple, q2: tuple):
        a, b = q1[:2], q2[:2]
        if self.sweep_free(a, b):
            yield (("btraj", (a, b)),)
            return
        x0, y0, x1, y1 = self.limits
        for n in (1, 2):
            for _ in range(TRIES):
                ws = tuple((rnd(random.uniform(x0, x1)), rnd(random.uniform(y0, y1))) for _ in range(n))
                path = (a,) + ws + (b,)
                if all(self.sweep_free(u, v) for u, v in zip(path, path[1:])):
                    yield (("btraj", path),)
                    return

    def cfree_pose_pose(self, o1: str, p1: Point, o2: str, p2: Point) -> bool:
        return o1 == o2 or not overlap(self.footprint(o1, p1), self.footprint(o2, p2))

    def cfree_approach_pose(self, o1: str, p1: Point, g1: tuple, o2: str, p2: Point) -> bool:
        if o1 == o2:
            return True
        block = self.footprint(o2, p2)
        return not any(overlap(s, block) for s in self.approach(o1, p1, g1))

    def cfree_traj_pose(self, t: tuple, o2: str, p2: Point) -> bool:
        block = self.footprint(o2, p2)
        return not any(overlap(s, block) for s in t[1])

    def streams(self) -> dict:
        return {"sample-pose": self.sample_pose, "sample-grasp": self.sample_grasp,
                "inverse-kinematics": self.inverse_kinematics, "plan-base-motion": self.plan_base_motion,
                "test-cfree-pose-pose": self.cfree_pose_pose,
                "test-cfree-approach-pose": self.cfree_approach_pose,
                "test-cfree-traj-pose": self.cfree_traj_pose}

    def init(self, stackable: dict[str, list[str]]) -> list[tuple]:
        """The facts both domains share: the arm, the base, the blocks where they stand and on
        what (``Supported`` for every surface holding the block's square), ``Stackable`` as given."""
        base = self.base
        facts = [("CanMove",), ("BConf", base), ("AtBConf", base), ("Arm", "left"), ("Controllable", "left"),
                 ("HandEmpty", "left"), ("=", ("PickCost",), 1.0), ("=", ("PlaceCost",), 1.0)]
        for o, p in self.start.items():
            facts += [("Graspable", o), ("Pose", o, p), ("AtPose", o, p)]
            facts += [("Supported", o, p, r) for r, region in self.surfaces.items()
                      if inside(self.footprint(o, p), region)]
        facts += [("Stackable", o, r) for o, rs in stackable.items() for r in rs]
        return facts


def distance(q1: tuple, q2: tuple) -> float:
    return round(math.hypot(q2[0] - q1[0], q2[1] - q1[1]), 4)


def path_length(t: tuple) -> float:
    pts = t[1]
    return round(sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(pts, pts[1:])), 4)


# -- the layouts ------------------------------------------------------------------------------
TABLE = (-0.3, -0.6, 0.3, 0.6)


def packed(num: int = 5) -> Scene:
    """PDDLStream's ``packed``: blocks on a table go onto a 27 cm plate in its middle (top
    grasps; the base starts west of the table)."""
    spots = [(-0.16, 0.3), (0.12, 0.42), (-0.05, -0.3), (0.18, -0.46), (-0.2, -0.5), (0.2, 0.26)]
    return Scene(tables={"table": TABLE}, surfaces={"table": TABLE, "plate": (-0.135, -0.135, 0.135, 0.135)},
                 walls=(), blocks={f"b{i}": 0.035 for i in range(num)},
                 start={f"b{i}": spots[i] for i in range(num)}, base=(-1.0, 0.0, 0.0),
                 limits=(-2.5, -2.5, 2.5, 2.5), grasp="top")


def blocked() -> Scene:
    """PDDLStream's ``blocked``: on the east table a green block is walled in on three sides and
    a red one stands on the fourth; the plate is on the same table; a second green block stands
    on the west table, 9 m away (side grasps; the base starts between the tables)."""
    t1, t2 = (4.2, -0.6, 4.8, 0.6), (-4.8, -0.6, -4.2, 0.6)
    walls = ((4.645, 0.15, 4.655, 0.45), (4.5, 0.445, 4.65, 0.455), (4.5, 0.145, 4.65, 0.155))
    return Scene(tables={"table1": t1, "table2": t2},
                 surfaces={"table1": t1, "table2": t2, "plate": (4.2, -0.6, 4.8, 0.0)}, walls=walls,
                 blocks={"green1": 0.035, "red": 0.035, "green2": 0.035},
                 start={"green1": (4.5, 0.3), "red": (4.35, 0.3), "green2": (-4.5, 0.1)},
                 base=(2.5, 0.0, 0.0), limits=(-5.0, -5.0, 5.0, 5.0), grasp="side")


def kitchen() -> Scene:
    """A cabbage on a table, a sink on a counter north of it and a stove on one east of it
    (top grasps)."""
    sink, stove = (-0.3, 1.6, 0.3, 2.2), (1.6, -0.3, 2.2, 0.3)
    return Scene(tables={"table": TABLE, "sink": sink, "stove": stove},
                 surfaces={"table": TABLE, "sink": sink, "stove": stove}, walls=(),
                 blocks={"cabbage": 0.04}, start={"cabbage": (0.0, 0.3)}, base=(-1.0, 0.0, 0.0),
                 limits=(-2.5, -2.5, 3.5, 3.5), grasp="top")
