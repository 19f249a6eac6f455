"""One budget for every algorithm (tamp/algorithms/scaffold.py) and one Settings for every solve."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from tamp import Settings, Status, TampError, load, solve
from tamp.planning import plan_pddl

ROOT = Path(__file__).resolve().parents[2]
BLOCKS2D = ROOT / "domains" / "blocks2d"

DOMAIN = """(define (domain line) (:requirements :strips)
  (:predicates (at ?x) (link ?x ?y))
  (:action go :parameters (?x ?y) :precondition (and (at ?x) (link ?x ?y))
   :effect (and (at ?y) (not (at ?x)))))"""
PROBLEM = """(define (problem p) (:domain line) (:objects a b c d)
  (:init (at a) (link a b) (link b c) (link c d)) (:goal (at d)))"""


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
def test_max_expansions_zero_stops_a_tamp_solve(algorithm: str) -> None:
    s = solve(load(BLOCKS2D, name="one", seed=1), algorithm=algorithm, seed=1, max_expansions=0)
    assert s.status is Status.TIMEOUT and "expansions" in s.message and s.stats["expanded"] == 0


@pytest.mark.parametrize("algorithm", ["adaptive", "incremental"])
def test_expansions_are_summed_over_every_search(algorithm: str) -> None:
    # improve=0: the cheaper-plan search after the first plan is optional work, which a cut
    # budget simply skips (the first plan is then returned); without it every expansion counted
    # here was needed to find a plan
    full = solve(load(BLOCKS2D, name="blocked", seed=1), algorithm=algorithm, seed=1, improve=0)
    assert full.solved and full.stats["expanded"] > 2
    cut = solve(load(BLOCKS2D, name="blocked", seed=1), algorithm=algorithm, seed=1, improve=0,
                max_expansions=full.stats["expanded"] // 2)
    assert cut.status is Status.TIMEOUT and "expansions" in cut.message
    assert cut.stats["expanded"] <= full.stats["expanded"] // 2 + 1


def test_cli_max_expansions_zero_exits_3_with_one_json_object() -> None:
    r = subprocess.run([sys.executable, "-m", "tamp", "solve", str(BLOCKS2D), "--max-expansions", "0", "--json",
                        "-q"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 3
    out = json.loads(r.stdout)
    assert out["status"] == "timeout" and "expansions" in out["message"]


def test_plan_pddl_takes_the_same_settings_object() -> None:
    s = plan_pddl(DOMAIN, PROBLEM, Settings(search="astar", heuristic="hmax"))
    assert s.solved and [step.args for step in s.plan] == [("a", "b"), ("b", "c"), ("c", "d")]
    assert s.stats["search"] == "astar"
    cut = plan_pddl(DOMAIN, PROBLEM, Settings(search="astar", heuristic="hmax"), max_expansions=1)
    assert cut.status is Status.TIMEOUT


def test_unknown_option_names_the_known_ones() -> None:
    with pytest.raises(TampError, match="unknown option.*max_tme"):
        plan_pddl(DOMAIN, PROBLEM, max_tme=3)
    with pytest.raises(TampError, match="max_expansions must be a number >= 0"):
        Settings(max_expansions=-1)
