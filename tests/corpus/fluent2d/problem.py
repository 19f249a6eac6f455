"""fluent2d: blocks 1 wide on the table [-10, 12]; a block's pose is its centre x. The gripper
carries a block just above the table, so the carried block hits every block standing between
the gripper's start and end x: s-motion gets the state's AtPose and AtGrasp facts (``fluents``)
and returns no path when a standing block is in the way. An empty gripper passes over blocks.

``over``: block a at 0 must go into red [6, 9]; block b stands at 4, in a's way, so b must first
be moved where it is not in the way (or a must go around nothing: there is no way around).
"""
import random

WIDTH = 1.0
REGIONS = {"table": (-10.0, 12.0), "red": (6.0, 9.0)}
GRASP = 1.0  # the gripper holds a block this far above its pose


def sample_pose(block, region):
    lo, hi = REGIONS[region]
    while True:
        yield (round(random.uniform(lo + WIDTH / 2, hi - WIDTH / 2), 3),)


def sample_grasp(block):
    yield (GRASP,)


def ik(block, pose, grasp):
    yield (pose,)  # the gripper stands above the block's centre


def motion(q1, q2, fluents=()):
    held = [f for f in fluents if f[0] == "atgrasp"]
    standing = [f[2] for f in fluents if f[0] == "atpose"]
    lo, hi = min(q1, q2) - WIDTH, max(q1, q2) + WIDTH
    if held and any(lo < x < hi for x in standing):
        return  # the carried block would hit a standing one
    yield ((q1, q2),)


def cfree(b1, p1, b2, p2):
    return b1 == b2 or abs(p1 - p2) >= WIDTH


def dist(q1, q2):
    return abs(q2 - q1)


streams = {"s-pose": sample_pose, "s-grasp": sample_grasp, "s-ik": ik, "s-motion": motion, "t-cfree": cfree,
           "Dist": dist}
objects = {"a": "block", "b": "block", "table": "region", "red": "region"}
START = -8.0


def build(poses):
    init = [("Conf", START), ("AtConf", START), ("HandEmpty",), ("CanMove",)]
    for block, x in poses.items():
        init += [("Pose", block, x), ("AtPose", block, x)]
    return {"init": init, "goal": ("In", "a", "red")}


problems = {"over": lambda: build({"a": 0.0, "b": 4.0}), "clear": lambda: build({"a": 0.0, "b": -5.0})}
default = "over"
