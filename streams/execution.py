"""Robot plans as commands, executed step by step in a world, and checked.

A plan's actions become :class:`Move`, :class:`Pick` and :class:`Place`
commands (a domain's problem.py says which action is which).
:func:`execute` runs commands in a world, yielding after every fine step so a
checker or a renderer can look; :func:`replay` runs them in a fresh copy of the
world and reports every collision, every discontinuity and whether the goal
holds at the end.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Iterator, Sequence

import numpy as np

from tamp.streams.collision import MARGIN, Attachment, CollisionChecker, interpolate
from tamp.streams.geometry import Pose
from tamp.streams.grasps import Grasp
from tamp.streams.motion import Trajectory
from tamp.streams.robot import Conf, JointLimits, Panda
from tamp.streams.timing import timing_problems
from tamp.streams.world import World

JOINT_TOLERANCE = 1e-6
CLEARANCE_CAP = 0.05  # metres: clearances are measured up to this
POSE_TOLERANCE = 1e-3  # metres: where a released object must be relative to the pose the plan says


@dataclass(frozen=True)
class Move:
    """Follow ``trajectory`` (holding whatever it says it holds)."""

    trajectory: Trajectory


@dataclass(frozen=True)
class Pick:
    """Descend along ``approach`` (from its start), grasp ``body`` with ``grasp``, rise back."""

    body: str
    grasp: Grasp
    approach: Trajectory


@dataclass(frozen=True)
class Place:
    """Descend along ``approach`` holding ``body``, release it at ``pose``, rise back."""

    body: str
    pose: Pose
    grasp: Grasp
    approach: Trajectory


Command = Move | Pick | Place


@dataclass(frozen=True)
class Step:
    """One moment of execution: which command, the arm's conf and the held body (if any)."""

    index: int
    conf: Conf
    held: Attachment | None


@dataclass(frozen=True)
class ReplayReport:
    """The outcome of :func:`replay`: ``ok`` when no problem was found."""

    problems: tuple[str, ...]
    steps: int
    goal_holds: bool
    clearance: float = 0.0  # metres: the smallest distance to an obstacle (capped at CLEARANCE_CAP)

    @property
    def ok(self) -> bool:
        """No problem found and the goal holds."""
        return not self.problems and self.goal_holds


class ExecutionError(Exception):
    """A command that cannot run from the current state (wrong start conf, hand not empty, ...)."""


def _segment(robot: Panda, index: int, path: Sequence[Conf], held: Attachment | None, step: float) -> Iterator[Step]:
    for q in interpolate(list(path), step):
        robot.set_conf(q)
        if held is not None:
            robot.world.set_pose(held.body, robot.tool_pose() * held.tool_from_object)
        yield Step(index, q, held)


def _same(a: Conf, b: Conf) -> bool:
    return bool(np.max(np.abs(a.array() - b.array())) <= JOINT_TOLERANCE)


def execute(robot: Panda, commands: Sequence[Command], step: float = 0.01) -> Iterator[Step]:
    """Run ``commands`` in ``robot``'s world, yielding every ``step`` rad. Raises :class:`ExecutionError`."""
    held: Attachment | None = None
    yield Step(-1, robot.conf(), None)
    for i, cmd in enumerate(commands):
        if isinstance(cmd, Move):
            t = cmd.trajectory
            if not _same(robot.conf(), t.start):
                raise ExecutionError(f"command {i}: the move starts at {t.start}, the arm is at {robot.conf()}")
            if (held is None) != (t.attachment is None) or (held and t.attachment and held.body != t.attachment.body):
                raise ExecutionError(f"command {i}: the move's held object does not match the hand")
            yield from _segment(robot, i, t.path, held, step)
        elif isinstance(cmd, Pick):
            if held is not None:
                raise ExecutionError(f"command {i}: pick {cmd.body} while holding {held.body}")
            if not _same(robot.conf(), cmd.approach.start):
                raise ExecutionError(f"command {i}: the pick's approach does not start at the arm's conf")
            yield from _segment(robot, i, cmd.approach.path, None, step)
            held = Attachment(cmd.body, cmd.grasp.tool_from_object)
            object_pose = robot.world.pose(cmd.body)
            expected = robot.tool_pose() * held.tool_from_object
            if object_pose.distance(expected)[0] > POSE_TOLERANCE:
                raise ExecutionError(f"command {i}: the gripper is not at {cmd.body}'s grasp")
            yield from _segment(robot, i, cmd.approach.reversed().path, held, step)
        elif isinstance(cmd, Place):
            if held is None or held.body != cmd.body:
                raise ExecutionError(f"command {i}: place {cmd.body} but the hand holds "
                                     f"{held.body if held else 'nothing'}")
            if not _same(robot.conf(), cmd.approach.start):
                raise ExecutionError(f"command {i}: the place's approach does not start at the arm's conf")
            yield from _segment(robot, i, cmd.approach.path, held, step)
            if robot.world.pose(cmd.body).distance(cmd.pose)[0] > POSE_TOLERANCE:
                raise ExecutionError(f"command {i}: {cmd.body} would be released away from its planned pose")
            robot.world.set_pose(cmd.body, cmd.pose)
            held = None
            yield from _segment(robot, i, cmd.approach.reversed().path, None, step)
        else:  # pragma: no cover
            raise ExecutionError(f"command {i}: unknown command {cmd!r}")


