"""Inverse kinematics of the Panda with Pinocchio, on the URDF PyBullet loads.

The two finger joints are locked (open) with ``buildReducedModel``, leaving the
7-DOF arm. :meth:`PandaIK.solve` runs damped least squares on the 6D pose
error from random restarts inside the joint limits; random restarts, not more
iterations, are what make it reliable.
"""
from __future__ import annotations

import time
from typing import Callable

import numpy as np
import pinocchio as pin

from tamp.streams.geometry import Pose
from tamp.streams.robot import FINGER_OPEN, Conf, JointLimits

TOOL_FRAME = "panda_grasptarget"
STALL_WINDOW = 10  # iterations: a descent whose error has not dropped below
STALL_RATIO = 0.9  # this fraction of its value that many iterations before is given up


class PandaIK:
    """IK for a Panda whose base sits at ``base`` in the world."""

    def __init__(self, urdf: str, base: Pose = Pose(), *, rng: np.random.Generator | None = None,
                 damping: float = 1e-3, tolerance: float = 1e-4, iterations: int = 60,
                 limits: JointLimits | None = None) -> None:
        """``limits`` bound the solutions (default: the URDF's ``<limit>`` bounds as Pinocchio
        reads them; a :class:`~tamp.streams.robot.Panda` passes its own)."""
        full = pin.buildModelFromUrdf(urdf)
        q_ref = pin.neutral(full)
        locked = []
        for name in ("panda_finger_joint1", "panda_finger_joint2"):
            jid = full.getJointId(name)
            locked.append(jid)
            q_ref[full.joints[jid].idx_q] = FINGER_OPEN
        self.model = pin.buildReducedModel(full, locked, q_ref)
        self.data = self.model.createData()
        self.frame = self.model.getFrameId(TOOL_FRAME)
        self.lower = np.array(limits.lower) if limits else self.model.lowerPositionLimit.copy()
        self.upper = np.array(limits.upper) if limits else self.model.upperPositionLimit.copy()
        self.base_inverse = base.inverse()
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.damping = damping
        self.tolerance = tolerance
        self.iterations = iterations
        self.calls = 0
        self.solved = 0
        self.rejected = 0  # solutions that reached the target but ``accept`` turned down, last solve() call
        self.seconds: list[float] = []  # per solve() call

    def forward(self, conf: Conf) -> Pose:
        """The tool pose in the world frame (base pose applied)."""
        pin.framesForwardKinematics(self.model, self.data, conf.array())
        m = self.data.oMf[self.frame]
        return self.base_inverse.inverse() * Pose.from_matrix(m.homogeneous)

    def _descend(self, q: np.ndarray, target: pin.SE3) -> np.ndarray | None:
        """Damped least squares from ``q``; None when it does not reach ``target`` within the
        iterations, or stalls: the error no smaller than 90% of its value :data:`STALL_WINDOW`
        iterations before (a descent stuck against a joint limit or in a local minimum: on
        three kitchen solves this cut the iterations by 66% and lost 2 of 190 converging
        descents, which other restarts make up for)."""
        model, data, frame = self.model, self.data, self.frame
        eye = np.eye(6)
        errors = []
        for k in range(self.iterations):
            pin.forwardKinematics(model, data, q)
            pin.updateFramePlacement(model, data, frame)
            error = pin.log6(data.oMf[frame].actInv(target)).vector
            squared = float(np.dot(error, error))
            if squared < self.tolerance ** 2:
                return q
            errors.append(squared)
            if k >= STALL_WINDOW and squared > STALL_RATIO ** 2 * errors[k - STALL_WINDOW]:
                return None
            jac = pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL)
            step = jac.T @ np.linalg.solve(jac @ jac.T + self.damping * eye, error)
            q = np.clip(q + step, self.lower, self.upper)
        return None

    def solve(self, target: Pose, seed: Conf | None = None, restarts: int = 20,
              accept: Callable[[Conf], bool] | None = None) -> Conf | None:
        """A configuration putting the tool at ``target`` (world frame), or None.

        Starts from ``seed`` when given, then from random configurations. With ``accept``, a
        solution it turns down (an arm in collision) counts as a failed restart and the next
        restart goes on; :attr:`rejected` then says how many were turned down.
        """
        self.calls += 1
        self.rejected = 0
        began = time.perf_counter()
        try:
            return self._solve(target, seed, restarts, accept)
        finally:
            self.seconds.append(time.perf_counter() - began)

    def _solve(self, target: Pose, seed: Conf | None, restarts: int,
               accept: Callable[[Conf], bool] | None = None) -> Conf | None:
        local = self.base_inverse * target
        goal = pin.SE3(local.matrix())
        starts = [seed.array()] if seed is not None else []
        for attempt in range(restarts + len(starts)):
            q0 = starts[attempt] if attempt < len(starts) else self.rng.uniform(self.lower, self.upper)
            q = self._descend(np.array(q0, dtype=float), goal)
            if q is not None:
                conf = Conf.of(q)
                if accept is not None and not accept(conf):
                    self.rejected += 1
                    continue
                self.solved += 1
                return conf
        return None
