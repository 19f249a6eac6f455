"""doorway: a cleaning robot (a disc) drives a roadmap to its dock; crates in doorways must be
lifted into its bin first.

Written after PDDLStream's pybullet ``namo`` example, in a style unlike tamp's own domains: the
roadmap (fixed low-discrepancy samples, plus the start, the dock and each door's centre) is
given in the initial state, and a track between two configurations is computed by a stream over
every pair, which fails for most of them (longer than one step, or through a wall). The
``edge`` stream is marked :func:`tamp.eager`, as namo's ``compute-motion`` is eager in
PDDLStream (``build(name, eager=False)`` leaves it lazy). Problems:

- ``doorway``: two rooms, one crate in the door between them.
- ``two-doors``: three rooms in a row, a crate in each door.
- ``aside``: two rooms, the door free, a crate in a corner of the first room, out of the way.
"""
from __future__ import annotations

import math
import random

import tamp

ROBOT = 0.15  # radius
CRATE = 0.25  # radius
STEP = 0.6  # longest track
RESOLUTION = 0.02
REACH = ROBOT + CRATE + 0.05  # the robot's centre from the crate's when it lifts it
HEIGHT = 2.0
DOOR = (0.6, 1.4)  # a door's extent in y
THICK = 0.1

PROBLEMS = {  # rooms, crate positions, roadmap samples
    "doorway": (2, [(2.0, 1.0)], 60),
    "two-doors": (3, [(2.0, 1.0), (4.0, 1.0)], 90),
    "aside": (2, [(0.8, 0.35)], 60),
}


def walls(rooms: int) -> list[tuple[float, float, float, float]]:
    """Rectangles (x0, y0, x1, y1): the wall between each pair of rooms, on both sides of its door."""
    out = []
    for k in range(1, rooms):
        x = 2.0 * k
        out += [(x - THICK / 2, 0.0, x + THICK / 2, DOOR[0]), (x - THICK / 2, DOOR[1], x + THICK / 2, HEIGHT)]
    return out


def halton(i: int, base: int) -> float:
    f, r = 1.0, 0.0
    while i > 0:
        f /= base
        r += f * (i % base)
        i //= base
    return r


def build(name: str, eager: bool = True) -> dict:
    rooms, crates, samples = PROBLEMS[name]
    width = 2.0 * rooms
    blocks = walls(rooms)

    def free(p: tuple[float, float]) -> bool:
        if not (ROBOT <= p[0] <= width - ROBOT and ROBOT <= p[1] <= HEIGHT - ROBOT):
            return False
        for x0, y0, x1, y1 in blocks:
            if math.hypot(max(x0 - p[0], 0.0, p[0] - x1), max(y0 - p[1], 0.0, p[1] - y1)) < ROBOT:
                return False
        return True

    def points(t):
        (x1, y1), (x2, y2) = t
        n = max(1, math.ceil(math.dist(t[0], t[1]) / RESOLUTION))
        return [(x1 + (x2 - x1) * k / n, y1 + (y2 - y1) * k / n) for k in range(n + 1)]

    def edge(q1, q2):
        if q1 != q2 and math.dist(q1, q2) <= STEP and all(free(p) for p in points((q1, q2))):
            yield ((q1, q2),)

    def reach(c, p):
        while True:
            for _ in range(50):
                a = random.uniform(-math.pi, math.pi)
                q = (round(p[0] + REACH * math.cos(a), 3), round(p[1] + REACH * math.sin(a), 3))
                if free(q):
                    yield (q,)
                    break
            else:
                return

    def clear(t, c, p):
        return all(math.dist(x, p) >= ROBOT + CRATE for x in points(t))

    start, dock = (0.5, 1.0), (width - 0.5, 1.0)
    roadmap = [start, dock] + [(2.0 * k, 1.0) for k in range(1, rooms)]
    i = 0
    while len(roadmap) < samples + rooms + 1:
        i += 1
        q = (round(width * halton(i, 2), 3), round(HEIGHT * halton(i, 3), 3))
        if free(q):
            roadmap.append(q)
    objects = {"robot": "robot"}
    init = [("At", "robot", start)] + [("Conf", q) for q in roadmap]
    for k, p in enumerate(crates):
        c = f"crate{k + 1}"
        objects[c] = "crate"
        init += [("Spot", c, p), ("Standing", c, p)]
    streams = {"edge": tamp.eager(edge) if eager else edge, "reach": reach, "clear": clear,
               "Length": lambda q1, q2: round(math.dist(q1, q2), 4)}
    return {"init": init, "goal": ("At", "robot", dock), "objects": objects, "streams": streams}


problems = {name: (lambda name=name: build(name)) for name in PROBLEMS}
default = "doorway"
