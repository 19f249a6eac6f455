"""``tamp bench``: problems x algorithms x seeds -> a table (and optionally a CSV file).

Each solve runs in this process on a freshly loaded problem (``--seed`` as in
``tamp solve``). Stream calls are split into sampler and test calls (streams,
tests, external predicates) and cost-function calls.
"""
from __future__ import annotations

import csv
import statistics
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

from tamp.api import solve
from tamp.errors import TampError
from tamp.loading import Source, load, problem_names
from tamp.settings import Settings


@dataclass(frozen=True)
class Run:
    problem: str
    algorithm: str
    seed: int
    status: str
    time: float
    sample_calls: int
    function_calls: int
    search_calls: int
    cost: float | None
    per_stream: tuple[tuple[str, int], ...] = ()
    domain: tuple[tuple[str, object], ...] = ()  # problem.py's statistics() (robot domains: IK, motion)
    plan: tuple[tuple[str, object], ...] = ()  # problem.py's plan_statistics(plan) (robot domains: duration)
    reason: str = ""  # why no plan: 'refused' (the algorithm cannot run the problem) or the solve's message


def run_label(source: Source, name: str | None) -> str:
    """A row's problem name: the source's label, and the problem's name if it has several."""
    return f"{source.label}/{name}" if name else source.label


def run_one(source: "Source | Path", name: str | None, algorithm: str, seed: int, max_time: float) -> Run:
    source = source if isinstance(source, Source) else Source.of(source)
    problem = load(domain=source.domain, stream=source.stream, problem=source.problem, name=name, seed=seed)
    function_names = {f.name for f in problem.streams.functions}
    start = time.perf_counter()
    s = solve(problem, Settings(algorithm=algorithm, max_time=max_time, seed=seed))
    elapsed = time.perf_counter() - start
    streams = s.stats.get("streams", {})
    fcalls = sum(v["calls"] for k, v in streams.items() if k in function_names)
    scalls = sum(v["calls"] for k, v in streams.items() if k not in function_names)
    label = run_label(source, name)
    per_stream = tuple((k, v["calls"]) for k, v in streams.items())
    return Run(label, algorithm, seed, s.status.value, elapsed, scalls, fcalls, s.stats.get("search_calls", 0),
               s.cost, per_stream, tuple(s.stats.get("domain", {}).items()), tuple(s.stats.get("plan", {}).items()),
               reason="" if s.plan is not None else (s.message or "").split("; ")[0][:300])


def process_time(source: "Source | Path", name: str | None, algorithm: str, seed: int) -> float:
    """Wall time of a whole ``tamp solve`` process (start-up and imports included)."""
    source = source if isinstance(source, Source) else Source.of(source)
    cmd = [sys.executable, "-m", "tamp", "solve", *source.files(), "--algorithm", algorithm, "--seed", str(seed),
           "-q"]
    if name:
        cmd += ["--problem", name]
    start = time.perf_counter()
    subprocess.run(cmd, capture_output=True, timeout=600)
    return time.perf_counter() - start


def table(runs: Sequence[Run], process: dict[tuple[str, str], list[float]] | None = None) -> str:
    groups: dict[tuple[str, str], list[Run]] = {}
    for r in runs:
        groups.setdefault((r.problem, r.algorithm), []).append(r)
    w = max([24] + [len(r.problem) for r in runs])
    head = (f"{'problem':{w}} {'algorithm':11} {'solved':>7} {'proven':>6} {'median s':>9} {'max s':>8} {'samples+tests':>13} "
            f"{'functions':>9} {'searches':>8} {'cost':>8}")
    if process:
        head += f" {'process s':>9}"
    lines = [head, "-" * len(head)]
    refusals = []
    for (prob, alg), rs in groups.items():
        if rs[0].status == "refused":
            lines.append(f"{prob:{w}} {alg:11} refused (see below)")
            refusals.append(f"{prob} {alg}: {rs[0].reason}")
            continue
        ok = [r for r in rs if r.status == "solved"]
        med = statistics.median(r.time for r in rs)
        costs = [r.cost for r in ok if r.cost is not None]
        proven = sum(1 for r in rs if r.status == "unsolvable")  # proven to have no plan: not a failure
        line = (f"{prob:{w}} {alg:11} {len(ok):>3}/{len(rs):<3} {proven:>6} {med:9.3f} {max(r.time for r in rs):8.3f} "
                f"{statistics.median(r.sample_calls for r in rs):13.0f} {statistics.median(r.function_calls for r in rs):9.0f} "
                f"{statistics.median(r.search_calls for r in rs):8.0f} "
                f"{statistics.median(costs) if costs else float('nan'):8.1f}")
        if process:
            times = process.get((prob, alg))
            line += f" {statistics.median(times):9.3f}" if times else f" {'-':>9}"
        lines.append(line)
    if refusals:
        lines += ["", "refused (the algorithm cannot run the problem):"] + refusals
    names = list(dict.fromkeys(k for r in runs for k, _ in r.per_stream))
    if names:
        lines += ["", "median calls per stream:",
                  f"{'problem':{w}} {'algorithm':11} " + " ".join(f"{n[:10]:>10}" for n in names)]
        for (prob, alg), rs in groups.items():
            if rs[0].status == "refused":
                continue
            cells = []
            for n in names:
                calls = [dict(r.per_stream).get(n, 0) for r in rs]
                cells.append(f"{statistics.median(calls):10.0f}")
            lines.append(f"{prob:{w}} {alg:11} " + " ".join(cells))
    lines += domain_lines(groups, w)
    lines += plan_lines(groups, w)
    return "\n".join(lines)


