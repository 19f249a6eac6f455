"""A free-floating copy of the Panda's hand: collision tests of a grasp that need no arm configuration.

Whether the hand, coming down onto an object with a grasp, hits another object is a
question about the grasp and the two poses alone: every IK solution puts the hand in
the same place. :class:`HandProbe` answers it once per (grasp, pose, other pose) instead
of once per IK solution. It is one static PyBullet body made of the collision shapes of
the links rigid with the tool (link7, the hand and the open fingers) at their poses in
the tool frame, read from the robot itself; it waits far below the scene between
queries, where no other query meets it. It is not one of the world's named bodies, so
:meth:`World.describe` and :meth:`World.clone` leave it out.
"""
from __future__ import annotations

import numpy as np
import pybullet as p

from tamp.streams.geometry import Pose
from tamp.streams.robot import FINGER_JOINTS, FINGER_OPEN, HAND_LINKS, Panda

PARKED = (0.0, 0.0, -100.0)  # metres: where the probe waits, far from any scene
SLAB = (100.0, 0.0, 0.0)  # metres: the top centre of the support slab, far from the scene and the probe
SWEEP_STEP = 0.01  # metres between the hand poses checked along an approach


class HandProbe:
    """The hand of ``robot`` (link7, hand, fingers open) as one body in the robot's world."""

    def __init__(self, robot: Panda) -> None:
        self.world = robot.world
        client = self.world.client
        for j in FINGER_JOINTS:
            p.resetJointState(robot.uid, j, FINGER_OPEN, physicsClientId=client)
        tool_inverse = robot.tool_pose().inverse()
        files, scales, positions, orientations = [], [], [], []
        for link in (6,) + HAND_LINKS:
            state = p.getLinkState(robot.uid, link, computeForwardKinematics=True, physicsClientId=client)
            com = Pose.of(state[0], state[1])  # a shape's local frame is given in its link's inertial frame
            for shape in p.getCollisionShapeData(robot.uid, link, physicsClientId=client):
                if shape[2] != p.GEOM_MESH:  # pragma: no cover - the Panda's links are meshes
                    continue
                frame = tool_inverse * com * Pose.of(shape[5], shape[6])
                files.append(shape[4].decode() if isinstance(shape[4], bytes) else shape[4])
                scales.append(list(shape[3]))
                positions.append(list(frame.position))
                orientations.append(list(frame.quaternion))
        shape = p.createCollisionShapeArray([p.GEOM_MESH] * len(files), fileNames=files, meshScales=scales,
                                            collisionFramePositions=positions,
                                            collisionFrameOrientations=orientations, physicsClientId=client)
        self.uid = p.createMultiBody(baseMass=0.0, baseCollisionShapeIndex=shape, basePosition=PARKED,
                                     physicsClientId=client)
        self._slab: int | None = None

    def touches_support(self, tool_from_object: Pose, height: float) -> bool:
        """True when the hand, holding an upright object of ``height`` (metres) with
        ``tool_from_object``, touches the surface the object stands on: then the grasp fails
        wherever the object rests (a side grasp of a 25 mm brick). Checked against a slab far
        from the scene, built on the first call."""
        client = self.world.client
        if self._slab is None:
            half = (1.0, 1.0, 0.01)
            shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
            self._slab = p.createMultiBody(baseMass=0.0, baseCollisionShapeIndex=shape,
                                           basePosition=(SLAB[0], SLAB[1], SLAB[2] - half[2]), physicsClientId=client)
        standing = Pose.of((SLAB[0], SLAB[1], SLAB[2] + height / 2))  # the object's centre, its base on the slab
        try:
            self.place(standing * tool_from_object.inverse())
            return bool(p.getClosestPoints(self.uid, self._slab, 0.0, physicsClientId=client))
        finally:
            self.park()

    def place(self, tool: Pose) -> None:
        """Put the probe's tool frame at ``tool``."""
        p.resetBasePositionAndOrientation(self.uid, tool.position, tool.quaternion,
                                          physicsClientId=self.world.client)

    def park(self) -> None:
        """Move the probe back out of the scene."""
        p.resetBasePositionAndOrientation(self.uid, PARKED, (0.0, 0.0, 0.0, 1.0), physicsClientId=self.world.client)

    def sweep_touches(self, start: Pose, end: Pose, body: int, margin: float = 0.0) -> bool:
        """True when the hand, moved in a straight line from tool pose ``start`` to ``end``
        (same orientation, every :data:`SWEEP_STEP` metres, both ends included), comes within
        ``margin`` of body ``body`` or touches it."""
        a, b = np.asarray(start.position), np.asarray(end.position)
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / SWEEP_STEP)))
        client = self.world.client
        try:
            for i in range(n + 1):
                self.place(Pose.of(a + (b - a) * (i / n), end.quaternion))
                if p.getClosestPoints(self.uid, body, margin, physicsClientId=client):
                    return True
            return False
        finally:
            self.park()

