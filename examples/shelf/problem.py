"""A cabinet: a Panda puts objects into, and takes them out of, a cupboard with a roof, on
panda_kitchen's domain::

    tamp solve examples/shelf [--problem NAME]

(``DOMAIN_PDDL`` and ``STREAM_PDDL`` below name panda_kitchen's files, so the folder is enough)

The cupboard stands on the counter in front of the robot: two side boards 40 cm apart, a back
board and a roof 32 cm above the counter, open towards the robot. Under the roof no top grasp
fits (the hand would meet it on the way down), so what goes in or comes out is held from the
side, and the arm reaches in under the roof.

- ``one`` (the default): a 12 cm box on the counter goes into the cupboard.
- ``store``: the box and a can go into the cupboard.
- ``fetch``: a bottle stands in the cupboard behind a box; the bottle goes to the counter's
  goal region on the left: the box is in the way of every side grasp of the bottle. The box's
  front face is 6 cm wide, so the hand holds it across that face, from the front. (It was 8 cm,
  as wide as the hand opens: then its only grasps were across its 5 cm depth, from the side
  boards' side, where no arm conf reaches, and ``fetch`` had no plan.)
"""
from __future__ import annotations

import random

from tamp.streams import Conf, Panda, PickPlaceStreams, Pose, World
from tamp.streams.execution import describe_scene, plan_quality
from tamp.streams.kitchen import kitchen_commands, kitchen_streams, replay_check
from tamp.streams.placement import contained

DOMAIN_PDDL = "../../domains/panda_kitchen/domain.pddl"  # read by tamp without running this file
STREAM_PDDL = "../../domains/panda_kitchen/stream.pddl"
READY = Conf((0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785))
WOOD = (0.75, 0.6, 0.45, 1.0)
BOARD = (0.55, 0.4, 0.3, 1.0)
INSIDE = ((0.5, -0.15), (0.68, 0.15))  # the cupboard's floor (the counter) between its boards


def cupboard(world: World) -> None:
    """The counter, and the cupboard on it: side boards, a back board and a roof."""
    world.add_box("counter", (1.0, 1.4, 0.05), Pose.of((0.45, 0.0, -0.025)), WOOD, movable=False)
    world.add_box("left_board", (0.3, 0.02, 0.32), Pose.of((0.6, 0.2, 0.16)), BOARD, movable=False)
    world.add_box("right_board", (0.3, 0.02, 0.32), Pose.of((0.6, -0.2, 0.16)), BOARD, movable=False)
    world.add_box("back_board", (0.02, 0.42, 0.32), Pose.of((0.76, 0.0, 0.16)), BOARD, movable=False)
    world.add_box("roof", (0.32, 0.42, 0.02), Pose.of((0.61, 0.0, 0.33)), BOARD, movable=False)


def build(problem: str) -> dict:
    """The world, streams and facts of ``problem`` ("one", "store" or "fetch")."""
    world = World()
    cupboard(world)
    robot = Panda(world, "panda", Pose.of((0.0, 0.0, 0.0)))
    world.add_region("table", "counter", (0.2, -0.6), (0.45, 0.6))
    world.add_region("inside", "counter", *INSIDE, (0.9, 0.9, 0.6, 1.0))
    if problem in ("one", "store"):
        world.add_box("box", (0.05, 0.05, 0.12), Pose.of((0.35, 0.35, 0.06)), (0.9, 0.2, 0.2, 1.0))
        world.add_cylinder("can", 0.03, 0.1, Pose.of((0.35, -0.35, 0.05)), (0.2, 0.8, 0.2, 1.0))
        items = ("box", "can")
        goal = (("box", "inside"),) if problem == "one" else (("box", "inside"), ("can", "inside"))
        regions = {"box": ("table", "inside"), "can": ("table", "inside")}
    else:
        world.add_region("left", "counter", (0.25, 0.3), (0.45, 0.5), (0.2, 0.3, 0.9, 1.0))
        world.add_cylinder("bottle", 0.03, 0.16, Pose.of((0.64, 0.0, 0.08)), (0.2, 0.8, 0.2, 1.0))
        world.add_box("box", (0.05, 0.06, 0.1), Pose.of((0.55, 0.0, 0.05)), (0.9, 0.2, 0.2, 1.0))
        items, goal = ("bottle", "box"), (("bottle", "left"),)
        regions = {"bottle": ("table", "inside", "left"), "box": ("table", "inside")}
    robot.set_conf(READY)
    facts: list[tuple] = [("Conf", READY), ("AtConf", READY), ("HandEmpty",), ("CanMove",)]
    for name in items:
        pose = world.pose(name)
        facts += [("Pose", name, pose), ("AtPose", name, pose)]
        facts += [("Stackable", name, region) for region in regions[name]]
    streams = PickPlaceStreams(world, robot, seed=random.randrange(2 ** 31), start=READY)

    def goal_holds(w: World) -> bool:
        return all(contained(w, name, w.pose(name), region) for name, region in goal)

    return {
        "init": facts, "goal": ("and", *[("On", name, region) for name, region in goal]),
        "objects": {**{n: "item" for n in items}, **{r: "region" for rs in regions.values() for r in rs}},
        "streams": kitchen_streams(streams),
        "check": replay_check(world, robot, READY, goal_holds),
        "scene": lambda: describe_scene(world, robot, READY),
        "statistics": streams.statistics,
        "plan_statistics": lambda plan: plan_quality(kitchen_commands(plan)),
    }


problems = {name: (lambda name=name: build(name)) for name in ("one", "store", "fetch")}
default = "one"