def command_trajectory(command: Command) -> Trajectory:
    """The trajectory a command follows (a pick's or place's approach, run down and back up)."""
    return command.trajectory if isinstance(command, Move) else command.approach


def plan_quality(commands: Sequence[Command]) -> dict[str, float]:
    """How long the plan takes to run and how far the arm travels: the timed duration of every
    motion (approaches down and back up) in seconds, and the joint-space path length in radians."""
    duration = length = 0.0
    for command in commands:
        trajectory = command_trajectory(command)
        times = 1 if isinstance(command, Move) else 2
        duration += times * trajectory.timed().duration
        length += times * trajectory.length()
    return {"duration_s": round(duration, 4), "path_length_rad": round(length, 4), "motions": len(commands)}


def replay(world: World, robot_name: str, start: Conf, commands: Sequence[Command],
           goal: Callable[[World], bool] = lambda w: True, step: float = 0.01,
           limits: JointLimits | None = None, margin: float = MARGIN) -> ReplayReport:
    """Execute ``commands`` in a fresh copy of ``world`` and check every step for collisions,
    clearance (``margin`` metres from every obstacle, except what a trajectory starts or ends
    next to, which may come nearer but not touch: see ``CollisionChecker.zone``), joint limits (``limits``, default
    Franka's datasheet limits), and every trajectory's timing (velocities and accelerations within
    the limits, by finite differences).

    The arm and the held object are checked against every other body (fixed
    and movable, at their current poses) and against the arm itself; ``goal``
    is evaluated on the final world. The report's ``clearance`` is the smallest distance found.
    """
    fresh = world.clone()
    try:
        robot = Panda.attach(fresh, robot_name, limits)
        robot.set_conf(start)
        checker = CollisionChecker(robot, margin=margin)
        checker.mount = {fresh.uid(n) for n in fresh.fixed() if n != robot_name}
        problems: list[str] = []
        count = 0
        smallest = CLEARANCE_CAP
        near: dict[int, frozenset[int]] = {}
        others = checker.ids(n for n in fresh.bodies if n != robot_name)
        try:
            for s in execute(robot, commands, step):
                count += 1
                outside = robot.limits.violations(s.conf.values)
                if outside:
                    problems.append(f"command {s.index}: joint limits: {', '.join(outside)}")
                obstacles = others - ({fresh.uid(s.held.body)} if s.held is not None else set())
                if s.index not in near:
                    near[s.index] = frozenset() if s.index < 0 else _handled(checker, commands[s.index], others, s.held)
                if checker.colliding(s.conf, obstacles, s.held, near=others):  # contact only
                    problems.append(f"command {s.index}: collision at {s.conf}")
                gap = checker.clearance(s.conf, obstacles, s.held, near[s.index], CLEARANCE_CAP)
                smallest = min(smallest, gap)
                if 0.0 < gap < margin:
                    problems.append(f"command {s.index}: clearance {gap * 1000:.1f} mm, below the "
                                    f"{margin * 1000:.1f} mm margin, at {s.conf}")
        except ExecutionError as exc:
            problems.append(str(exc))
        for i, command in enumerate(commands):
            for found in timing_problems(command_trajectory(command).timed(), robot.limits):
                problems.append(f"command {i}: timing: {found}")
        return ReplayReport(tuple(problems), count, bool(goal(fresh)), smallest)
    finally:
        fresh.close()


def _handled(checker: CollisionChecker, command: Command, others: frozenset[int],
             held: Attachment | None) -> frozenset[int]:
    """The bodies ``command`` may come nearer than the margin to (never touching): those the
    arm, or what it holds, is next to at either end of its trajectory (``CollisionChecker.zone``).
    A pick or place runs its approach both empty-handed and holding the object."""
    world = checker.world
    if isinstance(command, Move):
        t = command.trajectory
        carried = {world.uid(held.body)} if held is not None else set()
        return checker.zone((t.start, t.end), others - carried, held)
    ends = (command.approach.start, command.approach.end)
    grasped = Attachment(command.body, command.grasp.tool_from_object)
    with world.saved():
        if isinstance(command, Place):  # the zone of the object where it is set down
            world.set_pose(command.body, command.pose)
        return checker.zone(ends, others) | checker.zone(ends, others - {world.uid(command.body)}, grasped)


def describe_scene(world: World, robot: Panda, start: Conf) -> dict:
    """The initial scene as data, for any other tool to rebuild it and replay a plan:
    :meth:`World.describe` with the robot at ``start``, plus the robot's name, base pose, start
    conf and joint limits (what a problem's ``scene`` hook returns, exported as ``--json``'s
    ``scene``)."""
    limits = robot.limits
    with world.saved():
        robot.set_conf(start)
        return {**world.describe(), "robot": {
            "name": robot.name, "base": robot.base.to_json(), "start": start.to_json(),
            "limits": {"lower": limits.lower, "upper": limits.upper, "velocity": limits.velocity,
                       "acceleration": limits.acceleration}}}
