"""What a solve returns: status, plan with the user's values, cost and statistics as data."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from tamp.status import Status


@dataclass(frozen=True)
class PlanStep:
    """One action of a plan: its name, its arguments (the user's own objects) and its cost."""

    action: str
    args: tuple[Any, ...]
    cost: float = 1.0

    def __str__(self) -> str:
        return "(" + " ".join([self.action] + [format_value(a) for a in self.args]) + ")"


@dataclass(frozen=True)
class Solution:
    """The outcome of a solve. ``message`` explains a failure; ``stats`` is plain data;
    ``certificate`` lists the static facts (initial or certified by streams) the plan relies on."""

    status: Status
    plan: tuple[PlanStep, ...] | None
    cost: float | None
    stats: dict[str, Any] = field(default_factory=dict)
    message: str = ""
    certificate: tuple[tuple[Any, ...], ...] = ()

    @property
    def solved(self) -> bool:
        """True when the status is ``solved``."""
        return self.status is Status.SOLVED

    def to_json(self) -> dict[str, Any]:
        """The JSON document of ``tamp solve --json`` (numpy arrays become nested lists)."""
        return {
            "status": self.status.value,
            "plan": None if self.plan is None else [
                {"action": s.action, "args": [to_jsonable(a) for a in s.args], "cost": s.cost} for s in self.plan],
            "cost": self.cost,
            "stats": to_jsonable(self.stats),
            "message": self.message,
            "certificate": [to_jsonable(list(f)) for f in self.certificate],
        }


def to_jsonable(value: Any) -> Any:
    """Numbers, strings, lists and dicts for JSON; arrays as nested lists; anything else as its repr."""
    if isinstance(value, (str, bool, int)) or value is None:
        return value
    if isinstance(value, float):
        return value if value == value and abs(value) != float("inf") else str(value)
    if isinstance(value, dict):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_jsonable(v) for v in value]
    tolist = getattr(value, "tolist", None)
    if callable(tolist):
        return to_jsonable(tolist())
    to_json = getattr(value, "to_json", None)  # user values may describe themselves
    if callable(to_json):
        return to_jsonable(to_json())
    return repr(value)


def format_value(value: Any) -> str:
    """A short text for a plan argument: symbols as they are, numbers rounded, arrays as [x y]."""
    if isinstance(value, str):
        return value
    if isinstance(value, float):
        return f"{value:.4g}"
    tolist = getattr(value, "tolist", None)
    if callable(tolist):
        value = tolist()
    if isinstance(value, (list, tuple)):
        inner = " ".join(format_value(v) for v in value)
        return f"[{inner}]"
    return str(value)
