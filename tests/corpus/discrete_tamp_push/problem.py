"""PDDLStream's ``discrete_tamp/push`` problem, built for tamp (its files stay in
``../shared/pddlstream/discrete_tamp_push``, unchanged; its stream file uses a predicate the
domain does not declare, ``GoalPose``, which tamp accepts with a warning, as PDDLStream does)::

    tamp solve ../shared/pddlstream/discrete_tamp_push/domain.pddl \\
               ../shared/pddlstream/discrete_tamp_push/stream.pddl tests/corpus/discrete_tamp_push/problem.py

Blocks b0 and b1 stand on cells 0 and 1 of a row of 10; the gripper starts at (0, -5). The goal:
b0 on cell 2 and the gripper back at its start. A push moves a block one cell left or right, the
gripper with it (it stands on the block's cell); nothing may stand on the cell a block is pushed
to. Moves and pushes cost their L1 length. As in PDDLStream's ``run.py``: ``push-target`` gives
the push from a pose onto a goal cell when they are next to each other, and otherwise the facts
of the one-cell pushes along the way (a :class:`tamp.WildOutput` with no output: the stream
file's ``:rule`` makes their cells poses and their grippers confs); ``push-direction`` gives the
pushes one cell over.
"""
import math

from tamp import WildOutput

COLUMNS = 10
START_CONF = (0, -5)
START = {"b0": (0, 0), "b1": (1, 0)}
GOAL = {"b0": (2, 0)}


def conf_at(pose):
    return tuple(pose)  # the gripper stands on the block's cell (PDDLStream's grasp offset is 0)


def cells_between(p1, p2):
    """p1, the cells a push passes on its way (one per unit of length), and p2."""
    dx, dy = p2[0] - p1[0], p2[1] - p1[1]
    length = abs(dx) + abs(dy)
    if length == 0:
        return [p1, p2]
    steps = math.ceil(length)
    return [p1] + [(int(p1[0] + i * dx / length), int(p1[1] + i * dy / length)) for i in range(1, steps)] + [p2]


def push_target(p1, p2):
    cells = cells_between(tuple(p1), tuple(p2))
    confs = [conf_at(p) for p in cells]
    if len(cells) == 2:
        yield (confs[0], confs[1])
    else:  # a longer push: the facts of its one-cell pushes, for the search to chain
        yield WildOutput(facts=[("Push", a, qa, b, qb) for a, qa, b, qb in zip(cells, confs, cells[1:], confs[1:])])


def push_direction(p1):
    for dx in (1, -1):
        p2 = (p1[0] + dx, p1[1])
        if 0 <= p2[0] < COLUMNS:
            yield (conf_at(p1), p2, conf_at(p2))


def test_cfree(p1, p2):
    return tuple(p1) != tuple(p2)


def distance(q1, q2):
    return float(abs(q2[0] - q1[0]) + abs(q2[1] - q1[1]))


init = [("CanMove",), ("Conf", START_CONF), ("AtConf", START_CONF), ("HandEmpty",)]
init += [("Block", b) for b in START]
init += [("Pose", p) for p in sorted(set(START.values()) | set(GOAL.values()))]
init += [("AtPose", b, p) for b, p in START.items()]
init += [("GoalPose", p) for p in GOAL.values()]
goal = ("and", ("AtConf", START_CONF)) + tuple(("AtPose", b, p) for b, p in GOAL.items())
streams = {"push-target": push_target, "push-direction": push_direction, "test-cfree": test_cfree,
           "Distance": distance}
