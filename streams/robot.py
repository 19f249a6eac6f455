"""The Franka Panda arm in a :class:`World`: joints, limits, configurations, tool pose.

A configuration is a :class:`Conf` (seven joint angles, hashable). The tool
frame is ``panda_grasptarget``, between the fingertips; its z axis points out of
the hand and the fingers open along its y axis.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p

from tamp.streams.geometry import Pose
from tamp.streams.world import World, data_path

PANDA_URDF = "franka_panda/panda.urdf"
ARM_JOINTS = (0, 1, 2, 3, 4, 5, 6)
FINGER_JOINTS = (9, 10)
FINGER_OPEN = 0.04
TOOL_LINK = 11
HAND_LINKS = (7, 8, 9, 10, 11)  # link8, hand, fingers, grasp target: rigid with the held object
MAX_OPENING = 2 * FINGER_OPEN
HOME = (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785)


@dataclass(frozen=True)
class Conf:
    """Seven joint angles (radians) of the Panda arm."""

    values: tuple[float, ...]

    @staticmethod
    def of(values) -> "Conf":
        """A conf from any sequence of seven numbers."""
        return Conf(tuple(float(v) for v in values))

    def array(self) -> np.ndarray:
        """The angles as a NumPy array."""
        return np.asarray(self.values)

    def to_json(self) -> list[float]:
        """The seven angles."""
        return list(self.values)

    def __str__(self) -> str:
        return "conf(" + " ".join(f"{v:.2f}" for v in self.values) + ")"


class Panda:
    """A Panda loaded into ``world`` at ``base`` with self-collision enabled and the fingers open."""

    def __init__(self, world: World, name: str = "panda", base: Pose = Pose()) -> None:
        self.world = world
        self.name = name
        self.base = base
        self.urdf = data_path(PANDA_URDF)
        self.uid = world.load_urdf(name, PANDA_URDF, base, fixed=True, self_collision=True)
        self._setup()

    @classmethod
    def attach(cls, world: World, name: str = "panda") -> "Panda":
        """Wrap a Panda the world already holds (e.g. in a :meth:`World.clone`)."""
        robot = cls.__new__(cls)
        robot.world, robot.name, robot.urdf = world, name, data_path(PANDA_URDF)
        robot.uid = world.uid(name)
        robot.base = world.pose(name)
        robot._setup()
        return robot

    def _setup(self) -> None:
        world = self.world
        client = world.client
        self.lower = np.array([p.getJointInfo(self.uid, j, physicsClientId=client)[8] for j in ARM_JOINTS])
        self.upper = np.array([p.getJointInfo(self.uid, j, physicsClientId=client)[9] for j in ARM_JOINTS])
        for j in FINGER_JOINTS:
            p.resetJointState(self.uid, j, FINGER_OPEN, physicsClientId=client)
        self.parents = {j: p.getJointInfo(self.uid, j, physicsClientId=client)[16]
                        for j in range(p.getNumJoints(self.uid, physicsClientId=client))}
        self.set_conf(Conf(HOME))

    def set_conf(self, conf: Conf) -> None:
        """Set the seven arm joints in one call."""
        p.resetJointStatesMultiDof(self.uid, ARM_JOINTS, [[v] for v in conf.values],
                                   physicsClientId=self.world.client)

    def conf(self) -> Conf:
        """The arm's current configuration."""
        states = p.getJointStates(self.uid, ARM_JOINTS, physicsClientId=self.world.client)
        return Conf.of(s[0] for s in states)

    def tool_pose(self) -> Pose:
        """The tool frame in the world at the current configuration (link frame, not centre of mass)."""
        state = p.getLinkState(self.uid, TOOL_LINK, computeForwardKinematics=True,
                               physicsClientId=self.world.client)
        return Pose.of(state[4], state[5])

    def within_limits(self, conf: Conf) -> bool:
        """True when every joint of ``conf`` is inside its URDF limits."""
        q = conf.array()
        return bool(np.all(q >= self.lower - 1e-9) and np.all(q <= self.upper + 1e-9))
