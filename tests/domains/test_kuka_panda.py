"""examples/kuka_panda: a Panda with tamp's streams on PDDLStream's own kuka domain and stream
files, read unchanged from ../shared/pddlstream (fluent motion streams, clean and cook, derived
unsafe-pose/approach/trajectory conditions, no action costs)."""
from __future__ import annotations

from pathlib import Path

import pytest

import tamp
from tests.conftest import PDDLSTREAM

KUKA = PDDLSTREAM / "pybullet_kuka"
PROBLEM = Path(__file__).resolve().parents[2] / "examples" / "kuka_panda" / "problem.py"
pytestmark = pytest.mark.skipif(not KUKA.exists(), reason="shared/pddlstream not present")


def _solve(name: str, seed: int = 0):
    problem = tamp.load(domain=KUKA / "domain.pddl", stream=KUKA / "stream.pddl", problem=PROBLEM,
                        name=name, seed=seed)
    return problem, tamp.solve(problem, seed=seed, max_time=120)


def _actions(plan) -> list[tuple[str, str]]:
    return [(step.action, step.args[0]) for step in plan if step.action in ("pick", "place", "clean", "cook")]


def test_the_cabbage_is_cleaned_in_the_sink_then_cooked_in_the_shortest_plan() -> None:
    """10 steps: to the sink, clean, to the stove, back home, cook; the replay (collisions,
    limits, timing, where the cabbage stands when cleaned and cooked, the arm back at its
    start) finds nothing. Before a cheaper plan with a "loop" (the cabbage held with the same
    grasp twice, around its cleaning) was accepted, seed 0's plan took it to the stove first:
    13 steps."""
    problem, s = _solve("cook")
    assert s.solved, s.message
    assert tamp.check_plan(problem, s) == []
    assert _actions(s.plan) == [("pick", "cabbage"), ("place", "cabbage"), ("clean", "cabbage"),
                                ("pick", "cabbage"), ("place", "cabbage"), ("cook", "cabbage")]
    assert len(s.plan) == 10 and s.cost == 10
    assert [step.action for step in s.plan][-2:] == ["move_free", "cook"]


def test_a_pot_on_the_stove_is_moved_off_it_before_the_cabbage_goes_on() -> None:
    problem, s = _solve("occupied")
    assert s.solved, s.message
    assert tamp.check_plan(problem, s) == []
    acts = _actions(s.plan)
    assert ("pick", "pot") in acts and acts.index(("place", "pot")) < acts.index(("cook", "cabbage"))
    assert acts.index(("clean", "cabbage")) < acts.index(("cook", "cabbage"))
    last_pot = [step.args[1] for step in s.plan if step.action == "place" and step.args[0] == "pot"][-1]
    assert abs(last_pot.position[0] - 0.40) > 0.05 or abs(last_pot.position[1] + 0.40) > 0.05  # off the stove


def test_the_replay_catches_a_cook_before_the_cabbage_reaches_the_stove() -> None:
    problem, s = _solve("cook")
    steps = list(s.plan)
    cook = next(i for i, step in enumerate(steps) if step.action == "cook")
    first_place = next(i for i, step in enumerate(steps) if step.action == "place")
    tampered = steps[:first_place + 1] + [steps[cook]] + steps[first_place + 1:cook]
    from dataclasses import replace

    assert "cook with the cabbage not in the stove" in tamp.check_plan(problem, replace(s, plan=tuple(tampered)))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_serve_cooks_the_cabbage_and_puts_the_box_on_the_stove_in_the_shortest_plan(seed: int) -> None:
    """14 steps: the cabbage to the sink, clean, to the stove, cook, the box beside it on the
    stove, home. The domain writes its unsafe-trajectory condition with the collision test
    before the pose it is about; plans relied on a test of each trajectory with every pose
    known, a test that said no where no object stood killed the skeleton, and seeds 0 and 1
    took 17 steps (seed 0 took the cabbage off the stove again; seed 1 put it there and picked
    it up at once, to be allowed a second move)."""
    problem, s = _solve("serve", seed)
    assert s.solved, s.message
    assert tamp.check_plan(problem, s) == []
    assert len(s.plan) == 14 and s.cost == 14
    acts = _actions(s.plan)
    cabbage = [a for a in acts if a[1] == "cabbage"]
    assert cabbage == [("pick", "cabbage"), ("place", "cabbage"), ("clean", "cabbage"),
                       ("pick", "cabbage"), ("place", "cabbage"), ("cook", "cabbage")]
    assert [a for a in acts if a[1] == "box"] == [("pick", "box"), ("place", "box")]
