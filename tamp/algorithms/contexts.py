"""States a fluent stream gave nothing in: the optimistic task does not plan to use it there.

A stream with ``:fluents`` is called for the state where a candidate plan first uses its
outputs. When it ends without giving anything in that state (PDDLStream's ``advanced/fluent`` example: a block
is pickable only once the other is off the table), the optimistic search would otherwise
propose the same plan, in the same state, again and again: its stand-in does not say which
state it was tried in. Here each failed state becomes a derived fact that holds exactly when the
state's facts over the stream's ``:fluents`` predicates are that state's, and every action that
takes one of the instance's stand-in outputs gets that fact as a negative precondition.
"""
from __future__ import annotations

from dataclasses import replace
from typing import Any, Callable

from tamp.planners.task import AxiomRule, GroundTask

Context = tuple[tuple[str, ...], ...]


def block_failed_contexts(task: GroundTask, failures: dict[tuple[str, tuple[str, ...]], set[Context]],
                          outputs_of: Callable[[str, tuple[str, ...]], set[str]],
                          fluents_of: Callable[[str], tuple[str, ...]],
                          fact_id: dict[tuple[str, ...], int]) -> tuple[GroundTask, bool]:
    """``task`` with the actions that take the stand-in outputs of a failed fluent instance
    made inapplicable in the states it failed in; and whether any action was so restricted.

    ``failures`` maps (stream, inputs) to the contexts (sorted facts over its ``:fluents``
    predicates) it ended in without an output (a sampler that fails now and then is not
    blocked: it may give something there on its next call); ``outputs_of`` gives that instance's stand-in names in this
    task (empty if the closure made none), ``fact_id`` the ids of the grounder's facts."""
    n = len(task.facts)
    facts = list(task.facts)
    rules: list[AxiomRule] = []
    blocked: dict[int, list[int]] = {}
    scopes: dict[tuple[str, ...], list[int]] = {}
    taking: dict[str, list[int]] | None = None  # argument -> the operators that take it, in order
    for (name, inputs), contexts in sorted(failures.items(), key=lambda kv: (kv[0][0], kv[0][1])):
        outs = outputs_of(name, inputs)
        if not outs:
            continue
        if taking is None:
            taking = {}
            for i, o in enumerate(task.operators):
                for a in set(o.args):
                    taking.setdefault(a, []).append(i)
        ops = sorted({i for out in outs for i in taking.get(out, ())})
        if not ops:
            continue
        preds = tuple(sorted(fluents_of(name)))
        scope = scopes.get(preds)
        if scope is None:
            scope = scopes[preds] = sorted(fid for atom, fid in fact_id.items() if atom[0] in preds and fid < n)
        for context in sorted(contexts):
            pos = [fact_id.get(f) for f in context]
            if any(p is None or p >= n for p in pos):
                continue  # a fact of that state is not in this task: no state here is that one
            head = len(facts)
            facts.append(f"(failed-state {name} {' '.join(inputs)} {len(rules)})")
            neg = sorted(set(scope) - set(pos))  # type: ignore[arg-type]
            rules.append(AxiomRule(head, tuple(sorted(pos)), tuple(neg)))  # type: ignore[arg-type]
            for i in ops:
                blocked.setdefault(i, []).append(head)
    if not rules:
        return task, False
    operators = tuple(replace(o, neg=tuple(sorted(set(o.neg) | set(blocked[i])))) if i in blocked else o
                      for i, o in enumerate(task.operators))
    return replace(task, facts=tuple(facts), operators=operators, strata=task.strata + (tuple(rules),)), True


__all__ = ["block_failed_contexts"]
