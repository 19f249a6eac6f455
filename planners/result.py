"""What a search returns: a status, the plan as operator indices, and statistics."""
from __future__ import annotations

import enum
from dataclasses import dataclass, field


class SearchStatus(enum.Enum):
    SOLVED = "solved"
    UNSOLVABLE = "unsolvable"   # the reachable state space was exhausted
    TIMEOUT = "timeout"         # out of budget (time or expansions)


@dataclass
class SearchStats:
    expanded: int = 0
    generated: int = 0
    evaluated: int = 0
    dead_ends: int = 0
    reopened: int = 0
    time: float = 0.0

    def as_dict(self) -> dict[str, float]:
        return {"expanded": self.expanded, "generated": self.generated, "evaluated": self.evaluated,
                "dead_ends": self.dead_ends, "reopened": self.reopened, "search_time": round(self.time, 6)}


@dataclass(frozen=True)
class SearchResult:
    status: SearchStatus
    plan: tuple[int, ...] | None
    cost: float | None
    stats: SearchStats = field(default_factory=SearchStats)
