"""Values set aside: a value that failed a test in the binding it was sampled for is hidden from
the optimistic search until the complexity limit passes its level plus its failures."""
from __future__ import annotations

from tamp import TampProblem
from tamp.algorithms.binding import Binder
from tamp.algorithms.focused import Optimistic
from tamp.algorithms.optimistic import StandIns, optimistic_closure
from tamp.algorithms.runtime import StreamRuntime
from tamp.algorithms.skeletons import Skeleton
from tamp.settings import Settings

DOMAIN = """
(define (domain crowd)
  (:requirements :strips :negative-preconditions)
  (:predicates (Spot ?s) (Apart ?a ?b) (Used ?s) (Put ?s))
  (:action put :parameters (?s)
    :precondition (and (Spot ?s) (not (Used ?s)))
    :effect (and (Used ?s) (Put ?s))))
"""

STREAMS = """
(define (stream crowd)
  (:stream sample-spot :outputs (?s) :certified (Spot ?s))
  (:stream test-apart :inputs (?a ?b) :domain (and (Spot ?a) (Spot ?b)) :certified (Apart ?a ?b)))
"""


def crowd() -> TampProblem:
    def spots():
        for k in range(1, 100):
            yield (f"s{k}",)

    return TampProblem.from_python(DOMAIN, STREAMS, [("Spot", "s0")], ("Put", "s0"),
                                   {"sample-spot": spots, "test-apart": lambda a, b: a != b and a < b})


def test_facts_of_a_value_set_aside_are_hidden_until_the_limit_passes_its_level_plus_failures() -> None:
    runtime = StreamRuntime(crowd())
    try:
        decl = {d.name: d for d in runtime.decls}
        spots = runtime.get_instance(decl["sample-spot"], ())
        runtime.call(spots)  # s1, complexity 2 (inputs 0, + 1, + its one call)
        (first,) = spots.outputs[0]
        assert runtime.complexity[first] == 2

        def visible(limit: int) -> bool:
            closure = optimistic_closure(runtime, StandIns(), limit, {})
            return ("spot", first) not in closure.hidden

        assert visible(1) and visible(2)
        runtime.set_aside(first)
        runtime.set_aside(first)
        assert not visible(2) and not visible(3)  # 2 + 2 failures = 4
        assert visible(4)
        assert optimistic_closure(runtime, StandIns(), 3, {}).pruned  # hiding is pruning: no proof
    finally:
        runtime.close()


def test_a_failed_test_sets_aside_the_values_the_skeleton_sampled_and_only_those() -> None:
    """Binding a skeleton whose test fails on two values it sampled sets both aside; when the
    test is on a value it sampled and one it did not (the problem's own, or an earlier sample
    the plan reused), only the one it sampled."""
    state = Optimistic(crowd(), Settings())
    try:
        runtime = state.runtime
        decl = {d.name: d for d in runtime.decls}
        spots = runtime.get_instance(decl["sample-spot"], ())
        for _ in range(3):
            runtime.call(spots)
        (a,), (b,), (c,) = spots.outputs
        state.stand_ins.origin.update({"@x": ("sample-spot", (), 0), "@y": ("sample-spot", (), 0)})
        binder = Binder(state)
        sk = Skeleton(key=("k",), steps=[], tests=[("test-apart", ("@x", "@y"))], binding={"@x": b, "@y": a})
        verdict, roots, _ = binder.tests_hold(sk)
        assert verdict.value == "failed" and roots == {"@x", "@y"}
        assert runtime.failed_tests == {a: 1, b: 1}
        s0 = runtime.table.name("s0")  # the initial spot's object
        for other in (s0, a):  # s2 < s0 and s2 < s1 are false: the test fails
            sk = Skeleton(key=("k", other), steps=[], tests=[("test-apart", ("@x", other))], binding={"@x": c})
            verdict, roots, _ = binder.tests_hold(sk)
            assert verdict.value == "failed" and roots == {"@x"}
        assert runtime.failed_tests == {a: 1, b: 1, c: 2}
    finally:
        state.runtime.close()
