"""Someone else's domain lists its conjuncts and actions in its own order: the order must not
change what a solve does. Every conjunction of every precondition and axiom body is shuffled
(semantics unchanged): the same seed must give the same plan, stream calls and cost; with the
lists of actions and axioms shuffled too, the same steps, calls and cost. PDDLStream's kuka domain writes its collision
test before the pose it is about; until the validator looked negated tests up last, its plans
relied on a different set of tests in each order."""
from __future__ import annotations

import random
from dataclasses import replace
from pathlib import Path

import pytest

import tamp
from tamp.pddl.formulas import And, transform
from tests.conftest import PDDLSTREAM

CT = PDDLSTREAM / "continuous_tamp"
HERE = Path(__file__).resolve().parent
KUKA = PDDLSTREAM / "pybullet_kuka"
KUKA_PROBLEM = HERE.parents[1] / "examples" / "kuka_panda" / "problem.py"
pytestmark = pytest.mark.skipif(not KUKA.exists(), reason="shared/pddlstream not present")


def shuffled(problem: tamp.TampProblem, rng: random.Random, lists: bool) -> tamp.TampProblem:
    """``problem`` with every conjunction's parts in another order, and (``lists``) its actions
    and axioms too."""
    def one(node):
        if isinstance(node, And):
            parts = list(node.parts)
            rng.shuffle(parts)
            return And(tuple(parts))
        return node

    d = problem.domain
    actions = [replace(a, precondition=transform(a.precondition, one)) for a in d.actions]
    axioms = [replace(x, body=transform(x.body, one)) for x in d.axioms]
    if lists:
        rng.shuffle(actions)
        rng.shuffle(axioms)
    return replace(problem, domain=replace(d, actions=tuple(actions), axioms=tuple(axioms)))


def fingerprint(problem: tamp.TampProblem, seed: int) -> tuple:
    s = tamp.solve(problem, seed=seed, max_time=60)
    assert s.solved, s.message
    return ([(step.action, repr(step.args)) for step in s.plan], s.stats["stream_calls"], s.cost)


CASES = [
    ("kuka serve", KUKA / "domain.pddl", KUKA / "stream.pddl", KUKA_PROBLEM, "serve", 1),
    ("continuous_tamp blocked", CT / "domain.pddl", CT / "stream.pddl",
     HERE / "continuous_tamp" / "problem.py", "blocked", 0),
]


@pytest.mark.parametrize("label, domain, stream, problem, name, seed", CASES, ids=[c[0] for c in CASES])
def test_a_domain_in_another_order_gives_the_same_solve(label, domain, stream, problem, name, seed) -> None:
    def load() -> tamp.TampProblem:
        return tamp.load(domain=domain, stream=stream, problem=problem, name=name, seed=seed)

    expected = fingerprint(load(), seed)
    for order in (1, 2, 3):
        assert fingerprint(shuffled(load(), random.Random(order), lists=False), seed) == expected, (label, order)
        # another order of the actions may break a tie between independent steps the other way
        # (kuka: the arm's last move home and the cook swap): the same steps and calls, the same cost
        plan, calls, cost = fingerprint(shuffled(load(), random.Random(order), lists=True), seed)
        assert (sorted(plan), calls, cost) == (sorted(expected[0]), expected[1], expected[2]), (label, order)
