"""blocks2d problems: the samplers and the initial states.

The table is the x axis; a block's pose is the (x, y) of its bottom centre
(y = 0 on the table). The gripper's conf is the (x, y) of its tip; holding a
block with grasp g means pose = conf + g. Blocks are BLOCK_HEIGHT tall and
have their own widths. Regions are x intervals.

Pick a problem with ``tamp solve domains/blocks2d --problem NAME``:
``one`` (one block to red), ``blocked`` (the default: block b sits in red and
must be moved out before a goes in; red is 4 wide, the blocks 2) and ``tight``
(two blocks of width 2 into green, which is 5 wide) and ``clear`` (both blocks
into blue, 5 wide, where b sits in the middle and must make room).
"""
import random

import numpy as np

BLOCK_HEIGHT = 1.0
TRAVEL_HEIGHT = 5.0
REGIONS = {"table": (-10.0, 10.0), "red": (5.0, 9.0), "green": (-9.5, -4.5), "blue": (3.0, 8.0)}
WIDTHS = {"a": 2.0, "b": 2.0}


def interval(block, pose):
    half = WIDTHS[block] / 2
    return pose[0] - half, pose[0] + half


def sample_pose(block, region):
    """Uniform positions of ``block`` fully inside ``region`` (an infinite generator)."""
    lo, hi = REGIONS[region]
    half = WIDTHS[block] / 2
    if hi - lo < 2 * half:
        return
    while True:
        yield (np.array([random.uniform(lo + half, hi - half), 0.0]),)


def sample_grasp(block):
    yield (np.array([0.0, -BLOCK_HEIGHT]),)


def inverse_kinematics(block, pose, grasp):
    yield (pose - grasp,)


def plan_motion(q1, q2):
    """Straight up, across at the travel height, straight down."""
    path = np.array([q1, [q1[0], TRAVEL_HEIGHT], [q2[0], TRAVEL_HEIGHT], q2])
    yield (path,)


def collision_free(b1, p1, b2, p2):
    if b1 == b2:
        return True
    lo1, hi1 = interval(b1, p1)
    lo2, hi2 = interval(b2, p2)
    return hi1 <= lo2 or hi2 <= lo1


def in_region(block, pose, region):
    lo, hi = REGIONS[region]
    left, right = interval(block, pose)
    return lo <= left and right <= hi


def distance(q1, q2):
    return float(abs(TRAVEL_HEIGHT - q1[1]) + abs(q2[0] - q1[0]) + abs(TRAVEL_HEIGHT - q2[1]))


streams = {
    "s-pose": sample_pose,
    "s-grasp": sample_grasp,
    "s-ik": inverse_kinematics,
    "s-motion": plan_motion,
    "t-cfree": collision_free,
    "t-region": in_region,
    "Dist": distance,
}

objects = {"a": "block", "b": "block", "table": "region", "red": "region", "green": "region", "blue": "region"}
START = np.array([0.0, TRAVEL_HEIGHT])


def initial_state(poses):
    facts = [("Conf", START), ("AtConf", START), ("HandEmpty",), ("CanMove",)]
    for block, x in poses.items():
        pose = np.array([x, 0.0])
        facts += [("Pose", block, pose), ("AtPose", block, pose)]
    return facts


problems = {
    "one": {"init": initial_state({"a": -5.0}), "goal": ("In", "a", "red"),
            "objects": {"a": "block", "table": "region", "red": "region", "green": "region", "blue": "region"}},
    "blocked": {"init": initial_state({"a": -5.0, "b": 7.0}), "goal": ("In", "a", "red")},
    "tight": {"init": initial_state({"a": 0.0, "b": 3.0}), "goal": ("and", ("In", "a", "green"), ("In", "b", "green"))},
    "clear": {"init": initial_state({"a": -5.0, "b": 5.5}), "goal": ("and", ("In", "a", "blue"), ("In", "b", "blue"))},
}

def render(plan, path):
    """Draw a plan with matplotlib: the table, the regions, each block's start and end, the gripper's path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    colors = {"red": "#d62728", "green": "#2ca02c", "blue": "#1f77b4", "table": "#8c564b"}
    fig, ax = plt.subplots(figsize=(8, 3))
    lo, hi = REGIONS["table"]
    ax.add_patch(Rectangle((lo, -0.3), hi - lo, 0.3, color=colors["table"], alpha=0.4))
    for name, (a, b) in REGIONS.items():
        if name != "table":
            ax.add_patch(Rectangle((a, -0.25), b - a, 0.2, color=colors[name], alpha=0.6, label=name))
    poses = {}
    for step in plan:
        if step.action in ("pick", "place"):
            block, pose = step.args[0], step.args[1]
            poses.setdefault(block, []).append(np.asarray(pose, dtype=float))
        if step.action == "move":
            waypoints = np.asarray(step.args[1], dtype=float)
            ax.plot(waypoints[:, 0], waypoints[:, 1], color="gray", lw=1)
    for block, seen in poses.items():
        for i, pose in enumerate(seen[:1] + seen[-1:]):
            w = WIDTHS[block]
            ax.add_patch(Rectangle((pose[0] - w / 2, 0.0), w, BLOCK_HEIGHT, fill=i == 1, alpha=0.8 if i else 1.0,
                                   edgecolor="black", facecolor="#ff7f0e"))
            ax.text(pose[0], BLOCK_HEIGHT / 2, block, ha="center", va="center")
    ax.set_xlim(lo - 0.5, hi + 0.5)
    ax.set_ylim(-0.5, TRAVEL_HEIGHT + 0.5)
    ax.set_aspect("equal")
    ax.set_title(f"blocks2d plan: {len(plan)} steps (outline: start, filled: end)")
    ax.legend(loc="upper right", fontsize=7)
    fig.savefig(path, dpi=80, bbox_inches="tight")
    plt.close(fig)
    return str(path)


# the default problem
init = problems["blocked"]["init"]
goal = problems["blocked"]["goal"]
