"""Reusable robotics streams on PyBullet, Pinocchio and OMPL (installed as ``tamp.streams``).

:class:`World` owns a headless PyBullet client; :class:`Panda` is the arm;
:class:`PickPlaceStreams` provides placement, grasp, IK, motion and collision
streams for a problem.py; :func:`replay` checks a plan in a fresh copy of the
world; :func:`render_plan` draws it.
"""
from tamp.streams.collision import Attachment, CollisionChecker
from tamp.streams.execution import Move, Pick, Place, ReplayReport, execute, replay
from tamp.streams.geometry import Pose
from tamp.streams.grasps import Grasp, cylinder_side_grasps, side_grasps, top_grasps
from tamp.streams.kinematics import PandaIK
from tamp.streams.motion import MotionPlanner, Trajectory
from tamp.streams.primitives import PickPlaceStreams
from tamp.streams.render import Camera, render_plan
from tamp.streams.robot import Conf, Panda
from tamp.streams.world import Region, World

__all__ = ["Attachment", "Camera", "CollisionChecker", "Conf", "Grasp", "Move", "MotionPlanner", "Panda",
           "PandaIK", "Pick", "PickPlaceStreams", "Place", "Pose", "Region", "ReplayReport", "Trajectory",
           "World", "execute", "render_plan", "replay", "side_grasps", "top_grasps", "cylinder_side_grasps"]
