"""Two bays: a cupboard 60 cm wide, with a roof and a divider down its middle, on panda_kitchen's
domain::

    tamp solve examples/bays [--problem NAME]

Each bay's floor (26 by 27 cm, 1 cm from the boards) is a region; the objects start on the
counter in front. Written after the slot rule of ``sample_placements`` (a packed placement is not
pressed against either board of a slot), as a layout that was not tuned on: the bays are wide
enough for a 5 cm box that its placements are not packed at all.

- ``box`` (the default): the box goes into the left bay.
- ``both``: the box into the left bay, the can into the right one.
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


def build(goal_pairs: tuple[tuple[str, str], ...]) -> dict:
    """The world, streams and facts with ``goal_pairs`` ((object, region), ...) to reach."""
    world = World()
    world.add_box("counter", (1.0, 1.4, 0.05), Pose.of((0.45, 0.0, -0.025)), (0.75, 0.6, 0.45, 1.0), movable=False)
    wood = (0.55, 0.4, 0.3, 1.0)
    world.add_box("left_board", (0.3, 0.02, 0.34), Pose.of((0.62, 0.3, 0.17)), wood, movable=False)
    world.add_box("right_board", (0.3, 0.02, 0.34), Pose.of((0.62, -0.3, 0.17)), wood, movable=False)
    world.add_box("divider", (0.3, 0.02, 0.34), Pose.of((0.62, 0.0, 0.17)), wood, movable=False)
    world.add_box("back_board", (0.02, 0.62, 0.34), Pose.of((0.78, 0.0, 0.17)), wood, movable=False)
    world.add_box("roof", (0.32, 0.62, 0.02), Pose.of((0.63, 0.0, 0.35)), wood, movable=False)
    robot = Panda(world, "panda", Pose.of((0.0, 0.0, 0.0)))
    world.add_region("counter_front", "counter", (0.2, -0.6), (0.45, 0.6))
    world.add_region("left_bay", "counter", (0.49, 0.02), (0.76, 0.28), (0.9, 0.9, 0.6, 1.0))
    world.add_region("right_bay", "counter", (0.49, -0.28), (0.76, -0.02), (0.6, 0.9, 0.9, 1.0))
    world.add_box("box", (0.05, 0.05, 0.12), Pose.of((0.32, 0.4, 0.06)), (0.9, 0.2, 0.2, 1.0))
    world.add_cylinder("can", 0.03, 0.1, Pose.of((0.32, -0.4, 0.05)), (0.2, 0.8, 0.2, 1.0))
    robot.set_conf(READY)
    facts = [("Conf", READY), ("AtConf", READY), ("HandEmpty",), ("CanMove",)]
    for name in ("box", "can"):
        pose = world.pose(name)
        facts += [("Pose", name, pose), ("AtPose", name, pose)]
        facts += [("Stackable", name, r) for r in ("counter_front", "left_bay", "right_bay")]
    streams = PickPlaceStreams(world, robot, seed=random.randrange(2 ** 31), start=READY)

    def goal_holds(w: World) -> bool:
        return all(contained(w, n, w.pose(n), r) for n, r in goal_pairs)

    return {
        "init": facts, "goal": ("and", *[("On", n, r) for n, r in goal_pairs]),
        "objects": {"box": "item", "can": "item", "counter_front": "region", "left_bay": "region", "right_bay": "region"},
        "streams": kitchen_streams(streams),
        "check": replay_check(world, robot, READY, goal_holds),
        "scene": lambda: describe_scene(world, robot, READY),
        "statistics": streams.statistics,
        "plan_statistics": lambda plan: plan_quality(kitchen_commands(plan)),
    }


problems = {"box": lambda: build((("box", "left_bay"),)),
            "both": lambda: build((("box", "left_bay"), ("can", "right_bay")))}
default = "box"
