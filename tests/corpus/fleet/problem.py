"""fleet: disc robots (radius 0.5) in a corridor 10 long that only one can use at a place,
with side bays to step into. A robot moves in a straight line between two confs; a move may
not pass within 1.0 of another robot, nor end there.

The floor, as the free space of a robot's centre: the corridor ``x in [0.5, 9.5]``, ``|y| <=
0.1``; each bay at ``x = b``: ``x in [b - 0.3, b + 0.3]``, ``y in [-0.1, 1.9]`` (so a robot
parked at ``y >= 1.1`` in a bay lets another pass below it). Confs are sampled in zones: the
corridor, a bay's mouth (where the bay meets the corridor), the bay's back. A straight motion
from the corridor into a bay that is not through its mouth leaves the floor: no motion.

Problems: ``swap`` (two robots at the ends trade places, one bay at x = 5), ``clear`` (a
robot standing in the mouth of the only bay must step aside for another to pass), ``three``
(two robots trade places while a third moves from one bay to the other).
"""
from __future__ import annotations

import math
import random

RADIUS = 0.5
CLEAR = 2 * RADIUS          # centres closer than this collide
CORRIDOR = ((0.5, 9.5), (-0.1, 0.1))
STEP = 0.05                 # a motion is checked at points this far apart


def bay(b: float) -> tuple[tuple[float, float], tuple[float, float]]:
    return (b - 0.3, b + 0.3), (-0.1, 1.9)


def inside(p, rect) -> bool:
    (x0, x1), (y0, y1) = rect
    return x0 - 1e-9 <= p[0] <= x1 + 1e-9 and y0 - 1e-9 <= p[1] <= y1 + 1e-9


def on_floor(p, bays) -> bool:
    return inside(p, CORRIDOR) or any(inside(p, bay(b)) for b in bays)


def segment_points(a, b):
    n = max(1, math.ceil(math.dist(a, b) / STEP))
    return [(a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n) for k in range(n + 1)]


def segment_distance(a, b, q) -> float:
    """The distance from ``q`` to the segment from ``a`` to ``b``."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    den = dx * dx + dy * dy
    s = 0.0 if den == 0 else max(0.0, min(1.0, ((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / den))
    return math.dist((a[0] + s * dx, a[1] + s * dy), q)


def zones(bays) -> dict[str, tuple[tuple[float, float], tuple[float, float]]]:
    out = {"corridor": CORRIDOR}
    for b in bays:
        out[f"mouth{b:g}"] = ((b - 0.3, b + 0.3), (-0.1, 0.1))
        out[f"bay{b:g}"] = ((b - 0.3, b + 0.3), (1.1, 1.9))
    return out


def make_streams(bays):
    table = zones(bays)

    def s_conf(zone):
        (x0, x1), (y0, y1) = table[zone]
        while True:
            yield ((round(random.uniform(x0, x1), 3), round(random.uniform(y0, y1), 3)),)

    def s_motion(q1, q2):
        if q1 == q2 or not all(on_floor(p, bays) for p in segment_points(q1, q2)):
            return
        yield ((q1, q2),)

    def conf_conf(q1, q2):
        return math.dist(q1, q2) < CLEAR

    def traj_conf(t, q):
        return segment_distance(t[0], t[1], q) < CLEAR

    def length(t):
        return math.dist(t[0], t[1])

    return {"s-conf": s_conf, "s-motion": s_motion, "ConfConfCollision": conf_conf,
            "TrajConfCollision": traj_conf, "Length": length}


#: name -> (bays, robots' starts, robots' goals)
PROBLEMS = {
    "swap": ((5.0,), {"r1": (1.0, 0.0), "r2": (9.0, 0.0)}, {"r1": (9.0, 0.0), "r2": (1.0, 0.0)}),
    "clear": ((5.0,), {"r1": (1.0, 0.0), "r2": (5.0, 0.0)}, {"r1": (9.0, 0.0)}),
    "three": ((3.0, 7.0), {"r1": (1.0, 0.0), "r2": (9.0, 0.0), "r3": (3.0, 1.5)},
              {"r1": (9.0, 0.0), "r2": (1.0, 0.0), "r3": (7.0, 1.5)}),
}


def build(name: str):
    bays, starts, goals = PROBLEMS[name]
    init = [("Zone", z) for z in zones(bays)]
    objects = {r: "robot" for r in starts}
    for r, q in starts.items():
        init += [("Conf", q), ("AtConf", r, q)]
    for q in goals.values():
        init.append(("Conf", q))
    goal = ("and",) + tuple(("AtConf", r, q) for r, q in goals.items())
    return {"init": init, "goal": goal, "objects": objects, "streams": make_streams(bays)}


def make(name: str):
    def problem():
        return build(name)
    problem.__doc__ = {"swap": "r1 and r2 trade ends of the corridor; one bay at x = 5.",
                       "clear": "r2 stands in the bay's mouth; r1 must pass to the far end.",
                       "three": "r1 and r2 trade ends while r3 moves from the bay at 3 to the bay at 7."}[name]
    return problem


problems = {name: make(name) for name in PROBLEMS}
default = "swap"
