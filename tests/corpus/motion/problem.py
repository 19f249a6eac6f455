"""PDDLStream's ``motion`` example (a roadmap in the unit square), built for tamp; the domain and
stream files stay in ``../shared/pddlstream/motion``, unchanged::

    tamp solve ../shared/pddlstream/motion/domain.pddl ../shared/pddlstream/motion/stream.pddl \\
               tests/corpus/motion/problem.py --algorithm incremental

From (0, 0) into the green square [0.6, 1] x [0.6, 1], around the obstacle [0.4, 0.6]^2;
``sample-region`` draws points of a region, ``connect`` is true for two points at most 0.25
apart whose segment misses the obstacle, a move costs its length (PDDLStream's
``examples/motion/run.py`` layout; the functions are tamp's own).
"""
import random

import numpy as np

REGIONS = {"env": ((0.0, 0.0), (1.0, 1.0)), "green": ((0.6, 0.6), (1.0, 1.0))}
OBSTACLE = ((0.4, 0.4), (0.6, 0.6))
MAX_STEP = 0.25
START = (0.0, 0.0)


def inside(q, box) -> bool:
    (x0, y0), (x1, y1) = box
    return x0 <= q[0] <= x1 and y0 <= q[1] <= y1


def segment_free(a, b, step: float = 0.01) -> bool:
    a, b = np.asarray(a, float), np.asarray(b, float)
    n = max(2, int(np.ceil(np.linalg.norm(b - a) / step)) + 1)
    return not any(inside(a + t * (b - a), OBSTACLE) for t in np.linspace(0.0, 1.0, n))


def sample_region(region):
    (x0, y0), (x1, y1) = REGIONS[region]
    while True:
        yield ((round(random.uniform(x0, x1), 6), round(random.uniform(y0, y1), 6)),)


def connect(q1, q2):
    return float(np.hypot(q2[0] - q1[0], q2[1] - q1[1])) <= MAX_STEP and segment_free(q1, q2)


def distance(q1, q2):
    return float(np.hypot(q2[0] - q1[0], q2[1] - q1[1]))


init = [("Conf", START), ("AtConf", START)] + [("Region", r) for r in REGIONS]
goal = ("In", "green")
streams = {"sample-region": sample_region, "connect": connect, "Distance": distance}
