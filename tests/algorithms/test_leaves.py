"""Leaf samplers: the samplers whose outputs no other sampler, no cost function and no stream
marked ``tamp.eager`` takes, also through the tests (and the facts they certify) in between.
A sweep after a skeleton dies on one makes no new chains, so it is swept at least once per death."""
from __future__ import annotations

from pathlib import Path

import pytest

from tamp import TampProblem, solve
from tamp.algorithms.focused import Optimistic
from tamp.loading import import_problem, load
from tamp.settings import Settings
from tamp.status import Status

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("folder, leaves", [
    ("tests/corpus/doorway", {"edge"}),  # tracks: only the test `clear` and the actions take them
    ("domains/blocks2d", {"s-motion"}),  # motions: only t-cfree and the actions
    ("tests/corpus/fluent2d", {"s-motion"}),
    ("tests/corpus/rooms", set()),  # s-motion's Traj: the cost function Length prices it
    ("tests/corpus/fleet", set()),  # Length, and an external collision predicate on every conf
    ("tests/corpus/stacker", set()),  # every output feeds another sampler
])
def test_the_leaves_of_each_domain(folder: str, leaves: set[str]) -> None:
    state = Optimistic(load(ROOT / folder, seed=0), Settings(seed=0))
    assert set(state.leaves) == leaves


CHAIN_DOMAIN = """
(define (domain chain)
  (:requirements :strips)
  (:predicates (A ?x) (B ?y) (C ?y) (Ok ?y) (Done))
  (:action go :parameters (?x ?y) :precondition (and (A ?x) (B ?y) (Ok ?y)) :effect (Done)))
"""
CHAIN_STREAMS = """
(define (stream chain)
  (:stream make-b :inputs (?x) :domain (A ?x) :outputs (?y) :certified (B ?y))
  (:stream check :inputs (?y) :domain (B ?y) :certified (C ?y))
  (:stream use-c :inputs (?y) :domain (C ?y) :outputs (?z) :certified (Ok ?z)))
"""


def test_a_sampler_feeding_another_through_a_test_is_no_leaf() -> None:
    """``make-b``'s outputs reach ``use-c`` only through the test ``check``: not a leaf;
    ``use-c``'s outputs only an action takes: a leaf."""
    problem = TampProblem.from_python(CHAIN_DOMAIN, CHAIN_STREAMS, [("A", "a")], ("Done",),
                                      {"make-b": lambda x: iter([(x + "b",)]), "check": lambda y: True,
                                       "use-c": lambda y: iter([(y,)])})
    assert set(Optimistic(problem, Settings(seed=0)).leaves) == {"use-c"}


def test_a_lazy_roadmap_is_swept_rather_than_proposed_one_pair_per_search() -> None:
    """doorway with ``edge`` left lazy (as PDDLStream's namo leaves compute-motion): without the
    leaf sweep the adaptive algorithm ran 908 optimistic searches (56.5 s), one dead skeleton per
    failing pair of configurations; with it, 35."""
    folder = ROOT / "tests/corpus/doorway"
    lazy = import_problem(str(folder / "problem.py")).build("doorway", eager=False)
    problem = TampProblem.from_python((folder / "domain.pddl").read_text(), (folder / "stream.pddl").read_text(),
                                      lazy["init"], lazy["goal"], lazy["streams"], objects=lazy["objects"])
    solution = solve(problem, algorithm="adaptive", max_time=60, seed=0)
    assert solution.status is Status.SOLVED, solution.message
    assert solution.stats["swept"] > 0
    assert solution.stats["optimistic_searches"] <= 80
