"""Independent plan validation with unified-planning's sequential plan validator (optional dependency)."""
from __future__ import annotations

from pathlib import Path
from typing import Sequence


def up_validate(domain_file: Path, problem_file: Path, plan: Sequence[tuple[str, Sequence[str]]]) -> bool | None:
    """True/False from unified-planning's validator; None when it cannot read the domain or is not installed."""
    try:
        import unified_planning.shortcuts as ups
        from unified_planning.engines.plan_validator import SequentialPlanValidator
        from unified_planning.io import PDDLReader
        from unified_planning.plans import ActionInstance, SequentialPlan
    except ImportError:
        return None
    ups.get_environment().credits_stream = None
    try:
        problem = PDDLReader().parse_problem(str(domain_file), str(problem_file))
    except Exception:  # the reader rejects some IPC domains (derived predicates, 'either' in predicates)
        return None
    actions = [ActionInstance(problem.action(name), [problem.object(a) for a in args]) for name, args in plan]
    validator = SequentialPlanValidator()
    validator.skip_checks = True  # it refuses undefined numeric values that the plan never reads
    result = validator.validate(problem, SequentialPlan(actions))
    return result.status.name == "VALID"
