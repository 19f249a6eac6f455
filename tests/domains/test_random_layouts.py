"""examples/random_layouts: random Panda layouts on panda_kitchen's domain, solved and replayed."""
from __future__ import annotations

from pathlib import Path

import pytest

import tamp

from .goal_places import assert_goal_objects_end_in_their_regions

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "random_layouts"  # it names panda_kitchen's files


def _load(name: str) -> tamp.TampProblem:
    return tamp.load(EXAMPLE, name=name, seed=0)


def test_a_layout_is_the_same_every_time_and_layouts_differ() -> None:
    scenes = [_load(name).hooks["scene"]() for name in ("r0", "r0", "r1")]
    assert scenes[0] == scenes[1] and scenes[0] != scenes[2]
    assert scenes[0]["robot"]["base"] != scenes[2]["robot"]["base"]  # the base moves with the layout


def test_a_crowded_layout_puts_three_objects_into_one_small_region() -> None:
    for name in ("c0", "c7", "c19"):
        problem = _load(name)
        scene = problem.hooks["scene"]()
        goals = [r for r in scene["regions"] if r["name"] != "table"]
        assert len(goals) == 1
        (low, high), = [(r["lower"], r["upper"]) for r in goals]
        assert all(0.16 <= high[i] - low[i] <= 0.20 for i in (0, 1))
        assert problem.goal == ("and", *[("On", f"obj{i}", goals[0]["name"]) for i in range(3)])
    assert _load("r99").hooks["scene"]() != _load("r0").hooks["scene"]()


@pytest.mark.parametrize("name", ["r3", "r15", "c11"])
def test_a_random_layout_is_solved_and_its_plan_replays(name: str) -> None:
    problem = _load(name)
    s = tamp.solve(problem, seed=0, max_time=60)
    assert s.plan is not None, s.message
    assert tamp.check_plan(problem, s) == []
    assert_goal_objects_end_in_their_regions(problem, s)
