"""blocks2d problems: the samplers and the initial states.

The table is the x axis; a block's pose is the (x, y) of its bottom centre
(y = 0 on the table). The gripper's conf is the (x, y) of its tip; holding a
block with grasp g means pose = conf + g. Blocks are BLOCK_HEIGHT tall and
have their own widths. Regions are x intervals.

Pick a problem with ``tamp solve domains/blocks2d --problem NAME``:
``one`` (one block to red), ``blocked`` (the default: block b sits in red and
must be moved out before a goes in; red is 4 wide, the blocks 2) and ``tight``
(two blocks of width 2 into green, which is 5 wide) and ``clear`` (both blocks
into blue, 5 wide, where b sits in the middle and must make room).
"""
import random

import numpy as np

BLOCK_HEIGHT = 1.0
TRAVEL_HEIGHT = 5.0
REGIONS = {"table": (-10.0, 10.0), "red": (5.0, 9.0), "green": (-9.5, -4.5), "blue": (3.0, 8.0)}
WIDTHS = {"a": 2.0, "b": 2.0}


def interval(block, pose):
    half = WIDTHS[block] / 2
    return pose[0] - half, pose[0] + half


def sample_pose(block, region):
    """Uniform positions of ``block`` fully inside ``region`` (an infinite generator)."""
    lo, hi = REGIONS[region]
    half = WIDTHS[block] / 2
    if hi - lo < 2 * half:
        return
    while True:
        yield (np.array([random.uniform(lo + half, hi - half), 0.0]),)


def sample_grasp(block):
    yield (np.array([0.0, -BLOCK_HEIGHT]),)


def inverse_kinematics(block, pose, grasp):
    yield (pose - grasp,)


def plan_motion(q1, q2):
    """Straight up, across at the travel height, straight down."""
    path = np.array([q1, [q1[0], TRAVEL_HEIGHT], [q2[0], TRAVEL_HEIGHT], q2])
    yield (path,)


def collision_free(b1, p1, b2, p2):
    if b1 == b2:
        return True
    lo1, hi1 = interval(b1, p1)
    lo2, hi2 = interval(b2, p2)
    return hi1 <= lo2 or hi2 <= lo1


def in_region(block, pose, region):
    lo, hi = REGIONS[region]
    left, right = interval(block, pose)
    return lo <= left and right <= hi


def distance(q1, q2):
    return float(abs(TRAVEL_HEIGHT - q1[1]) + abs(q2[0] - q1[0]) + abs(TRAVEL_HEIGHT - q2[1]))


streams = {
    "s-pose": sample_pose,
    "s-grasp": sample_grasp,
    "s-ik": inverse_kinematics,
    "s-motion": plan_motion,
    "t-cfree": collision_free,
    "t-region": in_region,
    "Dist": distance,
}

objects = {"a": "block", "b": "block", "table": "region", "red": "region", "green": "region", "blue": "region"}
START = np.array([0.0, TRAVEL_HEIGHT])


def initial_state(poses):
    facts = [("Conf", START), ("AtConf", START), ("HandEmpty",), ("CanMove",)]
    for block, x in poses.items():
        pose = np.array([x, 0.0])
        facts += [("Pose", block, pose), ("AtPose", block, pose)]
    return facts


problems = {
    "one": {"init": initial_state({"a": -5.0}), "goal": ("In", "a", "red"),
            "objects": {"a": "block", "table": "region", "red": "region", "green": "region", "blue": "region"}},
    "blocked": {"init": initial_state({"a": -5.0, "b": 7.0}), "goal": ("In", "a", "red")},
    "tight": {"init": initial_state({"a": 0.0, "b": 3.0}), "goal": ("and", ("In", "a", "green"), ("In", "b", "green"))},
    "clear": {"init": initial_state({"a": -5.0, "b": 5.5}), "goal": ("and", ("In", "a", "blue"), ("In", "b", "blue"))},
}

# the default problem
init = problems["blocked"]["init"]
goal = problems["blocked"]["goal"]
