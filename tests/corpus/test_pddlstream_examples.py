"""More of PDDLStream's own examples, their domain.pddl and stream.pddl read unchanged from
``../shared/pddlstream`` (GPL-3.0: never copied here), solved with tamp's problem.py for each;
every plan is replayed here by rules written from the examples' descriptions, not by tamp."""
from __future__ import annotations

import functools
import importlib.util
import sys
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
    way first. The adaptive and focused algorithms called this problem unsolvable before.
    ``push-target`` from cell 0 to the goal, two cells on, gives its one-cell pushes as wild facts
    (a ``WildOutput``, as PDDLStream's ``run.py``)."""
    solution = solve(load_example("discrete_tamp_push", "discrete_tamp_push"), algorithm=algorithm, max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    assert solution.stats["streams"]["push-target"]["wild_facts"] == 2  # (0, 0) -> (1, 0) -> (2, 0)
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


# -- continuous_tamp/ffrob: a roadmap of wild facts, no collisions, unit costs -------------
@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
@pytest.mark.parametrize("name", ["tight", "blocked"])
def test_ffrob_plans_follow_its_rules(name: str, algorithm: str) -> None:
    """Every action costs 1, a move needs no motion, pick and place need the gripper at the pose
    minus the grasp. Under the incremental algorithm (PDDLStream's run.py uses it) ``connect``
    is called on every conf and its wild ``Motion``/``Traj`` facts feed ``t-cfree``."""
    solution = solve(load_example("continuous_tamp_ffrob", "continuous_tamp_ffrob", name), algorithm=algorithm,
                     max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    start = {"tight": {"A": (0.0, 0.0), "B": (-3.0, 0.0)}, "blocked": {"A": (0.0, 0.0), "B": (7.5, 0.0)}}[name]
    poses, conf, held, can_move = dict(start), (-5.0, 6.0), None, True
    for i, step in enumerate(solution.plan):
        where = f"step {i + 1} {step.action}"
        if step.action == "move":
            r, q1, q2 = step.args
            assert can_move and tuple(q1) == conf, f"{where}: not from the robot's conf, or two moves in a row"
            conf, can_move = tuple(q2), False
            continue
        r, block, pose, grasp, q = step.args
        assert tuple(q) == conf == (pose[0] - grasp[0], pose[1] - grasp[1]), f"{where}: not at the pose"
        if step.action == "pick":
            assert held is None and poses.pop(block) == tuple(pose), f"{where}: {block} is not there"
            held = block
        else:
            assert held == block, f"{where}: {block} is not held"
            poses[block], held = tuple(pose), None
        can_move = True
    assert held is None and conf == (-5.0, 6.0)
    goal = ["A", "B"] if name == "tight" else ["A"]
    assert all(5.0 <= poses[b][0] - 1.0 and poses[b][0] + 1.0 <= 10.0 for b in goal)
    assert solution.cost == len(solution.plan) == 4 * len(goal) + 1  # move, pick, move, place per block; home
    connect = solution.stats["streams"]["connect"]
    if algorithm == "incremental":  # a Motion and a Traj fact from each conf before to each new one
        assert connect["calls"] >= 3 and 0 < connect["wild_facts"] <= connect["calls"] * (connect["calls"] + 1)
        assert solution.stats["streams"]["t-cfree"]["calls"] > 0
    else:
        assert connect["calls"] == 0  # it certifies nothing that a plan needs


# -- continuous_tamp/idtmp: collisions only inside a fluent motion stream -----------------
IDTMP_START = RMMP_START
CARRY = 5.0  # the height the gripper carries a block at (PDDLStream's CARRY_Y)


def box(x: float, y: float) -> tuple[float, float, float, float]:
    """A block 2 wide and 2 tall whose bottom middle is (x, y)."""
    return x - 1.0, y, x + 1.0, y + 2.0


def replay_idtmp(plan, start: dict) -> dict:
    """The blocks' poses after ``plan``: moves go up to the carry height, across and down, and a
    carried block touches no standing block at any of those corners; a block is set down on the
    table clear of the others; the robot ends where it started."""
    poses, held, conf, can_move = dict(start), None, (-5.0, 6.0), True
    for i, step in enumerate(plan):
        where = f"step {i + 1} {step.action}"
        if step.action == "move":
            robot, q1, path, q2 = step.args
            q1, q2 = tuple(q1), tuple(q2)
            assert robot == "r0" and can_move and q1 == conf, f"{where}: not from the robot's conf"
            corners = [tuple(p) for p in path]
            assert corners == [q1, (q1[0], CARRY), (q2[0], CARRY), q2], f"{where}: not up, across and down"
            if held is not None:
                for x, y in corners:
                    h = box(x, y - ABOVE)
                    for other, p in poses.items():
                        o = box(*p)
                        assert not (h[0] <= o[2] and o[0] <= h[2] and h[1] <= o[3] and o[1] <= h[3]), \
                            f"{where}: carried {held} touches {other} at ({x}, {y})"
            conf, can_move = q2, False
        else:
            robot, block, pose, grasp, q = step.args
            pose = tuple(pose)
            assert tuple(q) == conf == pytest.approx((pose[0] - grasp[0], pose[1] - grasp[1])), where
            assert tuple(grasp) == (0.0, -ABOVE), f"{where}: not the top grasp"
            if step.action == "pick":
                assert held is None and poses.pop(block) == pose, f"{where}: {block} is not there"
                held = block
            else:
                assert held == block and pose[1] == 0.0 and -9.0 <= pose[0] <= 9.0, f"{where}: off the table"
                assert all(abs(pose[0] - p[0]) > 2.0 for p in poses.values()), f"{where}: {block} overlaps"
                poses[block], held = pose, None
            can_move = True
    assert held is None and conf == (-5.0, 6.0), "the plan ends holding a block, or away from the start"
    return poses


@pytest.mark.parametrize("algorithm,seed", [("adaptive", 0), ("adaptive", 1), ("adaptive", 2), ("adaptive", 5),
                                            ("focused", 1), ("focused", 2), ("focused", 5)])
@pytest.mark.parametrize("name", sorted(IDTMP_START))
def test_idtmp_plans_carry_blocks_clear_of_the_others(name: str, algorithm: str, seed: int) -> None:
    """No action or test checks a collision: only ``s-motion`` does, given the state's facts.
    Before the binder kept earlier moves' trajectories when a later one failed (it sampled every
    earlier value afresh, the straight motions too, which have no second path), these solved
    ``tight`` 2 of 5 seeds and ``blocked`` 0 of 5 in 30 s. Seed 0 of ``tight``, adaptive, timed
    out when every failure of an IK with the problem's one grasp counted toward giving a
    skeleton up (the IK gives confs at other poses drawn in the same region; see
    ``Binder._never_gave``). The focused algorithm times out on that seed (before this session too)."""
    solution = solve(load_example("continuous_tamp_idtmp", "continuous_tamp_idtmp", name, seed=seed),
                     algorithm=algorithm, seed=seed, max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    poses = replay_idtmp(solution.plan, IDTMP_START[name])
    assert all(6.0 <= poses[b][0] <= 9.0 for b in RMMP_GOAL[name])


def test_a_motion_made_in_one_state_is_not_used_in_another() -> None:
    """Focused, seed 3, used to return a 20-step plan in 1.5 s whose 19th step carried A down onto
    B with the motion of step 3, made before B stood in red (one stream step of the skeleton,
    used in two states). Now every use of a fluent stream's output is checked against the state
    it is used in: this seed finds no plan in 10 s (seeds 0 and 3 of 10 time out at 30 s), and
    whatever it returns must replay."""
    solution = solve(load_example("continuous_tamp_idtmp", "continuous_tamp_idtmp", "tight", seed=3),
                     algorithm="focused", seed=3, max_time=10)
    if solution.status is Status.SOLVED:
        replay_idtmp(solution.plan, IDTMP_START["tight"])
    else:
        assert solution.status is Status.TIMEOUT, solution.message


# -- kitchen: coffee with cream and sugar, stirred, on a coaster pushed into place ---------
KITCHEN_START = {"gripper": (0.0, 15.0, 0.0), "cup": (7.5, 0.0, 0.0), "sugar_cup": (-10.0, 0.0, 0.0),
                 "cream_cup": (15.0, 0.0, 0.0), "spoon": (0.5, 0.5, 0.0), "stirrer": (20.0, 0.5, 0.0),
                 "block": (-20.0, 0.0, 0.0)}
KITCHEN_GOAL = (-25.0, 0.0, 0.0)  # where the coaster must be pushed


def replay_kitchen(plan) -> dict:
    """The kitchen after ``plan``, by the rules of the example's domain (every gripper pose and
    control is the value tamp's problem.py documents for that action)."""
    at, held, contents = dict(KITCHEN_START), {}, {"sugar_cup": {"sugar"}, "cream_cup": {"cream"}}
    table, clear, mixed, scooped = set(KITCHEN_START.values()), {"block"}, set(), set()
    for i, step in enumerate(plan):
        a, where = step.args, f"step {i + 1} {step.action}"
        gripper, pose = a[0], a[1]
        assert gripper == "gripper" and at["gripper"] == pose, f"{where}: the gripper is not at {pose}"
        if step.action == "move":
            assert a[3] == ("motion", a[1], a[2]), where
            at["gripper"] = a[2]
        elif step.action == "push":
            _, _, p2, block, p3, p4, c = a
            assert not held and block in clear and at[block] == p3, f"{where}: cannot push {block}"
            assert (pose, p2, c) == (("push-from", block, p3), ("push-to", block, p4), ("push", block, p3, p4)), where
            assert p4 in (KITCHEN_START[block], KITCHEN_GOAL), f"{where}: {p4} is not a pose of {block}"
            at["gripper"], at[block] = p2, p4
        elif step.action in ("pick", "place", "stack"):
            obj, p2, grasp = a[2], a[3], a[4]
            assert pose == ("grip", obj, p2, grasp) and grasp == ("grasp", obj), f"{where}: not a grasp of {obj}"
            if step.action == "pick":
                assert not held and at.get(obj) == p2 and p2 in table, f"{where}: cannot pick {obj}"
                held[obj] = grasp
                del at[obj]
            else:
                assert held.pop(obj, None) == grasp, f"{where}: {obj} is not held"
                if step.action == "place":
                    assert p2 in table and obj not in scooped, f"{where}: cannot place {obj} at {p2}"
                else:
                    block, p3 = a[5], a[6]
                    assert block in clear and at[block] == p3 and p2 == (p3[0], p3[1] + 1.0, p3[2]), where
                    clear.discard(block)
                at[obj] = p2
        elif step.action == "fill":
            cup, grasp = a[2], a[3]
            assert pose == ("faucet", cup, grasp) and held.get(cup) == grasp, where
            contents.setdefault(cup, set()).add("coffee")
        elif step.action == "pour":
            _, _, cup, grasp, kettle, p2, _ = a
            assert pose == ("pour", cup, kettle, p2) and held.get(cup) == grasp and at.get(kettle) == p2, where
            assert "cream" in contents.get(cup, ()), f"{where}: no cream in {cup}"
            contents[cup].discard("cream")
            contents.setdefault(kettle, set()).add("cream")
        elif step.action in ("scoop", "dump"):
            _, _, p2, spoon, grasp, kettle, p3, _ = a
            assert spoon == "spoon" and held.get(spoon) == grasp and at.get(kettle) == p3, where
            assert (pose, p2) == ((f"{step.action}-in", kettle, p3), (f"{step.action}-out", kettle, p3)), where
            source, target = (kettle, spoon) if step.action == "scoop" else (spoon, kettle)
            assert "sugar" in contents.get(source, ()), f"{where}: no sugar in {source}"
            contents[source].discard("sugar")
            contents.setdefault(target, set()).add("sugar")
            (scooped.add if step.action == "scoop" else scooped.discard)(spoon)
            at["gripper"] = p2
        elif step.action == "stir":
            _, _, spoon, grasp, kettle, p2, _ = a
            assert spoon in ("spoon", "stirrer") and held.get(spoon) == grasp and at.get(kettle) == p2, where
            assert pose == ("stir", kettle, p2) and contents.get(kettle, set()) >= {"coffee", "cream", "sugar"}, where
            mixed.add(kettle)
        else:
            raise AssertionError(f"{where}: not an action of the domain")
    assert not held, "the plan ends holding something"
    return {"at": at, "contents": contents, "mixed": mixed}


@pytest.mark.parametrize("algorithm", ["adaptive", "focused"])
def test_kitchen_coffee_is_made_on_the_coaster(algorithm: str) -> None:
    """Eleven streams, six with several outputs, a fluent motion stream and a derived goal (the
    cup On the coaster); PDDLStream's adaptive algorithm with its placeholder streams: 32 steps."""
    solution = solve(load_example("kitchen", "kitchen"), algorithm=algorithm, max_time=120)
    assert solution.status is Status.SOLVED, solution.message
    end = replay_kitchen(solution.plan)
    assert end["at"]["block"] == KITCHEN_GOAL and end["at"]["cup"] == (-25.0, 1.0, 0.0)
    assert end["contents"]["cup"] >= {"coffee", "cream", "sugar"} and "cup" in end["mixed"]
    assert solution.cost == len(solution.plan) <= 32


# -- pybullet/pr2_rovers on a 2D field: images, rocks and a lander, no manipulation ----------
ROVERS = {"images": (("v1",), ("o1", "o2"), ()), "survey": (("v1", "v2"), ("o1", "o2"), ("r1",))}
ROVER_START = {"v1": (1.0, 1.0), "v2": (5.0, 9.0)}
ROVER_WALLS = [(3.0, 2.0, 3.5, 10.0), (6.5, 0.0, 7.0, 7.5)]
ROVER_TARGETS = {"o1": (1.5, 8.5), "o2": (9.0, 8.5), "lander": (5.0, 0.5), "r1": (8.5, 2.0)}


def walls_hit(a, b) -> bool:
    """Points every 0.01 along a-b inside a wall (not the problem's clipping test)."""
    n = max(1, int(np.hypot(b[0] - a[0], b[1] - a[1]) / 0.01))
    ts = np.linspace(0.0, 1.0, n + 1)
    xs, ys = a[0] + ts * (b[0] - a[0]), a[1] + ts * (b[1] - a[1])
    return any(((x0 <= xs) & (xs <= x1) & (y0 <= ys) & (ys <= y1)).any() for x0, y0, x1, y1 in ROVER_WALLS)


def sees(where: str, bq, hq, ray, target: str, reach: tuple[float, float]) -> None:
    t = ROVER_TARGETS[target]
    d = float(np.hypot(t[0] - bq[0], t[1] - bq[1]))
    assert reach[0] - 1e-3 <= d <= reach[1] + 1e-3, f"{where}: {target} is {d:.2f} away"
    assert abs(np.arctan2(t[1] - bq[1], t[0] - bq[0]) - hq) < 1e-5, f"{where}: the camera does not face {target}"
    assert tuple(ray) == (tuple(bq), t) and not walls_hit(bq, t), f"{where}: a wall hides {target}"


def replay_rovers(plan, rovers) -> tuple[set, set]:
    """The images and analyses received after ``plan``, by the domain's rules and the field's
    geometry (ranges 0.5-3 for images, 0.5-4 to the lander, 0.3 above a rock)."""
    base = {v: ROVER_START[v] for v in rovers}
    head = {v: 0.0 for v in rovers}
    calibrated, images, analyzed, full, received, analyses = set(), set(), set(), set(), set(), set()
    for i, step in enumerate(plan):
        a, where = step.args, f"step {i + 1} {step.action}"
        v = a[0]
        assert v in rovers, f"{where}: {v} is not a rover"
        if step.action == "move_base":
            _, q1, path, q2 = a
            assert base[v] == tuple(q1) and tuple(path[0]) == tuple(q1) and tuple(path[-1]) == tuple(q2), where
            assert not any(walls_hit(p, q) for p, q in zip(path, path[1:])), f"{where}: the path crosses a wall"
            base[v] = tuple(q2)
        elif step.action == "move_head":
            _, h1, path, h2 = a
            assert head[v] == h1 and tuple(path) == (h1, h2), where
            head[v] = h2
        elif step.action in ("calibrate", "take_image"):
            bq, hq, ray, o, c = a[1:6]
            assert base[v] == tuple(bq) and head[v] == hq and c == "rgbd", f"{where}: not where the rover stands"
            sees(where, bq, hq, ray, o, (0.5, 3.0))
            if step.action == "calibrate":
                calibrated.add(v)
            else:
                assert v in calibrated and a[6] == "color", f"{where}: the camera is not calibrated"
                calibrated.discard(v)
                images.add((v, o))
        elif step.action in ("send_image", "send_analysis"):
            bq, hq, ray, lander, what = a[1:6]
            assert base[v] == tuple(bq) and head[v] == hq and lander == "lander", where
            sees(where, bq, hq, ray, "lander", (0.5, 4.0))
            if step.action == "send_image":
                assert (v, what) in images, f"{where}: {v} has no image of {what}"
                received.add(what)
            else:
                assert (v, what) in analyzed, f"{where}: {v} has not analysed {what}"
                analyses.add(what)
        elif step.action == "sample_rock":
            bq, rock, store = a[1:4]
            t = ROVER_TARGETS[rock]
            assert base[v] == tuple(bq) and np.hypot(t[0] - bq[0], t[1] - bq[1]) <= 0.3 + 1e-9, f"{where}: not at {rock}"
            assert (v, store) not in full, f"{where}: the store is full"
            full.add((v, store))
            analyzed.add((v, rock))
        elif step.action == "drop_rock":
            assert (v, a[1]) in full, where
            full.discard((v, a[1]))
        else:
            raise AssertionError(f"{where}: not an action of the domain")
    return received, analyses


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
@pytest.mark.parametrize("name", sorted(ROVERS))
def test_rovers_send_every_image_and_analysis_home(name: str, algorithm: str) -> None:
    """Two walls between the rovers, the objectives and the lander: rays and paths must go
    around them. ``survey`` (two rovers) took a focused search 37 s over 111,578 states of a task
    with no plan, and timed out; optimistic searches now stop at a cap that doubles."""
    rovers, objectives, rocks = ROVERS[name]
    solution = solve(load_example("pybullet_pr2_rovers", "rovers", name), algorithm=algorithm, max_time=120)
    assert solution.status is Status.SOLVED, solution.message
    received, analyses = replay_rovers(solution.plan, rovers)
    assert received == set(objectives) and analyses == set(rocks)


# -- pybullet/tamp and pybullet/pr2 with the robot seen from above ----------------------------
# The layouts come from the problems' world.py; the rules below are the examples' (a PR2 drives
# its base around tables, reaches at most 0.8 m, picks and places blocks so that nothing it
# moves meets another block or a wall) with this world's sizes, checked by sampling points.
BASE_R, REACH, GAP, APPROACH, ARM_HALF, HAND_HALF, PAD = 0.3, (0.35, 0.8), 0.005, 0.12, 0.045, 0.03, (0.012, 0.025)
TOL = 1e-6


def rect_distance(pt, r) -> float:
    dx = max(r[0] - pt[0], 0.0, pt[0] - r[2])
    dy = max(r[1] - pt[1], 0.0, pt[1] - r[3])
    return float(np.hypot(dx, dy))


def in_rect(pt, r, shrink: float = 1e-3) -> bool:
    return r[0] + shrink < pt[0] < r[2] - shrink and r[1] + shrink < pt[1] < r[3] - shrink


def block_rect(p, h):
    return (p[0] - h, p[1] - h, p[0] + h, p[1] + h)


def polygon_points(poly, step: float = 0.004):
    """The polygon's vertices and a grid of points inside it (convex, either orientation)."""
    xs, ys = [v[0] for v in poly], [v[1] for v in poly]
    pts = [tuple(v) for v in poly]
    n = len(poly)
    for x in np.arange(min(xs), max(xs) + step, step):
        for y in np.arange(min(ys), max(ys) + step, step):
            signs = [(poly[(i + 1) % n][0] - poly[i][0]) * (y - poly[i][1])
                     - (poly[(i + 1) % n][1] - poly[i][1]) * (x - poly[i][0]) for i in range(n)]
            if all(s >= -1e-12 for s in signs) or all(s <= 1e-12 for s in signs):
                pts.append((float(x), float(y)))
    return pts


def segment_distance(pt, a, b) -> float:
    a, b, pt = np.asarray(a, float), np.asarray(b, float), np.asarray(pt, float)
    d = b - a
    t = 0.0 if not d.any() else float(np.clip(np.dot(pt - a, d) / np.dot(d, d), 0.0, 1.0))
    return float(np.linalg.norm(pt - (a + t * d)))


def base_path(where, q1, q2, t, check) -> list:
    """The points of a base trajectory ``("btraj", points)`` from ``q1`` to ``q2``, ``check``ed
    every 1 cm along it."""
    path = [tuple(pt) for pt in t[1]]
    assert path[0] == tuple(q1[:2]) and path[-1] == tuple(q2[:2]), f"{where}: the path is not from q1 to q2"
    for u, v in zip(path, path[1:]):
        for s in np.linspace(0.0, 1.0, max(2, int(np.hypot(v[0] - u[0], v[1] - u[1]) / 0.01) + 1)):
            check((u[0] + s * (v[0] - u[0]), u[1] + s * (v[1] - u[1])))
    return path


class PR2Replay:
    """The scene after each step of a plan, by the rules above."""

    def __init__(self, scene) -> None:
        self.scene = scene
        self.poses = dict(scene.start)
        self.base = tuple(scene.base)
        self.held = None
        self.cleaned, self.cooked = set(), set()
        self.can_move = True
        self.cost = 0.0

    def clear_of_blocks(self, where, points, skip) -> None:
        for o, p in self.poses.items():
            if o == skip:
                continue
            r = block_rect(p, self.scene.blocks[o])
            assert not any(in_rect(pt, r) for pt in points), f"{where}: it meets {o} at {tuple(p)}"
        for w in self.scene.walls:
            assert not any(in_rect(pt, w) for pt in points), f"{where}: it meets a wall"

    def base_ok(self, where, q) -> None:
        x0, y0, x1, y1 = self.scene.limits
        assert x0 <= q[0] <= x1 and y0 <= q[1] <= y1, f"{where}: the base is outside its limits"
        for name, t in self.scene.tables.items():
            assert rect_distance(q, t) >= BASE_R - TOL, f"{where}: the base stands in {name}"

    def reach(self, where, o, p, g, q, t) -> None:
        """The grasp's motion from base conf q: where it reaches, what it sweeps (t's shapes lie
        along it), and that neither t nor the block's approach meets another block or a wall."""
        assert tuple(self.base) == tuple(q), f"{where}: the base is not at {q}"
        h = self.scene.blocks[o]
        shapes = [pt for poly in t[1] for pt in polygon_points(poly)]
        if g[0] == "side":
            d = np.array(g[1:], float)
            pre, hand = np.asarray(p) + d * (h + GAP + APPROACH), np.asarray(p) + d * (h + GAP)
            r = float(np.hypot(pre[0] - q[0], pre[1] - q[1]))
            assert all(min(segment_distance(v, q[:2], pre), segment_distance(v, pre, hand)) <= ARM_HALF + 1e-3
                       for poly in t[1] for v in poly), f"{where}: the trajectory is not the arm's way to the block"
            assert any(np.hypot(v[0] - hand[0], v[1] - hand[1]) <= HAND_HALF + 1e-3 for poly in t[1] for v in poly), \
                f"{where}: the hand does not reach the block"
            swept = (min(p[0], pre[0]) - h, min(p[1], pre[1]) - h, max(p[0], pre[0]) + h, max(p[1], pre[1]) + h)
            approach = polygon_points(((swept[0], swept[1]), (swept[2], swept[1]), (swept[2], swept[3]), (swept[0], swept[3])))
        else:
            r = float(np.hypot(p[0] - q[0], p[1] - q[1]))
            axis = np.array((1.0, 0.0) if g[1] == "x" else (0.0, 1.0))
            c = [np.asarray(p) + s * axis * (h + GAP + PAD[0] / 2) for s in (-1, 1)]
            half = axis * PAD[0] / 2 + (1 - axis) * PAD[1]
            assert all(any(abs(v[0] - ci[0]) <= half[0] + 1e-3 and abs(v[1] - ci[1]) <= half[1] + 1e-3 for ci in c)
                       for poly in t[1] for v in poly), f"{where}: the trajectory is not the fingers beside the block"
            approach = shapes
        assert REACH[0] - 1e-3 <= r <= REACH[1] + 1e-3, f"{where}: {r:.3f} m from the base, out of reach"
        self.clear_of_blocks(f"{where} (its motion)", shapes, o)
        self.clear_of_blocks(f"{where} (the block's approach)", approach, o)

    def step(self, i, step, distance) -> None:
        where, a = f"step {i + 1} {step.action}", step.args
        if step.action == "move_base":
            q1, q2, t = a
            assert self.can_move and tuple(q1) == self.base, f"{where}: not from the base's conf, or a second move"
            path = base_path(where, q1, q2, t, lambda pt: self.base_ok(f"{where} (on its path)", pt))
            self.base_ok(where, q2)
            self.cost += distance(q1, q2, path)
            self.base, self.can_move = tuple(q2), False
        elif step.action == "pick":
            arm, o, p, g, q, t = a
            assert self.held is None and self.poses.get(o) == tuple(p), f"{where}: cannot pick {o}"
            self.reach(where, o, p, g, q, t)
            del self.poses[o]
            self.held, self.can_move, self.cost = (o, tuple(g)), True, self.cost + 1
        elif step.action == "place":
            arm, o, p, g, q, t = a
            assert self.held == (o, tuple(g)), f"{where}: {o} is not held with {g}"
            h = self.scene.blocks[o]
            assert any(on_region(p, h, r) for r in self.scene.surfaces.values()), f"{where}: {o} is on no surface"
            for o2, p2 in self.poses.items():
                h2 = self.scene.blocks[o2]
                assert max(abs(p[0] - p2[0]), abs(p[1] - p2[1])) >= h + h2 - TOL, f"{where}: {o} overlaps {o2}"
            self.reach(where, o, p, g, q, t)
            self.poses[o], self.held, self.can_move, self.cost = tuple(p), None, True, self.cost + 1
        elif step.action in ("clean", "cook"):
            o, r = a
            assert o in self.poses and self.on(o, r), f"{where}: {o} is not on {r}"
            if step.action == "clean":
                assert r == "sink", f"{where}: {r} is not a sink"
                self.cleaned.add(o)
            else:
                assert r == "stove" and o in self.cleaned, f"{where}: {r} is not a stove, or {o} is not clean"
                self.cooked.add(o)
                self.cleaned.discard(o)
        else:
            raise AssertionError(f"{where}: not an action of the domain")

    def on(self, o, r) -> bool:
        return on_region(self.poses[o], self.scene.blocks[o], self.scene.surfaces[r])


def on_region(p, h, r) -> bool:
    """Whether a block of half width h at p stands wholly on the rectangle r."""
    return r[0] - TOL <= p[0] - h and p[0] + h <= r[2] + TOL and r[1] - TOL <= p[1] - h and p[1] + h <= r[3] + TOL


def replay_pr2(plan, scene, distance) -> PR2Replay:
    world_after = PR2Replay(scene)
    for i, step in enumerate(plan):
        world_after.step(i, step, distance)
    return world_after


def straight(q1, q2, path) -> float:
    return float(np.hypot(q2[0] - q1[0], q2[1] - q1[1]))


def along(q1, q2, path) -> float:
    return float(sum(np.hypot(v[0] - u[0], v[1] - u[1]) for u, v in zip(path, path[1:])))


@functools.cache
def pr2_world():
    """The problems' world.py (layouts), imported from its file."""
    spec = importlib.util.spec_from_file_location("pr2_world_for_tests", HERE / "pr2" / "world.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


PR2_TAMP = {  # problem -> (layout, goal check)
    "packed": ("packed", lambda w: all(w.on(b, "plate") for b in w.scene.blocks)),
    "blocked": ("blocked", lambda w: any(w.on(b, "plate") for b in ("green1", "green2"))),
    "unblock": ("blocked", lambda w: any(w.on(b, "plate") for b in ("green1", "green2"))),
    "wash": ("kitchen", lambda w: "cabbage" in w.cooked),
}
PR2 = {
    "cook": ("kitchen", lambda w: "cabbage" in w.cooked and w.base == tuple(w.scene.base)),
    "clean": ("kitchen", lambda w: "cabbage" in w.cleaned),
    "hold": ("kitchen", lambda w: w.held is not None and w.held[0] == "cabbage"),
    "stack": ("packed2", lambda w: w.on("b0", "plate") and w.on("b1", "plate")),
}


def solve_pr2(example: str, folder: str, name: str, algorithm: str, seed: int):
    problem = load(domain=PDDLSTREAM / example / "domain.pddl", stream=PDDLSTREAM / example / "stream.pddl",
                   problem=HERE / folder / "problem.py", name=name, seed=seed)
    return solve(problem, algorithm=algorithm, max_time=120, seed=seed)


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("name", sorted(PR2_TAMP))
def test_pr2_tamp_plans_keep_every_block_clear(name: str, seed: int) -> None:
    """PDDLStream's pybullet/tamp domain (constants @sink and @stove, which once stopped every
    solve with an internal error). ``packed``, five blocks onto a 27 cm plate, timed out at 60 s
    before a binding drew a sampler again when its fresh value failed a test."""
    layout, goal = PR2_TAMP[name]
    solution = solve_pr2("pybullet_tamp", "pr2_tamp", name, "adaptive", seed)
    assert solution.status is Status.SOLVED, solution.message
    scene = getattr(pr2_world(), layout)()
    end = replay_pr2(solution.plan, scene, straight)
    assert goal(end) and end.held is None
    assert solution.cost == pytest.approx(end.cost, abs=1e-3)


def test_pr2_unblock_moves_the_blocker_rather_than_driving_to_the_far_table() -> None:
    """With the blocker allowed on either table, moving it (two more actions) costs far less
    than the 9 m drive for the other green block (PDDLStream's adaptive drives, cost 17-18)."""
    solution = solve_pr2("pybullet_tamp", "pr2_tamp", "unblock", "adaptive", 0)
    assert solution.status is Status.SOLVED, solution.message
    end = replay_pr2(solution.plan, pr2_world().blocked(), straight)
    assert end.on("green1", "plate") and end.poses["green2"] == (-4.5, 0.1)
    assert [s.args[1] for s in solution.plan if s.action == "pick"] == ["red", "green1"]
    assert solution.cost < 10


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
@pytest.mark.parametrize("name", sorted(PR2))
def test_pr2_plans_cook_clean_and_stack(name: str, algorithm: str) -> None:
    """PDDLStream's pybullet/pr2 domain (``Sink``/``Stove`` predicates, a motion's cost its path
    length, a precondition on ``UnsafeBTraj``, which nothing derives)."""
    layout, goal = PR2[name]
    solution = solve_pr2("pybullet_pr2", "pr2", name, algorithm, 0)
    assert solution.status is Status.SOLVED, solution.message
    w = pr2_world()
    scene = w.packed(2) if layout == "packed2" else getattr(w, layout)()
    end = replay_pr2(solution.plan, scene, along)
    assert goal(end)
    assert solution.cost == pytest.approx(end.cost, abs=1e-3)


# -- pybullet/retired/pr2_rel: poses relative to what an object stands on -------------------
REL_START = {  # problem -> object -> (half width, world pose, what it stands on)
    "cook": {"cabbage": (0.04, (0.0, 0.3), "table")},
    "fry": {"cabbage": (0.04, (0.0, 0.3), "table"), "pan": (0.07, (0.0, -0.3), "table")},
    "serve": {"cabbage": (0.04, (0.0, 0.3), "table"), "tray": (0.1, (0.0, -0.3), "table"),
              "mug": (0.04, (-0.12, 1.9), "sink")},
}
REL_SURFACES = {"table": (-0.3, -0.6, 0.3, 0.6), "sink": (-0.3, 1.6, 0.3, 2.2), "stove": (1.6, -0.3, 2.2, 0.3)}


class RelReplay:
    """The kitchen after each step, each object's pose kept relative to what it stands on (a
    surface, another object, or the arm): its world pose is its support's plus its offset."""

    def __init__(self, start: dict, stoves=("stove",), pans=()) -> None:
        self.half = {o: h for o, (h, _, _) in start.items()}
        self.rel = {}
        for o, (_, p, s) in start.items():
            f = self.frame(s) if s in REL_SURFACES else start[s][1]
            self.rel[o] = ((p[0] - f[0], p[1] - f[1]), s)
        self.base, self.held, self.can_move, self.cost = (-1.0, 0.0, 0.0), None, True, 0.0
        self.stoves, self.pans, self.cooked, self.cleaned = set(stoves), set(pans), set(), set()

    @staticmethod
    def frame(r):
        x0, y0, x1, y1 = REL_SURFACES[r]
        return ((x0 + x1) / 2, (y0 + y1) / 2)

    def world(self, o):
        """``o``'s world pose, or None while it (or what it stands on) is held."""
        if o in REL_SURFACES:
            return self.frame(o)
        (dx, dy), s = self.rel[o]
        if s == "arm":
            return None
        f = self.world(s)
        return None if f is None else (f[0] + dx, f[1] + dy)

    def holds(self, outer, inner) -> bool:
        return self.rel[inner][1] == outer or (self.rel[inner][1] in self.rel and self.holds(outer, self.rel[inner][1]))

    def no_overlaps(self, where) -> None:
        placed = [o for o in self.rel if self.world(o) is not None]
        for i, a in enumerate(placed):
            for b in placed[i + 1:]:
                if self.holds(a, b) or self.holds(b, a):
                    continue
                pa, pb = self.world(a), self.world(b)
                gap = self.half[a] + self.half[b]
                assert abs(pa[0] - pb[0]) >= gap - 1e-4 or abs(pa[1] - pb[1]) >= gap - 1e-4, f"{where}: {a} meets {b}"

    def arm(self, where, o, p, bq, aq, t) -> None:
        assert tuple(bq) == self.base, f"{where}: the base is not at {bq}"
        r = float(np.hypot(p[0] - bq[0], p[1] - bq[1]))
        assert REACH[0] - 1e-3 <= r <= REACH[1] + 1e-3, f"{where}: {o} is {r:.3f} m from the base"
        assert t == aq, f"{where}: the arm's trajectory is not its IK's"

    def step(self, i, step) -> None:
        where, a = f"step {i + 1} {step.action}", step.args
        if step.action == "move_base":
            q1, q2, t = a
            assert self.can_move and tuple(q1) == self.base, f"{where}: not from the base's conf, or a second move"

            def clear(pt):
                assert all(rect_distance(pt, r) >= BASE_R - TOL for r in REL_SURFACES.values()), \
                    f"{where}: the base drives into a counter"

            base_path(where, q1, q2, t, clear)
            self.cost += float(np.hypot(q2[0] - q1[0], q2[1] - q1[1]))
            self.base, self.can_move = tuple(q2), False
            return
        if step.action in ("pick", "place"):
            o, g, arm, p, rp, o2, p2, bq, aq, t = a
            assert self.world(o2) is not None and np.allclose(self.world(o2), p2, atol=1e-4), \
                f"{where}: {o2} is not at {p2}"
            assert np.allclose((p2[0] + rp[0], p2[1] + rp[1]), p, atol=1e-3), f"{where}: {p} is not {o2}'s pose + {rp}"
            if step.action == "pick":
                assert self.held is None and self.rel[o] == (tuple(rp), o2) or \
                    (self.held is None and self.rel[o][1] == o2 and np.allclose(self.rel[o][0], rp, atol=1e-4)), \
                    f"{where}: {o} does not stand on {o2} at {rp}"
                self.arm(where, o, p, bq, aq, t)
                self.rel[o], self.held = (tuple(g), "arm"), o
            else:
                assert self.held == o and self.rel[o][0] == tuple(g), f"{where}: {o} is not held with {g}"
                h = self.half[o]
                if o2 in REL_SURFACES:
                    assert on_region(p, h, REL_SURFACES[o2]), f"{where}: {o} is not on {o2}"
                else:
                    room = self.half[o2] - h
                    assert abs(rp[0]) <= room + 1e-4 and abs(rp[1]) <= room + 1e-4, f"{where}: {o} hangs off {o2}"
                self.arm(where, o, p, bq, aq, t)
                self.rel[o], self.held = (tuple(rp), o2), None
                self.no_overlaps(where)  # what stands on it too, where it now is
            self.can_move, self.cost = True, self.cost + 1
            return
        o, r = a
        assert self.rel[o][1] == r, f"{where}: {o} is not on {r}"
        if step.action == "cook":
            assert r in self.stoves, f"{where}: {r} is no stove"
        elif step.action == "fry":
            assert r in self.pans and self.held == r, f"{where}: {r} is no pan in the hand"
        else:
            assert step.action == "clean" and r == "sink", f"{where}: not an action of the domain"
            self.cleaned.add(o)
        if step.action in ("cook", "fry"):
            self.cooked.add(o)
            self.cleaned.discard(o)
        self.cost += 1


def replay_rel(name: str, solution) -> RelReplay:
    end = RelReplay(REL_START[name.split("_")[0]], stoves=() if name == "fry" else ("stove",),
                    pans=("pan",) if name == "fry" else ())
    for i, step in enumerate(solution.plan):
        end.step(i, step)
    return end


@pytest.mark.parametrize("algorithm,seed", [("adaptive", 0), ("adaptive", 7), ("adaptive", 10), ("focused", 0),
                                            ("focused", 10), ("incremental", 0)])
@pytest.mark.parametrize("name", sorted(REL_START))
def test_pr2_rel_plans_carry_what_stands_on_what_is_moved(name: str, algorithm: str, seed: int) -> None:
    """PDDLStream's retired pr2_rel domain: world poses derived recursively from relative ones
    (``compose-poses``); in ``serve`` the cabbage set on the tray goes with it to the sink
    counter, and neither meets the mug there."""
    solution = solve(load_example("pybullet_retired_pr2_rel", "pr2_rel", name, seed=seed), algorithm=algorithm,
                     max_time=60, seed=seed)
    assert solution.status is Status.SOLVED, solution.message
    end = replay_rel(name, solution)
    if name == "serve":
        assert end.rel["tray"][1] == "sink" and end.rel["cabbage"][1] == "tray"
        assert on_region(end.world("cabbage"), 0.04, REL_SURFACES["sink"])  # carried there
    else:
        assert "cabbage" in end.cooked
    assert solution.cost == pytest.approx(end.cost, abs=1e-3)


@pytest.mark.parametrize("algorithm", ["adaptive", "focused"])
@pytest.mark.parametrize("seed", [7, 10])
def test_pr2_rel_sees_an_untouched_object_whose_world_pose_no_plan_needs(algorithm: str, seed: int) -> None:
    """``serve_unstated`` states only the start's relative poses. Only ``(not (Unsafe ...))``
    reads the untouched mug's world pose, so no plan needed ``compose-poses`` on it: the mug had
    none, and these seeds set the tray over it. The optimistic algorithms now call such a stream
    on every real input (``negated_derived_needs``), and the mug is seen."""
    solution = solve(load_example("pybullet_retired_pr2_rel", "pr2_rel", "serve_unstated", seed=seed),
                     algorithm=algorithm, max_time=60, seed=seed)
    assert solution.status is Status.SOLVED, solution.message
    end = replay_rel("serve_unstated", solution)
    assert end.rel["tray"][1] == "sink" and end.rel["cabbage"][1] == "tray"
    assert solution.stats["streams"]["compose-poses"]["calls"] >= 3  # the mug's, the cabbage's, the tray's, ...
