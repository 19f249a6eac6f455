"""PDDLStream's ``continuous_tamp/ffrob`` formulation, built for tamp; its domain and stream files
stay in ``../shared/pddlstream/continuous_tamp_ffrob``, unchanged::

    tamp solve ../shared/pddlstream/continuous_tamp_ffrob/domain.pddl \\
               ../shared/pddlstream/continuous_tamp_ffrob/stream.pddl \\
               tests/corpus/continuous_tamp_ffrob/problem.py --problem tight --algorithm incremental

An unfinished formulation in PDDLStream (its ``run.py`` uses the incremental algorithm): moves
need no motion, nothing tests collisions (its ``UnsafeTraj`` has a variable no quantifier binds,
and no action uses it), and every action costs 1. Its ``connect`` stream has no outputs and no
certified facts: in PDDLStream's ``run.py`` it gives a roadmap as wild facts, a straight-line
``Motion`` (and its ``Traj``) from every conf seen before to the conf given; here it yields
:class:`tamp.WildOutput` the same way. The derived ``Reachable`` reads them, but only a comment
in the domain's ``move`` uses it. PDDLStream's ``create_problem`` states no ``Grasp`` fact, which
``s-ik`` needs: here each block has its one grasp in ``init``. The geometry is
``tests/corpus/continuous_tamp``'s. Problems: ``tight`` (both blocks into red), ``blocked`` (a
block stands in red, where the other must go; with no collision test it may go on top).
"""
import random

import numpy as np

import tamp

ct = tamp.import_problem("../continuous_tamp/problem.py", __file__)
GRASP = (0.0, -(ct.BLOCK_HEIGHT + ct.SUCTION_HEIGHT / 2))
START = {"tight": {"A": (0.0, 0.0), "B": (-3.0, 0.0)}, "blocked": {"A": (0.0, 0.0), "B": (7.5, 0.0)}}
GOALS = {"tight": {"A": "red", "B": "red"}, "blocked": {"A": "red"}}
ROBOT = "r0"
START_CONF = (-5.0, ct.CARRY_Y + 1)


def build(name: str):
    regions = ct.REGIONS
    roadmap = [START_CONF]  # the confs connected so far, as PDDLStream's get_connect keeps them

    def s_region(block, region):
        lo, hi = regions[region]
        while True:
            yield ((round(random.uniform(lo + ct.BLOCK_WIDTH / 2, hi - ct.BLOCK_WIDTH / 2), 6), 0.0),)

    def t_region(block, pose, region):
        lo, hi = regions[region]
        return lo <= pose[0] - ct.BLOCK_WIDTH / 2 and pose[0] + ct.BLOCK_WIDTH / 2 <= hi

    def s_ik(block, pose, grasp):
        yield ((pose[0] - grasp[0], pose[1] - grasp[1]),)

    def connect(q2):
        facts = []
        for q1 in roadmap:
            path = (q1, (q1[0], ct.CARRY_Y), (q2[0], ct.CARRY_Y), q2)
            facts += [("Motion", q1, path, q2), ("Traj", path)]
        roadmap.append(q2)
        return tamp.WildOutput(facts=facts)  # no answer of its own (false), as PDDLStream's list function

    def t_cfree(traj, b1, g1, b2, p2):
        return True  # PDDLStream's run.py: test_cfree returns True

    init = [("Robot", ROBOT), ("CanMove", ROBOT), ("Conf", START_CONF), ("AtConf", ROBOT, START_CONF),
            ("HandEmpty", ROBOT)]
    for block, pose in START[name].items():
        init += [("Block", block), ("Pose", block, pose), ("AtPose", block, pose), ("Grasp", block, GRASP),
                 ("Placeable", block, ct.GROUND)]
    goal = [("AtConf", ROBOT, START_CONF)]
    for block, region in GOALS[name].items():
        init += [("Region", region), ("Placeable", block, region)]
        goal.append(("In", block, region))
    return {"init": init, "goal": ("and",) + tuple(goal),
            "streams": {"s-region": s_region, "t-region": t_region, "s-ik": s_ik, "connect": connect,
                        "t-cfree": t_cfree},
            "roadmap": roadmap}


problems = {name: (lambda name=name: build(name)) for name in START}
default = "tight"
