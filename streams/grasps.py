"""Top and side grasps of boxes and cylinders, as the object's pose in the tool frame.

The tool frame's z axis points into the object and the fingers close along its
y axis, so a grasp is possible when the box's width across the fingers is
below the gripper's opening. Every grasp has a lift: the pre-grasp tool pose
is the grasp tool pose raised by ``lift`` metres (the approach and retreat).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tamp.streams.geometry import Pose, matrix_quat
from tamp.streams.robot import MAX_OPENING

CLEARANCE = 0.008  # the fingers' margin on the box's width
FINGERTIP_REACH = 0.013  # how far the fingertips reach past the grasp target (measured: 12.6 mm)
SURFACE_GAP = 0.005  # ...and how far above what the object stands on they stay, in a top grasp


@dataclass(frozen=True)
class Grasp:
    """How ``body`` is held: ``tool_from_object`` and the vertical ``lift`` of the approach."""

    body: str
    kind: str  # "top" or "side"
    tool_from_object: Pose
    lift: float = 0.1

    def tool_pose(self, object_pose: Pose) -> Pose:
        """Where the tool is when the object is at ``object_pose`` and held this way."""
        return object_pose * self.tool_from_object.inverse()

    def approach_pose(self, object_pose: Pose) -> Pose:
        """The pre-grasp tool pose: the grasp pose raised by ``lift``."""
        return Pose.of((0.0, 0.0, self.lift)) * self.tool_pose(object_pose)

    def to_json(self) -> dict:
        """The body, the kind and the tool-from-object pose."""
        return {"body": self.body, "kind": self.kind, "tool_from_object": self.tool_from_object.to_json()}

    def __str__(self) -> str:
        x, y, z = self.tool_from_object.position
        return f"{self.kind}-grasp({self.body} {x:.2f} {y:.2f} {z:.2f} yaw {math.degrees(self.tool_from_object.yaw()):.0f})"


def grasp_from_axes(body: str, kind: str, x_axis, y_axis, z_axis, origin, lift: float) -> Grasp:
    """The grasp whose tool frame, in the object's frame, has these axes (z into the object, y
    the fingers' closing line) and its origin at ``origin``."""
    rot = np.column_stack([x_axis, y_axis, z_axis])
    object_from_tool = Pose.of(origin, matrix_quat(rot))
    return Grasp(body, kind, object_from_tool.inverse(), lift)


def top_grasps(body: str, size: tuple[float, float, float], depth: float = 0.03, lift: float = 0.1) -> list[Grasp]:
    """Grasps from above, fingers across the box's x or y side (four yaws), ``depth`` below the top
    (at most halfway down), and high enough that the fingertips stay clear of what the box stands
    on: a Lego brick 25 mm tall is held 5.5 mm above its centre, not at it."""
    sx, sy, sz = size
    z_axis = np.array([0.0, 0.0, -1.0])
    height = max(sz / 2 - min(depth, sz / 2), -sz / 2 + FINGERTIP_REACH + SURFACE_GAP)
    origin = np.array([0.0, 0.0, min(height, sz / 2)])
    grasps = []
    for k in range(4):
        angle = k * math.pi / 2
        y_axis = np.array([math.cos(angle), math.sin(angle), 0.0])
        width = sx if k % 2 == 0 else sy
        if width > MAX_OPENING - CLEARANCE:
            continue
        grasps.append(grasp_from_axes(body, "top", np.cross(y_axis, z_axis), y_axis, z_axis, origin, lift))
    return grasps


def side_grasps(body: str, size: tuple[float, float, float], height: float = 0.0, depth: float = 0.02,
                lift: float = 0.1) -> list[Grasp]:
    """Grasps from each of the four sides of a box at ``height`` above the centre, in both wrist rolls."""
    sx, sy, sz = size
    grasps = []
    for k in range(4):
        extent = sx if k % 2 == 0 else sy
        width = sy if k % 2 == 0 else sx
        grasps += _side(body, k * math.pi / 2, extent, width, height, depth, lift)
    return grasps


def cylinder_side_grasps(body: str, diameter: float, height: float = 0.0, depth: float = 0.02, lift: float = 0.1,
                         yaws: int = 8) -> list[Grasp]:
    """Grasps of an upright cylinder from ``yaws`` directions evenly around its axis, at ``height``
    above its centre, in both wrist rolls: the fingers close across the diameter from any side."""
    grasps = []
    for k in range(yaws):
        grasps += _side(body, 2 * math.pi * k / yaws, diameter, diameter, height, depth, lift)
    return grasps


def _side(body: str, angle: float, extent: float, width: float, height: float, depth: float,
          lift: float) -> list[Grasp]:
    """The two side grasps (wrist rolls) approaching horizontally along ``angle``: ``extent`` deep
    along the approach, ``width`` across the fingers (none if it exceeds the opening)."""
    if width > MAX_OPENING - CLEARANCE:
        return []
    towards = np.array([math.cos(angle), math.sin(angle), 0.0])  # from the gripper into the body
    origin = -towards * (extent / 2 - min(depth, extent / 2)) + np.array([0.0, 0.0, height])
    y_axis = np.array([-towards[1], towards[0], 0.0])
    return [grasp_from_axes(body, "side", np.cross(roll * y_axis, towards), roll * y_axis, towards, origin, lift)
            for roll in (1.0, -1.0)]
