"""PDDLStream's ``continuous_tamp/rmmp`` formulation (a graph of modes), built for tamp; its domain
and stream files stay in ``../shared/pddlstream/continuous_tamp_rmmp``, unchanged::

    tamp solve ../shared/pddlstream/continuous_tamp_rmmp/domain.pddl \\
               ../shared/pddlstream/continuous_tamp_rmmp/stream.pddl \\
               tests/corpus/continuous_tamp_rmmp/problem.py --problem tight

The geometry is ``tests/corpus/continuous_tamp``'s (PDDLStream's 2D blocks). Here the values are
whole modes and whole configurations, as PDDLStream's ``rmmp/run.py`` has them:

- a mode: for each block, ``(block, where, frame)``: standing at pose ``where`` (frame ``None``)
  or held by the robot with grasp ``where`` (frame ``"r0"``);
- a conf: the robot's point and every block's point in the world, ``(("r0", q), ("A", p), ...)``;
- ``s-forward`` gives the modes one pick or one place away, ``s-intersection`` the conf where
  two adjacent modes meet (the robot above the block, every standing block clear of the
  others), ``s-connection`` a straight path within a mode, ``t-goal`` holds of a conf whose
  goal blocks stand in their regions.
"""
import random

import numpy as np

import tamp

ct = tamp.import_problem("../continuous_tamp/problem.py", __file__)
ROBOT = "r0"
GRASP = (0.0, -(ct.BLOCK_HEIGHT + ct.SUCTION_HEIGHT / 2))  # the block hangs below the gripper
START = {"tight": {"A": (0.0, 0.0), "B": (-3.0, 0.0)}, "blocked": {"A": (0.0, 0.0), "B": (7.5, 0.0)}}
GOALS = {"tight": {"A": "red", "B": "red"}, "blocked": {"A": "red"}}


def held(mode):
    return [b for b, _, frame in mode if frame == ROBOT]


def overlaps(p1, p2) -> bool:
    return abs(p1[0] - p2[0]) <= ct.BLOCK_WIDTH  # touching counts, as in PDDLStream


def world(mode, robot):
    """The conf of a mode with the robot at ``robot``: held blocks hang from it."""
    points = [(ROBOT, robot)]
    for b, where, frame in mode:
        points.append((b, (robot[0] + where[0], robot[1] + where[1]) if frame == ROBOT else where))
    return tuple(points)


def build(name: str):
    regions = ct.REGIONS
    goal_regions = GOALS[name]

    def s_forward(mode):
        holding = held(mode)
        if holding:  # set the held block down in a region, anywhere it fits
            (block,) = holding
            while True:
                lo, hi = regions[random.choice(sorted(regions))]
                x = random.uniform(lo + ct.BLOCK_WIDTH / 2, hi - ct.BLOCK_WIDTH / 2)
                yield (tuple((b, (round(x, 6), 0.0), None) if b == block else (b, w, f) for b, w, f in mode),)
        else:
            for block in random.sample([b for b, _, _ in mode], len(mode)):
                yield (tuple((b, GRASP, ROBOT) if b == block else (b, w, f) for b, w, f in mode),)

    def s_intersection(mode1, mode2):
        (changed,) = [a[0] for a, b in zip(mode1, mode2) if a != b]
        standing = mode1 if dict((b, f) for b, _, f in mode1)[changed] is None else mode2
        pose = dict((b, w) for b, w, _ in standing)[changed]
        robot = (pose[0] - GRASP[0], pose[1] - GRASP[1])
        down = [w for b, w, f in standing if f is None]
        if all(not overlaps(p, q) for i, p in enumerate(down) for q in down[i + 1:]):
            yield (world(mode1, robot),)

    def s_connection(mode, q1, q2):
        yield ((q1, q2),)

    def t_goal(mode, q):
        frames = {b: f for b, _, f in mode}
        points = dict(q)
        return all(frames[b] is None and regions[r][0] <= points[b][0] - ct.BLOCK_WIDTH / 2
                   and points[b][0] + ct.BLOCK_WIDTH / 2 <= regions[r][1] for b, r in goal_regions.items())

    mode = tuple((b, p, None) for b, p in sorted(START[name].items()))
    conf = world(mode, tuple(float(v) for v in ct.INITIAL_CONF))
    init = [("CanMove",), ("Mode", mode), ("AtMode", mode), ("Conf", mode, conf), ("AtConf", conf)]
    goal = ("exists", ("?m", "?q"), ("and", ("GoalState", "?m", "?q"), ("AtMode", "?m"), ("AtConf", "?q")))
    streams = {"s-forward": s_forward, "s-intersection": s_intersection, "s-connection": s_connection,
               "t-goal": t_goal}
    return {"init": init, "goal": goal, "streams": streams}


problems = {name: (lambda n=name: build(n)) for name in START}
default = "tight"
