"""Shared fixtures: paths to the benchmark set and the test data."""
from __future__ import annotations

import csv
import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).resolve().parent / "data"
#: the team's shared folder (benchmarks, PDDLStream's example files): beside the checkout, or
#: wherever TAMP_SHARED says; tests that need it are skipped when it is absent
SHARED = Path(os.environ.get("TAMP_SHARED", ROOT.parent / "shared"))
BENCHMARKS = SHARED / "benchmarks"
PDDLSTREAM = SHARED / "pddlstream"


def benchmark_tasks() -> list[dict[str, str]]:
    """The rows of shared/benchmarks/tasks.tsv (empty when the folder is absent)."""
    tsv = BENCHMARKS / "tasks.tsv"
    if not tsv.exists():
        return []
    with tsv.open() as f:
        return list(csv.DictReader(f, delimiter="\t"))


@pytest.fixture
def data_dir() -> Path:
    return DATA
