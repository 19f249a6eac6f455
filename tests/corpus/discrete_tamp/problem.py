"""PDDLStream's ``discrete_tamp`` problems, built for tamp (the domain and stream files stay in
``../shared/pddlstream/discrete_tamp``, unchanged)::

    tamp solve ../shared/pddlstream/discrete_tamp/domain.pddl ../shared/pddlstream/discrete_tamp/stream.pddl \\
               tests/corpus/discrete_tamp/problem.py --problem shift_all

A row of cells: block ``bI`` starts at cell ``I`` (poses ``(x, 0)``), the gripper at ``(0, -1)``.
``shift_one``: b0 to cell 1; ``shift_all``: every block one cell right (the last one first).
The gripper holds a block where it stands (grasp offset 0); a move costs its L1 length, a pick
or a place 1. The domain names a constant ``q100`` (a parking conf, ``(100, 100)``): it is a
conf here too, a symbol that the cost function reads as that point. What is written after
PDDLStream's ``examples/discrete_tamp/primitives.py``: the sizes, the start and the goals; the
functions are tamp's own.
"""
import numpy as np

START_CONF = (0, -1)
PARKING = {"q100": (100, 100)}


def point(q):
    """A conf or pose as an array (the constant ``q100`` by its point)."""
    return np.array(PARKING.get(q, q), dtype=float)


def build(n_blocks: int, n_poses: int, shift_all: bool):
    blocks = [f"b{i}" for i in range(n_blocks)]
    cells = [(x, 0) for x in range(n_poses)]
    start = dict(zip(blocks, cells))
    goal_poses = dict(zip(blocks, cells[1:])) if shift_all else {blocks[0]: cells[1]}
    free = cells[n_blocks + 1:] if shift_all else cells[n_blocks:]  # the cells sample-pose offers

    def sample_pose():
        for cell in free:
            yield (cell,)

    def inverse_kinematics(pose):
        yield (tuple(pose),)  # the gripper stands on the block's cell

    def test_cfree(p1, p2):
        return bool(np.abs(point(p1) - point(p2)).sum() > 1e-3)

    def distance(q1, q2):
        return float(np.abs(point(q2) - point(q1)).sum())

    init = [("CanMove",), ("HandEmpty",), ("Conf", "q100"), ("Conf", START_CONF), ("AtConf", START_CONF)]
    init += [("Block", b) for b in blocks]
    init += [("Pose", p) for p in sorted(set(start.values()) | set(goal_poses.values()))]
    init += [("AtPose", b, p) for b, p in start.items()]
    goal = ("and",) + tuple(("AtPose", b, p) for b, p in goal_poses.items())
    streams = {"sample-pose": sample_pose, "inverse-kinematics": inverse_kinematics,
               "test-cfree": test_cfree, "Distance": distance}
    return {"init": init, "goal": goal, "streams": streams}


problems = {
    "shift_one": lambda: build(2, 9, False),
    "shift_all": lambda: build(2, 9, True),
    "shift_one_6": lambda: build(6, 12, False),
    "shift_all_4": lambda: build(4, 12, True),
}
default = "shift_one"
