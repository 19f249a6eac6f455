"""The incremental grounder against a fresh grounding of every task a solve searches: the same
reachable operators and axiom rules (by fact names), for TAMP solves and classical tasks."""
from __future__ import annotations

from pathlib import Path

import pytest

from tamp.api import solve
from tamp.grounding import ground, normalize
from tamp.grounding.incremental import IncrementalGrounder
from tamp.loading import load
from tamp.pddl import parse_domain
from tamp.pddl.problem_parser import parse_problem
from tamp.status import Status
from tests.conftest import PDDLSTREAM as SHARED_PDDLSTREAM

ROOT = Path(__file__).resolve().parents[2]
PDDLSTREAM = SHARED_PDDLSTREAM / "continuous_tamp"


def semantics(task, within: set[str] | None = None):
    """Operators and axiom rules by fact names; ``within`` keeps only those names (and only the
    instances whose preconditions lie within it)."""
    names = task.facts
    keep = (lambda ids: frozenset(names[i] for i in ids if within is None or names[i] in within))
    ops = set()
    for o in task.operators:
        if within is not None and not all(names[i] in within for i in o.pre):
            continue
        conds = frozenset((keep(c.pre), keep(c.neg), keep(c.add), keep(c.delete)) for c in o.cond)
        ops.add((o.name, o.args, keep(o.pre), keep(o.neg), keep(o.add), keep(o.delete), conds, o.cost))
    rules = set()
    for stratum in task.strata:
        for r in stratum:
            if within is not None and not (names[r.head] in within and all(names[i] in within for i in r.pre)):
                continue
            rules.add((names[r.head], keep(r.pre), keep(r.neg)))
    goal = (keep(task.goal_pos), keep(task.goal_neg), frozenset(task.fact_names(task.init)))
    return ops, rules, goal


class Checked(IncrementalGrounder):
    """Grounds every task both ways and compares."""

    def __init__(self) -> None:
        super().__init__()
        self.compared = 0

    def ground(self, task):  # type: ignore[override]
        incremental = super().ground(task)
        fresh = ground(task)
        reachable = set(fresh.task.facts)
        ops, rules, goal = semantics(incremental.task, reachable)
        fops, frules, fgoal = semantics(fresh.task)
        assert ops == fops
        assert rules == frules
        assert goal[0] == fgoal[0] and goal[1] == fgoal[1]
        assert goal[2] & reachable == fgoal[2]
        assert set(incremental.unreachable_goals) <= set(fresh.unreachable_goals)
        self.compared += 1
        return incremental


def solve_checked(problem, **options):
    from tamp.algorithms import runtime as runtime_module

    made = []
    original = runtime_module.IncrementalGrounder

    class Recording(Checked):
        def __init__(self) -> None:
            super().__init__()
            made.append(self)

    runtime_module.IncrementalGrounder = Recording
    try:
        s = solve(problem, **options)
    finally:
        runtime_module.IncrementalGrounder = original
    return s, sum(g.compared for g in made)


@pytest.mark.parametrize("name, algorithm", [("blocked", "adaptive"), ("tight", "adaptive"),
                                             ("blocked", "incremental")])  # tight-incremental: a minute of checks
def test_blocks2d_searches_ground_alike(name: str, algorithm: str) -> None:
    s, compared = solve_checked(load(ROOT / "domains" / "blocks2d", name=name, seed=4), algorithm=algorithm,
                                seed=4, max_time=600)  # a guard only: the checks make it slow under load
    assert s.status is Status.SOLVED and compared >= 2


def test_rooms_searches_ground_alike() -> None:
    s, compared = solve_checked(load(ROOT / "tests" / "corpus" / "rooms", name="across", seed=1), seed=1,
                                max_time=600)
    assert s.status is Status.SOLVED and compared >= 3


@pytest.mark.skipif(not PDDLSTREAM.exists(), reason="shared/pddlstream not present")
def test_continuous_tamp_searches_ground_alike() -> None:
    problem = load(domain=PDDLSTREAM / "domain.pddl", stream=PDDLSTREAM / "stream.pddl",
                   problem=ROOT / "tests" / "corpus" / "continuous_tamp" / "problem.py", name="dual", seed=2)
    s, compared = solve_checked(problem, seed=2, max_time=60)
    assert s.status is Status.SOLVED and compared >= 3


def first_task_per_domain() -> list[dict[str, str]]:
    from tests.conftest import benchmark_tasks

    seen: dict[str, dict[str, str]] = {}
    for row in benchmark_tasks():
        seen.setdefault(row["domain"], row)
    return list(seen.values())


@pytest.mark.parametrize("row", first_task_per_domain(), ids=lambda r: f"{r['domain']}/{r['task']}")
def test_classical_tasks_ground_alike(row: dict[str, str]) -> None:
    """The first task of every IPC domain in shared/benchmarks (conditional effects, axioms,
    negative preconditions, costs), ground in one shot both ways."""
    from tests.conftest import BENCHMARKS

    dpath, ppath = BENCHMARKS / row["domain_file"], BENCHMARKS / row["problem_file"]
    domain = parse_domain(dpath.read_text(), str(dpath))
    task = normalize(domain, parse_problem(ppath.read_text(), domain, str(ppath)))
    Checked().ground(task)


def test_blocksworld_grounds_alike() -> None:
    base = ROOT / "domains" / "blocksworld"
    domain = parse_domain((base / "domain.pddl").read_text())
    Checked().ground(normalize(domain, parse_problem((base / "problem.pddl").read_text(), domain)))
