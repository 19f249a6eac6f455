"""One run of a batch: a (problem, seed) solve in a fresh worker process with a hard deadline.

:func:`run_isolated` starts the worker, waits for its record and kills it past ``kill_after``
seconds: a crash or a hang costs that run only, and is reported as such (status ``crashed`` or
``killed``). Each run is a fresh Python process (``python -m tamp.batch.jobs``, the job as JSON
on its stdin), so nothing one run leaves behind (OMPL's process-wide generator, a stream's
globals) reaches the next, and the caller's own script is never re-imported: the plan depends
only on (problem, seed, options). The price is the interpreter's start and imports, about 0.7 s
a run on this machine.
"""
from __future__ import annotations

import contextlib
import io
import logging
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from tamp.settings import Settings
from tamp.solution import to_jsonable

#: statuses a batch record can have besides a solve's own (solved, unsolvable, timeout, ...)
CRASHED = "crashed"  # the worker process died (a signal, os._exit, a fault in a C extension)
KILLED = "killed"    # the worker ran past its deadline and was killed (a stream that swallowed signals)
OUTPUT_KEPT = 4000   # characters of what user code printed that a record keeps


@dataclass(frozen=True)
class Job:
    """One (problem, seed) of a batch; ``problem`` None is a problem.py's only problem."""

    problem: str | None
    seed: int

    @property
    def key(self) -> tuple[str, int]:
        return (self.problem or "", self.seed)


@dataclass(frozen=True)
class Files:
    """The files of the domain solved: domain.pddl, stream.pddl (or None), problem.py."""

    domain: str
    stream: str | None
    problem: str


def options_of(settings: Settings) -> dict[str, Any]:
    """The options a record carries (and resuming compares): everything that can change a plan."""
    chosen = {k: v for k, v in asdict(settings).items() if k not in ("seed", "progress")}
    return to_jsonable(chosen)


def solve_job(files: Files, job: Job, settings: Settings) -> dict[str, Any]:
    """Load and solve one job in this process; its record (a solve's JSON document plus the job,
    the options, the time, and the scene when problem.py has a ``scene()`` hook)."""
    from tamp.api import call_hook, replay_checked, solve
    from tamp.errors import TampError
    from tamp.loading import load
    from tamp.solution import Solution
    from tamp.status import Status

    began = time.perf_counter()
    printed = io.StringIO()
    scene = goal = None
    with contextlib.redirect_stdout(printed):
        try:
            problem = load(domain=files.domain, stream=files.stream, problem=files.problem, name=job.problem,
                           seed=job.seed)
            goal = to_jsonable(problem.goal)
            result = solve(problem, settings.with_(seed=job.seed, progress=False))
            if settings.validate:
                result = replay_checked(problem, result)
            if "scene" in problem.hooks:
                scene = to_jsonable(call_hook(problem, "scene"))
            document = result.to_json()
        except TampError as err:
            document = Solution(Status.ERROR, None, None, {}, err.format()).to_json()
    record = {"problem": job.problem, "seed": job.seed, **document, "goal": goal, "scene": scene,
              "options": options_of(settings), "time": round(time.perf_counter() - began, 6)}
    if printed.getvalue():
        record["stdout"] = printed.getvalue()[-OUTPUT_KEPT:]
    return record


def worker_main() -> None:
    """The worker process (``python -m tamp.batch.jobs``): a job as JSON on stdin, its record as
    one JSON line on stdout (what user code prints is kept in the record, not mixed in)."""
    import json
    import sys

    request = json.loads(sys.stdin.read())
    logging.basicConfig(level=request["log_level"], format="tamp batch worker: %(message)s")
    logging.getLogger("tamp").setLevel(request["log_level"])
    files, job = Files(**request["files"]), Job(**request["job"])
    settings = Settings(**request["settings"])
    try:
        record = solve_job(files, job, settings)
    except BaseException as exc:  # a bug of ours, or user code raising past every guard
        record = failure(job, settings, "error", f"the run raised {type(exc).__name__}: {exc}", None)
    sys.__stdout__.write(json.dumps(record) + "\n")
    sys.__stdout__.flush()


def failure(job: Job, settings: Settings, status: str, message: str, seconds: float | None) -> dict[str, Any]:
    """The record of a run that gave no result of its own."""
    return {"problem": job.problem, "seed": job.seed, "status": status, "plan": None, "cost": None, "stats": {},
            "message": message, "certificate": [], "goal": None, "scene": None, "options": options_of(settings),
            "time": None if seconds is None else round(seconds, 6)}


def kill_after_default(settings: Settings) -> float:
    """How long a worker may run: its time budget, a tenth more, and 30 s to start and load."""
    return settings.max_time * 1.1 + 30.0


def run_isolated(files: Files, job: Job, settings: Settings, kill_after: float | None = None,
                 log_level: int = logging.ERROR) -> dict[str, Any]:
    """Run one job in a fresh Python process; its record, or a ``crashed``/``killed`` record
    (with the end of what the worker wrote on stderr)."""
    import json
    import subprocess
    import sys
    import tempfile

    limit = kill_after if kill_after is not None else kill_after_default(settings)
    request = json.dumps({"files": asdict(files), "job": asdict(job), "settings": asdict(settings),
                          "log_level": log_level})
    began = time.perf_counter()
    with tempfile.TemporaryFile("w+") as errors:
        proc = subprocess.Popen([sys.executable, "-m", "tamp.batch.jobs"], stdin=subprocess.PIPE,
                                stdout=subprocess.PIPE, stderr=errors, text=True)
        try:
            out, _ = proc.communicate(request, timeout=None if limit == float("inf") else limit)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.communicate()
            return failure(job, settings, KILLED, f"the worker ran past {limit:.4g}s and was killed",
                           time.perf_counter() - began)
        errors.seek(0)
        tail = errors.read()[-500:].strip()
    lines = [line for line in out.splitlines() if line.startswith("{")]
    if proc.returncode == 0 and lines:
        return json.loads(lines[-1])
    said = f"; it said: {tail}" if tail else ""
    return failure(job, settings, CRASHED, f"the worker process died (exit code {proc.returncode}){said}",
                   time.perf_counter() - began)


def job_files(folder: Path, domain: Path | None = None, stream: Path | None = None) -> Files:
    """The files of a domain folder (domain and stream files may be kept elsewhere)."""
    from tamp.loading import Source

    source = Source.of(folder, domain, stream)
    return Files(str(source.domain.resolve()), str(source.stream.resolve()) if source.stream else None,
                 str(source.problem.resolve()))


if __name__ == "__main__":
    worker_main()
