"""More of PDDLStream's own examples, their domain.pddl and stream.pddl read unchanged from
``../shared/pddlstream`` (GPL-3.0: never copied here), solved with tamp's problem.py for each;
every plan is replayed here by rules written from the examples' descriptions, not by tamp."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tamp.api import solve
from tamp.loading import load
from tamp.status import Status
from tests.conftest import PDDLSTREAM

HERE = Path(__file__).resolve().parent
pytestmark = pytest.mark.skipif(not (PDDLSTREAM / "discrete_tamp").exists(), reason="shared/pddlstream not present")


def load_example(example: str, folder: str, name: str | None = None, seed: int = 0):
    return load(domain=PDDLSTREAM / example / "domain.pddl", stream=PDDLSTREAM / example / "stream.pddl",
                problem=HERE / folder / "problem.py", name=name, seed=seed)


# -- discrete_tamp: a row of cells, a gripper that holds a block where it stands --------------
SHIFT = {  # problem -> (blocks, goal cells, the least cost: moves' L1 lengths + 1 per pick or place)
    "shift_one": (2, {"b0": (1, 0)}, 10.0),
    "shift_all": (2, {"b0": (1, 0), "b1": (2, 0)}, 10.0),
    "shift_one_6": (6, {"b0": (1, 0)}, 18.0),
    "shift_all_4": (4, {"b0": (1, 0), "b1": (2, 0), "b2": (3, 0), "b3": (4, 0)}, 22.0),
}


def replay_discrete(plan, blocks: int) -> tuple[dict, float]:
    poses = {f"b{i}": (i, 0) for i in range(blocks)}
    conf, held, cost, can_move = (0, -1), None, 0.0, True
    for i, step in enumerate(plan):
        where = f"step {i + 1} {step.action}{step.args}"
        if step.action == "move":
            q1, q2 = step.args
            assert can_move and tuple(q1) == conf, f"{where}: not from the gripper, or a second move in a row"
            point = (100, 100) if q2 == "q100" else tuple(q2)
            cost += abs(point[0] - conf[0]) + abs(point[1] - conf[1])
            conf, can_move = point, False
        elif step.action == "pick":
            block, pose, q = step.args
            assert held is None and poses.get(block) == tuple(pose) == tuple(q) == conf, f"{where}: cannot pick"
            held, can_move = block, True
            del poses[block]
            cost += 1
        else:
            block, pose, q = step.args
            assert held == block and tuple(pose) == tuple(q) == conf, f"{where}: cannot place"
            assert tuple(pose) not in poses.values(), f"{where}: the cell is taken"
            poses[block], held, can_move = tuple(pose), None, True
            cost += 1
    assert held is None
    return poses, cost


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
@pytest.mark.parametrize("name", sorted(SHIFT))
def test_discrete_tamp_plans_are_valid_and_cheapest(name: str, algorithm: str) -> None:
    blocks, goal, least = SHIFT[name]
    solution = solve(load_example("discrete_tamp", "discrete_tamp", name), algorithm=algorithm, max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    poses, cost = replay_discrete(solution.plan, blocks)
    assert all(poses[b] == cell for b, cell in goal.items())
    assert solution.cost == pytest.approx(cost) == pytest.approx(least)


# -- motion: a roadmap in the unit square ---------------------------------------------------
def on_obstacle(q) -> bool:
    return 0.4 <= q[0] <= 0.6 and 0.4 <= q[1] <= 0.6


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_motion_roadmap_plans_reach_green_around_the_obstacle(seed: int) -> None:
    """PDDLStream runs this example with its incremental algorithm; so does this test (the
    optimistic ones do not solve it within a minute yet: every untested pair of samples looks
    connected to them)."""
    solution = solve(load_example("motion", "motion", seed=seed), algorithm="incremental", max_time=60, seed=seed)
    assert solution.status is Status.SOLVED, solution.message
    conf, length = np.zeros(2), 0.0
    for i, step in enumerate(solution.plan):
        q1, q2 = (np.asarray(q, float) for q in step.args)
        assert step.action == "move" and np.array_equal(q1, conf), f"step {i + 1} does not start at the robot"
        step_length = float(np.linalg.norm(q2 - q1))
        assert step_length <= 0.25 + 1e-9, f"step {i + 1} is {step_length:.3f} long"
        assert not any(on_obstacle(q1 + t * (q2 - q1)) for t in np.linspace(0, 1, 500)), f"step {i + 1} hits"
        conf, length = q2, length + step_length
    assert 0.6 <= conf[0] <= 1.0 and 0.6 <= conf[1] <= 1.0, "the robot does not end in green"
    assert solution.cost == pytest.approx(length)


# -- advanced/fluent: a fluent stream that gives nothing in the start state ------------------
@pytest.mark.parametrize("algorithm", ["adaptive", "focused"])
def test_fluent_stream_that_fails_in_the_start_state_is_planned_around(algorithm: str) -> None:
    """sample-pickable(b1) gives nothing while b2 stands on the table: the search must not keep
    proposing to pick b1 first (before, 28,000 iterations in 20 s without a plan)."""
    solution = solve(load_example("advanced_fluent", "advanced_fluent"), algorithm=algorithm, max_time=30)
    assert solution.status is Status.SOLVED, solution.message
    on_table, held, clean, cooked = {"b1", "b2"}, set(), False, False
    for i, step in enumerate(solution.plan):
        block = step.args[0]
        if step.action == "pick":
            assert block in on_table and not (block != "b2" and "b2" in on_table), f"step {i + 1}: not pickable"
            on_table.discard(block)
            held.add(block)
        elif step.action == "clean":
            assert block in held
            clean = True
        else:
            assert block in held and clean, f"step {i + 1}: cooks a dirty or unheld block"
            cooked, clean = True, False
    assert clean and cooked
    assert [s.action for s in solution.plan] == ["pick", "pick", "clean", "cook", "clean"]


# -- continuous_tamp/rmmp: modes and whole configurations as values ------------------------
RMMP_START = {"tight": {"A": (0.0, 0.0), "B": (-3.0, 0.0)}, "blocked": {"A": (0.0, 0.0), "B": (7.5, 0.0)}}
RMMP_GOAL = {"tight": ("A", "B"), "blocked": ("A",)}  # blocks that must end standing in red [5, 10]
ABOVE = 2.5  # the gripper's height above a block it holds or reaches (block 2 tall, suction 1)


def replay_rmmp(plan, start: dict) -> dict:
    """The blocks' standing poses after ``plan``; a mode is ((block, where, frame), ...)."""
    mode = tuple((b, p, None) for b, p in sorted(start.items()))
    conf = (("r0", (-5.0, 6.0)),) + tuple(sorted(start.items()))
    for i, step in enumerate(plan):
        where = f"step {i + 1} {step.action}"
        if step.action == "move":
            m, q1, q2, path = step.args
            assert m == mode and q1 == conf and tuple(path) == (q1, q2), f"{where}: not from the state"
            robot = dict(q2)["r0"]
            for b, w, frame in mode:
                expect = (robot[0], robot[1] - ABOVE) if frame == "r0" else w
                assert dict(q2)[b] == pytest.approx(expect), f"{where}: block {b} is not where its mode says"
            conf = q2
        else:
            m1, m2, q = step.args
            assert m1 == mode and q == conf, f"{where}: not from the state"
            changed = [(a, b) for a, b in zip(m1, m2) if a != b]
            assert len(changed) == 1, f"{where}: {len(changed)} blocks change"
            (block, w1, f1), (_, w2, f2) = changed[0]
            robot = dict(q)["r0"]
            pose = w1 if f1 is None else w2
            assert {f1, f2} == {None, "r0"} and robot == pytest.approx((pose[0], pose[1] + ABOVE)), where
            if f2 is None:  # a place: on the ground, inside the table [-10, 10], clear of the others
                assert pose[1] == 0.0 and -9.0 <= pose[0] <= 9.0, f"{where}: {block} off the table"
                others = [w for b, w, f in m2 if f is None and b != block]
                assert all(abs(pose[0] - o[0]) > 2.0 for o in others), f"{where}: {block} overlaps"
            mode = m2
    assert not [b for b, _, f in mode if f == "r0"], "the plan ends holding a block"
    return {b: w for b, w, _ in mode}


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
@pytest.mark.parametrize("name", sorted(RMMP_START))
def test_rmmp_mode_graph_plans_put_the_blocks_in_red(name: str, algorithm: str) -> None:
    solution = solve(load_example("continuous_tamp_rmmp", "continuous_tamp_rmmp", name), algorithm=algorithm,
                     max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    poses = replay_rmmp(solution.plan, RMMP_START[name])
    assert all(5.0 <= poses[b][0] - 1.0 and poses[b][0] + 1.0 <= 10.0 for b in RMMP_GOAL[name])
    assert len(solution.plan) == 8  # two picks and two places, each after a move: the shortest


# -- discrete_tamp/push: blocks pushed one cell at a time ----------------------------------
@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
def test_push_plans_clear_the_way_and_come_back(algorithm: str) -> None:
    """b1 stands on cell 1, between b0 (cell 0) and b0's goal (cell 2): it is pushed out of the
    way first. The adaptive and focused algorithms called this problem unsolvable before."""
    solution = solve(load_example("discrete_tamp_push", "discrete_tamp_push"), algorithm=algorithm, max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    poses, conf, cost, can_move = {"b0": (0, 0), "b1": (1, 0)}, (0, -5), 0.0, True
    for i, step in enumerate(solution.plan):
        where = f"step {i + 1} {step.action}{step.args}"
        if step.action == "move":
            q1, q2 = step.args
            assert can_move and tuple(q1) == conf, f"{where}: not from the gripper, or two moves in a row"
            can_move = False
        else:
            block, p1, q1, p2, q2 = step.args
            assert tuple(q1) == conf == tuple(p1) == poses[block], f"{where}: the gripper is not at the block"
            assert abs(p2[0] - p1[0]) + abs(p2[1] - p1[1]) == 1 and tuple(q2) == tuple(p2), f"{where}: not one cell"
            assert tuple(p2) not in poses.values(), f"{where}: the cell is taken"
            poses[block], can_move = tuple(p2), True
        cost += abs(q2[0] - q1[0]) + abs(q2[1] - q1[1])
        conf = tuple(q2)
    assert poses["b0"] == (2, 0) and conf == (0, -5)
    assert solution.cost == pytest.approx(cost) == pytest.approx(20.0)