def domain_lines(groups: dict[tuple[str, str], list[Run]], w: int) -> list[str]:
    """The domain's own statistics (problem.py's ``statistics()``) over all seeds of each group:
    numbers summed, lists of numbers (timings, say) as median and max; whatever keys it returns."""
    lines: list[str] = []
    for (prob, alg), rs in groups.items():
        merged: dict[str, list[float]] = {}
        counts: dict[str, float] = {}
        for r in rs:
            for key, value in r.domain:
                if isinstance(value, bool):
                    continue
                if isinstance(value, (int, float)):
                    counts[key] = counts.get(key, 0) + value
                elif isinstance(value, (list, tuple)) and all(isinstance(v, (int, float)) for v in value):
                    merged.setdefault(key, []).extend(value)
        if not counts and not merged:
            continue
        cells = [f"{k} {format_stat(v)}" for k, v in counts.items()]
        cells += [f"{k} med {format_stat(statistics.median(v))} max {format_stat(max(v))}"
                  for k, v in merged.items() if v]
        if not lines:
            lines += ["", "domain statistics (problem.py's statistics(), all seeds: totals; lists as median and max):"]
        lines.append(f"{prob:{w}} {alg:11} " + " · ".join(cells))
    return lines


def plan_lines(groups: dict[tuple[str, str], list[Run]], w: int) -> list[str]:
    """The plans' own figures (problem.py's ``plan_statistics(plan)``, e.g. duration and path
    length) over the solved seeds of each group, as median and max."""
    lines: list[str] = []
    for (prob, alg), rs in groups.items():
        merged: dict[str, list[float]] = {}
        for r in rs:
            for key, value in r.plan:
                if isinstance(value, (int, float)) and not isinstance(value, bool):
                    merged.setdefault(key, []).append(float(value))
        if not merged:
            continue
        if not lines:
            lines += ["", "plans (problem.py's plan_statistics(plan), solved seeds: median and max):"]
        lines.append(f"{prob:{w}} {alg:11} " + " · ".join(
            f"{k} med {format_stat(statistics.median(v))} max {format_stat(max(v))}" for k, v in merged.items()))
    return lines


def format_stat(value: float) -> str:
    if float(value).is_integer():
        return str(int(value))
    return f"{value:.4g}"


def bench(folders: Sequence["Source | Path"], algorithms: Sequence[str], seeds: Sequence[int], max_time: float,
          csv_path: Path | None = None, process_seeds: int = 0, only: str | None = None) -> str:
    """Solve every problem of ``folders`` with each algorithm and seed; the table as text."""
    runs: list[Run] = []
    process: dict[tuple[str, str], list[float]] = {}
    for entry in folders:
        source = entry if isinstance(entry, Source) else Source.of(entry)
        folder = source.folder
        for name in problem_names(source):
            if only and (name or folder.name) != only:
                continue
            label = run_label(source, name)
            for alg in algorithms:
                try:
                    for seed in seeds:
                        runs.append(run_one(source, name, alg, seed, max_time))
                except TampError as exc:  # the algorithm cannot run this problem: say so, go on
                    runs.append(Run(label, alg, seed, "refused", 0.0, 0, 0, 0, None, reason=str(exc).splitlines()[0]))
                    continue
                for seed in list(seeds)[:process_seeds]:
                    process.setdefault((label, alg), []).append(process_time(source, name, alg, seed))
    if csv_path is not None:
        with csv_path.open("w", newline="") as f:
            w = csv.writer(f)
            w.writerow(Run.__dataclass_fields__)
            for r in runs:
                w.writerow([dict(getattr(r, k)) if k in ("per_stream", "domain", "plan") else getattr(r, k)
                            for k in Run.__dataclass_fields__])
    return table(runs, process or None)
