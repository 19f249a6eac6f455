"""An independent simulator of PDDLStream continuous_tamp plans, written from the example's
geometry (not from tamp's or the problem's stream code): robots carry blocks by suction; every
step is checked against the state it runs in, and the goal at the end."""
from __future__ import annotations

import numpy as np

WIDTH = 2.0          # blocks are 2 wide
CARRY_Y = 5.0        # the gripper travels at this height
GRASP_Y = -2.5       # a block hangs 2.5 below the suction point


class PlanError(AssertionError):
    pass


def overlaps(x1: float, x2: float) -> bool:
    """Closed intervals of width 2 centred at x1, x2 touch or overlap."""
    return abs(x1 - x2) <= WIDTH + 1e-9


def simulate(plan, poses: dict, confs: dict) -> tuple[dict, dict, dict]:
    """Run ``plan`` from block ``poses`` and robot ``confs``; returns (poses, confs, held)."""
    poses = {b.lower(): np.asarray(p, float) for b, p in poses.items()}
    confs = {r.lower(): np.asarray(q, float) for r, q in confs.items()}
    held: dict[str, tuple[str, np.ndarray]] = {}
    moved_since_manipulation: dict[str, bool] = {r: True for r in confs}
    for i, step in enumerate(plan):
        where = f"step {i + 1} ({step.action})"
        robot = step.args[0].lower()
        if robot not in confs:
            raise PlanError(f"{where}: unknown robot {robot}")
        if step.action == "move":
            q1, traj, q2 = np.asarray(step.args[1], float), [np.asarray(w, float) for w in step.args[2]], \
                np.asarray(step.args[3], float)
            if not moved_since_manipulation[robot]:
                raise PlanError(f"{where}: two moves without a pick or place between them")
            if not np.allclose(q1, confs[robot]) or not np.allclose(traj[0], q1) or not np.allclose(traj[-1], q2):
                raise PlanError(f"{where}: the trajectory does not join the robot's conf to its target")
            for a, b in zip(traj, traj[1:]):
                if not (np.isclose(a[0], b[0]) or np.isclose(a[1], b[1])):
                    raise PlanError(f"{where}: a trajectory segment is not axis-aligned")
            confs[robot] = q2
            moved_since_manipulation[robot] = False
            continue
        block, pose, grasp, q = step.args[1].lower(), *(np.asarray(a, float) for a in step.args[2:])
        if not np.allclose(q, confs[robot]):
            raise PlanError(f"{where}: the robot is not at the step's conf")
        if not np.isclose(grasp[1], GRASP_Y) or not np.isclose(grasp[0], 0.0):
            raise PlanError(f"{where}: not a top suction grasp")
        if not np.allclose(q, [pose[0], pose[1] + CARRY_Y]):
            raise PlanError(f"{where}: the conf is not above the block at the carry height")
        if step.action == "pick":
            if robot in held or block not in poses or not np.allclose(poses[block], pose):
                raise PlanError(f"{where}: {block} is not at that pose, or the hand is full")
            del poses[block]
            held[robot] = (block, grasp)
        elif step.action == "place":
            if held.get(robot, (None,))[0] != block or not np.allclose(held[robot][1], grasp):
                raise PlanError(f"{where}: {robot} does not hold {block} with this grasp")
            if not np.isclose(pose[1], 0.0):
                raise PlanError(f"{where}: {block} is not put on the ground")
            for other, p in poses.items():
                if overlaps(pose[0], p[0]):
                    raise PlanError(f"{where}: {block} at x={pose[0]:.3f} collides with {other} at x={p[0]:.3f}")
            poses[block] = pose
            del held[robot]
        else:
            raise PlanError(f"{where}: unknown action")
        moved_since_manipulation[robot] = True
    return poses, confs, held


def inside(pose, region) -> bool:
    return region[0] - 1e-9 <= pose[0] - WIDTH / 2 and pose[0] + WIDTH / 2 <= region[1] + 1e-9
