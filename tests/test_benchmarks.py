"""The IPC benchmark set: everything parses; the first task of each domain solves and validates."""
from __future__ import annotations

import pytest

from tamp.bench.tasks import load_tasks
from tamp.bench.up_validate import up_validate
from tamp.planning import load_pddl, plan_pddl
from tamp.validate import validate_plan

from .conftest import BENCHMARKS

pytestmark = pytest.mark.skipif(not (BENCHMARKS / "tasks.tsv").exists(), reason="shared/benchmarks not present")
TASKS = load_tasks(BENCHMARKS) if (BENCHMARKS / "tasks.tsv").exists() else []
FIRST = list({t.domain: t for t in reversed(TASKS)}.values())[::-1]
UP_UNREADABLE = {"psr-middle", "philosophers", "optical-telegraphs", "zenotravel"}  # derived predicates, 'either'


def test_every_task_parses() -> None:
    assert len(TASKS) == 120
    for t in TASKS:
        d, p = load_pddl(t.domain_file, t.problem_file)
        assert d.actions and p.goal is not None


@pytest.mark.parametrize("task", FIRST, ids=[t.label for t in FIRST])
def test_first_task_of_each_domain(task) -> None:
    r = plan_pddl(task.domain_file, task.problem_file, max_time=60)
    assert r.solved, r.message
    steps = [(s.action, s.args) for s in r.plan]
    d, p = load_pddl(task.domain_file, task.problem_file)
    v = validate_plan(d, p, steps)
    assert v.valid and v.cost == pytest.approx(r.cost)
    if task.domain not in UP_UNREADABLE:
        assert up_validate(task.domain_file, task.problem_file, steps) is True
    # and a broken plan is caught
    if len(steps) > 1:
        assert not validate_plan(d, p, steps[1:]).valid or not validate_plan(d, p, steps[:-1]).valid


@pytest.mark.parametrize("search,heuristic", [("astar", "hmax"), ("eager", "hff"), ("gbfs", "hadd"), ("lazy", "goalcount")])
def test_other_settings_on_a_small_task(search: str, heuristic: str) -> None:
    t = next(t for t in TASKS if t.label == "elevators-opt08/p01")
    r = plan_pddl(t.domain_file, t.problem_file, search=search, heuristic=heuristic, max_time=60)
    assert r.solved
    if search == "astar":
        assert r.cost == 42.0  # the optimal cost
