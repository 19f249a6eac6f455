"""A deep bin: walls 12 cm high around a 22 by 22 cm floor, on panda_kitchen's domain (written
from the public API alone, as a layout not tuned on)::

    tamp solve examples/deep_bin [--problem NAME]

The Panda's hand is 20 cm across its fingers' opening axis, so inside the bin a 10 cm box can be
grasped from above only near the middle: a few centimetres off it, the hand on its way down
meets a wall with every grasp. With ``PickPlaceStreams(..., reachable_placements=True)``,
``sample_pose`` passes over such placements (neither a place nor a pick can use them): seeds
0-4 at 60 s, 16 of 20 runs solved against 4 of 20 without (``two``: 4 of 5 against 0).

Problems: ``box``: the box into the bin; ``two`` (the default): the box and the can; ``three``:
the box, the can and pybullet_data's small cube; ``deeper``: the box and the can, walls 16 cm.
"""
from __future__ import annotations

import random

from tamp.streams import Conf, Panda, Pose, World
from tamp.streams.kitchen import kitchen_problem

DOMAIN_PDDL = "../../domains/panda_kitchen/domain.pddl"  # read by tamp without running this file
STREAM_PDDL = "../../domains/panda_kitchen/stream.pddl"
READY = Conf((0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785))


def build(goal_objects: tuple[str, ...], wall: float = 0.12, x: float = 0.5, y: float = 0.25) -> dict:
    """The world, streams and facts with ``goal_objects`` to go into the bin (walls ``wall``
    high, its floor centred at ``x``, ``y``)."""
    world = World()
    world.add_box("table", (0.8, 1.2, 0.04), Pose.of((0.5, 0.0, -0.02)), movable=False)
    t, inner = 0.015, 0.22
    for name, size, dx, dy in (("wall_n", (inner + 2 * t, t, wall), 0, inner / 2 + t / 2),
                               ("wall_s", (inner + 2 * t, t, wall), 0, -inner / 2 - t / 2),
                               ("wall_e", (t, inner, wall), inner / 2 + t / 2, 0),
                               ("wall_w", (t, inner, wall), -inner / 2 - t / 2, 0)):
        world.add_box(name, size, Pose.of((x + dx, y + dy, wall / 2)), movable=False)
    robot = Panda(world, "panda", Pose())
    world.add_region("top", "table", (0.25, -0.55), (0.85, 0.05))
    world.add_region("bin", "table", (x - inner / 2 + 0.005, y - inner / 2 + 0.005),
                     (x + inner / 2 - 0.005, y + inner / 2 - 0.005))
    world.add_box("box", (0.05, 0.05, 0.10), Pose.of((0.45, -0.25, 0.051)))
    world.add_cylinder("can", 0.03, 0.10, Pose.of((0.6, -0.1, 0.051)))
    world.load_urdf("cube", "cube_small.urdf", Pose.of((0.4, -0.05, 0.1)), fixed=False)
    world.set_pose("cube", Pose.of((0.4, -0.05, world.size("cube")[2] / 2 + 0.001)))
    return kitchen_problem(world, robot, READY, ("box", "can", "cube"), ("top", "bin"),
                           [(name, "bin") for name in goal_objects], random.randrange(2 ** 31),
                           reachable_placements=True)


problems = {"box": lambda: build(("box",)), "two": lambda: build(("box", "can")),
            "three": lambda: build(("box", "can", "cube")), "deeper": lambda: build(("box", "can"), wall=0.16)}
default = "two"
