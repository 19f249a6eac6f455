"""rooms: a domain in another style (costs on every action, a quantified goal, a test that only a
stream's :domain uses). Plans are replayed by an independent checker of the corridor's geometry."""
from __future__ import annotations

from pathlib import Path

import pytest

from tamp.api import solve
from tamp.loading import load
from tamp.status import Status

FOLDER = Path(__file__).resolve().parent / "rooms"
ROOMS = {"kitchen": (0.0, 10.0), "hall": (9.0, 21.0), "office": (20.0, 30.0)}
TARGETS = {"next": {"box": "hall"}, "across": {"box": "office", "crate": "kitchen"}}
START = {"next": {"box": 4.0}, "across": {"box": 4.0, "crate": 25.0}}


def rooms_of(x: float) -> set[str]:
    return {r for r, (lo, hi) in ROOMS.items() if lo <= x <= hi}


def replay(plan, parcels: dict[str, float], start: float = 2.0) -> tuple[dict[str, float], float, float]:
    """(final parcel positions, final robot position, cost); fails at the first impossible step."""
    at, held, cost = start, None, 0.0
    parcels = dict(parcels)
    for i, step in enumerate(plan):
        if step.action == "drive":
            q1, (a, b), q2 = step.args
            assert q1 == at == a and b == q2, f"step {i + 1}: the drive does not start where the robot is"
            assert rooms_of(a) & rooms_of(b), f"step {i + 1}: {a} -> {b} leaves every room"
            at, cost = q2, cost + abs(q2 - q1)
        elif step.action == "pick":
            parcel, pose, q = step.args
            assert held is None and parcels.get(parcel) == pose == q == at, f"step {i + 1}: cannot pick {parcel}"
            held = parcels.pop(parcel)
            cost += 1.0
        elif step.action == "place":
            parcel, pose, q = step.args
            assert held is not None and pose == q == at, f"step {i + 1}: cannot place {parcel}"
            parcels[parcel], held = pose, None
            cost += 2.0
        else:
            raise AssertionError(step.action)
    assert held is None
    return parcels, at, cost


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
@pytest.mark.parametrize("name", sorted(TARGETS))
def test_rooms_solve_and_replay(name: str, algorithm: str) -> None:
    solution = solve(load(FOLDER, name=name, seed=3), algorithm=algorithm, seed=3, max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    parcels, at, cost = replay(solution.plan, START[name])
    assert at == 2.0
    for parcel, room in TARGETS[name].items():
        lo, hi = ROOMS[room]
        assert lo <= parcels[parcel] <= hi, f"{parcel} at {parcels[parcel]} is not in the {room}"
    assert solution.cost == pytest.approx(cost)


def test_test_used_only_by_a_stream_domain_is_evaluated() -> None:
    """t-inroom certifies InRoom, which no action uses, only s-motion's :domain: the adaptive
    algorithm plans for it (it loops for ever otherwise, binding s-motion with 0 calls)."""
    solution = solve(load(FOLDER, name="next", seed=0), seed=0, max_time=30)
    assert solution.status is Status.SOLVED, solution.message
    assert solution.stats["streams"]["t-inroom"]["calls"] > 0
    assert solution.stats["streams"]["s-motion"]["calls"] > 0
    replay(solution.plan, START["next"])
