"""refuel: a domain in the style of PDDLStream's ``cashpoint`` (every quantity a number that
streams compute; a two-output stream whose domain pairs every tank level with every pump stock;
the goal reached through a test on the last value computed). Plans are replayed here from the
domain's rules: every fill pours from the tank's level and the pump's stock of that moment,
within the tank's capacity and the pump's stock, and the tanker delivers at least the need."""
from __future__ import annotations

from pathlib import Path

import pytest

from tamp.api import solve
from tamp.loading import load
from tamp.status import Status

FOLDER = Path(__file__).resolve().parent / "refuel"
CAPACITY = 100.0
START = {"top-up": (10.0, 30.0, {"pump1": 60.0}),
         "two-pumps": (0.0, 70.0, {"pump1": 40.0, "pump2": 40.0}),
         "small": (0.0, 50.0, {"pump1": 100.0})}


def replay(plan, name: str) -> float:
    """The plan's cost (the amounts poured), after checking every step."""
    level, need, stocks = START[name]
    stocks, cost, delivered = dict(stocks), 0.0, False
    for i, step in enumerate(plan):
        where = f"step {i + 1} {step.action}{step.args}"
        assert not delivered, f"{where}: after the delivery"
        if step.action == "fill":
            truck, pump, a, l1, l2, s1, s2 = step.args
            assert truck == "tanker" and l1 == level and s1 == stocks[pump], f"{where}: not from the state"
            assert 0 < a and l2 == pytest.approx(l1 + a) and s2 == pytest.approx(s1 - a), f"{where}: wrong sums"
            assert l2 <= CAPACITY and s2 >= 0, f"{where}: past the capacity or the stock"
            level, stocks[pump], cost = l2, s2, cost + a
        else:
            assert step.action == "deliver", where
            truck, l, n = step.args
            assert l == level and n == need and level >= need, f"{where}: not enough in the tank"
            delivered = True
    assert delivered, "never delivered"
    return cost


def fills(plan) -> int:
    return sum(step.action == "fill" for step in plan)


@pytest.mark.parametrize("name", sorted(START))
@pytest.mark.parametrize("algorithm", ["adaptive", "incremental"])
@pytest.mark.parametrize("seed", [0, 1])
def test_refuel_plans_deliver_what_the_depot_needs(name: str, algorithm: str, seed: int) -> None:
    solution = solve(load(FOLDER, name=name, seed=seed), algorithm=algorithm, max_time=60, seed=seed)
    assert solution.status is Status.SOLVED, solution.message
    assert solution.cost == pytest.approx(replay(solution.plan, name))
    if name == "two-pumps":  # 70 from pumps of 40: both pumps
        assert {step.args[1] for step in solution.plan if step.action == "fill"} == {"pump1", "pump2"}
    if name == "small":  # amounts of at most 20 and a need of 50: three fills at least
        assert fills(solution.plan) >= 3


def test_a_sweep_past_its_limit_makes_only_the_instances_one_input_away() -> None:
    """pour's domain pairs every amount with every level and every stock. After a skeleton dies
    on a pour, a sweep calls more pours on known values; past ``SWEEP_ALL_UP_TO`` instances it
    makes only those that differ from the culprit in one input, not every combination (seed 1:
    38,047 instances instead of 401,454, the same plan)."""
    from tamp.algorithms.focused import SWEEP_ALL_UP_TO

    solution = solve(load(FOLDER, name="small", seed=1), max_time=60, seed=1)
    assert solution.status is Status.SOLVED, solution.message
    assert solution.cost == pytest.approx(replay(solution.plan, "small"))
    assert solution.stats["swept"] > 0 and solution.stats["instances"] > SWEEP_ALL_UP_TO
    assert solution.stats["instances"] < 100_000
