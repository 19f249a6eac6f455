"""The Franka Panda arm in a :class:`World`: joints, limits, configurations, tool pose.

A configuration is a :class:`Conf` (seven joint angles, hashable). The tool
frame is ``panda_grasptarget``, between the fingertips; its z axis points out of
the hand and the fingers open along its y axis.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from functools import lru_cache
from dataclasses import dataclass
from pathlib import Path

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


#: Franka's datasheet joint acceleration limits (rad/s^2); the URDF carries none
PANDA_ACCELERATION = (15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0)
ARM_JOINT_NAMES = tuple(f"panda_joint{i}" for i in range(1, 8))


@dataclass(frozen=True)
class JointLimits:
    """Position (rad), velocity (rad/s) and acceleration (rad/s^2) limits of the seven arm joints."""

    lower: tuple[float, ...]
    upper: tuple[float, ...]
    velocity: tuple[float, ...]
    acceleration: tuple[float, ...] = PANDA_ACCELERATION

    @staticmethod
    def from_urdf(urdf: str | Path, soft: bool = True, joints: tuple[str, ...] = ARM_JOINT_NAMES) -> "JointLimits":
        """The limits a URDF gives ``joints``: with ``soft`` (the default) the ``safety_controller``
        soft limits, which for the Panda are Franka's datasheet limits (q2 within +-1.7628, say);
        else the wider ``<limit>`` bounds. Velocities from ``<limit velocity=...>``."""
        root = ET.parse(str(urdf)).getroot()
        by_name = {j.get("name"): j for j in root.iter("joint")}
        lower, upper, velocity = [], [], []
        for name in joints:
            joint = by_name[name]
            limit = joint.find("limit")
            safety = joint.find("safety_controller")
            if soft and safety is not None and safety.get("soft_lower_limit") is not None:
                lo, hi = float(safety.get("soft_lower_limit")), float(safety.get("soft_upper_limit"))
            else:
                lo, hi = float(limit.get("lower")), float(limit.get("upper"))
            lower.append(lo)
            upper.append(hi)
            velocity.append(float(limit.get("velocity", "inf")))
        return JointLimits(tuple(lower), tuple(upper), tuple(velocity))

    def violations(self, values, tolerance: float = 1e-6) -> list[str]:
        """One line per joint of ``values`` outside its position limits."""
        return [f"q{i + 1} = {v:.4f} outside [{lo:.4f}, {hi:.4f}]"
                for i, (v, lo, hi) in enumerate(zip(values, self.lower, self.upper))
                if v < lo - tolerance or v > hi + tolerance]


@lru_cache(maxsize=1)
def datasheet_limits() -> JointLimits:
    """Franka's datasheet limits of the Panda (the URDF's soft limits), read once."""
    return JointLimits.from_urdf(data_path(PANDA_URDF))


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
    """A Panda loaded into ``world`` at ``base`` with self-collision enabled and the fingers open.

    ``limits`` (default: Franka's datasheet limits, the URDF's soft limits) bound every
    configuration the streams sample, solve for or plan through, and the replay checks them."""

    def __init__(self, world: World, name: str = "panda", base: Pose = Pose(),
                 limits: JointLimits | None = None) -> None:
        self.world = world
        self.name = name
        self.base = base
        self.urdf = data_path(PANDA_URDF)
        self.uid = world.load_urdf(name, PANDA_URDF, base, fixed=True, self_collision=True)
        self._setup(limits)

    @classmethod
    def attach(cls, world: World, name: str = "panda", limits: JointLimits | None = None) -> "Panda":
        """Wrap a Panda the world already holds (e.g. in a :meth:`World.clone`)."""
        robot = cls.__new__(cls)
        robot.world, robot.name, robot.urdf = world, name, data_path(PANDA_URDF)
        robot.uid = world.uid(name)
        robot.base = world.pose(name)
        robot._setup(limits)
        return robot

    def _setup(self, limits: JointLimits | None) -> None:
        world = self.world
        client = world.client
        self.limits = limits or JointLimits.from_urdf(self.urdf)
        self.lower = np.array(self.limits.lower)
        self.upper = np.array(self.limits.upper)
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
        """True when every joint of ``conf`` is inside the arm's limits (:attr:`limits`)."""
        q = conf.array()
        return bool(np.all(q >= self.lower - 1e-9) and np.all(q <= self.upper + 1e-9))
