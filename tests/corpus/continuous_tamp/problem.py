"""PDDLStream's ``continuous_tamp`` problems, built for tamp from their published geometry.

Solve with PDDLStream's own files, unchanged (they stay in ``../shared/pddlstream``)::

    tamp solve ../shared/pddlstream/continuous_tamp/domain.pddl \\
               ../shared/pddlstream/continuous_tamp/stream.pddl tests/corpus/continuous_tamp/problem.py \\
               --problem blocked

The geometry follows PDDLStream's ``examples/continuous_tamp/primitives.py`` (2 blocks, 2 wide
and 2 tall, a suction gripper 1 tall, carry height 5, move cost 10 plus the L1 distance,
pick and place cost 1); the samplers, tests and problems here are written for tamp.
Problems: ``tight`` (both blocks into red), ``blocked`` (a block stands where the other must go),
``dual`` (each block into red or green; red is too narrow for a block), ``mirror`` (two robots,
each block to its mirrored pose), ``blocked_cost`` (both blocks into a wide red region); with more
blocks, as PDDLStream's ``run.py -n N`` makes them: ``tight-4``, ``tight-6``, ``tight-8``,
``blocked-4``, ``blocked-5``.
"""
import random

import numpy as np

BLOCK_WIDTH = 2.0
BLOCK_HEIGHT = 2.0
SUCTION_HEIGHT = 1.0
CARRY_Y = 2 * BLOCK_WIDTH + SUCTION_HEIGHT
GRASP = np.array([0.0, -(BLOCK_HEIGHT + SUCTION_HEIGHT / 2)])
MOVE_COST = 10.0
INITIAL_CONF = np.array([-5.0, CARRY_Y + 1])
GROUND = "grey"
REGIONS = {GROUND: (-10.0, 10.0), "red": (5.0, 10.0)}


def block_interval(pose):
    return pose[0] - BLOCK_WIDTH / 2, pose[0] + BLOCK_WIDTH / 2


def make_streams(regions):
    """The stream functions of one problem (the regions differ between problems)."""

    def sample_region(block, region):
        lo, hi = regions[region]
        lo, hi = lo + BLOCK_WIDTH / 2, hi - BLOCK_WIDTH / 2
        if hi < lo:
            return
        while True:
            yield (np.array([random.uniform(lo, hi), 0.0]),)

    def grasp(block):
        yield (GRASP.copy(),)

    def ik(block, pose, grasp):
        # the gripper stands above the block at the carry height (PDDLStream's approach conf)
        yield (np.array([pose[0], pose[1] + CARRY_Y]),)

    def motion(q1, q2):
        yield ([q1, np.array([q1[0], CARRY_Y]), np.array([q2[0], CARRY_Y]), q2],)

    def in_region(block, pose, region):
        lo, hi = regions[region]
        left, right = block_interval(pose)
        return lo <= left and right <= hi

    def cfree(b1, p1, b2, p2):
        if b1 == b2:
            return True
        l1, r1 = block_interval(p1)
        l2, r2 = block_interval(p2)
        return r1 < l2 or r2 < l1  # touching counts as a collision, as in PDDLStream

    def dist(q1, q2):
        return MOVE_COST + float(np.abs(np.asarray(q2) - np.asarray(q1)).sum())

    def duration(traj):
        return sum(float(np.linalg.norm(b - a)) for a, b in zip(traj, traj[1:])) / 4.0

    return {"s-region": sample_region, "s-grasp": grasp, "s-ik": ik, "s-motion": motion,
            "t-region": in_region, "t-cfree": cfree, "Dist": dist, "Duration": duration}


