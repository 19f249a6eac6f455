"""The pick-and-place streams of a Panda at a table, ready to map in a problem.py.

:class:`PickPlaceStreams` bundles one world's IK solver, collision checker and
motion planner and exposes the usual TAMP streams as methods: placements,
grasps, IK with an approach, free and holding motions, and the collision
tests the domain uses under ``not``. Samplers treat only the fixed scene as
obstacles; movable objects are the planner's business, through the tests. The
motion streams also take the state's object poses when the stream is declared
with ``:fluents (AtPose)``, and plan around the objects where they stand.
Each instance keeps its own random generator: same seed, same samples.
"""
from __future__ import annotations

import itertools
import logging
import time
from collections import deque
from dataclasses import dataclass, field
from typing import Callable, Iterable, Iterator, Sequence

import numpy as np
import pybullet as p

from tamp.errors import TampError
from tamp.problem import costly
from tamp.streams.collision import MARGIN, Attachment, CollisionChecker, interpolate
from tamp.streams.geometry import Pose
from tamp.streams.grasps import Grasp, cylinder_side_grasps, side_grasps, top_grasps
from tamp.streams.hand import SWEEP_STEP, HandProbe
from tamp.streams.kinematics import PandaIK
from tamp.streams.motion import FALLBACK, MotionPlanner, Trajectory
from tamp.streams.placement import contained, sample_placements
from tamp.streams.probed_grasps import probed_grasps
from tamp.streams.robot import MAX_OPENING, Conf, Panda
from tamp.streams.world import World

START_OVERLAP = 0.001  # metres an object may start into another body (a mesh's contact is not exact)
log = logging.getLogger("tamp.streams")
STACKED = 0.002  # metres: an object whose bottom is this near another's top, over it, stands on it

PLACEMENT_TRIES = 10  # placements drawn in one sample_pose call before it gives none (each hand-blocked)
RECENT = 3  # of each other body's placements in a region, the latest this many are kept clear of
UNREACHABLE = object()  # _ik's answer when no IK restart reaches the approach pose
MAX_APPROACH_JUMP = 1.0  # rad: an approach whose IK branch flips is not a straight lift


@dataclass
class IKStats:
    """IK stream calls, successes and seconds per call."""

    calls: int = 0
    solved: int = 0
    seconds: list[float] = field(default_factory=list)


