"""Fluent streams: s-motion declares `:fluents (AtPose AtGrasp)` and is called with the facts of
the state where the plan moves. Plans are replayed by an independent simulator that knows where
every block stands and rejects a carried block passing over a standing one."""
from __future__ import annotations

from pathlib import Path

import pytest

from tamp.api import solve
from tamp.errors import TampError
from tamp.loading import load, run_problem_module
from tamp.pddl import parse_domain
from tamp.pddl.stream_parser import parse_streams
from tamp.status import Status
from tests.conftest import PDDLSTREAM

FOLDER = Path(__file__).resolve().parent / "fluent2d"
START = {"over": {"a": 0.0, "b": 4.0}, "clear": {"a": 0.0, "b": -5.0}}


def replay(plan, poses: dict[str, float], conf: float = -8.0) -> dict[str, float]:
    poses, held = dict(poses), None
    for i, step in enumerate(plan):
        if step.action == "move":
            q1, (a, b), q2 = step.args
            assert q1 == conf == a and b == q2, f"step {i + 1}: the move does not start at the gripper"
            if held is not None:
                lo, hi = min(q1, q2) - 1.0, max(q1, q2) + 1.0
                hit = [o for o, x in poses.items() if lo < x < hi]
                assert not hit, f"step {i + 1}: carrying {held} from {q1} to {q2} hits {hit}"
            conf = q2
        elif step.action == "pick":
            block, pose, _, q = step.args
            assert held is None and poses.get(block) == pose == q == conf, f"step {i + 1}: cannot pick {block}"
            held = block
            del poses[block]
        else:
            block, pose, _, q = step.args
            assert held == block and pose == q == conf, f"step {i + 1}: cannot place {block}"
            assert all(abs(pose - x) >= 1.0 for x in poses.values()), f"step {i + 1}: {block} overlaps"
            poses[block], held = pose, None
    assert held is None
    return poses


@pytest.mark.parametrize("algorithm, seed", [("adaptive", 0), ("adaptive", 1), ("adaptive", 2), ("adaptive", 3),
                                             ("focused", 3), ("focused", 4), ("focused", 5)])
@pytest.mark.parametrize("name", sorted(START))
def test_fluent_motion_plans_replay(name: str, seed: int, algorithm: str) -> None:
    """Focused solves ``over`` 8 of seeds 0-9 in 30 s (0 and 6 do not), 1 of 10 before a failed
    motion kept the trajectories bound before it."""
    solution = solve(load(FOLDER, name=name, seed=seed), algorithm=algorithm, seed=seed, max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    poses = replay(solution.plan, START[name])
    assert 6.5 <= poses["a"] <= 8.5
    assert solution.cost == pytest.approx(sum(abs(s.args[2] - s.args[0]) if s.action == "move" else 1.0
                                              for s in solution.plan))
    if name == "over":  # b stood in a's way: it was picked up before a was set down for good
        steps = [(s.action, s.args[0]) for s in solution.plan]
        last_a = max(i for i, step in enumerate(steps) if step == ("place", "a"))
        assert ("pick", "b") in steps[:last_a]


@pytest.mark.parametrize("seed", [0, 7])
def test_the_stream_gets_the_state_of_its_move(seed: int) -> None:
    """Every call of s-motion gets the AtPose and AtGrasp facts of a state; in the plan returned,
    each move's trajectory was made for exactly the state the move runs in. The trajectory here
    carries the state it was made for, so a trajectory made for another state is another value.
    Seed 7 fails when a move's trajectory is kept after a value of its state (where b was set
    down) was sampled afresh and the move's own inputs were not."""
    module = run_problem_module(FOLDER / "problem.py")

    def tagged(q1, q2, fluents=()):
        for (path,) in module["motion"](q1, q2, fluents=fluents):
            yield ((path, tuple(sorted(fluents, key=str))),)

    problem = load(FOLDER, name="over", seed=seed)
    impls = dict(problem.implementations, **{"s-motion": tagged})
    from dataclasses import replace
    s = solve(replace(problem, implementations=impls), seed=seed, max_time=60)
    assert s.status is Status.SOLVED, s.message
    poses, held = dict(START["over"]), None
    for i, step in enumerate(s.plan):
        if step.action == "move":
            state = [("atpose", b, x) for b, x in poses.items()] + ([("atgrasp", held, 1.0)] if held else [])
            assert step.args[1][1] == tuple(sorted(state, key=str)), f"step {i + 1}: made for another state"
        elif step.action == "pick":
            held = step.args[0]
            del poses[held]
        else:
            poses[step.args[0]], held = step.args[1], None


def test_incremental_refuses_fluent_streams() -> None:
    with pytest.raises(TampError, match="cannot evaluate fluent streams \\(s-motion\\)"):
        solve(load(FOLDER, name="clear", seed=0), algorithm="incremental")


@pytest.mark.skipif(not (PDDLSTREAM / "kitchen").exists(), reason="shared/pddlstream not present")
def test_pddlstream_kitchen_fluent_motion_pattern_is_read() -> None:
    """PDDLStream's kitchen: `sample-motion ... :fluents (AtPose Grasped)`, the pattern fluent2d uses."""
    folder = PDDLSTREAM / "kitchen"
    domain = parse_domain((folder / "domain.pddl").read_text(), str(folder / "domain.pddl"))
    spec = parse_streams((folder / "stream.pddl").read_text(), domain, str(folder / "stream.pddl"))
    motion = next(d for d in spec.streams if d.name == "sample-motion")
    assert motion.fluents == ("atpose", "grasped") and motion.outputs == ("?control",)


@pytest.mark.parametrize("seed", [0, 1])
def test_a_motion_that_fails_in_a_fixed_state_gives_its_plan_up(seed: int, caplog) -> None:
    """The first plans carry a straight to red while b still stands at 4, in its way: every new
    pose in red fails the same way, in a state no sampled value decides. After three such
    failures the plan is given up and the search moves b first: the shortest plan (8 steps).
    Resampling on (the code before) ended in 11 steps on these seeds, a set down aside first."""
    import logging
    with caplog.at_level(logging.INFO, logger="tamp.focused"):
        solution = solve(load(FOLDER, name="over", seed=seed), seed=seed, max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    replay(solution.plan, START["over"])
    assert "times in a state that no value sampled for this plan decides" in caplog.text
    assert [(s.action, s.args[0]) for s in solution.plan if s.action != "move"] == \
        [("pick", "b"), ("place", "b"), ("pick", "a"), ("place", "a")]
