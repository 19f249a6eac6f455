"""Collision checking of the arm (and a held object) against the scene and itself, with a margin.

The inner loop of motion planning. One call sets the seven joints with a single
PyBullet call, places the held object at the tool, runs the broad and narrow
phase once (``performCollisionDetection``) and reads the contacts of the arm
and the held object: any penetration or touch is a collision. Then the
clearance: the arm and the held object must stay ``margin`` metres away from
every obstacle (exact closest-point queries, one per obstacle; PyBullet's
contact points are not reliable at positive distances). Bodies in ``near``
are exempt from the margin, not from contact, except that the held object may
sink up to :data:`RESTING` into them: an object a problem sets exactly on its
surface touches it where it is picked, and IK's residual puts it a hair lower.
Which bodies those are is one rule (:meth:`CollisionChecker.zone`): the bodies within ``margin`` +
:data:`HANDLING` of the arm or the held object at either end of a
trajectory, that is what a motion starts or ends next to: the object about
to be grasped, the surface the held object is set on, its neighbours there.
Only bodies in ``obstacles`` count.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable

import numpy as np
import pybullet as p

from tamp.errors import TampError
from tamp.streams.geometry import Pose
from tamp.streams.robot import HAND_LINKS, TOOL_LINK, Conf, Panda

RIGID_WITH_HAND = (6,) + HAND_LINKS  # link7 and everything bolted to it
MARGIN = 0.003  # metres: the default clearance a path keeps from obstacles
HANDLING = 0.01  # metres beyond the margin: bodies this near a trajectory's ends may be neared
# metres: how far the held object may sink into a body in ``near`` (an object standing exactly
# on the counter, z = height / 2, touches it at the grasp; IK stops within 0.1 mm, and with
# every contact a collision, 20 of 48 grasps of such boxes failed on their first IK call
# against 11 of 48 lifted 1 mm)
RESTING = 0.0005
NO_BODIES: frozenset[int] = frozenset()


@dataclass(frozen=True)
class Attachment:
    """A body held at a grasp: its pose is ``tool_pose * tool_from_object``."""

    body: str
    tool_from_object: Pose


class CollisionChecker:
    """Checks configurations of ``robot`` in its world, keeping ``margin`` metres (default
    :data:`MARGIN`; 0 checks contact only) from obstacles. Counts its calls."""

    def __init__(self, robot: Panda, *, margin: float = MARGIN) -> None:
        if not 0.0 <= margin < 0.1 or margin != margin:
            raise TampError(f"collision margin {margin!r} m is not in [0, 0.1)", expected="metres, e.g. 0.003")
        self.robot = robot
        self.world = robot.world
        self.margin = float(margin)
        self.calls = 0
        rigid = set(RIGID_WITH_HAND)
        self.allowed_self = {(a, b) for a in rigid for b in rigid if a != b}
        for a, b in self.allowed_self:  # always in contact and never a collision: not computed at all
            if a < b:  # (link7 and the hand overlap by 2.5 cm: that pair took 13 of a contact pass's 18 us)
                p.setCollisionFilterPair(robot.uid, robot.uid, a, b, 0, physicsClientId=robot.world.client)
        self.mount: set[int] = set()  # bodies the base link may touch (the table it stands on)
        #: attachment -> (body id, the body's centre-of-mass frame in the tool frame), for place_attachment
        self._held: dict[Attachment, tuple[int, tuple, tuple]] = {}

    def ids(self, names: Iterable[str]) -> frozenset[int]:
        """The PyBullet ids of named bodies, as an obstacle set."""
        return frozenset(self.world.uid(n) for n in names)

    def place_attachment(self, attachment: Attachment | None) -> None:
        """Move the held body to the tool at the arm's current configuration (what
        ``world.set_pose(body, robot.tool_pose() * tool_from_object)`` does, in PyBullet's own
        transform arithmetic: once per collision check, it was 65 us in Python, 4.5 us so)."""
        if attachment is None:
            return
        held = self._held.get(attachment)
        if held is None:
            uid = self.world.uid(attachment.body)
            frame = attachment.tool_from_object * self.world.inertial(uid)
            held = self._held[attachment] = (uid, frame.position, frame.quaternion)
        uid, position, quaternion = held
        client = self.world.client
        tool = p.getLinkState(self.robot.uid, TOOL_LINK, computeForwardKinematics=True, physicsClientId=client)
        at, turned = p.multiplyTransforms(tool[4], tool[5], position, quaternion)
        p.resetBasePositionAndOrientation(uid, at, turned, physicsClientId=client)

    def colliding(self, conf: Conf, obstacles: frozenset[int], attachment: Attachment | None = None,
                  self_collisions: bool = True, near: frozenset[int] = NO_BODIES) -> bool:
        """True when ``conf`` (holding ``attachment``) touches an obstacle or itself, or comes
        within the margin of an obstacle not in ``near``."""
        self.calls += 1
        self.robot.set_conf(conf)
        self.place_attachment(attachment)
        held = self.world.uid(attachment.body) if attachment is not None else None
        # the clearance first: a configuration that comes too near is rejected without the broad phase
        return self._too_close(obstacles - near, held) or self._touching(obstacles, held, self_collisions, near)

    def _touching(self, obstacles: frozenset[int], held: int | None, self_collisions: bool,
                  near: frozenset[int] = NO_BODIES) -> bool:
        client = self.world.client
        robot = self.robot.uid
        p.performCollisionDetection(physicsClientId=client)
        for c in p.getContactPoints(bodyA=robot, physicsClientId=client):
            if c[8] > 0.0:
                continue
            other = c[2]
            if other == robot:
                hit = self_collisions and (c[3], c[4]) not in self.allowed_self
            elif other == held:
                hit = c[3] not in HAND_LINKS
            else:
                hit = other in obstacles and not (c[3] == -1 and other in self.mount)
            if hit and self._confirmed(c):
                return True
        if held is not None:
            for c in p.getContactPoints(bodyA=held, physicsClientId=client):
                if c[2] not in obstacles or c[2] == held:
                    continue
                depth = -RESTING if c[2] in near else 0.0  # it may rest on what it starts or ends at
                if c[8] <= depth and self._confirmed(c, depth):
                    return True
        return False

    def _too_close(self, obstacles: frozenset[int], held: int | None) -> bool:
        """The arm or the held body is within the margin of one of ``obstacles``."""
        margin = self.margin
        if margin <= 0.0:
            return False
        for uid in sorted(obstacles):
            if self._gap(uid, held, margin) < margin:
                return True
        return False

    def _gap(self, uid: int, held: int | None, within: float) -> float:
        """The smallest distance from the arm, and from the held body ``held``, to body ``uid``
        (inf when nothing is within ``within`` metres); the base link's contact with the body it
        is mounted on does not count."""
        gap = self._closer(self.robot.uid, uid, within, uid in self.mount)
        if held is not None and uid != held:
            gap = min(gap, self._closer(held, uid, within))
        return gap

    def _closer(self, a: int, b: int, within: float, mounted: bool = False) -> float:
        """The smallest distance between bodies ``a`` and ``b`` (inf when none is within
        ``within`` metres), leaving out the base link's points if ``b`` is what it is mounted on."""
        points = p.getClosestPoints(a, b, within, physicsClientId=self.world.client)
        if not points:  # the common case, far apart: no generator to make
            return math.inf
        return min((pt[8] for pt in points if not (mounted and pt[3] == -1)), default=math.inf)

    def _confirmed(self, c, depth: float = 0.0) -> bool:
        """Recompute one reported contact from scratch: is it deeper than ``depth`` (a distance,
        zero or negative)? PyBullet keeps contact manifolds between calls, and after a body is
        teleported out of a deep penetration the stale points can survive
        ``performCollisionDetection``; a fresh closest-point query is exact."""
        points = p.getClosestPoints(c[1], c[2], 0.0, c[3], c[4], physicsClientId=self.world.client)
        return any(pt[8] <= depth for pt in points)

    def path_colliding(self, path: list[Conf], obstacles: frozenset[int], attachment: Attachment | None = None,
                       step: float = 0.01, near: frozenset[int] = NO_BODIES) -> bool:
        """True when any configuration on the piecewise-linear ``path``, sampled every ``step`` rad,
        collides (see :meth:`colliding`)."""
        return any(self.colliding(q, obstacles, attachment, near=near) for q in interpolate(path, step))

    def clearance(self, conf: Conf, obstacles: frozenset[int], attachment: Attachment | None = None,
                  near: frozenset[int] = NO_BODIES, cap: float = 0.05) -> float:
        """The smallest distance (metres, capped at ``cap``; negative: penetration) from the arm
        at ``conf`` and the held body to the ``obstacles`` not in ``near``."""
        self.robot.set_conf(conf)
        self.place_attachment(attachment)
        held = self.world.uid(attachment.body) if attachment is not None else None
        return min([cap] + [self._gap(uid, held, cap) for uid in sorted(obstacles - near)])

    def zone(self, ends: Iterable[Conf], bodies: Iterable[int], attachment: Attachment | None = None) -> frozenset[int]:
        """The bodies of ``bodies`` within ``margin`` + :data:`HANDLING` of the arm, or of the
        body it holds, at one of ``ends`` (a trajectory's first and last configurations): what the
        motion starts or ends next to. A path may come nearer than the margin to them (never
        touching): a grasp puts the fingers next to the object, a place puts it on its surface.
        The world is left as it was."""
        within = self.margin + HANDLING
        held = self.world.uid(attachment.body) if attachment is not None else None
        candidates = sorted(set(bodies) - {held, self.robot.uid})
        found: set[int] = set()
        with self.world.saved():
            for conf in ends:
                self.robot.set_conf(conf)
                self.place_attachment(attachment)
                found.update(uid for uid in candidates if uid not in found and self._gap(uid, held, within) < within)
        return frozenset(found)

    def bodies_touch(self, a: str, b: str) -> bool:
        """Two bodies at their current poses are closer than the margin (or touch)."""
        return self._near(self.world.uid(a), self.world.uid(b))

    def robot_touches(self, conf: Conf, body: str, attachment: Attachment | None = None,
                      margin: float | None = None) -> bool:
        """The arm at ``conf`` (or the object it holds) comes within ``margin`` (default: the
        checker's) of ``body`` at its current pose, or touches it."""
        self.calls += 1
        self.robot.set_conf(conf)
        self.place_attachment(attachment)
        uid = self.world.uid(body)
        if self._near(self.robot.uid, uid, margin):
            return True
        return attachment is not None and attachment.body != body and \
            self._near(self.world.uid(attachment.body), uid, margin)

    def _near(self, a: int, b: int, margin: float | None = None) -> bool:
        """Bodies ``a`` and ``b`` touch or are closer than ``margin`` (default: the checker's)."""
        margin = self.margin if margin is None else margin
        gap = self._closer(a, b, margin)
        return gap <= 0.0 or gap < margin


def interpolate(path: list[Conf], step: float = 0.01) -> list[Conf]:
    """Configurations along ``path`` no more than ``step`` rad apart in any joint (ends included)."""
    if len(path) < 2:
        return list(path)
    out = [path[0]]
    for a, b in zip(path, path[1:]):
        qa, qb = a.array(), b.array()
        n = max(1, int(np.ceil(np.max(np.abs(qb - qa)) / step)))
        for i in range(1, n + 1):
            out.append(Conf.of(qa + (qb - qa) * (i / n)))
    return out
