"""An independent simulator of blocks2d plans: kinematics, overlaps and regions, checked step by step."""
from __future__ import annotations

import numpy as np

HEIGHT = 1.0


class PlanError(AssertionError):
    pass


def simulate(plan, init_poses: dict[str, np.ndarray], widths: dict[str, float], start_conf: np.ndarray):
    """Run ``plan``; returns the final block poses. Raises PlanError at the first bad step."""
    poses = {b: np.asarray(p, float) for b, p in init_poses.items()}
    conf = np.asarray(start_conf, float)
    held = None  # (block, grasp)
    last_was_move = False
    for i, step in enumerate(plan):
        where = f"step {i + 1} {step}"
        if step.action == "move":
            q1, traj, q2 = (np.asarray(a, float) for a in step.args)
            if last_was_move:
                raise PlanError(f"{where}: two moves in a row")
            if not np.allclose(q1, conf) or not np.allclose(traj[0], q1) or not np.allclose(traj[-1], q2):
                raise PlanError(f"{where}: trajectory does not start at the conf or end at its target")
            for a, b in zip(traj[:-1], traj[1:]):
                if not (np.isclose(a[0], b[0]) or np.isclose(a[1], b[1])):
                    raise PlanError(f"{where}: a trajectory segment is not axis-aligned")
            conf = q2
            last_was_move = True
            continue
        last_was_move = False
        block, pose, grasp, q = step.args[0], *(np.asarray(a, float) for a in step.args[1:])
        if not np.allclose(conf, q) or not np.allclose(pose, q + grasp):
            raise PlanError(f"{where}: kinematics do not hold (pose != conf + grasp, or robot elsewhere)")
        if step.action == "pick":
            if held is not None or block not in poses or not np.allclose(poses[block], pose):
                raise PlanError(f"{where}: cannot pick")
            if not np.isclose(grasp[1], -HEIGHT):
                raise PlanError(f"{where}: not a top grasp")
            del poses[block]
            held = (block, grasp)
        elif step.action == "place":
            if held is None or held[0] != block or not np.allclose(held[1], grasp):
                raise PlanError(f"{where}: not holding {block} with this grasp")
            if not np.isclose(pose[1], 0.0):
                raise PlanError(f"{where}: the block is not put on the table")
            lo, hi = pose[0] - widths[block] / 2, pose[0] + widths[block] / 2
            for other, p in poses.items():
                olo, ohi = p[0] - widths[other] / 2, p[0] + widths[other] / 2
                if hi > olo + 1e-9 and ohi > lo + 1e-9:
                    raise PlanError(f"{where}: {block} overlaps {other}")
            poses[block] = pose
            held = None
        else:
            raise PlanError(f"{where}: unknown action")
    return poses, held


def inside(pose, width, region) -> bool:
    lo, hi = region
    return lo - 1e-9 <= pose[0] - width / 2 and pose[0] + width / 2 <= hi + 1e-9
