"""Into a tray: a Panda problem built from pybullet_data's furniture, on panda_kitchen's domain::

    tamp solve examples/tray [--problem three]

(``DOMAIN_PDDL`` and ``STREAM_PDDL`` below name panda_kitchen's files, so the folder is enough)

What differs from the bundled problems:

- the table is ``table/table.urdf`` (a mesh top 62.5 cm up) and the robot stands on it,
- the goal region lies inside ``tray/traybox.urdf`` (at half size: 30 cm square, walls 6 cm
  high): its height is the tray's floor, found by rays, not the top of the tray's bounding box;
  placements and every approach keep clear of the walls,
- a pybullet_data cube (``cube_small.urdf``), a cylinder and, in ``three``, the rubber duck
  (stood up) set down by hand, touching the table.

``two`` (the default) puts the cube and the can into the tray; ``three`` the duck as well.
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
TABLE_TOP = 0.625  # metres: where table/table.urdf's top is, loaded at the origin
TRAY = ((0.31, 0.21), (0.59, 0.49))  # the region: the tray's floor inside its walls


def build(goal_objects: tuple[str, ...]) -> dict:
    """The world, streams and facts with ``goal_objects`` to go into the tray."""
    world = World()
    world.load_urdf("table", "table/table.urdf", Pose.of((0.5, 0.0, 0.0)))
    robot = Panda(world, "panda", Pose.of((0.0, 0.0, TABLE_TOP)))
    world.load_urdf("tray", "tray/traybox.urdf", Pose.of((0.45, 0.35, TABLE_TOP + 0.005)), scale=0.5)
    world.add_region("top", "table", (0.25, -0.5), (0.75, 0.2))
    world.add_region("tray", "tray", *TRAY)
    world.load_urdf("cube", "cube_small.urdf", Pose.of((0.45, -0.2, 0.0)), fixed=False)
    world.add_cylinder("can", 0.03, 0.11, Pose.of((0.6, -0.05, TABLE_TOP + 0.055)), (0.2, 0.8, 0.2, 1.0))
    world.load_urdf("duck", "duck_vhacd.urdf", Pose.of((0.4, 0.0, 0.0), quat_from_euler(roll=math.pi / 2)),
                    fixed=False)
    for name in ("cube", "duck"):  # on the table, touching it
        x, y, _ = world.pose(name).position
        world.set_pose(name, Pose.of((x, y, TABLE_TOP + world.size(name)[2] / 2)))
    robot.set_conf(READY)
    items = ("cube", "can", "duck")
    facts: list[tuple] = [("Conf", READY), ("AtConf", READY), ("HandEmpty",), ("CanMove",)]
    for name in items:
        pose = world.pose(name)
        facts += [("Pose", name, pose), ("AtPose", name, pose), ("Stackable", name, "top"),
                  ("Stackable", name, "tray")]
    streams = PickPlaceStreams(world, robot, seed=random.randrange(2 ** 31), start=READY)

    def in_tray(w: World) -> bool:
        return all(contained(w, name, w.pose(name), "tray") for name in goal_objects)

    return {
        "init": facts, "goal": ("and", *[("On", name, "tray") for name in goal_objects]),
        "objects": {**{n: "item" for n in items}, "top": "region", "tray": "region"},
        "streams": kitchen_streams(streams),
        "check": replay_check(world, robot, READY, in_tray), "scene": lambda: describe_scene(world, robot, READY),
        "statistics": streams.statistics,
        "plan_statistics": lambda plan: plan_quality(kitchen_commands(plan)),
    }


problems = {"two": lambda: build(("cube", "can")), "three": lambda: build(("cube", "can", "duck"))}
default = "two"
