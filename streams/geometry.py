"""Rigid transforms as immutable values: positions and unit quaternions (x, y, z, w).

A :class:`Pose` is hashable and compared by value, so it can be a stream output
and a PDDL object. The math is plain NumPy, independent of any physics client.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def quat_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The Hamilton product a * b of quaternions in (x, y, z, w) order."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return np.array([
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ])


def quat_matrix(q: np.ndarray) -> np.ndarray:
    """The 3x3 rotation matrix of a unit quaternion (x, y, z, w)."""
    x, y, z, w = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def matrix_quat(m: np.ndarray) -> np.ndarray:
    """The unit quaternion (x, y, z, w) of a rotation matrix (w >= 0)."""
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, s / 4]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [s / 4, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 1] + m[1, 0]) / s, s / 4, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, s / 4, (m[1, 0] - m[0, 1]) / s]
    q = np.array(q)
    q /= np.linalg.norm(q)
    return -q if q[3] < 0 else q


def quat_from_euler(roll: float = 0.0, pitch: float = 0.0, yaw: float = 0.0) -> np.ndarray:
    """The quaternion of extrinsic x-y-z rotations (roll about x, then pitch about y, then yaw about z)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return np.array([
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    ])


@dataclass(frozen=True)
class Pose:
    """A rigid transform: ``position`` (metres) and ``quaternion`` (x, y, z, w)."""

    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    quaternion: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)

    @staticmethod
    def of(position, quaternion=(0.0, 0.0, 0.0, 1.0)) -> "Pose":
        """A pose from any sequences (arrays are converted to tuples of floats)."""
        q = np.asarray(quaternion, dtype=float)
        q = q / np.linalg.norm(q)
        return Pose(tuple(float(v) for v in position), tuple(float(v) for v in q))

    @staticmethod
    def from_xyz_yaw(x: float, y: float, z: float, yaw: float = 0.0) -> "Pose":
        """A pose at (x, y, z) turned by ``yaw`` about the vertical axis."""
        return Pose.of((x, y, z), quat_from_euler(yaw=yaw))

    @staticmethod
    def from_matrix(m: np.ndarray) -> "Pose":
        """A pose from a 4x4 homogeneous matrix."""
        return Pose.of(m[:3, 3], matrix_quat(m[:3, :3]))

    def matrix(self) -> np.ndarray:
        """The 4x4 homogeneous matrix."""
        m = np.eye(4)
        m[:3, :3] = quat_matrix(np.asarray(self.quaternion))
        m[:3, 3] = self.position
        return m

    def __mul__(self, other: "Pose") -> "Pose":
        """Composition: ``a * b`` is b expressed in a's parent frame."""
        rot = quat_matrix(np.asarray(self.quaternion))
        position = np.asarray(self.position) + rot @ np.asarray(other.position)
        return Pose.of(position, quat_multiply(np.asarray(self.quaternion), np.asarray(other.quaternion)))

    def inverse(self) -> "Pose":
        """The inverse transform."""
        q = np.asarray(self.quaternion)
        conj = np.array([-q[0], -q[1], -q[2], q[3]])
        return Pose.of(-(quat_matrix(conj) @ np.asarray(self.position)), conj)

    def yaw(self) -> float:
        """The rotation about the vertical axis (of the rotated x axis)."""
        m = quat_matrix(np.asarray(self.quaternion))
        return math.atan2(m[1, 0], m[0, 0])

    def distance(self, other: "Pose") -> tuple[float, float]:
        """(translation distance in metres, rotation angle in radians) between two poses."""
        d = float(np.linalg.norm(np.subtract(self.position, other.position)))
        dot = abs(float(np.dot(self.quaternion, other.quaternion)))
        return d, 2.0 * math.acos(min(1.0, dot))

    def to_json(self) -> dict:
        """``{"position": [...], "quaternion": [...]}``."""
        return {"position": list(self.position), "quaternion": list(self.quaternion)}

    def __str__(self) -> str:
        x, y, z = self.position
        return f"pose({x:.3f} {y:.3f} {z:.3f} yaw {math.degrees(self.yaw()):.0f})"
