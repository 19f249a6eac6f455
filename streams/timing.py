"""Time a joint-space path within the arm's velocity and acceleration limits, with TOPP-RA.

A planned path is a polyline of configurations. :func:`time_path` samples it
densely (every :data:`STEP` rad at most, so the timed waypoints lie on the same
segments the collision checker checked), fits TOPP-RA's spline through those
waypoints, and computes the time-optimal parameterization under the joint
velocity and acceleration limits (scaled down for a margin), at rest
at both ends. The result is each waypoint's ``time_from_start``.
:func:`timing_problems` checks a timed path independently, by finite differences.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
import toppra as ta
import toppra.algorithm as ta_algorithm
import toppra.constraint as ta_constraint

from tamp.errors import TampError
from tamp.streams.robot import Conf, JointLimits

STEP = 0.05  # rad: the largest joint change between two timed waypoints
MIN_WAYPOINTS = 16  # a short path is still cut this fine: the ends at rest need grid points between them
RETRY_SCALES = (0.97, 0.85, 0.7, 0.5, 0.35)  # the shares of each limit a timing uses, tried in turn
TOLERANCE = 0.02  # the check accepts limits exceeded by this share (finite differences of a spline's samples)
ta.setup_logging("WARNING")


@dataclass(frozen=True)
class TimedPath:
    """Waypoints with the time each is reached (seconds from the start; the arm rests at both ends)."""

    waypoints: tuple[Conf, ...]
    times: tuple[float, ...]

    @property
    def duration(self) -> float:
        """Seconds from the first waypoint to the last."""
        return self.times[-1] if self.times else 0.0


def densify(path: Sequence[Conf], step: float = STEP) -> np.ndarray:
    """The polyline ``path`` as waypoints no more than ``step`` rad apart in any joint."""
    qs = [np.asarray(q.values, dtype=float) for q in path]
    out = [qs[0]]
    for a, b in zip(qs[:-1], qs[1:]):
        n = max(1, int(np.ceil(np.abs(b - a).max() / step)))
        out += [a + (b - a) * k / n for k in range(1, n)] + [b]  # the corners exactly
    return np.array(out)


def time_path(path: Sequence[Conf], limits: JointLimits) -> TimedPath:
    """The time-optimal timing of ``path`` within ``limits``' velocities and accelerations.

    TOPP-RA times the spline through the waypoints; the waypoints' own finite differences can
    exceed the limits slightly where the path turns sharply, so the timing is checked with
    :func:`timing_problems` and, if it fails, redone with the limits scaled down (the first of
    :data:`RETRY_SCALES` that passes)."""
    timed = None
    for scale in RETRY_SCALES:
        timed = _time_path(path, limits, scale)
        if not timing_problems(timed, limits):
            return timed
    return timed  # the replay reports what is still wrong


def _time_path(path: Sequence[Conf], limits: JointLimits, scale: float) -> TimedPath:
    if not path:
        raise TampError("cannot time an empty path")
    spans = [float(np.abs(np.subtract(b.values, a.values)).max()) for a, b in zip(path[:-1], path[1:])]
    dense = densify(path, min(STEP, max(sum(spans), 1e-9) / MIN_WAYPOINTS))
    keep = np.concatenate([[True], np.linalg.norm(np.diff(dense, axis=0), axis=1) > 1e-9])
    dense = dense[keep]
    if len(dense) < 2:
        return TimedPath((path[0],), (0.0,))
    ss = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))])
    velocity = scale * np.asarray(limits.velocity, dtype=float)
    acceleration = scale * np.asarray(limits.acceleration, dtype=float)
    spline = ta.SplineInterpolator(ss, dense, bc_type="clamped")
    constraints = [ta_constraint.JointVelocityConstraint(np.stack([-velocity, velocity], axis=1)),
                   ta_constraint.JointAccelerationConstraint(np.stack([-acceleration, acceleration], axis=1))]
    solver = ta_algorithm.TOPPRA(constraints, spline, gridpoints=ss, parametrizer="ParametrizeConstAccel")
    result = solver.compute_parameterization(0.0, 0.0)
    speed = None if result is None else result[1]
    if speed is None or np.any(~np.isfinite(speed)):
        raise TampError("TOPP-RA found no timing for the path", expected="a path inside the joint limits")
    speed = np.maximum(speed, 0.0)
    dt = 2 * np.diff(ss) / np.maximum(speed[:-1] + speed[1:], 1e-12)
    times = np.concatenate([[0.0], np.cumsum(dt)])
    return TimedPath(tuple(Conf.of(q) for q in dense[:-1]) + (path[-1],), tuple(float(t) for t in times))


def timing_problems(timed: TimedPath, limits: JointLimits, tolerance: float = TOLERANCE) -> list[str]:
    """What is wrong with ``timed`` under ``limits``: times that do not increase, segment
    velocities or accelerations (finite differences) over the limits. Empty: the timing is good."""
    problems: list[str] = []
    if len(timed.waypoints) != len(timed.times):
        return [f"{len(timed.waypoints)} waypoints but {len(timed.times)} times"]
    if len(timed.times) < 2:
        return []
    t = np.asarray(timed.times)
    q = np.array([w.values for w in timed.waypoints])
    dt = np.diff(t)
    if t[0] != 0.0 or np.any(dt <= 0):
        return ["time_from_start does not start at 0 and increase"]
    velocity = np.diff(q, axis=0) / dt[:, None]
    vmax = np.asarray(limits.velocity)
    over = np.abs(velocity) / vmax
    if over.max() > 1 + tolerance:
        i, j = np.unravel_index(np.argmax(over), over.shape)
        problems.append(f"joint {j + 1} moves at {abs(velocity[i, j]):.3f} rad/s over its limit {vmax[j]:.3f}")
    # accelerations between segment midpoints, with the rest at both ends
    mids = np.concatenate([[t[0]], (t[:-1] + t[1:]) / 2, [t[-1]]])
    rest = np.zeros((1, q.shape[1]))
    accel = np.diff(np.vstack([rest, velocity, rest]), axis=0) / np.diff(mids)[:, None]
    amax = np.asarray(limits.acceleration)
    over = np.abs(accel) / amax
    if over.max() > 1 + 4 * tolerance:
        i, j = np.unravel_index(np.argmax(over), over.shape)
        problems.append(f"joint {j + 1} accelerates at {abs(accel[i, j]):.2f} rad/s^2 over its limit {amax[j]:.2f}")
    return problems
