"""Hand-placed objects: a Panda problem written the way a new user writes one, from the public
API alone (nothing from domains/panda_kitchen/problem.py), on panda_kitchen's domain::

    tamp solve examples/hand_placed [--problem two]

(``DOMAIN_PDDL`` and ``STREAM_PDDL`` below name panda_kitchen's files, so the folder is enough)

What differs from the bundled problems:

- every object is set down by hand at exactly half its height above the table (touching it,
  with no gap: the bundled problems stand objects 1 mm up, as placements do),
- the robot starts at the Panda's usual ready pose and its base stands 30 cm from the table's
  near edge, on a table that is 70 cm deep,
- the streams get no hints: no grasp kinds (every object may be grasped from above or from the
  side) and no regions to keep out of,
- a rubber duck (a mesh from pybullet_data, stood up), a cylinder and a box.

``tidy`` (the default) puts all three into the bin on the robot's left; ``two`` only the duck and
the box.
"""
from __future__ import annotations

import math
import random

from tamp.streams import Conf, Panda, PickPlaceStreams, Pose, World
from tamp.streams.execution import describe_scene, plan_quality
from tamp.streams.geometry import quat_from_euler
from tamp.streams.kitchen import kitchen_commands, kitchen_streams, replay_check
from tamp.streams.placement import contained

DOMAIN_PDDL = "../../domains/panda_kitchen/domain.pddl"  # read by tamp without running this file
STREAM_PDDL = "../../domains/panda_kitchen/stream.pddl"
READY = Conf((0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785))
BIN = ((0.30, 0.22), (0.52, 0.44))  # metres: the bin's corners on the table


def build(goal_objects: tuple[str, ...]) -> dict:
    """The world, streams and facts with ``goal_objects`` to go into the bin."""
    world = World()
    world.add_box("table", (0.7, 1.2, 0.04), Pose.of((0.55, 0.0, -0.02)), (0.7, 0.7, 0.7, 1.0), movable=False)
    robot = Panda(world, "panda", Pose())
    world.add_region("top", "table", (0.22, -0.58), (0.88, 0.58))
    world.add_region("bin", "table", *BIN, (0.2, 0.3, 0.9, 1.0))
    world.add_box("box", (0.05, 0.07, 0.12), Pose.of((0.45, -0.25, 0.06)), (0.9, 0.2, 0.2, 1.0))
    world.add_cylinder("can", 0.03, 0.11, Pose.of((0.60, -0.05, 0.055)), (0.2, 0.8, 0.2, 1.0))
    world.load_urdf("duck", "duck_vhacd.urdf", Pose.of((0.55, 0.15, 0.0), quat_from_euler(roll=math.pi / 2)),
                    fixed=False)
    world.set_pose("duck", Pose.of((0.55, 0.15, world.size("duck")[2] / 2)))  # on the table, touching it
    robot.set_conf(READY)
    items = ("box", "can", "duck")
    facts: list[tuple] = [("Conf", READY), ("AtConf", READY), ("HandEmpty",), ("CanMove",)]
    for name in items:
        pose = world.pose(name)
        facts += [("Pose", name, pose), ("AtPose", name, pose), ("Stackable", name, "top"),
                  ("Stackable", name, "bin")]
    streams = PickPlaceStreams(world, robot, seed=random.randrange(2 ** 31), start=READY)
    goal = ("and", *[("On", name, "bin") for name in goal_objects])

    def in_bin(w: World) -> bool:
        return all(contained(w, name, w.pose(name), "bin") for name in goal_objects)

    return {
        "init": facts, "goal": goal, "objects": {**{n: "item" for n in items}, "top": "region", "bin": "region"},
        "streams": kitchen_streams(streams),
        "check": replay_check(world, robot, READY, in_bin), "scene": lambda: describe_scene(world, robot, READY),
        "statistics": streams.statistics,
        "plan_statistics": lambda plan: plan_quality(kitchen_commands(plan)),
    }


problems = {"tidy": lambda: build(("box", "can", "duck")), "two": lambda: build(("box", "duck"))}
default = "tidy"
