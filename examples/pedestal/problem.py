"""A Panda on a pedestal, turned to face +y, with a side table at another height, on
panda_kitchen's domain (written from the public API alone, to check the JSON replay)::

    tamp solve examples/pedestal [--problem NAME]

What differs from the other layouts:

- the robot's base stands on a fixed 40 cm pedestal (its mount), turned a quarter to face +y;
- the objects stand on a table 5 cm below the base, in front of the robot (+y);
- the goal region is on a side table to the robot's right, 5 cm above the base (``low``: 15 cm
  below it, lower than the first table);
- a mesh (pybullet_data's mug, scaled to 0.6), a cylinder and a box.

Problems: ``two`` (the default): the box and the can onto the side table; ``three``: the mug too;
``low``: the box and the mug onto a low side table; ``back``: the robot turned to face -y, with
the tables behind it, the can onto the side table.
"""
from __future__ import annotations

import math
import random

from tamp.streams import Conf, Panda, Pose, World
from tamp.streams.kitchen import kitchen_problem

DOMAIN_PDDL = "../../domains/panda_kitchen/domain.pddl"  # read by tamp without running this file
STREAM_PDDL = "../../domains/panda_kitchen/stream.pddl"
READY = Conf((0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785))


def build(goal_objects: tuple[str, ...], side_z: float = 0.45, yaw: float = math.pi / 2) -> dict:
    """The world, streams and facts with ``goal_objects`` to go onto the side table (its top at
    ``side_z``), the robot turned by ``yaw``."""
    world = World()
    world.add_box("pedestal", (0.3, 0.3, 0.4), Pose.of((0.0, 0.0, 0.2)), movable=False)
    world.add_box("table", (0.9, 0.5, 0.05), Pose.of((0.0, 0.6, 0.325)), movable=False)
    world.add_box("side", (0.4, 0.4, 0.05), Pose.of((0.6, 0.1, side_z - 0.025)), movable=False)
    robot = Panda(world, "panda", Pose.from_xyz_yaw(0.0, 0.0, 0.4, yaw))
    world.add_region("top", "table", (-0.4, 0.38), (0.4, 0.82))
    world.add_region("goal", "side", (0.45, -0.05), (0.75, 0.25))
    world.add_box("box", (0.05, 0.06, 0.14), Pose.of((-0.15, 0.55, 0.35 + 0.071)))
    world.add_cylinder("can", 0.03, 0.12, Pose.of((0.1, 0.65, 0.35 + 0.061)))
    world.add_mesh("mug", "objects/mug.obj", Pose.of((0.2, 0.5, 0.4)), collision="objects/mug_col.obj", scale=0.6)
    world.set_pose("mug", Pose.of((0.2, 0.5, 0.35 + world.size("mug")[2] / 2 + 0.001)))
    return kitchen_problem(world, robot, READY, ("box", "can", "mug"), ("top", "goal"),
                           [(name, "goal") for name in goal_objects], random.randrange(2 ** 31))


problems = {"two": lambda: build(("box", "can")), "three": lambda: build(("box", "can", "mug")),
            "low": lambda: build(("box", "mug"), side_z=0.25), "back": lambda: build(("can",), yaw=-math.pi / 2)}
default = "two"