class PickPlaceStreams:
    """Streams over ``world`` for ``robot``. ``grasp_kinds`` maps a body to "top", "side" or "both"."""

    def __init__(self, world: World, robot: Panda, *, seed: int = 0, grasp_kinds: dict[str, str] | None = None,
                 motion_planner: str = "rrtconnect", motion_time: float = 1.0, ik_restarts: int = 20,
                 ik_attempts: int = 3, step: float = 0.01, start: Conf | None = None,
                 margin: float = MARGIN, keep_out: dict[str, Sequence[str]] | None = None,
                 motion_fallback: str | None = FALLBACK, reachable_placements: bool = False) -> None:
        """``motion_planner`` plans each motion; one it has not solved within
        :data:`~tamp.streams.motion.FALLBACK_AFTER` checks goes on with ``motion_fallback``
        (None: no fallback; see :class:`~tamp.streams.motion.MotionPlanner`). ``margin``: the
        clearance (metres) every motion keeps from obstacles (see
        :class:`~tamp.streams.collision.CollisionChecker`). ``keep_out`` maps a body to regions
        its placements in any other region stay out of (an object set aside on the counter
        does not go into another object's goal region). ``reachable_placements``: ``sample_pose``
        passes over placements where no grasp's hand clears the fixed scene on its way down
        (inside a deep bin, all but its middle; off by default: on the cupboard layouts it lost
        runs, see the README's *Measured figures*)."""
        self.world = world
        self.robot = robot
        self.rng = np.random.default_rng(seed)
        self.ik = PandaIK(robot.urdf, robot.base, rng=np.random.default_rng(seed + 1), limits=robot.limits)
        self.checker = CollisionChecker(robot, margin=margin)
        self.checker.mount = {world.uid(n) for n in world.fixed() if n != robot.name}
        self.motion = MotionPlanner(self.checker, planner=motion_planner, time_limit=motion_time,
                                    step=step, seed=seed + 1, fallback=motion_fallback)
        self.grasp_kinds = grasp_kinds or {}
        self.keep_out = {body: tuple(regions) for body, regions in (keep_out or {}).items()}
        self.reachable_placements = reachable_placements
        #: region -> body -> footprints of the latest RECENT placements given (see sample_pose)
        self._placed: dict[str, dict[str, deque[np.ndarray]]] = {}
        self.ik_restarts = ik_restarts
        self.ik_attempts = ik_attempts
        self.start = start if start is not None else robot.conf()
        self.step = step
        self.ik_stats = IKStats()
        scene = tuple(n for n in world.fixed() if n != robot.name)
        self.fixed = self.checker.ids(scene)
        self.walls = scene  # the fixed bodies that may wall a region's side
        self.start_poses = {n: world.pose(n) for n in world.movable()}
        self.blockers: dict[str, Pose] = {}  # body -> the last pose at which it blocked a trajectory
        self._hand: HandProbe | None = None  # built on the first approach test (most domains use none)
        self._candidates: dict[str, tuple[list[Grasp], list[bool]]] = {}  # body -> _grasps(body)
        self.hand_blocked_placements = 0  # placements passed over: no grasp's hand clears the fixed scene
        self._check_start()

    def _check_start(self) -> None:
        """Refuse a start that no plan can leave (every motion from it, or every pick of an
        object, would fail, and the search could only time out): a start conf outside the arm's
        limits or more than :data:`START_OVERLAP` into a body or into itself, or an object that
        far into another body, or one standing on a movable one."""
        world, robot, start = self.world, self.robot, self.start
        outside = robot.limits.violations(start.values)
        if outside:
            raise TampError(f"the start conf {start} is outside the arm's joint limits: {'; '.join(outside)} "
                            "(Franka's datasheet limits unless Panda(..., limits=...) says otherwise)")
        # closest points, not the contact pass the streams use: that pass keeps contact manifolds
        # between calls, and queries made here would change what later checks report
        with world.saved():
            robot.set_conf(start)
            parents = robot.parents
            for a, b in itertools.combinations(sorted(parents), 2):
                if parents[b] == a or parents[a] == b or (a, b) in self.checker.allowed_self:
                    continue  # joined links touch; the hand's parts are one rigid piece
                points = p.getClosestPoints(robot.uid, robot.uid, 0.0, linkIndexA=a, linkIndexB=b,
                                            physicsClientId=world.client)
                if any(pt[8] < -START_OVERLAP for pt in points):
                    raise TampError(f"the arm at the start conf {start} collides with itself "
                                    f"(links {a} and {b})")
            for name in world.bodies:
                if name == robot.name:
                    continue
                uid = world.uid(name)
                points = p.getClosestPoints(robot.uid, uid, 0.0, physicsClientId=world.client)
                # the base link may stand on (or in) the fixed body it is mounted on
                hits = [pt for pt in points if pt[8] < -START_OVERLAP
                        and not (pt[3] == -1 and not world.bodies[name].movable)]
                if hits:
                    raise TampError(f"the arm at the start conf {start} collides with '{name}' "
                                    f"({-min(pt[8] for pt in hits) * 1000:.1f} mm into it)")
        movable = world.movable()
        for i, name in enumerate(movable):
            for other in list(world.fixed()) + movable[i + 1:]:
                if other == robot.name:
                    continue
                points = p.getClosestPoints(world.uid(name), world.uid(other), 0.0, physicsClientId=world.client)
                depth = -min((pt[8] for pt in points), default=0.0)
                if depth > START_OVERLAP:
                    raise TampError(f"'{name}' starts {depth * 1000:.1f} mm into '{other}' (at {world.pose(name)}): "
                                    "objects start apart, or resting on what they stand on (a box's centre half "
                                    "its height above the surface)")
        boxes = {n: np.asarray(p.getAABB(world.uid(n), physicsClientId=world.client)) for n in movable}
        for top in movable:
            for below in movable:
                (lo, hi), (blo, bhi) = boxes[top], boxes[below]
                overlap = np.minimum(hi[:2], bhi[:2]) - np.maximum(lo[:2], blo[:2])  # of the footprints, x and y
                if top != below and abs(lo[2] - bhi[2]) <= STACKED and overlap.min() > STACKED:
                    raise TampError(f"'{top}' starts on '{below}', which can move: the streams model objects "
                                    f"that stand on fixed surfaces, and picking '{below}' would leave '{top}' in "
                                    "the air; set it on a fixed body")

    # --- samplers ---------------------------------------------------------
    def sample_pose(self, body: str, region: str) -> Iterator[tuple[Pose] | None]:
        """Placements of ``body`` in ``region`` (infinite), outside its ``keep_out`` regions, and
        where they can, clear of the latest :data:`RECENT` placements given to each other body in
        the region (``crowd`` of :func:`sample_placements`)."""
        placed = self._placed.setdefault(region, {})

        def crowd() -> list[np.ndarray]:
            return [fp for other, fps in placed.items() if other != body for fp in fps]

        tries = 0
        for out in sample_placements(self.world, body, region, self.rng, avoid=self.keep_out.get(body, ()),
                                     near=tuple(self.robot.base.position[:2]), crowd=crowd,
                                     walls=self.walls):
            if out is not None and self.reachable_placements and not self._graspable(body, out[0]):
                self.hand_blocked_placements += 1
                tries += 1
                if tries < PLACEMENT_TRIES:
                    continue  # no hand can come down onto it there: neither a place nor a pick can use it
                out = None
            tries = 0
            if out is not None:
                placed.setdefault(body, deque(maxlen=RECENT)).append(self.world.footprint(body, out[0]))
            yield out

    def _graspable(self, body: str, pose: Pose) -> bool:
        """Some grasp of ``body`` at ``pose`` has a hand whose straight way down clears the fixed
        scene (the same for every IK solution, see :meth:`_hand_blocked`)."""
        grasps, offered = self._grasps(body)
        return any(ok and not self._hand_blocked(pose, g) for g, ok in zip(grasps, offered))

    def sample_grasp(self, body: str) -> Iterator[tuple[Grasp]]:
        """The body's grasps (finite), in a seeded random order, less those whose hand would touch
        the surface the body stands on (a side grasp of a low box): no pose of it helps them.
        Boxes (and URDFs that are one box) and cylinders get their exact grasps
        (:func:`top_grasps`, :func:`side_grasps`, :func:`cylinder_side_grasps`); meshes and other
        URDFs get grasps probed on their collision shapes (:func:`probed_grasps`)."""
        grasps, offered = self._grasps(body)
        given = 0
        for i in self.rng.permutation(len(grasps)):  # over every candidate: the same draws as ever
            if offered[i]:
                given += 1
                yield (grasps[i],)
        if not given:  # the solve can only time out on this body: say why, once, where the user sees it
            size = self.world.size(body)
            kind = self.grasp_kinds.get(body, "both")
            kinds = ("top", "side") if kind == "both" else (kind,)
            probed = self.world.bodies[body].shape != "cylinder" and not self.world.boxlike(body)
            cm = " x ".join(f"{v * 100:.1f}" for v in size)
            hint = ("its shape was probed for a place the open hand fits around; a mesh that lies on its side "
                    "in its file may fit standing up (the rotation of its pose at load_urdf or add_mesh)"
                    if probed else f"the hand opens {MAX_OPENING * 1000:.0f} mm")
            log.warning("no grasp of '%s' (%s cm, %s grasps) fits the Panda's hand: %s", body, cm,
                        " or ".join(kinds), hint)

    def _grasps(self, body: str) -> tuple[list[Grasp], list[bool]]:
        """Every grasp :meth:`sample_grasp` considers for ``body``, in a fixed order, and which of
        them it gives (not those whose hand would touch the surface the body stands on; probed
        grasps have been checked for that already). Made once per body."""
        found = self._candidates.get(body)
        if found is None:
            size = self.world.size(body)
            kind = self.grasp_kinds.get(body, "both")
            kinds = ("top", "side") if kind == "both" else (kind,)
            if self._hand is None:
                self._hand = HandProbe(self.robot)
            shape = self.world.bodies[body].shape
            if shape != "cylinder" and not self.world.boxlike(body):  # a mesh: a duck is wider than the hand opens
                grasps = probed_grasps(self.world, self._hand, body, kinds)
                offered = [True] * len(grasps)
            else:
                sides = cylinder_side_grasps(body, size[0]) if shape == "cylinder" else side_grasps(body, size)
                grasps = (top_grasps(body, size) if "top" in kinds else []) + (sides if "side" in kinds else [])
                offered = [not self._hand.touches_support(g.tool_from_object, size[2]) for g in grasps]
            found = self._candidates[body] = (grasps, offered)
        return found

    def inverse_kinematics(self, body: str, pose: Pose, grasp: Grasp) -> Iterator[tuple[Conf, Trajectory] | None]:
        """(approach conf, approach trajectory) for holding ``body`` at ``pose`` with ``grasp``.

        Up to ``ik_attempts`` calls, each with ``ik_restarts`` random restarts (the first from the
        robot's start conf, for natural arm postures). A grasp whose approach pose no restart
        reaches, in twice ``ik_restarts``, is given up at once (the stream ends): out of reach
        stays out of reach (with 20 restarts, 8 of 10 grasps of a box at the edge of the reach
        were solved 10 of 10 times or 0 of 10; on the rack's far pad 5 of 320 grasp and pose
        pairs between 1 and 9 of 10). One reached whose straight approach collides is tried
        again, as another IK solution may clear it, up to ``ik_attempts`` calls in all; from the
        second call on, a restart whose solution puts the arm into the fixed scene or the object is
        passed over for the next restart (the first restart starts from the start conf, so a
        second call would otherwise find the first one's solution again; in a cupboard, 100 of 235
        first solutions above a grasp touched a board or the roof).
        """
        for attempt in range(self.ik_attempts):
            began = time.perf_counter()
            result = self._ik(body, pose, grasp, passing_over=attempt > 0)
            self.ik_stats.calls += 1
            self.ik_stats.solved += isinstance(result, tuple)
            self.ik_stats.seconds.append(time.perf_counter() - began)
            if result is UNREACHABLE:
                return
            yield result

    def _ik(self, body: str, pose: Pose, grasp: Grasp,
            passing_over: bool = True) -> tuple[Conf, Trajectory] | object | None:
        """An IK solution (``ik_restarts`` restarts, the first from the start conf) and its
        approach; None if the approach is not clear or (``passing_over``) every solution found
        put the arm into the fixed scene or the object, :data:`UNREACHABLE` if the hand's own way
        down touches the fixed scene (no arm configuration helps) or no restart reaches the
        approach pose."""
        # one solution per attempt: trying the next when the approach is blocked made the IK
        # stream 4x slower per call and timed out a sort seed; with ``passing_over`` (calls after
        # the first) only a solution that touches something at the approach conf (one contact
        # check) is passed over for the next. Passing over from the first call on: crowded
        # layouts c0-c19, seeds 1-3, 47 of 60 solved at 30 s against 52 before; from the second,
        # 50. Seeding only the first attempt from the start conf, the later ones at random, cost
        # 20-70% more calls on platform, boxed, rack and swap, seeds 0-9, and put an object back
        # on platform seed 2.
        if self._hand_blocked(pose, grasp):
            return UNREACHABLE
        attachment = Attachment(body, grasp.tool_from_object)
        accept: Callable[[Conf], bool] | None = None
        if passing_over:
            touching = self.fixed | {self.world.uid(body)}

            def clear(q: Conf) -> bool:  # the arm above the grasp touches nothing (the margin is the approach's)
                return not self.checker.colliding(q, touching, None, near=touching)

            accept = clear

        with self.world.saved():
            self.world.set_pose(body, pose)
            above = self.ik.solve(grasp.approach_pose(pose), seed=self.start, restarts=self.ik_restarts, accept=accept)
            reached = self.ik.rejected > 0
            if above is None:  # as many restarts again before the grasp is given up for good
                above = self.ik.solve(grasp.approach_pose(pose), restarts=self.ik_restarts, accept=accept)
                reached = reached or self.ik.rejected > 0
            if above is None:
                return None if reached else UNREACHABLE  # reached only in collision: another call may clear it
            path = self._approach(body, pose, grasp, above, attachment)
        return None if path is None else (above, Trajectory(tuple(path), attachment, self.robot.limits))

    def _hand_blocked(self, pose: Pose, grasp: Grasp) -> bool:
        """The hand, on its straight way down from the approach pose to the grasp of a body at
        ``pose``, touches a fixed body (a side grasp from between the object and a wall): the
        same for every IK solution."""
        if self._hand is None:
            self._hand = HandProbe(self.robot)
        start, end = grasp.approach_pose(pose), grasp.tool_pose(pose)
        return any(self._hand.sweep_touches(start, end, uid) for uid in sorted(self.fixed))

    def _approach(self, body: str, pose: Pose, grasp: Grasp, above: Conf, attachment: Attachment) -> list[Conf] | None:
        """The straight approach from ``above`` down to the grasp, if it is clear both ways."""
        at = self.ik.solve(grasp.tool_pose(pose), seed=above, restarts=2)
        if at is None or np.max(np.abs(at.array() - above.array())) > MAX_APPROACH_JUMP:
            return None
        path = [above, at]
        # descending empty-handed around the object, and rising with it; the fingers come
        # next to the object and the object rests on its surface: those may be neared
        obstacles = self.fixed | {self.world.uid(body)}
        if self.checker.path_colliding(path, obstacles, None, self.step, self.checker.zone(path, obstacles)):
            return None
        if self.checker.path_colliding(path, self.fixed, attachment, self.step,
                                       self.checker.zone(path, self.fixed, attachment)):
            return None
        return path

    @costly  # a motion plan takes 10-100 times an IK call: a skeleton binds it after its IKs
    def plan_free_motion(self, q1: Conf, q2: Conf,
                         fluents: Iterable[tuple] | None = None) -> Iterator[tuple[Trajectory] | None]:
        """Empty-handed paths from ``q1`` to ``q2`` (retried on failure; see :meth:`_motions`).
        With ``fluents`` (the state's ``AtPose`` facts, from a stream declared with
        ``:fluents (AtPose)``), around the objects where they stand in that state."""
        return self._motions(q1, q2, None, fluents)

    @costly
    def plan_holding_motion(self, q1: Conf, q2: Conf, body: str, grasp: Grasp,
                            fluents: Iterable[tuple] | None = None) -> Iterator[tuple[Trajectory] | None]:
        """Paths holding ``body`` with ``grasp`` (retried on failure; see :meth:`_motions`);
        ``fluents`` as for :meth:`plan_free_motion`."""
        return self._motions(q1, q2, Attachment(body, grasp.tool_from_object), fluents)

    def _motions(self, q1: Conf, q2: Conf, attachment: Attachment | None,
                 fluents: Iterable[tuple] | None = None) -> Iterator[tuple[Trajectory] | None]:
        """Paths around the fixed scene, retried on failure, each call avoiding a different guess
        of where the movable objects will be: first their start poses (objects mostly stay put),
        then the poses at which objects last blocked a trajectory in a collision test (evidence
        from the planner's own tests), then none at all, so that a path which must cross one of
        those poses is still found. Objects that the path's ends touch at a guessed pose must
        have moved, and are not avoided there. A conf outside the arm's limits (one the problem
        gave: the streams make none) is an error, not a path that is never found."""
        for which, q in (("from", q1), ("to", q2)):
            outside = self.robot.limits.violations(q.values)
            if outside:
                raise TampError(f"cannot plan a motion {which} {q}: it is outside the arm's joint limits: "
                                + "; ".join(outside))
        if fluents is not None:  # where the state puts them, every call
            poses = {f[1]: f[2] for f in fluents if f[0].lower() == "atpose"
                     and (attachment is None or f[1] != attachment.body)}
            while True:
                t = self._plan_around(q1, q2, attachment, poses, guessed=False)
                yield None if t is None else (t,)
        guesses = (self._start_guess, self._blocker_guess, lambda: {})
        for attempt in itertools.count():
            poses = {n: p for n, p in guesses[attempt % 3]().items()
                     if attachment is None or n != attachment.body}
            t = self._plan_around(q1, q2, attachment, poses, guessed=True)
            yield None if t is None else (t,)

    def _plan_around(self, q1: Conf, q2: Conf, attachment: Attachment | None, poses: dict[str, Pose],
                     guessed: bool) -> Trajectory | None:
        """One path around the fixed scene and the movable objects at ``poses``; of a ``guessed``
        pose, an object that the path's ends touch there must have moved, and is not avoided."""
        with self.world.saved():
            for name, pose in poses.items():
                self.world.set_pose(name, pose)
            stay = [n for n in poses if not guessed or not (self.checker.robot_touches(q1, n, attachment)
                                                            or self.checker.robot_touches(q2, n, attachment))]
            obstacles = self.fixed | self.checker.ids(stay)
            near = self.checker.zone((q1, q2), obstacles, attachment)
            return self.motion.plan(q1, q2, obstacles, attachment, near)

    def _start_guess(self) -> dict[str, Pose]:
        return dict(self.start_poses)

    def _blocker_guess(self) -> dict[str, Pose]:
        return dict(self.blockers)

    # --- tests ------------------------------------------------------------
    def supported(self, body: str, pose: Pose, region: str) -> bool:
        """``body`` at ``pose`` stands inside ``region``."""
        return contained(self.world, body, pose, region)

    def cfree_pose_pose(self, b1: str, p1: Pose, b2: str, p2: Pose) -> bool:
        """``b1`` at ``p1`` and ``b2`` at ``p2`` do not touch (a body never collides with itself)."""
        if b1 == b2:
            return True
        with self.world.saved():
            self.world.set_pose(b1, p1)
            self.world.set_pose(b2, p2)
            return not self.checker.bodies_touch(b1, b2)

    def cfree_approach_pose(self, body: str, pose: Pose, grasp: Grasp, body2: str, pose2: Pose) -> bool:
        """The hand coming down onto ``body`` at ``pose`` with ``grasp`` (the grasp's vertical
        lift, as a pick or a place does it), and ``body`` itself along that lift, do not touch
        ``body2`` at ``pose2``. Every IK solution of the grasp puts the hand there: when this
        fails, no arm configuration helps, and the planner learns it from one test, not from
        the approach trajectories of IK calls one after another. Contact only: the approach
        may come nearer than the margin to what stands next to the object (see
        :meth:`CollisionChecker.zone`)."""
        if body == body2:
            return True
        with self.world.saved():
            self.world.set_pose(body2, pose2)
            other = self.world.uid(body2)
            if self._hand is None:
                self._hand = HandProbe(self.robot)
            if self._hand.sweep_touches(grasp.approach_pose(pose), grasp.tool_pose(pose), other):
                return False
            steps = max(1, int(np.ceil(grasp.lift / SWEEP_STEP)))
            for i in range(steps + 1):
                self.world.set_pose(body, Pose.of((0.0, 0.0, grasp.lift * i / steps)) * pose)
                if self.world.closest_distance_below(body, body2, 0.0):
                    return False
        return True

    def cfree_traj_pose(self, traj: Trajectory, body: str, pose: Pose) -> bool:
        """The arm (and what it holds) along ``traj`` stays clear of ``body`` at ``pose``."""
        held = traj.attachment
        if held is not None and held.body == body:
            return True
        with self.world.saved():
            self.world.set_pose(body, pose)
            uid = self.world.uid(body)
            # what the trajectory starts or ends next to may be neared (see CollisionChecker.zone)
            margin = 0.0 if uid in self.checker.zone((traj.start, traj.end), (uid,), held) else None
            hit = any(self.checker.robot_touches(q, body, held, margin)
                      for q in interpolate(list(traj.path), self.step))
        if hit:
            self.blockers[body] = pose  # later motions try to avoid it there
        return not hit

    @staticmethod
    def distance(q1: Conf, q2: Conf) -> float:
        """Joint-space distance: the cost of a move (with its :meth:`detour`)."""
        return float(np.linalg.norm(q1.array() - q2.array()))

    @classmethod
    def detour(cls, traj: Trajectory) -> float:
        """How much longer (radians) ``traj`` is than the straight line between its ends: with
        :meth:`distance`, a move's cost is its path's joint-space length."""
        return max(0.0, traj.length() - cls.distance(traj.start, traj.end))

    def statistics(self) -> dict:
        """IK and motion counters as data (and the placements passed over because no grasp's hand
        could come down onto them)."""
        m = self.motion.stats
        return {"ik_calls": self.ik_stats.calls, "ik_solved": self.ik_stats.solved,
                "ik_seconds": list(self.ik_stats.seconds), "ik_solver_calls": self.ik.calls,
                "ik_solver_solved": self.ik.solved, "ik_solver_seconds": list(self.ik.seconds),
                "motion_calls": m.calls, "motion_solved": m.solved, "motion_direct": m.direct,
                "motion_fallbacks": m.fallbacks,
                "motion_seconds": list(m.seconds), "collision_checks": self.checker.calls,
                "hand_blocked_placements": self.hand_blocked_placements}
