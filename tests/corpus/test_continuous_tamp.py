"""PDDLStream's own continuous_tamp domain.pddl and stream.pddl, read unchanged from
``../shared/pddlstream`` (GPL-3.0: never copied here), solved with tamp's problem.py for them; every
plan checked step by step by an independent simulator."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tamp.api import solve
from tamp.loading import load
from tamp.solution import PlanStep
from tamp.status import Status

from .continuous_tamp_sim import PlanError, inside, simulate
from tests.conftest import PDDLSTREAM as SHARED_PDDLSTREAM

HERE = Path(__file__).resolve().parent
PDDLSTREAM = SHARED_PDDLSTREAM / "continuous_tamp"
PROBLEM = HERE / "continuous_tamp" / "problem.py"
pytestmark = pytest.mark.skipif(not (PDDLSTREAM / "domain.pddl").exists(), reason="shared/pddlstream not present")

GOALS = {  # block -> regions, block -> pose, per problem (from the problem's docstring, not its code)
    "tight": ({"a": [(5.0, 10.0)], "b": [(5.0, 10.0)]}, {}),
    "blocked": ({"a": [(5.0, 10.0)]}, {}),
    "blocked_cost": ({"a": [(2.0, 10.0)], "b": [(2.0, 10.0)]}, {}),
    "dual": ({"a": [(5.0, 10.0)], "b": [(5.0, 10.0)]}, {}),  # red (-10, -8.5) holds no block
    "mirror": ({}, {"a": [2.0, 0.0], "b": [5.0, 0.0]}),
}


def load_problem(name: str, seed: int):
    return load(domain=PDDLSTREAM / "domain.pddl", stream=PDDLSTREAM / "stream.pddl", problem=PROBLEM,
                name=name, seed=seed)


def check(problem, solution, name: str) -> None:
    init_poses = {f[1]: f[2] for f in problem.init if f[0] == "AtPose"}
    init_confs = {f[1]: f[2] for f in problem.init if f[0] == "AtConf"}
    poses, confs, held = simulate(solution.plan, init_poses, init_confs)
    assert not held, "a block is still held at the end"
    regions, goal_poses = GOALS[name]
    for block, allowed in regions.items():
        assert any(inside(poses[block], r) for r in allowed), f"{block} at {poses[block]} is not in {allowed}"
    for block, pose in goal_poses.items():
        assert np.allclose(poses[block], pose)
    for robot, q in init_confs.items():
        assert np.allclose(confs[robot.lower()], q), f"{robot} is not back at its start"
    # cost: each move 10 + the L1 distance; each pick and place 1
    expected = sum(10 + np.abs(np.asarray(s.args[3]) - np.asarray(s.args[1])).sum() if s.action == "move" else 1.0
                   for s in solution.plan)
    assert solution.cost == pytest.approx(expected)


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5])
@pytest.mark.parametrize("name", sorted(GOALS))
def test_pddlstream_continuous_tamp_solves(name: str, seed: int) -> None:
    problem = load_problem(name, seed)
    solution = solve(problem, seed=seed, max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    check(problem, solution, name)


@pytest.mark.parametrize("name", ["tight-8", "blocked-5"])
def test_more_blocks_as_pddlstreams_generators_make_them(name: str) -> None:
    """PDDLStream's ``run.py -n N``: six blocks that stand in nobody's way (tight-8), three beside
    the blocker (blocked-5). The plan moves only the blocks it must: A and B (B first in
    blocked-5, out of A's way), and the simulator checks every step."""
    problem = load_problem(name, 0)
    solution = solve(problem, seed=0, max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    kind = name.split("-")[0]
    check(problem, solution, kind)
    picks = [s.args[1] for s in solution.plan if s.action == "pick"]
    assert set(picks) == {"A", "B"}, picks
    if kind == "blocked":
        assert picks[0] == "B" and picks[-1] == "A"


def test_blocked_moves_the_blocker_first() -> None:
    problem = load_problem("blocked", 1)
    solution = solve(problem, seed=1, max_time=60)
    picks = [s.args[1] for s in solution.plan if s.action == "pick"]
    assert picks[0] == "B" and picks[-1] == "A"


def test_simulator_rejects_a_colliding_place() -> None:
    """A hand-made plan: pick A, carry it over B and put it down on B."""
    a, b = np.array([0.0, 0.0]), np.array([7.5, 0.0])
    q0, qa, qb = np.array([-5.0, 6.0]), a + [0, 5], b + [0, 5]
    g = np.array([0.0, -2.5])
    path = lambda q1, q2: [q1, np.array([q1[0], 5.0]), np.array([q2[0], 5.0]), q2]  # noqa: E731
    plan = [PlanStep("move", ("r0", q0, path(q0, qa), qa)), PlanStep("pick", ("r0", "A", a, g, qa)),
            PlanStep("move", ("r0", qa, path(qa, qb), qb)), PlanStep("place", ("r0", "A", b, g, qb))]
    simulate(plan[:3], {"A": a, "B": b}, {"r0": q0})  # fine so far
    with pytest.raises(PlanError, match="collides with b"):
        simulate(plan, {"A": a, "B": b}, {"r0": q0})


def test_cli_reads_pddlstream_files_unchanged() -> None:
    out = subprocess.run([sys.executable, "-m", "tamp", "solve", str(PDDLSTREAM / "domain.pddl"),
                          str(PDDLSTREAM / "stream.pddl"), str(PROBLEM), "--problem", "tight", "--json",
                          "--max-time", "60"], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    assert result["status"] == "solved"
    assert [s["action"] for s in result["plan"]].count("place") >= 2
    assert "Duration" in out.stderr and "warning" in out.stderr  # the function the domain does not list


@pytest.mark.parametrize("name,seed", [("tight", 0), ("blocked", 1), ("mirror", 0)])
def test_streams_in_a_worker_process_give_the_plans_of_streams_in_process(name, seed) -> None:
    plans = []
    for isolation in ("none", "process"):
        s = solve(load_problem(name, seed), seed=seed, max_time=60, isolation=isolation)
        assert s.status is Status.SOLVED, s.message
        assert s.stats["isolation"]["forks"] == (isolation == "process")
        plans.append(s.to_json()["plan"])
    assert plans[0] == plans[1]
