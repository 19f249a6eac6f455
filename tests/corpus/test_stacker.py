"""stacker: a domain in another style (a support of type (either block table), a recursive
derived Above, a derived Clear over a negated existential of a fluent, a disjunctive place
with an existential inside, a negated-existential collision check, a cost function of the
height). Plans are replayed here from the geometry, not by the domain's rules."""
from __future__ import annotations

from pathlib import Path

import pytest

from tamp.api import solve
from tamp.errors import ProblemDefinitionError
from tamp.loading import load
from tamp.status import Status

from .stacker.problem import START, TABLE, WIDTH, overlap

FOLDER = Path(__file__).resolve().parent / "stacker"


def replay(plan, name: str) -> tuple[float, dict[str, str]]:
    """Check every step from the geometry; the plan's cost and what each block ends on."""
    poses: dict[str, tuple[float, float]] = {}
    under: dict[str, str] = {}
    for b, (x, support) in START[name].items():
        poses[b] = (x, 0.0 if support == "floor" else poses[support][1] + 1.0)
        under[b] = support
    held, cost = None, 0.0
    for i, step in enumerate(plan):
        where = f"step {i + 1} {step.action}{step.args}"
        b, p, s = step.args
        if step.action == "pick":
            assert held is None and poses.get(b) == p and under[b] == s, where
            assert b not in under.values(), f"{where}: something stands on {b}"
            held = b
            del poses[b], under[b]
            cost += 1
        elif step.action == "place":
            assert held == b, where
            x, z = p
            if s == "floor":
                assert z == 0 and TABLE[0] + WIDTH[b] / 2 - 1e-9 <= x <= TABLE[1] - WIDTH[b] / 2 + 1e-9, \
                    f"{where}: not on the table"
            else:
                assert s in poses and s not in under.values(), f"{where}: {s} is not clear"
                sx, sz = poses[s]
                assert z == sz + 1 and abs(x - sx) <= WIDTH[s] / 2 + 1e-9, f"{where}: not on {s}"
            for other, q in poses.items():
                assert not overlap(b, p, other, q), f"{where}: into {other}"
            poses[b], under[b] = p, s
            held = None
            cost += 1 + z
        else:
            raise AssertionError(f"unknown action {where}")
    assert held is None, "the plan ends with a block in the hand"
    return cost, under


def above(under: dict[str, str], b: str, s: str) -> bool:
    while b in under:
        b = under[b]
        if b == s:
            return True
    return False


@pytest.mark.parametrize("algorithm", ["adaptive", "focused"])
@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4])
def test_towers_are_built_as_the_geometry_allows(seed: int, algorithm: str) -> None:
    for name in ("above", "crowded", "reverse", "tower"):
        problem = load(FOLDER, name=name, seed=seed)
        solution = solve(problem, algorithm=algorithm, seed=seed, max_time=60)
        assert solution.status is Status.SOLVED, (name, solution.message)
        cost, under = replay(solution.plan, name)
        assert solution.cost == pytest.approx(cost), name
        if name == "tower":
            assert under["a"] == "b" and under["b"] == "c", under
        elif name == "above":  # a above c, with something between
            assert above(under, "a", "c") and under["a"] != "c", under
        elif name == "reverse":
            assert (under["d"], under["c"], under["b"], under["a"]) == ("c", "b", "a", "floor"), under
            if algorithm == "adaptive":  # each block moved once: a to the floor, then b, c, d
                assert len(solution.plan) == 8
            else:  # focused binds what one search proposes: on seed 4, draws that collide left
                assert len(solution.plan) <= 18  # values the next plans detour around (18 steps)
        else:
            assert under["c"] == "a", under


@pytest.mark.parametrize("name,seed,algorithm", [("reverse5", 0, "adaptive"), ("reverse5", 1, "adaptive"),
                                                 ("reverse5", 2, "adaptive"), ("reverse5", 0, "focused"),
                                                 ("reverse6", 0, "adaptive")])
def test_deep_towers_are_turned_upside_down_moving_each_block_once(name: str, seed: int, algorithm: str) -> None:
    """Five and six blocks: each new pose is sampled on a pose sampled on a pose, as deep as the
    tower. With a stand-in per instance the optimistic task grew about threefold per link (the
    five-block tower timed out at 60 s; PDDLStream takes 10-13.5 s on it); shared along the
    chain, it is solved in seconds, and the plan moves each block once (the top one to the
    table, then each onto the one that was above it)."""
    problem = load(FOLDER, name=name, seed=seed)
    solution = solve(problem, algorithm=algorithm, seed=seed, max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    cost, under = replay(solution.plan, name)
    assert solution.cost == pytest.approx(cost)
    blocks = list(START[name])  # bottom first
    assert under[blocks[-1]] == "floor" and all(under[b] == a for a, b in zip(blocks[1:], blocks)), under
    assert [(s.action, s.args[0]) for s in solution.plan] == [
        (action, b) for b in reversed(blocks) for action in ("pick", "place")]


def test_the_shortest_tower_takes_a_off_c_first() -> None:
    """a starts on c: it must be set down (anywhere clear), b put on c, a on b: 6 steps, cost
    1 + 1 + 1 + 2 + 1 + 3."""
    problem = load(FOLDER, name="tower", seed=0)
    solution = solve(problem, seed=0, max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    assert [(s.action, s.args[0], s.args[2]) for s in solution.plan] == [
        ("pick", "a", "c"), ("place", "a", "floor"), ("pick", "b", "floor"), ("place", "b", "c"),
        ("pick", "a", "floor"), ("place", "a", "b")]
    assert solution.cost == 9


def test_above_is_met_through_the_recursive_derived_predicate() -> None:
    """(Above a c) with (not (On a c)): b (or d) must go between; the cheapest plan puts b on c
    and a on b (cost 1 + 2 + 1 + 3)."""
    problem = load(FOLDER, name="above", seed=0)
    solution = solve(problem, seed=0, max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    assert [(s.action, s.args[0], s.args[2]) for s in solution.plan] == [
        ("pick", "b", "floor"), ("place", "b", "c"), ("pick", "a", "floor"), ("place", "a", "b")]
    assert solution.cost == 7


def test_a_goal_against_the_types_is_refused_at_load_saying_where(tmp_path) -> None:
    """The table on a block: ``floor`` is a ``table`` constant and ``On``'s first argument a
    block; refused when problem.py is loaded, naming the problem, the fact and the type."""
    for f in ("domain.pddl", "stream.pddl", "problem.py"):
        (tmp_path / f).write_text((FOLDER / f).read_text())
    text = (tmp_path / "problem.py").read_text().replace('"crowded": ("On", "c", "a"),', '"crowded": ("On", "floor", "a"),')
    (tmp_path / "problem.py").write_text(text)
    with pytest.raises(ProblemDefinitionError) as e:
        load(tmp_path, name="crowded", seed=0)
    assert "problem 'crowded': goal" in str(e.value) and "'floor' is a table, but argument 1 of 'On' is a block" in str(e.value)
