"""Running a batch: every (problem, seed) job on local worker processes or as Ray tasks,
records appended to the batch file as runs finish, runs already in the file skipped."""
from __future__ import annotations

import json
import logging
import time
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Sequence

from tamp.batch.jobs import (
    CRASHED, Files, Job, failure, job_files, kill_after_default, options_of, run_isolated,
)
from tamp.batch.records import cut_partial_line, done_keys
from tamp.errors import TampError
from tamp.output_paths import check_output_path
from tamp.progress import Progress
from tamp.settings import Settings


@dataclass
class BatchReport:
    """What a batch did: runs made now, runs found done in the file, statuses of the new runs."""

    ran: int = 0
    skipped: int = 0
    counts: dict[str, int] = field(default_factory=dict)
    seconds: float = 0.0

    @property
    def rate(self) -> float:
        return self.ran / self.seconds if self.seconds > 0 else 0.0


def parse_seeds(text: str) -> list[int]:
    """``A..B`` (inclusive), ``N`` (1..N) or a comma-separated list."""
    try:
        if ".." in text:
            first, last = (int(x) for x in text.split("..", 1))
            if last < first:
                raise ValueError
            return list(range(first, last + 1))
        if "," in text:
            return [int(x) for x in text.split(",") if x.strip()]
        return list(range(1, int(text) + 1))
    except ValueError:
        raise TampError(f"bad --seeds '{text}'", expected="A..B (inclusive), N (1..N) or a list 1,5,9") from None


def make_jobs(files: Files, problems: Sequence[str] | None, seeds: Iterable[int]) -> list[Job]:
    """Every (problem, seed); ``problems`` None means every problem of the problem.py."""
    from tamp.loading import problem_names

    names = problem_names(Path(files.problem).parent) if problems is None else list(problems)
    if problems is not None:
        known = [n for n in problem_names(Path(files.problem).parent) if n]
        unknown = [n for n in problems if n not in known]
        if unknown:
            raise TampError(f"no problem named {', '.join(repr(n) for n in unknown)} in {files.problem}",
                            expected="one of " + (", ".join(known) or "(a problem.py without named problems)"))
    return [Job(name, seed) for name in names for seed in seeds]


def run_batch(folder: str | Path, out: str | Path, *, problems: Sequence[str] | None = None,
              seeds: Iterable[int] = range(1, 11), settings: Settings | None = None, workers: int = 1,
              ray_address: str | None = None, use_ray: bool = False, kill_after: float | None = None,
              domain: str | Path | None = None, stream: str | Path | None = None,
              progress: bool = False, log_level: int = logging.ERROR) -> BatchReport:
    """Solve every (problem, seed) of the domain in ``folder``, each in its own worker process,
    appending one JSON record per run to ``out`` as it finishes. Runs already in ``out`` (with the
    same options) are skipped: run again to resume. ``use_ray`` runs the jobs as Ray tasks (on
    the cluster at ``ray_address``, or a local Ray with ``workers`` CPUs)."""
    settings = settings or Settings()
    files = job_files(Path(folder), Path(domain) if domain else None, Path(stream) if stream else None)
    out = Path(out).resolve()
    inputs = [Path(p) for p in (files.domain, files.stream, files.problem) if p]
    check_output_path(out, [p.resolve() for p in inputs], "--out", expected="a .jsonl file")  # before any run
    jobs = make_jobs(files, problems, seeds)
    done = done_keys(out, options_of(settings))
    todo = [j for j in jobs if j.key not in done]
    report = BatchReport(skipped=len(jobs) - len(todo))
    limit = kill_after if kill_after is not None else kill_after_default(settings)
    cut_partial_line(out)
    bar = Progress(progress)
    began = time.perf_counter()

    def finished(record: dict[str, Any]) -> None:
        with out.open("a") as f:  # one line per run, written whole and flushed at once
            f.write(json.dumps(record) + "\n")
        report.ran += 1
        report.counts[record["status"]] = report.counts.get(record["status"], 0) + 1
        report.seconds = time.perf_counter() - began
        left = len(todo) - report.ran
        eta = f", eta {left / report.rate:.0f}s" if report.rate > 0 and left else ""
        statuses = " · ".join(f"{k} {v}" for k, v in sorted(report.counts.items()))
        bar.show(f"tamp batch: {report.ran}/{len(todo)} runs · {statuses} · {report.rate:.2f} runs/s{eta}",
                 force=not left)

    try:
        if use_ray:
            run_on_ray(files, todo, settings, limit, workers, ray_address, finished, log_level)
        else:
            run_local(files, todo, settings, limit, workers, finished, log_level)
    finally:
        bar.close()
    report.seconds = time.perf_counter() - began
    return report


def run_local(files: Files, jobs: list[Job], settings: Settings, limit: float, workers: int,
              finished: Callable[[dict[str, Any]], None], log_level: int) -> None:
    """Each job in its own process; ``workers`` of them at a time (threads wait on the processes)."""
    if workers < 1:
        raise TampError(f"--workers must be at least 1, got {workers}")
    with ThreadPoolExecutor(max_workers=workers) as pool:
        pending = {pool.submit(run_isolated, files, job, settings, limit, log_level) for job in jobs}
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                finished(future.result())


def run_on_ray(files: Files, jobs: list[Job], settings: Settings, limit: float, workers: int,
               address: str | None, finished: Callable[[dict[str, Any]], None], log_level: int) -> None:
    """Each job as one Ray task (a task runs the job in a process of its own, killed past its
    deadline, so a hang or crash loses that run only); results come back as they finish."""
    try:
        import ray
    except ImportError:
        raise TampError("--ray needs Ray", expected='pip install -e ".[ray]"') from None
    started_here = not ray.is_initialized()
    if started_here:
        if address:
            ray.init(address=address, logging_level=logging.ERROR, log_to_driver=False)
        else:
            ray.init(num_cpus=workers, include_dashboard=False, logging_level=logging.ERROR,
                     log_to_driver=False)
    try:
        task = ray.remote(num_cpus=1, max_retries=0)(run_isolated)
        refs = {task.remote(files, job, settings, limit, log_level): job for job in jobs}
        while refs:
            ready, _ = ray.wait(list(refs), num_returns=1)
            for ref in ready:
                job = refs.pop(ref)
                try:
                    finished(ray.get(ref))
                except ray.exceptions.RayError as exc:  # the task's worker itself died
                    finished(failure(job, settings, CRASHED, f"the Ray task failed: {exc}", None))
    finally:
        if started_here:
            ray.shutdown()
