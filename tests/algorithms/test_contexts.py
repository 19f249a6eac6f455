"""A fluent stream that ended with nothing in a state: the optimistic task does not use its
stand-in outputs in that state again (tamp.algorithms.contexts)."""
from __future__ import annotations

from tamp.algorithms.contexts import block_failed_contexts
from tamp.planners.registry import run_search
from tamp.planners.task import GroundTask, Operator

FACTS = ("(ontable b2)", "(holding b1)", "(holding b2)")
FACT_ID = {("ontable", "b2"): 0, ("holding", "b1"): 1, ("holding", "b2"): 2}


def task() -> GroundTask:
    pick_b1 = Operator("pick", ("b1", "@0"), (), (), (1,), ())
    pick_b2 = Operator("pick", ("b2", "@1"), (0,), (), (2,), (0,))
    return GroundTask(facts=FACTS, init=1 << 0, goal_pos=(1,), goal_neg=(), operators=(pick_b1, pick_b2))


def outputs_of(name, inputs):
    return {"@0"} if (name, inputs) == ("sample-pickable", ("b1",)) else set()


def plan_of(t: GroundTask) -> list[str]:
    result = run_search(t)
    assert result.plan is not None
    return [str(t.operators[i]) for i in result.plan]


def test_an_action_is_kept_from_the_state_its_stream_failed_in() -> None:
    assert plan_of(task()) == ["(pick b1 @0)"]  # unconstrained: straight to b1
    failures = {("sample-pickable", ("b1",)): {(("ontable", "b2"),)}}  # failed while b2 stood on the table
    blocked, changed = block_failed_contexts(task(), failures, outputs_of, lambda name: ("ontable",), FACT_ID)
    assert changed
    assert plan_of(blocked) == ["(pick b2 @1)", "(pick b1 @0)"]
    assert blocked.operators[1] == task().operators[1]  # an action without the stand-in is unchanged


def test_a_state_that_differs_in_one_fact_is_not_blocked() -> None:
    # failed in the state where nothing stood on the table: the start (b2 on it) is another state
    failures = {("sample-pickable", ("b1",)): {()}}
    blocked, changed = block_failed_contexts(task(), failures, outputs_of, lambda name: ("ontable",), FACT_ID)
    assert changed
    assert plan_of(blocked) == ["(pick b1 @0)"]


def test_nothing_changes_without_a_stand_in_of_the_failed_instance() -> None:
    failures = {("sample-pickable", ("b3",)): {(("ontable", "b2"),)}}
    same, changed = block_failed_contexts(task(), failures, outputs_of, lambda name: ("ontable",), FACT_ID)
    assert not changed and same == task()
