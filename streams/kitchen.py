"""The glue between :class:`~tamp.streams.primitives.PickPlaceStreams` and a domain written in
panda_kitchen's style: the stream names of its ``stream.pddl``, the robot commands of its
actions' steps, and a replay check. A problem.py on that domain (the bundled one, or one of
``examples/``) needs only its world and facts besides::

    streams = PickPlaceStreams(world, robot, seed=..., start=START)
    return {"init": facts, "goal": goal, "streams": kitchen_streams(streams),
            "check": replay_check(world, robot, START, goal_holds), ...}
"""
from __future__ import annotations

from typing import Any, Callable, Iterable, Sequence

from tamp.streams.execution import Command, Move, Pick, Place, replay
from tamp.streams.primitives import PickPlaceStreams
from tamp.streams.robot import Conf, Panda
from tamp.streams.world import World


def kitchen_streams(streams: PickPlaceStreams) -> dict[str, Callable[..., Any]]:
    """The callables of panda_kitchen's ``stream.pddl``, by its names."""
    return {
        "sample-pose": streams.sample_pose,
        "sample-grasp": streams.sample_grasp,
        "inverse-kinematics": streams.inverse_kinematics,
        "plan-free-motion": streams.plan_free_motion,
        "plan-holding-motion": streams.plan_holding_motion,
        "test-supported": streams.supported,
        "test-cfree-pose-pose": streams.cfree_pose_pose,
        "test-cfree-traj-pose": streams.cfree_traj_pose,
        "Distance": streams.distance,
        "Detour": streams.detour,
    }


def kitchen_command(step: Any) -> Command:
    """The robot command of one plan step of panda_kitchen's actions: ``move_free`` and
    ``move_holding`` (their trajectory, the second argument), ``pick`` (body, grasp, approach) and
    ``place`` (body, pose, grasp, approach)."""
    a = step.args
    if step.action in ("move_free", "move_holding"):
        return Move(a[1])
    if step.action == "pick":
        return Pick(a[0], a[2], a[4])
    if step.action == "place":
        return Place(a[0], a[1], a[2], a[4])
    raise ValueError(f"not an action of panda_kitchen's domain: {step.action}")


def kitchen_commands(plan: Iterable[Any]) -> list[Command]:
    """The robot commands of a plan's steps (:func:`kitchen_command`)."""
    return [kitchen_command(step) for step in plan]


def replay_check(world: World, robot: Panda, start: Conf, goal_holds: Callable[[World], bool],
                 commands: Callable[[Sequence[Any]], list[Command]] = kitchen_commands
                 ) -> Callable[[Sequence[Any]], list[str]]:
    """A problem.py ``check`` hook: replay a plan's commands from ``start`` in a fresh copy of
    ``world`` (collisions, clearance, joint limits, timing) and list the problems found, with
    ``goal_holds`` (the replayed world) false as one of them; empty when the plan is good."""

    def check(plan: Sequence[Any]) -> list[str]:
        report = replay(world, robot.name, start, commands(plan), goal_holds)
        return list(report.problems) + ([] if report.goal_holds else ["the goal does not hold after the plan"])

    return check


def kitchen_problem(world: World, robot: Panda, start: Conf, items: Sequence[str], regions: Sequence[str],
                    goal_pairs: Sequence[tuple[str, str]], seed: int, **options: Any) -> dict[str, Any]:
    """A problem.py's problem on panda_kitchen's domain from a built world: the robot at
    ``start``, every item at its current pose and stackable in every one of ``regions``, the goal
    ``(On item region)`` of each of ``goal_pairs``; the streams (``options`` go to
    :class:`PickPlaceStreams`), the replay check, the scene and the statistics hooks."""
    from tamp.streams.execution import describe_scene, plan_quality
    from tamp.streams.placement import contained

    robot.set_conf(start)
    facts: list[tuple] = [("Conf", start), ("AtConf", start), ("HandEmpty",), ("CanMove",)]
    for name in items:
        pose = world.pose(name)
        facts += [("Pose", name, pose), ("AtPose", name, pose)] + [("Stackable", name, r) for r in regions]
    streams = PickPlaceStreams(world, robot, seed=seed, start=start, **options)

    def goal_holds(w: World) -> bool:
        return all(contained(w, n, w.pose(n), r) for n, r in goal_pairs)

    return {"init": facts, "goal": ("and", *[("On", n, r) for n, r in goal_pairs]),
            "objects": {**{n: "item" for n in items}, **{r: "region" for r in regions}},
            "streams": kitchen_streams(streams), "check": replay_check(world, robot, start, goal_holds),
            "scene": lambda: describe_scene(world, robot, start), "statistics": streams.statistics,
            "plan_statistics": lambda plan: plan_quality(kitchen_commands(plan))}
