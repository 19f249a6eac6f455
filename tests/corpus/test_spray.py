"""spray: a domain in another style (typed, a universal conditional effect that paints every
unmasked spot a nozzle covers, an external :predicate for coverage, a forall/imply goal, a move
action whose start is bound by a fluent only). Plans are replayed here from the domain's rules."""
from __future__ import annotations

from pathlib import Path

import pytest

from tamp.api import solve
from tamp.loading import load
from tamp.status import Status

FOLDER = Path(__file__).resolve().parent / "spray"
RADIUS = {"narrow": 0.6, "wide": 1.6}
SPOTS = {"row": {"s0": 0.0, "s1": 1.0, "s2": 2.0, "s3": 3.0},
         "masked": {"s0": 0.0, "s1": 1.0, "s2": 2.0, "s5": 5.0}}
MASKED = {"row": set(), "masked": {"s2"}}


def replay(plan, name: str) -> float:
    spots, masked, painted = SPOTS[name], set(MASKED[name]), set()
    conf, mounted, cost = -2.0, None, 0.0
    for i, step in enumerate(plan):
        where = f"step {i + 1} {step.action}{step.args}"
        if step.action == "travel":
            q1, q2 = step.args
            assert q1 == conf, f"{where}: not from the robot"
            cost, conf = cost + abs(q2 - q1), q2
        elif step.action == "mount":
            assert mounted is None, f"{where}: a nozzle is mounted already"
            mounted, cost = step.args[0], cost + 1
        elif step.action == "unmount":
            assert mounted == step.args[0], where
            mounted, cost = None, cost + 1
        elif step.action == "unmask":
            assert step.args[0] in masked, where
            masked.discard(step.args[0])
            cost += 2
        else:
            q, nozzle = step.args
            assert q == conf and mounted == nozzle, f"{where}: not aimed from here with this nozzle"
            assert any(abs(q - x) <= RADIUS[nozzle] for x in spots.values()), f"{where}: aimed at nothing"
            painted |= {s for s, x in spots.items() if abs(x - q) <= RADIUS[nozzle] and s not in masked}
            cost += 1
    assert painted == set(spots), f"unpainted: {sorted(set(spots) - painted)}"
    return cost


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
@pytest.mark.parametrize("name", sorted(SPOTS))
@pytest.mark.parametrize("seed", [0, 1])
def test_spray_plans_paint_every_target(name: str, algorithm: str, seed: int) -> None:
    solution = solve(load(FOLDER, name=name, seed=seed), algorithm=algorithm, max_time=60, seed=seed)
    assert solution.status is Status.SOLVED, solution.message
    assert solution.cost == pytest.approx(replay(solution.plan, name))
    if name == "masked":  # s2 is painted only after it is unmasked
        steps = [(s.action, s.args[0]) for s in solution.plan]
        assert ("unmask", "s2") in steps
