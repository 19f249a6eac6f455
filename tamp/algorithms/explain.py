"""Why no plan was found: unreachable goal facts, what nothing produces, streams that kept failing."""
from __future__ import annotations

from typing import Any

from tamp.pddl.formulas import NEGATED_TEST_PREFIX, Literal, atoms_of, signed_atoms, walk


def produced_predicates(runtime: Any) -> set[str]:
    """Predicates that an initial fact, an action effect, a stream or an external predicate can make true."""
    problem = runtime.problem
    out = {f[0] for f in runtime.facts}
    out.update(n.atom.predicate for a in problem.domain.actions for n in walk(a.effect)
               if isinstance(n, Literal) and not n.negated)
    for s in problem.streams.streams:
        out.update(a.predicate for a in s.certified)
    out.update(p.name for p in problem.streams.predicates)
    out.update(NEGATED_TEST_PREFIX + p for p in runtime.negated)  # the false answers of those tests
    return out


def missing_producers(runtime: Any, goal_predicates: set[str]) -> list[str]:
    """Basic predicates that the goal needs and nothing produces: through derived predicates
    (any atom of their bodies) and through actions (a predicate that every action adding a
    needed one requires, positively, and that nothing produces)."""
    domain = runtime.problem.domain
    produced = {f[0] for f in runtime.facts}
    produced.update(a.predicate for s in runtime.problem.streams.streams for a in s.certified)
    produced.update(p.name for p in runtime.problem.streams.predicates)
    produced.update(NEGATED_TEST_PREFIX + p for p in runtime.negated)
    axioms: dict[str, list] = {}
    for ax in domain.axioms:
        axioms.setdefault(ax.head, []).append(ax)
    adders: dict[str, list] = {}
    for act in domain.actions:
        for n in walk(act.effect):
            if isinstance(n, Literal) and not n.negated:
                adders.setdefault(n.atom.predicate, []).append(act)
    memo: dict[str, frozenset[str]] = {}

    def missing(p: str, active: frozenset[str]) -> frozenset[str]:
        if p == "=" or p in active or (p in produced and p not in adders):
            return frozenset()
        if p in memo:
            return memo[p]
        inner = active | {p}
        if p in axioms:
            found = frozenset().union(*(missing(a.predicate, inner) for ax in axioms[p] for a in atoms_of(ax.body)))
        elif p not in adders:
            found = frozenset({p})
        else:  # reached only by actions: blocked if each of them needs something never produced
            per_action = [frozenset().union(*(missing(a.predicate, inner)
                                              for a, positive in signed_atoms(act.precondition) if positive))
                          for act in adders[p]]
            found = frozenset().union(*per_action) if all(per_action) else frozenset()
        memo[p] = found
        return found

    return sorted(frozenset().union(*(missing(p, frozenset()) for p in goal_predicates)))


def failing_streams(runtime: Any) -> list[str]:
    out = []
    for name, s in runtime.stats.items():
        if s.calls and s.failures:
            faults = [f"{n} {what}" for n, what in ((s.errors - s.timeouts, "raised"), (s.timeouts, "timed out")) if n]
            out.append(f"{name} failed {s.failures} of {s.calls} call(s)" + (f" ({', '.join(faults)})" if faults else ""))
    return out


def empty_streams(runtime: Any, limit: int = 5) -> list[str]:
    """Stream instances on the problem's own objects (no sampled value among their inputs) that
    ran out without giving a single output and did not raise: a grasp sampler with no grasp of
    an object too big for the hand. Up to ``limit``, and how many more. An IK stream that finds
    nothing for one sampled pose is not listed: other poses may do."""
    empty = [inst.describe(runtime.table) for inst in runtime.instances.values()
             if inst.kind == "stream" and inst.exhausted and not inst.outputs and inst.calls
             and not runtime.stats[inst.decl.name].errors
             and all(runtime.table.is_symbol(n) for n in inst.inputs)]
    return sorted(empty)[:limit] + ([f"{len(empty) - limit} more"] if len(empty) > limit else [])


def explain_failure(state: Any, proven: bool = False) -> str:
    """A short paragraph: what could not be reached and which streams kept failing."""
    runtime = state.runtime
    parts = []
    last = state.last_optimistic
    if last is not None and last.unreachable_goals:
        parts.append("goal facts unreachable even optimistically: " + ", ".join(last.unreachable_goals[:10]))
        preds = {g.strip("()").split()[0] for g in last.unreachable_goals if g.startswith("(")}
        missing = missing_producers(runtime, preds)
        if missing:
            parts.append("no action, stream or initial fact produces: " + ", ".join(missing))
    elif proven:
        parts.append("no plan exists even with optimistic stand-ins for every stream output")
    failing = failing_streams(runtime)
    if failing:
        parts.append("streams that failed: " + "; ".join(failing))
    empty = empty_streams(runtime)
    if empty:
        parts.append("streams that gave nothing at all: " + "; ".join(empty))
    parts.append(f"{runtime.total_calls} stream call(s), {state.iterations} iteration(s)")
    return "; ".join(parts)
