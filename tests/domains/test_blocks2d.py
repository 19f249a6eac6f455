"""blocks2d end to end: each problem solves and its plan survives an independent simulation."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tamp.api import solve
from tamp.loading import load, run_problem_module
from tamp.status import Status

from .blocks2d_sim import PlanError, inside, simulate

DOMAIN = Path(__file__).resolve().parents[2] / "domains" / "blocks2d"
MODULE = run_problem_module(DOMAIN / "problem.py")
GOALS = {"one": {"a": "red"}, "blocked": {"a": "red"}, "tight": {"a": "green", "b": "green"},
         "clear": {"a": "blue", "b": "blue"}}
ALGORITHMS = ["adaptive", "focused", "incremental"]


def init_poses(name: str) -> dict[str, np.ndarray]:
    return {f[1]: f[2] for f in MODULE["problems"][name]["init"] if f[0] == "AtPose"}


@pytest.mark.parametrize("algorithm", ALGORITHMS)
@pytest.mark.parametrize("name", sorted(GOALS))
def test_problem_solves_and_simulates(name: str, algorithm: str) -> None:
    """Every problem, with every algorithm (so adaptive solves whatever incremental solves)."""
    problem = load(DOMAIN, name=name, seed=1)
    s = solve(problem, algorithm=algorithm, max_time=120)
    assert s.status is Status.SOLVED, s.message
    poses, held = simulate(s.plan, init_poses(name), MODULE["WIDTHS"], MODULE["START"])
    assert held is None
    for block, region in GOALS[name].items():
        assert inside(poses[block], MODULE["WIDTHS"][block], MODULE["REGIONS"][region])
    # the cost is the sum of the functions on the real values
    expected = sum(MODULE["distance"](st.args[0], st.args[2]) if st.action == "move" else 1.0 for st in s.plan)
    assert s.cost == pytest.approx(expected)


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_blocked_moves_b_out_first(algorithm: str) -> None:
    s = solve(load(DOMAIN, name="blocked", seed=0), algorithm=algorithm, max_time=60)
    picks = [st.args[0] for st in s.plan if st.action == "pick"]
    assert "b" in picks and picks[-1] == "a"  # b leaves red before a's last placement
    poses, _ = simulate(s.plan, init_poses("blocked"), MODULE["WIDTHS"], MODULE["START"])
    assert inside(poses["a"], 2.0, MODULE["REGIONS"]["red"])
    assert abs(poses["a"][0] - poses["b"][0]) >= 2.0


def test_plan_values_are_the_users_objects() -> None:
    problem = load(DOMAIN, name="one", seed=0)
    s = solve(problem, algorithm="incremental")
    start = next(f[1] for f in problem.init if f[0] == "AtConf")
    assert s.plan[0].args[0] is start  # identity kept, not a copy
    assert isinstance(s.plan[1].args[1], np.ndarray)


def test_simulator_rejects_a_broken_plan() -> None:
    s = solve(load(DOMAIN, name="one", seed=0), algorithm="incremental")
    with pytest.raises(PlanError):
        simulate(s.plan[1:], init_poses("one"), MODULE["WIDTHS"], MODULE["START"])


def test_stats_are_data() -> None:
    s = solve(load(DOMAIN, name="blocked", seed=0), algorithm="incremental")
    st = s.stats
    assert st["iterations"] >= 1 and st["search_calls"] == st["iterations"]
    assert st["streams"]["s-pose"]["calls"] >= 1 and st["streams"]["t-cfree"]["calls"] >= 1
    assert set(st["streams"]["s-ik"]) == {"calls", "successes", "failures", "outputs", "errors", "timeouts", "wild_facts", "time"}
    assert st["stream_calls"] == sum(v["calls"] for v in st["streams"].values())


def test_obstacle_is_cleared_by_adaptive() -> None:
    """b sits in the middle of blue, so a fits nowhere until b has moved; both must end in blue."""
    s = solve(load(DOMAIN, name="clear", seed=1), max_time=120)
    assert s.status is Status.SOLVED and s.stats["algorithm"] == "adaptive"
    picks = [st.args[0] for st in s.plan if st.action == "pick"]
    assert "b" in picks and "a" in picks


def test_adaptive_samples_less_than_incremental() -> None:
    calls = {}
    for alg in ("adaptive", "incremental"):
        s = solve(load(DOMAIN, name="blocked", seed=2), algorithm=alg)
        calls[alg] = sum(v["calls"] for k, v in s.stats["streams"].items() if k != "dist")
    assert calls["adaptive"] < calls["incremental"]


@pytest.mark.parametrize("algorithm,name", [(a, n) for a in ALGORITHMS for n in ("blocked", "tight")])
def test_same_seed_same_plan(algorithm: str, name: str) -> None:
    plans = []
    for _ in range(2):
        s = solve(load(DOMAIN, name=name, seed=1), algorithm=algorithm, max_iterations=400)
        assert s.status is Status.SOLVED
        plans.append([(st.action, [np.asarray(a).tolist() if not isinstance(a, str) else a for a in st.args])
                      for st in s.plan])
    assert plans[0] == plans[1]


@pytest.mark.parametrize("name", sorted(GOALS))
def test_forall_form_plans_like_the_derived_form(name: str, tmp_path) -> None:
    """domain_forall.pddl says "no collision" with forall/imply, domain.pddl with a derived
    UnsafePose: both compile to the same task, so the same seed gives the same plan and calls."""
    derived = load(DOMAIN, name=name, seed=2)
    forall = load(domain=DOMAIN / "domain_forall.pddl", stream=DOMAIN / "stream.pddl",
                  problem=DOMAIN / "problem.py", name=name, seed=2)
    # and a third way: the derived predicate's body written inline as (not (exists ...))
    text = (DOMAIN / "domain_forall.pddl").read_text()
    start = text.index("(forall (?b2 - block ?p2)")
    end = text.index("(CFree ?b ?p ?b2 ?p2))))", start) + len("(CFree ?b ?p ?b2 ?p2))))")
    inline = text[:start] + ("(not (exists (?b2 - block ?p2) (and (Pose ?b2 ?p2) (AtPose ?b2 ?p2) "
                             "(not (CFree ?b ?p ?b2 ?p2))))))") + text[end:]
    (tmp_path / "domain.pddl").write_text(inline)
    not_exists = load(domain=tmp_path / "domain.pddl", stream=DOMAIN / "stream.pddl",
                      problem=DOMAIN / "problem.py", name=name, seed=2)
    a = solve(derived, seed=2, max_time=60)
    b = solve(forall, seed=2, max_time=60)
    c = solve(not_exists, seed=2, max_time=60)
    assert a.status is b.status is c.status is Status.SOLVED, (a.message, b.message, c.message)
    assert [str(s) for s in a.plan] == [str(s) for s in b.plan] == [str(s) for s in c.plan]
    assert a.stats["stream_calls"] == b.stats["stream_calls"] == c.stats["stream_calls"]
    poses, held = simulate(b.plan, init_poses(name), MODULE["WIDTHS"], MODULE["START"])
    assert held is None
    for block, region in GOALS[name].items():
        assert inside(poses[block], MODULE["WIDTHS"][block], MODULE["REGIONS"][region])


def test_a_placement_that_a_test_keeps_refusing_is_not_given_up(caplog) -> None:
    """clear, seed 7: block b must go into blue, where block a, moved there by an earlier step of
    the same stream plan, leaves little room; the collision test refuses b's sampled poses more
    than 8 times against a's one pose. Such a skeleton is unlucky, not wrong: it is kept (when a
    test's refusals gave it up, this seed and seed 0 timed out at 30 s) and the plan simulates."""
    import logging
    import re

    caplog.set_level(logging.INFO, logger="tamp")
    problem = load(DOMAIN, name="clear", seed=7)
    s = solve(problem, max_time=120, seed=7)
    assert s.status is Status.SOLVED, s.message
    poses, held = simulate(s.plan, init_poses("clear"), MODULE["WIDTHS"], MODULE["START"])
    assert held is None and all(inside(poses[b], MODULE["WIDTHS"][b], MODULE["REGIONS"]["blue"]) for b in "ab")
    refusals: dict[str, int] = {}
    for record in caplog.records:
        found = re.search(r"test t-cfree\(b, #\d+=\S+ \S+, a, (#\d+)=", record.getMessage())
        if found:
            refusals[found.group(1)] = refusals.get(found.group(1), 0) + 1
    assert max(refusals.values()) > 8  # the same pose of a refused b's samples more than 8 times
    assert not any("given up" in record.getMessage() for record in caplog.records)
