"""Collision checking of the arm (and a held object) against the scene and itself.

The inner loop of motion planning. One call sets the seven joints with a single
PyBullet call, places the held object at the tool, runs the broad and narrow
phase once (``performCollisionDetection``) and reads the contacts of the arm
and the held object. Only bodies in ``obstacles`` count; contacts at positive
distance (PyBullet's margin) are ignored.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

import numpy as np
import pybullet as p

from tamp.streams.geometry import Pose
from tamp.streams.robot import HAND_LINKS, Conf, Panda

RIGID_WITH_HAND = (6,) + HAND_LINKS  # link7 and everything bolted to it


@dataclass(frozen=True)
class Attachment:
    """A body held at a grasp: its pose is ``tool_pose * tool_from_object``."""

    body: str
    tool_from_object: Pose


class CollisionChecker:
    """Checks configurations of ``robot`` in its world. Counts its calls."""

    def __init__(self, robot: Panda, *, depth: float = 0.0) -> None:
        self.robot = robot
        self.world = robot.world
        self.depth = depth  # contacts deeper than this (metres, <= 0) are collisions
        self.calls = 0
        rigid = set(RIGID_WITH_HAND)
        self.allowed_self = {(a, b) for a in rigid for b in rigid if a != b}
        self.mount: set[int] = set()  # bodies the base link may touch (the table it stands on)

    def ids(self, names: Iterable[str]) -> frozenset[int]:
        """The PyBullet ids of named bodies, as an obstacle set."""
        return frozenset(self.world.uid(n) for n in names)

    def place_attachment(self, attachment: Attachment | None) -> None:
        """Move the held body to the tool at the arm's current configuration."""
        if attachment is not None:
            self.world.set_pose(attachment.body, self.robot.tool_pose() * attachment.tool_from_object)

    def colliding(self, conf: Conf, obstacles: frozenset[int], attachment: Attachment | None = None,
                  self_collisions: bool = True) -> bool:
        """True when ``conf`` (holding ``attachment``) touches an obstacle or itself."""
        self.calls += 1
        client = self.world.client
        robot = self.robot.uid
        self.robot.set_conf(conf)
        self.place_attachment(attachment)
        p.performCollisionDetection(physicsClientId=client)
        held = self.world.uid(attachment.body) if attachment is not None else None
        for c in p.getContactPoints(bodyA=robot, physicsClientId=client):
            if c[8] > self.depth:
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
                if c[8] <= self.depth and c[2] in obstacles and c[2] != held and self._confirmed(c):
                    return True
        return False

    def _confirmed(self, c) -> bool:
        """Recompute one reported contact from scratch. PyBullet keeps contact manifolds between
        calls, and after a body is teleported out of a deep penetration the stale points can
        survive ``performCollisionDetection``; a fresh closest-point query is exact."""
        points = p.getClosestPoints(c[1], c[2], 0.0, c[3], c[4], physicsClientId=self.world.client)
        return any(pt[8] <= self.depth for pt in points)

    def path_colliding(self, path: list[Conf], obstacles: frozenset[int], attachment: Attachment | None = None,
                       step: float = 0.01) -> bool:
        """True when any configuration on the piecewise-linear ``path``, sampled every ``step`` rad, collides."""
        return any(self.colliding(q, obstacles, attachment) for q in interpolate(path, step))

    def bodies_touch(self, a: str, b: str) -> bool:
        """Two bodies at their current poses penetrate or touch."""
        points = p.getClosestPoints(self.world.uid(a), self.world.uid(b), distance=0.0,
                                    physicsClientId=self.world.client)
        return any(pt[8] <= self.depth for pt in points)

    def robot_touches(self, conf: Conf, body: str, attachment: Attachment | None = None) -> bool:
        """The arm at ``conf`` (or the object it holds) touches ``body`` at its current pose."""
        self.calls += 1
        client = self.world.client
        self.robot.set_conf(conf)
        self.place_attachment(attachment)
        uid = self.world.uid(body)
        if any(pt[8] <= self.depth for pt in p.getClosestPoints(self.robot.uid, uid, distance=0.0,
                                                                  physicsClientId=client)):
            return True
        if attachment is not None and attachment.body != body:
            held = self.world.uid(attachment.body)
            return any(pt[8] <= self.depth for pt in p.getClosestPoints(held, uid, distance=0.0,
                                                                          physicsClientId=client))
        return False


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
