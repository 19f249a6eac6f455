"""Reference planners run as whole processes (pyperplan, Fast Downward) for comparison tables."""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class ExternalRun:
    solved: bool
    time: float
    plan_length: int | None
    note: str = ""


def _run(cmd: list[str], timeout: float, cwd: str | None = None, env: dict | None = None) -> tuple[subprocess.CompletedProcess | None, float]:
    start = time.perf_counter()
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=cwd, env=env)
    except subprocess.TimeoutExpired:
        return None, time.perf_counter() - start
    return proc, time.perf_counter() - start


def run_pyperplan(domain: Path, problem: Path, timeout: float) -> ExternalRun:
    """pyperplan ``-s gbf -H hff`` (PYTHONHASHSEED fixed so that its plans repeat)."""
    with tempfile.TemporaryDirectory() as tmp:
        prob_copy = Path(tmp) / problem.name
        prob_copy.write_text(problem.read_text())
        env = dict(os.environ, PYTHONHASHSEED="0")
        proc, elapsed = _run([sys.executable, "-m", "pyperplan", "-l", "warning", "-s", "gbf", "-H", "hff",
                              str(domain), str(prob_copy)], timeout, env=env)
        if proc is None:
            return ExternalRun(False, elapsed, None, "timeout")
        soln = Path(str(prob_copy) + ".soln")
        if proc.returncode != 0 or not soln.exists():
            return ExternalRun(False, elapsed, None, (proc.stderr.strip().splitlines() or ["failed"])[-1][:60])
        steps = [l for l in soln.read_text().splitlines() if l.strip().startswith("(")]
        return ExternalRun(True, elapsed, len(steps))


def fast_downward_script() -> Path | None:
    try:
        import up_fast_downward
    except ImportError:
        return None
    script = Path(up_fast_downward.__file__).parent / "downward" / "fast-downward.py"
    return script if script.exists() else None


def run_fast_downward(domain: Path, problem: Path, timeout: float, alias: str = "lama-first") -> ExternalRun:
    """Fast Downward with ``--alias`` (from the up-fast-downward wheel), in a scratch folder."""
    script = fast_downward_script()
    if script is None:
        return ExternalRun(False, 0.0, None, "not installed")
    with tempfile.TemporaryDirectory() as tmp:
        proc, elapsed = _run([sys.executable, str(script), "--alias", alias, str(domain), str(problem)],
                             timeout, cwd=tmp)
        if proc is None:
            return ExternalRun(False, elapsed, None, "timeout")
        plan = Path(tmp) / "sas_plan"
        if not plan.exists():
            return ExternalRun(False, elapsed, None, f"exit {proc.returncode}")
        steps = [l for l in plan.read_text().splitlines() if l.startswith("(")]
        return ExternalRun(True, elapsed, len(steps))
