"""PDDLStream's PR2 ``rovers`` domain (``examples/pybullet/pr2_rovers``) on a 2D field, built for
tamp; its domain and stream files stay in ``../shared/pddlstream/pybullet_pr2_rovers``, unchanged::

    tamp solve ../shared/pddlstream/pybullet_pr2_rovers/domain.pddl \\
               ../shared/pddlstream/pybullet_pr2_rovers/stream.pddl tests/corpus/rovers/problem.py

Nothing is picked or placed: rovers drive (base confs are points), turn their cameras (a head
conf is a heading in radians), calibrate, take images of objectives, sample rocks and send what
they found to the lander; an image or a message needs the target within range and a ray to it
that no wall crosses. A base motion is a polyline clear of the walls (straight, or through one
sampled waypoint). The field is 10 x 10 with two walls; problems: ``images`` (two objectives
behind the walls, one rover), ``survey`` (two rovers, two images and a rock analysed).
"""
import math
import random

FIELD = (0.0, 0.0, 10.0, 10.0)
WALLS = [(3.0, 2.0, 3.5, 10.0), (6.5, 0.0, 7.0, 7.5)]  # x0, y0, x1, y1
TARGETS = {"o1": (1.5, 8.5), "o2": (9.0, 8.5), "lander": (5.0, 0.5), "r1": (8.5, 2.0)}
IMAGE_RANGE = (0.5, 3.0)
COM_RANGE = (0.5, 4.0)
ABOVE = 0.3  # a rover samples a rock from at most this far
START = {"v1": (1.0, 1.0), "v2": (5.0, 9.0)}
TRIES = 50


def crosses(a, b, wall) -> bool:
    """Whether the segment a-b meets the wall's rectangle (Liang-Barsky clipping)."""
    x0, y0, x1, y1 = wall
    dx, dy = b[0] - a[0], b[1] - a[1]
    lo, hi = 0.0, 1.0
    for p, q in ((-dx, a[0] - x0), (dx, x1 - a[0]), (-dy, a[1] - y0), (dy, y1 - a[1])):
        if p == 0:
            if q < 0:
                return False  # parallel to this side and outside it
            continue
        t = q / p
        if p < 0:
            lo = max(lo, t)
        else:
            hi = min(hi, t)
        if lo > hi:
            return False
    return True


def clear(a, b) -> bool:
    return not any(crosses(a, b, w) for w in WALLS)


def free(p) -> bool:
    return FIELD[0] <= p[0] <= FIELD[2] and FIELD[1] <= p[1] <= FIELD[3] and clear(p, p)


def heading(a, b) -> float:
    return round(math.atan2(b[1] - a[1], b[0] - a[0]), 6)


def sample_in_view(target, limits):
    """Base confs within ``limits`` of the target, the heading to it, and the ray."""
    lo, hi = limits
    t = TARGETS[target]
    while True:
        for _ in range(TRIES):
            r, a = random.uniform(lo, hi), random.uniform(-math.pi, math.pi)
            bq = (round(t[0] + r * math.cos(a), 3), round(t[1] + r * math.sin(a), 3))
            if free(bq) and clear(bq, t):
                yield (bq, heading(bq, t), (bq, t))
                break
        else:
            return


def obj_inv_visible(o):
    yield from sample_in_view(o, IMAGE_RANGE)


def com_inv_visible(l):
    yield from sample_in_view(l, COM_RANGE)


def sample_above(r):
    t = TARGETS[r]
    while True:
        a, d = random.uniform(-math.pi, math.pi), random.uniform(0.0, ABOVE)
        bq = (round(t[0] + d * math.cos(a), 3), round(t[1] + d * math.sin(a), 3))
        if free(bq):
            yield (bq,)


def base_motion(bq1, bq2):
    if clear(bq1, bq2):
        yield ((bq1, bq2),)
        return
    for _ in range(TRIES):
        w = (round(random.uniform(FIELD[0], FIELD[2]), 3), round(random.uniform(FIELD[1], FIELD[3]), 3))
        if clear(bq1, w) and clear(w, bq2):
            yield ((bq1, w, bq2),)
            return


def head_motion(hq1, hq2):
    yield ((hq1, hq2),)


def reachable(v, bq):
    return free(bq)


def build(rovers, objectives, rocks):
    camera, mode = "rgbd", "color"
    init = [("Lander", "lander"), ("Camera", camera), ("Supports", camera, mode), ("Mode", mode), ("Store", "store0")]
    for v in rovers:
        init += [("Rover", v), ("OnBoard", camera, v), ("BConf", START[v]), ("AtBConf", v, START[v]),
                 ("HConf", 0.0), ("AtHConf", v, 0.0), ("Free", v, "store0")]
    init += [("Objective", o) for o in objectives] + [("Rock", r) for r in rocks]
    goal = ("and",) + tuple(("ReceivedImage", o, mode) for o in objectives) \
        + tuple(("ReceivedAnalysis", r) for r in rocks)
    return {"init": init, "goal": goal}


streams = {"test-reachable": reachable, "obj-inv-visible": obj_inv_visible, "com-inv-visible": com_inv_visible,
           "sample-above": sample_above, "sample-base-motion": base_motion, "sample-head-motion": head_motion}
problems = {"images": lambda: build(["v1"], ["o1", "o2"], []),
            "survey": lambda: build(["v1", "v2"], ["o1", "o2"], ["r1"])}
default = "images"
