"""PDDLStream's pybullet ``turtlebot_rovers`` domain on a 2D field, built for tamp. Its domain
and stream files are not in ``../shared/pddlstream``: they come from a PDDLStream checkout
(``examples/pybullet/turtlebot_rovers/{domain,stream}.pddl``, GPL-3.0, read from there, never
copied here)::

    tamp solve PDDLSTREAM/examples/pybullet/turtlebot_rovers/domain.pddl \\
               PDDLSTREAM/examples/pybullet/turtlebot_rovers/stream.pddl \\
               tests/corpus/turtlebot_rovers/problem.py

Two rovers (discs) on a 10 x 10 field with two walls take images of objectives, analyse a rock
and send what they found to the lander. A view (``obj-inv-visible``, ``com-inv-visible``) is a
conf within range of the target and the ray from it, which no wall crosses; a ray is blocked
(the domain's derived ``Blocked``) by the other rover standing within ``BODY`` of it. A motion
is the shortest polyline clear of the walls through their corners (a visibility graph). Problems:
``images`` (two objectives), ``survey`` (two objectives and a rock).
"""
from __future__ import annotations

import heapq
import math
import random

FIELD = (0.0, 0.0, 10.0, 10.0)
WALLS = [(3.0, 2.0, 3.5, 10.0), (6.5, 0.0, 7.0, 7.5)]  # x0, y0, x1, y1
TARGETS = {"o1": (1.5, 8.5), "o2": (9.0, 8.5), "lander": (5.0, 0.5), "r1": (8.5, 2.0)}
IMAGE_RANGE = (0.5, 3.0)
COM_RANGE = (0.5, 4.0)
ABOVE = 0.3
BODY = 0.3  # a rover's radius: a ray closer than this to it is blocked
START = {"v1": (1.0, 1.0), "v2": (5.0, 9.0)}
MISSES = 1000
STEP = 0.05


def inside(q) -> bool:
    return FIELD[0] + BODY <= q[0] <= FIELD[2] - BODY and FIELD[1] + BODY <= q[1] <= FIELD[3] - BODY


def segment(a, b):
    n = max(1, math.ceil(math.dist(a, b) / STEP))
    return [(a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n) for k in range(n + 1)]


def off_walls(p, margin: float) -> bool:
    return all(math.hypot(max(x0 - p[0], 0.0, p[0] - x1), max(y0 - p[1], 0.0, p[1] - y1)) >= margin
               for x0, y0, x1, y1 in WALLS)


def passable(a, b) -> bool:
    """The rover's disc kept off the walls along the segment a-b."""
    return all(inside(p) and off_walls(p, BODY) for p in segment(a, b))


def seen(a, b) -> bool:
    """No wall crosses the ray a-b."""
    return all(off_walls(p, 1e-9) for p in segment(a, b))


def draw(target: str, limits):
    """Views of ``target``: confs drawn in the square around it, kept if within ``limits`` of it
    and seeing it past the walls; ends after ``MISSES`` draws in a row are refused."""
    lo, hi = limits
    t = TARGETS[target]
    misses = 0
    while misses < MISSES:
        q = (round(random.uniform(t[0] - hi, t[0] + hi), 3), round(random.uniform(t[1] - hi, t[1] + hi), 3))
        if lo <= math.dist(q, t) <= hi and inside(q) and off_walls(q, BODY) and seen(q, t):
            misses = 0
            yield q, (q, t)
        else:
            misses += 1


def obj_inv_visible(v, o):
    yield from draw(o, IMAGE_RANGE)


def com_inv_visible(v, l):
    yield from draw(l, COM_RANGE)


def sample_above(v, r):
    t = TARGETS[r]
    while True:
        a, d = random.uniform(-math.pi, math.pi), random.uniform(0.0, ABOVE)
        q = (round(t[0] + d * math.cos(a), 3), round(t[1] + d * math.sin(a), 3))
        if inside(q) and off_walls(q, BODY):
            yield (q,)


def corners() -> list[tuple[float, float]]:
    """The walls' corners pushed out diagonally past the rover's radius: the visibility graph's
    inner nodes."""
    d = BODY + 0.05
    out = [(round(x + sx * d, 3), round(y + sy * d, 3)) for x0, y0, x1, y1 in WALLS
           for x, sx in ((x0, -1), (x1, 1)) for y, sy in ((y0, -1), (y1, 1))]
    return [c for c in out if inside(c) and off_walls(c, BODY)]


def sample_motion(v, q1, q2):
    """The shortest path from q1 to q2 over the visibility graph of the walls' corners (Dijkstra),
    if one exists: one output, a polyline of confs."""
    if q1 == q2:
        return
    nodes = [q1, q2] + corners()
    best, before, todo = {0: 0.0}, {}, [(0.0, 0)]
    while todo:
        d, i = heapq.heappop(todo)
        if i == 1:
            path = [1]
            while path[-1] != 0:
                path.append(before[path[-1]])
            yield (tuple(nodes[k] for k in reversed(path)),)
            return
        if d > best[i]:
            continue
        for j, n in enumerate(nodes):
            if j != i and passable(nodes[i], n):
                e = d + math.dist(nodes[i], n)
                if e < best.get(j, math.inf):
                    best[j], before[j] = e, i
                    heapq.heappush(todo, (e, j))


def cfree_ray_conf(y, v, q):
    """Whether rover ``v`` at ``q`` keeps off the ray ``y`` (its own ray starts where it stands)."""
    start, target = y
    if q == start:
        return True
    return all(math.dist(p, q) >= BODY for p in segment(start, target))


def build(objectives, rocks):
    camera, mode, store = "camera", "color", "store"
    init = [("Lander", "lander"), ("Mode", mode), ("Store", store)]
    for v, q in START.items():
        init += [("Rover", v), ("Conf", v, q), ("AtConf", v, q), ("OnBoard", camera + v[1:], v),
                 ("Supports", camera + v[1:], mode), ("Free", v, store)]
    init += [("Objective", o) for o in objectives] + [("Rock", r) for r in rocks]
    goal = ("and",) + tuple(("ReceivedImage", o, mode) for o in objectives) \
        + tuple(("ReceivedAnalysis", r) for r in rocks)
    return {"init": init, "goal": goal}


streams = {"test-cfree-ray-conf": cfree_ray_conf, "obj-inv-visible": obj_inv_visible,
           "com-inv-visible": com_inv_visible, "sample-above": sample_above, "sample-motion": sample_motion}
problems = {"images": lambda: build(["o1", "o2"], []), "survey": lambda: build(["o1", "o2"], ["r1"])}
default = "images"
