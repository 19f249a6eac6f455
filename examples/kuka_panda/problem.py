"""A Panda on PDDLStream's own kuka domain: ``examples/pybullet/kuka``'s ``domain.pddl`` and
``stream.pddl``, read unchanged (they are GPL-3.0 and not part of tamp: this repository's tests
read them from ``../shared/pddlstream/pybullet_kuka``), with tamp's Panda streams behind them::

    tamp solve ../shared/pddlstream/pybullet_kuka/domain.pddl \\
        ../shared/pddlstream/pybullet_kuka/stream.pddl examples/kuka_panda/problem.py [--problem NAME]

What their domain does differently from ``domains/panda_kitchen``:

- motions are *fluent* streams (``:fluents (AtPose)``): each is planned around the objects
  where the plan's state puts them, so a move has no collision test of its own;
- ``clean`` and ``cook`` actions, which need the object ``On`` a sink or a stove region
  (a derived predicate over ``Supported`` and ``AtPose``);
- a grasp's approach is checked against the other objects by ``test-cfree-approach-pose``;
- nothing forbids putting an object back where it was, and there are no action costs.

Problems: ``cook`` (the default): the cabbage is cleaned in the sink, cooked on the stove, and
the arm ends at its start; ``occupied``: the same, but a pot fills the stove and must be moved
off it first; ``serve``: the cabbage cooked and a box onto the stove as well.
"""
from __future__ import annotations

import random

from tamp.streams import Conf, Move, Panda, Pick, PickPlaceStreams, Place, Pose, World, replay
from tamp.streams.execution import describe_scene, plan_quality
from tamp.streams.placement import contained

# PDDLStream's files, outside this repository (read, never copied): `tamp solve examples/kuka_panda`
DOMAIN_PDDL = "../../../shared/pddlstream/pybullet_kuka/domain.pddl"
STREAM_PDDL = "../../../shared/pddlstream/pybullet_kuka/stream.pddl"
HOME = Conf((0.0, -0.5, 0.0, -2.2, 0.0, 1.7, 0.785))


def build(goal: str) -> dict:
    """The world, the streams and the facts of problem ``goal`` (see the module's text)."""
    world = World()
    world.add_box("counter", (0.8, 1.3, 0.04), Pose.of((0.5, 0.0, -0.02)), (0.75, 0.7, 0.6, 1.0), movable=False)
    robot = Panda(world, "panda", Pose())
    world.add_region("table", "counter", (0.3, -0.2), (0.75, 0.2))
    world.add_region("sink", "counter", (0.3, 0.3), (0.5, 0.5), (0.3, 0.5, 0.9, 1.0))
    world.add_region("stove", "counter", (0.345, -0.455), (0.455, -0.345), (0.9, 0.3, 0.2, 1.0))  # 11 cm square
    world.add_box("cabbage", (0.05, 0.05, 0.08), Pose.of((0.55, 0.0, 0.041)), (0.3, 0.8, 0.3, 1.0))
    items = ["cabbage"]
    if goal == "occupied":  # a pot on the stove leaves 4.5 cm: the cabbage (5 cm) fits once it is moved
        world.add_box("pot", (0.065, 0.065, 0.06), Pose.of((0.40, -0.40, 0.031)), (0.3, 0.3, 0.35, 1.0))
        items.append("pot")
    if goal == "serve":
        world.add_box("box", (0.04, 0.1, 0.1), Pose.of((0.46, 0.12, 0.051)), (0.8, 0.6, 0.3, 1.0))
        items.append("box")
    robot.set_conf(HOME)
    facts: list[tuple] = [("Conf", HOME), ("AtConf", HOME), ("HandEmpty",), ("CanMove",),
                          ("Sink", "sink"), ("Stove", "stove")]
    for name in items:
        pose = world.pose(name)
        facts += [("Graspable", name), ("Pose", name, pose), ("AtPose", name, pose)]
        facts += [("Stackable", name, region) for region in ("table", "sink", "stove")]
        facts += [("Supported", name, pose, region) for region in ("table", "stove")
                  if contained(world, name, pose, region)]
    streams = PickPlaceStreams(world, robot, seed=random.randrange(2 ** 31), start=HOME)
    target = [("Cooked", "cabbage"), ("AtConf", HOME)]
    if goal == "serve":
        target.append(("On", "box", "stove"))

    def commands(plan) -> list:
        out = []
        for step in plan:
            a = step.args
            if step.action == "move_free":  # (?q1 ?q2 ?t)
                out.append(Move(a[2]))
            elif step.action == "move_holding":  # (?q1 ?q2 ?o ?g ?t)
                out.append(Move(a[4]))
            elif step.action == "pick":  # (?o ?p ?g ?q ?t)
                out.append(Pick(a[0], a[2], a[4]))
            elif step.action == "place":
                out.append(Place(a[0], a[1], a[2], a[4]))
        return out  # clean and cook do not move the robot

    def final(w: World) -> bool:  # Cooked is the plan's word; where things end is the world's
        return goal != "serve" or contained(w, "box", w.pose("box"), "stove")

    def check(plan) -> list[str]:
        """Replay ``plan`` in a fresh copy of the world: the problems found (none: it is good).
        Beyond the replay's collisions, limits and timing: the cabbage is in the sink when it is
        cleaned and on the stove when it is cooked (as each place left it), and the arm ends
        where it started."""
        report = replay(world, robot.name, HOME, commands(plan), final)
        problems = list(report.problems) + ([] if report.goal_holds else ["the box is not on the stove"])
        where = None
        for step in plan:
            if step.action == "place" and step.args[0] == "cabbage":
                where = next((r for r in ("sink", "stove", "table")
                              if contained(world, "cabbage", step.args[1], r)), None)
            elif step.action == "pick" and step.args[0] == "cabbage":
                where = None
            elif step.action in ("clean", "cook") and step.args[0] == "cabbage":
                wanted = "sink" if step.action == "clean" else "stove"
                if where != wanted:
                    problems.append(f"{step.action} with the cabbage not in the {wanted}")
        moves = commands([step for step in plan if step.action.startswith("move")])
        if moves and moves[-1].trajectory.end != HOME:
            problems.append("the arm does not end at its start")
        return problems

    return {
        "init": facts, "goal": ("and", *target),
        "streams": {
            "sample-pose": streams.sample_pose, "sample-grasp": streams.sample_grasp,
            "inverse-kinematics": streams.inverse_kinematics, "plan-free-motion": streams.plan_free_motion,
            "plan-holding-motion": streams.plan_holding_motion, "test-cfree-pose-pose": streams.cfree_pose_pose,
            "test-cfree-approach-pose": streams.cfree_approach_pose, "test-cfree-traj-pose": streams.cfree_traj_pose},
        "check": check, "scene": lambda: describe_scene(world, robot, HOME), "statistics": streams.statistics,
        "plan_statistics": lambda plan: plan_quality(commands(plan)),
    }


problems = {name: (lambda name=name: build(name)) for name in ("cook", "occupied", "serve")}
default = "cook"
