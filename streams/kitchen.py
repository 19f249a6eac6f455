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
