"""PDDLStream's pybullet ``namo`` domain (navigation among movable obstacles) on a 2D field,
built for tamp. Its domain and stream files are not in ``../shared/pddlstream``: they come from
a PDDLStream checkout (``examples/pybullet/namo/{domain,stream}.pddl``, GPL-3.0, read from
there, never copied here)::

    tamp solve PDDLSTREAM/examples/pybullet/namo/domain.pddl \\
               PDDLSTREAM/examples/pybullet/namo/stream.pddl tests/corpus/namo/problem.py

A disc robot starts left of a wall whose one door a block stands in, and must reach a
configuration right of it; ``pick`` takes the block out of the world (namo has no place). The
roadmap is the start, the goal and ``NAMO_N`` (environment, default 14) uniformly drawn
configurations of a fixed generator; ``compute-motion`` is a straight segment clear of the wall,
at most ``REACH`` long, so that most pairs fail, as PDDLStream's short-edge motions do. namo's
``run.py`` marks it eager (``StreamInfo(eager=True)``); here it is left lazy, as a user who has
not met that option writes it (``NAMO_EAGER=1`` marks it :func:`tamp.eager`). ``test-reachable``
is always false, as in ``run.py``, so ``move-teleport`` never applies.
"""
from __future__ import annotations

import math
import os
import random

import tamp

FIELD = (0.0, 0.0, 10.0, 4.0)
WALL = (4.6, 5.4)  # x extent; the door is y in DOOR
DOOR = (1.5, 2.5)
ROBOT = 0.2
BLOCK = 0.3
HOLD = ROBOT + BLOCK + 0.05  # the robot's centre from the block's when it picks it
REACH = 3.0  # longest motion
RESOLUTION = 0.05
START, GOAL, BLOCK_AT = (1.0, 2.0), (9.0, 2.0), (5.0, 2.0)


def free(q: tuple[float, float]) -> bool:
    """Whether the robot at ``q`` is inside the field and clear of the wall."""
    x, y = q
    if not (FIELD[0] + ROBOT <= x <= FIELD[2] - ROBOT and FIELD[1] + ROBOT <= y <= FIELD[3] - ROBOT):
        return False
    for y0, y1 in ((FIELD[1], DOOR[0]), (DOOR[1], FIELD[3])):
        dx = max(WALL[0] - x, 0.0, x - WALL[1])
        dy = max(y0 - y, 0.0, y - y1)
        if math.hypot(dx, dy) < ROBOT:
            return False
    return True


def points(q1, q2):
    n = max(1, math.ceil(math.dist(q1, q2) / RESOLUTION))
    return [(q1[0] + (q2[0] - q1[0]) * k / n, q1[1] + (q2[1] - q1[1]) * k / n) for k in range(n + 1)]


def build() -> dict:
    rng = random.Random(int(os.environ.get("NAMO_ROADMAP_SEED", "0")))
    roadmap = [START, GOAL]
    while len(roadmap) < 2 + int(os.environ.get("NAMO_N", "14")):
        q = (round(rng.uniform(FIELD[0], FIELD[2]), 3), round(rng.uniform(FIELD[1], FIELD[3]), 3))
        if free(q):
            roadmap.append(q)

    def sample_grasp(r, b):
        for k in range(8):  # the side the robot stands on
            yield (round(2 * math.pi * k / 8, 4),)

    def compute_ik(r, b, p, g):
        q = (round(p[0] + HOLD * math.cos(g), 3), round(p[1] + HOLD * math.sin(g), 3))
        if free(q):
            yield (q,)

    def compute_motion(r, q1, q2):
        if q1 != q2 and math.dist(q1, q2) <= REACH and all(free(x) for x in points(q1, q2)):
            yield ((q1, q2),)

    def cfree_conf_pose(r, q, b, p):
        return math.dist(q, p) >= ROBOT + BLOCK

    def cfree_traj_pose(r, t, b, p):
        return all(math.dist(x, p) >= ROBOT + BLOCK for x in points(*t))

    motion = tamp.eager(compute_motion) if os.environ.get("NAMO_EAGER") == "1" else compute_motion
    init = [("Robot", "robot"), ("AtConf", "robot", START), ("Free", "robot"),
            ("Body", "b1"), ("Pose", "b1", BLOCK_AT), ("AtPose", "b1", BLOCK_AT)]
    init += [("Conf", "robot", q) for q in roadmap]
    streams = {"sample-grasp": sample_grasp, "compute-ik": compute_ik, "compute-motion": motion,
               "test-cfree-conf-pose": cfree_conf_pose, "test-cfree-traj-pose": cfree_traj_pose,
               "test-reachable": lambda r, q: False,
               "Cost": lambda r, q1, q2: round(math.dist(q1, q2), 4)}
    return {"init": init, "goal": ("AtConf", "robot", GOAL), "streams": streams}


problems = {"namo": build}
default = "namo"
