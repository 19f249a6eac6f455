"""relay: two samplers that feed each other (a cart's stop from a drone's landing, a landing
from a stop), a goal at the far end of the road reached only through several of each, a filter
test (far enough) on every stop. Plans are replayed here from the road's rules, not the domain's."""
from __future__ import annotations

from pathlib import Path

import pytest

from tamp.algorithms.optimistic import chained_samplers
from tamp.api import solve
from tamp.loading import load
from tamp.status import Status

from .relay.problem import CARTS, DRONES, FAR, PROBLEMS

FOLDER = Path(__file__).resolve().parent / "relay"
SLACK = 5e-4 + 1e-9  # sampled values are rounded to 3 decimals


def replay(plan, name: str) -> float:
    """Check every step (a cart moves a parcel that a drone brought, or that starts, and a drone
    one that a cart brought); the plan's cost."""
    parcels, carts, drones, pond = PROBLEMS[name]
    where = {x: (0.0, "landed") for x in parcels}
    busy = {d: False for d in drones}
    cost = 0.0
    for i, step in enumerate(plan):
        at = f"step {i + 1} {step.action}{step.args}"
        if step.action == "recharge":
            (d,) = step.args
            assert busy[d], f"{at}: {d} is charged"
            busy[d] = False
            cost += 1
            continue
        x, carrier, p, q = step.args
        assert where[x][0] == p, f"{at}: {x} is at {where[x][0]}"
        if step.action == "drive":
            lo, hi = CARTS[carrier]
            assert carrier in carts and where[x][1] == "landed", at
            where[x] = (q, "parked")
        else:
            assert step.action == "fly", at
            lo, hi = DRONES[carrier]
            assert carrier in drones and where[x][1] == "parked" and not busy[carrier], at
            assert not (pond[0] <= q <= pond[1]), f"{at}: into the pond"
            busy[carrier] = True
            where[x] = (q, "landed")
        assert lo - SLACK <= q - p <= hi + SLACK, f"{at}: {q - p:.3f} is out of reach"
        cost += abs(q - p)
    assert all(p >= FAR for p, _ in where.values()), where
    return cost


def test_the_carriers_samplers_are_one_chain() -> None:
    problem = load(FOLDER, name="one", seed=0)
    chains = chained_samplers(list(problem.streams.streams))
    assert chains == {"s-drive": frozenset({"s-drive", "s-fly"}), "s-fly": frozenset({"s-drive", "s-fly"})}


@pytest.mark.parametrize("name,seed,algorithm", [
    ("one", 4, "adaptive"), ("two", 3, "adaptive"), ("two", 4, "adaptive"), ("one", 0, "focused"),
    ("two", 2, "focused"), ("pond", 0, "focused"), ("one", 2, "incremental"),
    ("two", 0, "incremental"), ("pond", 0, "incremental")])
def test_parcels_reach_the_far_end_in_turns(name: str, seed: int, algorithm: str) -> None:
    """Every step within its carrier's reach, a cart after a landing and a drone after a stop, no
    landing in the pond, no flight before a recharge; every parcel ends 8 or further along. The
    optimistic plans first assume that a stop near the start is far enough; such a plan is given
    up after 8 draws in a row that the filter refuses (before, the adaptive algorithm bound them
    again after every search; see the README for the runs solved)."""
    problem = load(FOLDER, name=name, seed=seed)
    solution = solve(problem, algorithm=algorithm, seed=seed, max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    assert solution.cost == pytest.approx(replay(solution.plan, name))
    hops = [s for s in solution.plan if s.action != "recharge"]
    assert len(hops) >= 4  # 8 along the road: at least two drives and two flights
