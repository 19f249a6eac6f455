"""The classical benchmark set of ``shared/benchmarks`` (listed in ``tasks.tsv``)."""
from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

#: Where the benchmark set lies next to a checkout of the repository.
DEFAULT_ROOT = Path(__file__).resolve().parents[2].parent / "shared" / "benchmarks"
STRIPS_DOMAINS = frozenset({
    "blocks", "logistics", "rovers", "visitall", "elevators", "sokoban", "scanalyzer", "miconic",
    "zenotravel", "gripper", "depot", "driverlog", "freecell", "satellite",
})


@dataclass(frozen=True)
class BenchmarkTask:
    domain: str
    name: str
    domain_file: Path
    problem_file: Path

    @property
    def strips(self) -> bool:
        return self.domain in STRIPS_DOMAINS

    @property
    def label(self) -> str:
        return f"{self.domain}/{self.name}"


def load_tasks(root: Path = DEFAULT_ROOT) -> list[BenchmarkTask]:
    """The tasks of ``root/tasks.tsv``, in file order."""
    with (root / "tasks.tsv").open() as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    return [BenchmarkTask(r["domain"], r["task"], root / r["domain_file"], root / r["problem_file"]) for r in rows]
