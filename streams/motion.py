"""Joint-space motion planning with OMPL.

RRTConnect by default; RRT, RRT*, BIT* and LBKPIECE by name. The collision
checker is the validity function. Each query first tries the straight line
(checked at the fine step), then runs the planner within its budget of validity
checks (counted work, not seconds: the same seed gives the same path on a loaded
machine; a wall-clock limit is only a safety net), simplifies the path, and
rechecks it at the fine step: a path that fails the recheck is not returned.
A failed query returns None.

A query the planner has not solved within ``fallback_after`` checks goes on with
the ``fallback`` planner (LBKPIECE by default) for the rest of its budget. On 30
queries into the cupboard of ``examples/shelf`` (``python examples/bench_motion.py
--scene cupboard``), RRTConnect alone solved 23, RRTConnect for 2,000 checks and
then LBKPIECE 28, LBKPIECE alone 29; on 30 queries on the open kitchen counter,
LBKPIECE alone made 1.6 times RRTConnect's validity checks, and the default
made exactly RRTConnect's: there almost every query is solved within 2,000
checks, so its path is RRTConnect's, as before.
"""
from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from tamp.errors import TampError
from tamp.streams.collision import NO_BODIES, Attachment, CollisionChecker, interpolate
from tamp.streams.robot import Conf, JointLimits, datasheet_limits
from tamp.streams.timing import TimedPath, time_path

log = logging.getLogger(__name__)
PLANNERS = {"rrtconnect": og.RRTConnect, "rrt": og.RRT, "rrtstar": og.RRTstar, "bitstar": og.BITstar,
            "lbkpiece": og.LBKPIECE1}
# OMPL's PRM grows its roadmap in a thread of its own; with a Python validity checker it deadlocked
# once in a test run (both threads waiting, no timeout can fire), so it is not offered
REFUSED = {"prm": "OMPL's PRM grows its roadmap in a second thread, which can deadlock with a Python "
                  "validity checker"}
MAX_REPAIRS = 4  # segments of one path planned again after failing the fine recheck
FALLBACK = "lbkpiece"  # the planner a query goes on with when the first has not solved it
FALLBACK_AFTER = 2000  # validity checks of a query before it goes on with the fallback
ANYTIME = {"rrtstar", "prm", "bitstar"}
ou.setLogLevel(ou.LOG_WARN)


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A joint-space path (waypoints, linear in between), possibly holding an object, with the
    arm's ``limits`` (default: the Panda's datasheet limits) that time it (:meth:`timed`)."""

    path: tuple[Conf, ...]
    attachment: Attachment | None = None
    limits: JointLimits | None = None

    @property
    def start(self) -> Conf:
        """The first waypoint."""
        return self.path[0]

    @property
    def end(self) -> Conf:
        """The last waypoint."""
        return self.path[-1]

    def length(self) -> float:
        """Sum of joint-space Euclidean segment lengths (radians)."""
        qs = np.array([q.values for q in self.path])
        return float(np.linalg.norm(np.diff(qs, axis=0), axis=1).sum()) if len(qs) > 1 else 0.0

    def reversed(self) -> "Trajectory":
        """The same path backwards."""
        return Trajectory(tuple(reversed(self.path)), self.attachment, self.limits)

    def arm_limits(self) -> JointLimits:
        """The limits this trajectory is timed within."""
        return self.limits or datasheet_limits()

    @cached_property
    def _timing(self) -> TimedPath:
        return time_path(self.path, self.arm_limits())

    def timed(self) -> TimedPath:
        """The path sampled every few hundredths of a radian, each waypoint with its
        ``time_from_start`` (time-optimal within the velocity and acceleration limits, at rest at
        both ends; computed once)."""
        return self._timing

    def to_json(self) -> dict:
        """The waypoints and the held body's name; the timed waypoints (``positions``, each with its
        ``time_from_start`` in seconds) and the ``duration``."""
        timed = self.timed()
        return {"path": [list(q.values) for q in self.path],
                "holding": None if self.attachment is None else self.attachment.body,
                "positions": [list(q.values) for q in timed.waypoints],
                "time_from_start": list(timed.times), "duration": timed.duration}

    def __str__(self) -> str:
        held = f" holding {self.attachment.body}" if self.attachment else ""
        return f"traj({len(self.path)} waypoints{held})"


@dataclass
class MotionStats:
    """Per-planner counters: queries, solved, direct (straight line), the OMPL runs that went on
    with the fallback planner, and total seconds."""

    calls: int = 0
    solved: int = 0
    direct: int = 0
    fallbacks: int = 0
    seconds: list[float] = field(default_factory=list)


def seed_ompl(seed: int) -> None:
    """Seed OMPL's process-wide generator of seeds (each planner, sampler and simplifier OMPL
    makes draws its own seed from it). OMPL logs an error when it is seeded after its first use,
    but takes the seed: the RNGs made afterwards follow it. Silenced here, since a planner reseeds
    it before each run (see :meth:`MotionPlanner._solve`)."""
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LOG_NONE)
    try:
        ou.RNG.setSeed(seed)
    finally:
        ou.setLogLevel(level)


def state_conf(state) -> Conf:
    """An OMPL state of the 7-joint space as a :class:`Conf`."""
    return Conf(tuple(state[i] for i in range(7)))


class SegmentValidator(ob.MotionValidator):
    """OMPL's motion check done by a Python function of the two states."""

    def __init__(self, info: ob.SpaceInformation, check) -> None:
        super().__init__(info)
        self._check = check

    def checkMotion(self, a, b) -> bool:  # noqa: N802 - OMPL's name
        return bool(self._check(a, b))