def build(poses, regions, goal_regions, robots=1, goal_poses=None):
    """init, goal and streams as PDDLStream's ``create_problem`` would state them."""
    confs = [INITIAL_CONF, np.array([-1.0, 1.0]) * INITIAL_CONF]
    init = [("=", ("Cost",), 1.0)]
    goal = []
    for block, pose in poses.items():
        init += [("Block", block), ("Pose", block, pose), ("AtPose", block, pose), ("Placeable", block, GROUND)]
    for block, choices in goal_regions.items():
        for region in choices:
            init += [("Region", region), ("Placeable", block, region)]
        goal.append(("or",) + tuple(("In", block, region) for region in choices))
    for block, pose in (goal_poses or {}).items():
        init.append(("Pose", block, pose))
        goal.append(("AtPose", block, pose))
    for i in range(robots):
        robot, q = f"r{i}", confs[i]
        init += [("Robot", robot), ("CanMove", robot), ("Conf", q), ("AtConf", robot, q), ("HandEmpty", robot)]
        goal.append(("AtConf", robot, q))
    return {"init": init, "goal": ("and",) + tuple(goal), "streams": make_streams(regions),
            "regions": regions, "robots": robots}


def tight():
    """Blocks A at 0 and B at -3; both into red (5, 10)."""
    return build({"A": np.array([0.0, 0.0]), "B": np.array([-3.0, 0.0])}, REGIONS, {"A": ["red"], "B": ["red"]})


def blocked():
    """A at 0 must go into red, where B stands at 7.5 and leaves no room."""
    return build({"A": np.array([0.0, 0.0]), "B": np.array([7.5, 0.0])}, REGIONS, {"A": ["red"]})


def blocked_cost():
    """Red is (2, 10); B stands at 5; both blocks into red."""
    regions = {GROUND: (-10.0, 10.0), "red": (2.0, 10.0)}
    return build({"A": np.array([0.0, 0.0]), "B": np.array([5.0, 0.0])}, regions, {"A": ["red"], "B": ["red"]})


def dual():
    """Each block into red (-10, -8.5), too narrow for a block, or green (5, 10)."""
    regions = {GROUND: (-10.0, 10.0), "red": (-10.0, -8.5), "green": (5.0, 10.0)}
    return build({"A": np.array([0.0, 0.0]), "B": np.array([-3.0, 0.0])}, regions,
                 {"A": ["red", "green"], "B": ["red", "green"]})


def mirror():
    """Two robots; each block to its mirrored pose."""
    poses = {"A": np.array([-2.0, 0.0]), "B": np.array([-5.0, 0.0])}
    return build(poses, REGIONS, {}, robots=2, goal_poses={b: -p for b, p in poses.items()})


def tight_n(n: int):
    """PDDLStream's ``tight(n)`` (its ``run.py -p tight -n N``): N blocks 3 apart from 0 leftwards,
    the first two into red; the others are in nobody's way."""
    poses = {chr(ord("A") + x): np.array([-(BLOCK_WIDTH + 1) * x, 0.0]) for x in range(n)}
    return build(poses, REGIONS, {b: ["red"] for b in list(poses)[:2]})


def blocked_n(n: int):
    """PDDLStream's ``blocked(n)``: A at 0 into red, where B stands at 7.5; the others 3 apart
    from -9 rightwards. Up to 5: from 6 blocks on, that generator puts the sixth where A stands."""
    assert n <= 5, "PDDLStream's blocked(n) overlaps its blocks from n = 6 on"
    lower = REGIONS[GROUND][0]
    ps = [np.zeros(2), np.array([7.5, 0.0])] + [np.array([lower + BLOCK_WIDTH / 2 + (BLOCK_WIDTH + 1) * x, 0.0])
                                               for x in range(n - 2)]
    return build({chr(ord("A") + i): p for i, p in enumerate(ps)}, REGIONS, {"A": ["red"]})


def with_blocks(make, n: int, doc: str):
    """``make(n)`` as a problem of its own, with the docstring ``doc`` (``tamp problems`` lists it)."""
    def problem():
        return make(n)
    problem.__doc__ = doc
    return problem


problems = {"tight": tight, "blocked": blocked, "blocked_cost": blocked_cost, "dual": dual, "mirror": mirror}
#: more blocks, as PDDLStream's generators make them (``-n N``): how tamp scales
problems.update({f"tight-{n}": with_blocks(tight_n, n, f"{n} blocks 3 apart from 0 leftwards; A and B into red.")
                 for n in (4, 6, 8)})
problems.update({f"blocked-{n}": with_blocks(blocked_n, n, f"{n} blocks: A at 0 into red, where B stands at 7.5; "
                                             "the others 3 apart from -9.") for n in (4, 5)})
default = "blocked"
