"""Why no plan was found: unreachable goal facts, what nothing produces, streams that kept failing."""
from __future__ import annotations

from typing import Any

from tamp.pddl.formulas import NEGATED_TEST_PREFIX, Literal, atoms_of, walk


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
    """Basic predicates needed by the goal (through derived predicates) that nothing produces."""
    domain = runtime.problem.domain
    produced = produced_predicates(runtime)
    axioms: dict[str, list] = {}
    for ax in domain.axioms:
        axioms.setdefault(ax.head, []).append(ax)
    seen: set[str] = set()
    missing: list[str] = []
    todo = sorted(goal_predicates)
    while todo:
        p = todo.pop()
        if p in seen or p == "=":
            continue
        seen.add(p)
        if p in axioms:
            for ax in axioms[p]:
                todo.extend(a.predicate for a in atoms_of(ax.body))
        elif p not in produced:
            missing.append(p)
    return sorted(missing)


def failing_streams(runtime: Any) -> list[str]:
    out = []
    for name, s in runtime.stats.items():
        if s.calls and s.failures:
            out.append(f"{name} failed {s.failures} of {s.calls} call(s)" + (f" ({s.errors} raised)" if s.errors else ""))
    return out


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
    parts.append(f"{runtime.total_calls} stream call(s), {state.iterations} iteration(s)")
    return "; ".join(parts)