class MotionPlanner:
    """Plans collision-free paths for ``checker``'s robot."""

    def __init__(self, checker: CollisionChecker, *, planner: str = "rrtconnect", time_limit: float = 1.0,
                 resolution: float = 0.005, step: float = 0.01, seed: int = 1, max_checks: int = 20000,
                 safety_factor: float = 10.0, fallback: str | None = FALLBACK,
                 fallback_after: int = FALLBACK_AFTER) -> None:
        """``max_checks``: validity checks a query may make (its budget: counted work, so the same
        seed gives the same paths on a loaded machine); ``time_limit`` x ``safety_factor``
        seconds is only a safety net against a pathological query. A query ``planner`` has not
        solved within ``fallback_after`` checks goes on with ``fallback`` (None: ``planner`` to
        the end of the budget; also when both are the same planner)."""
        for name in (planner, fallback):
            if name in REFUSED:
                raise TampError(f"motion planner '{name}' is not offered: {REFUSED[name]}",
                                expected=" | ".join(PLANNERS))
            if name is not None and name not in PLANNERS:
                raise TampError(f"unknown motion planner '{name}'", expected=" | ".join(PLANNERS))
        if fallback_after < 0:
            raise TampError(f"fallback_after must be a number of checks, 0 or more, not {fallback_after}")
        self.checker = checker
        self.planner = planner
        self.fallback = None if fallback == planner else fallback
        self.fallback_after = fallback_after
        self.time_limit = time_limit
        self.max_checks = max_checks
        self.safety = time_limit * safety_factor
        self.resolution = resolution
        self.step = step
        self.stats = MotionStats()
        self.seed = seed
        self.queries = 0  # OMPL is reseeded from (seed, query number) before each query
        robot = checker.robot
        self.space = ob.RealVectorStateSpace(7)
        bounds = ob.RealVectorBounds(7)
        for i in range(7):
            bounds.setLow(i, float(robot.lower[i]))
            bounds.setHigh(i, float(robot.upper[i]))
        self.space.setBounds(bounds)

    def plan(self, start: Conf, goal: Conf, obstacles: frozenset[int],
             attachment: Attachment | None = None, near: frozenset[int] = NO_BODIES) -> Trajectory | None:
        """A path from ``start`` to ``goal`` avoiding ``obstacles`` (holding ``attachment``) and
        keeping the checker's margin from them, except from those in ``near`` (only not touched),
        or None."""
        began = time.perf_counter()
        self.stats.calls += 1
        try:
            path = self._plan(start, goal, obstacles, attachment, near)
        finally:
            self.stats.seconds.append(time.perf_counter() - began)
        if path is not None:
            self.stats.solved += 1
            return Trajectory(tuple(path), attachment, self.checker.robot.limits)
        return None

    def _plan(self, start: Conf, goal: Conf, obstacles, attachment, near) -> list[Conf] | None:
        checker = self.checker
        for end, conf in (("start", start), ("goal", goal)):
            if checker.colliding(conf, obstacles, attachment, near=near):
                log.debug("motion: the %s conf is in collision or within the margin", end)
                return None
        if not checker.path_colliding([start, goal], obstacles, attachment, self.step, near):
            self.stats.direct += 1
            return [start, goal]

        checks = [0]

        def free(conf: Conf) -> bool:
            checks[0] += 1
            return not checker.colliding(conf, obstacles, attachment, near=near)

        def valid(state) -> bool:
            return free(state_conf(state))

        def segment(a, b) -> bool:  # the recheck's own samples, so a repaired segment passes the recheck
            return all(free(q) for q in interpolate([state_conf(a), state_conf(b)], self.step)[1:])

        deadline = time.perf_counter() + self.safety

        def spent() -> int:
            return checks[0]

        def stop() -> bool:  # the budget is work done; the clock only guards against a runaway query
            return checks[0] >= self.max_checks or time.perf_counter() >= deadline

        # a coarse validity resolution first (fast); a segment that fails the fine recheck (often
        # the last centimetres to a grasp, where the hand passes a millimetre from the object) is
        # planned again on its own, its motions checked at the recheck's own samples (OMPL's
        # evenly spaced ones can step over a contact a few millirad wide, and return the same
        # failing segment again), keeping the rest of the path
        path = self._query(start, goal, valid, self.resolution, stop, spent)
        for repairs in range(MAX_REPAIRS + 1):
            if path is None:
                log.debug("motion: no path within %d validity checks", checks[0])
                return None
            bad = next((i for i in range(len(path) - 1)
                        if checker.path_colliding(path[i:i + 2], obstacles, attachment, self.step, near)), None)
            if bad is None:
                return path
            if repairs == MAX_REPAIRS:
                return None
            log.debug("motion: segment %d of %d failed the fine recheck; planning it again", bad, len(path) - 1)
            part = None if stop() else self._query(path[bad], path[bad + 1], valid, self.resolution, stop,
                                                   spent, segment)
            path = None if part is None else path[:bad] + part + path[bad + 2:]
        return None  # pragma: no cover - the loop returns

    def _query(self, start: Conf, goal: Conf, valid, resolution: float, stop, spent, segment=None) -> list[Conf] | None:
        """One query: a simplified path from ``start`` to ``goal``, or None. ``spent()`` counts
        the checks made so far; :attr:`planner` runs until :attr:`fallback_after` more, then
        :attr:`fallback` (if any) for the rest of the budget (``stop``)."""
        if self.fallback is None:
            return self._solve(self.planner, start, goal, valid, resolution, stop, segment)
        switch = spent() + self.fallback_after
        path = self._solve(self.planner, start, goal, valid, resolution,
                           lambda: stop() or spent() >= switch, segment)
        if path is not None or stop():
            return path
        log.debug("motion: %s found no path within %d checks; going on with %s",
                  self.planner, self.fallback_after, self.fallback)
        self.stats.fallbacks += 1
        return self._solve(self.fallback, start, goal, valid, resolution, stop, segment)

    def _solve(self, planner: str, start: Conf, goal: Conf, valid, resolution: float, stop,
               segment=None) -> list[Conf] | None:
        """One OMPL run of ``planner``: a simplified path, or None. Motions are checked at OMPL's
        ``resolution``, or by ``segment(state, state)`` if given.

        OMPL's generator is reseeded from this planner's seed and run number first, so a run's
        path depends on neither the solves before it in the process nor other planners."""
        self.queries += 1
        seed_ompl((self.seed * 1_000_003 + self.queries) % 2_147_483_646 + 1)
        setup = og.SimpleSetup(self.space)
        setup.setStateValidityChecker(valid)
        info = setup.getSpaceInformation()
        info.setStateValidityCheckingResolution(resolution)
        if segment is not None:
            info.setMotionValidator(SegmentValidator(info, segment))
        s, g = self.space.allocState(), self.space.allocState()
        for i in range(7):
            s[i] = start.values[i]
            g[i] = goal.values[i]
        setup.setStartAndGoalStates(s, g)
        if planner in ANYTIME:  # stop at the first path instead of optimizing to the time limit
            objective = ob.PathLengthOptimizationObjective(setup.getSpaceInformation())
            objective.setCostThreshold(ob.Cost(float("inf")))
            setup.setOptimizationObjective(objective)
        setup.setPlanner(PLANNERS[planner](info))
        if not setup.solve(ob.PlannerTerminationCondition(stop)) or not setup.haveExactSolutionPath():
            return None
        # OMPL warns when a lazy planner's path touches an invalid state at its resolution; the
        # fine recheck after the query is the judge of every path, and repairs such a segment
        level = ou.getLogLevel()
        ou.setLogLevel(ou.LOG_ERROR)
        try:
            setup.simplifySolution()
        finally:
            ou.setLogLevel(level)
        path = [state_conf(st) for st in setup.getSolutionPath().getStates()]
        path[0], path[-1] = start, goal
        return path
