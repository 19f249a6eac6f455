"""PDDLStream's ``continuous_tamp/idtmp`` formulation, built for tamp; its domain and stream files
stay in ``../shared/pddlstream/continuous_tamp_idtmp``, unchanged::

    tamp solve ../shared/pddlstream/continuous_tamp_idtmp/domain.pddl \\
               ../shared/pddlstream/continuous_tamp_idtmp/stream.pddl \\
               tests/corpus/continuous_tamp_idtmp/problem.py --problem blocked

The geometry is ``tests/corpus/continuous_tamp``'s (PDDLStream's 2D blocks), but nothing in this
domain tests collisions: ``s-motion`` gets the state's ``AtPose``, ``AtGrasp`` and ``AtConf``
facts (``:fluents``) and refuses a motion whose held block, at one of its four waypoints (down
at the start, up at the carry height, across, down at the end), overlaps a standing block, as
PDDLStream's ``plan_motion`` does. The gripper stands 2.5 above a block it holds
(``inverse_kin``: the pose minus the grasp). Problems: ``tight`` (both blocks into red),
``blocked`` (a block stands where the other must go); the robot ends where it started.
"""
import random

import numpy as np

import tamp

ct = tamp.import_problem("../continuous_tamp/problem.py", __file__)
GRASP = (0.0, -(ct.BLOCK_HEIGHT + ct.SUCTION_HEIGHT / 2))
START = {"tight": {"A": (0.0, 0.0), "B": (-3.0, 0.0)}, "blocked": {"A": (0.0, 0.0), "B": (7.5, 0.0)}}
GOALS = {"tight": {"A": "red", "B": "red"}, "blocked": {"A": "red"}}
ROBOT = "r0"


def box(p):
    """A block's box at pose ``p`` (its bottom middle): (x0, y0, x1, y1)."""
    return p[0] - ct.BLOCK_WIDTH / 2, p[1], p[0] + ct.BLOCK_WIDTH / 2, p[1] + ct.BLOCK_HEIGHT


def overlap(b1, b2) -> bool:
    return b1[0] <= b2[2] and b2[0] <= b1[2] and b1[1] <= b2[3] and b2[1] <= b1[3]  # touching counts


def build(name: str):
    regions = ct.REGIONS

    def s_region(block, region):
        lo, hi = regions[region]
        while True:
            yield ((round(random.uniform(lo + ct.BLOCK_WIDTH / 2, hi - ct.BLOCK_WIDTH / 2), 6), 0.0),)

    def s_ik(block, pose, grasp):
        yield ((pose[0] - grasp[0], pose[1] - grasp[1]),)

    def s_motion(q1, q2, fluents=()):
        path = (q1, (q1[0], ct.CARRY_Y), (q2[0], ct.CARRY_Y), q2)
        grasps = [f[3] for f in fluents if f[0] == "atgrasp"]
        standing = [f[2] for f in fluents if f[0] == "atpose"]
        if grasps:
            (g,) = grasps
            for q in path:
                held = box((q[0] + g[0], q[1] + g[1]))
                if any(overlap(held, box(p)) for p in standing):
                    return
        yield (path,)

    start = START[name]
    q0 = tuple(float(v) for v in ct.INITIAL_CONF)
    init = [("Robot", ROBOT), ("CanMove", ROBOT), ("Conf", q0), ("AtConf", ROBOT, q0), ("HandEmpty", ROBOT)]
    init += [("Region", ct.GROUND)]
    for b, p in start.items():  # every block may stand anywhere on the table (PDDLStream's create_problem)
        init += [("Block", b), ("Pose", b, p), ("AtPose", b, p), ("Grasp", b, GRASP), ("Placeable", b, ct.GROUND)]
    for b, r in GOALS[name].items():
        init += [("Region", r), ("Placeable", b, r)]
    goal = ("and",) + tuple(("In", b, r) for b, r in GOALS[name].items()) + (("AtConf", ROBOT, q0),)
    streams = {"s-region": s_region, "s-ik": s_ik, "s-motion": s_motion}
    return {"init": init, "goal": goal, "streams": streams}


problems = {name: (lambda n=name: build(n)) for name in START}
default = "blocked"
