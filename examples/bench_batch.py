"""Throughput of ``tamp batch``: 1 and 2 local worker processes, and Ray tasks; Ray's own
per-task overhead; what 100 Ray machines would give for 10,000 Panda solves.

    python examples/bench_batch.py [--domain domains/panda_kitchen] [--seeds 1..10] [--ray]

Prints a table. The batch files go to a temporary folder.
"""
from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from tamp import Settings
from tamp.batch import parse_seeds, read_records, run_batch

ROOT = Path(__file__).resolve().parents[1]


def ray_task_overhead(tasks: int = 200) -> float:
    """Seconds per task of Ray itself: a task that does nothing, on a local Ray of 2 CPUs."""
    import ray

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        noop = ray.remote(num_cpus=1)(lambda: None)
        ray.get([noop.remote() for _ in range(20)])  # start the workers first
        began = time.perf_counter()
        ray.get([noop.remote() for _ in range(tasks)])
        return (time.perf_counter() - began) / tasks * 2  # two run at a time: per task, per CPU
    finally:
        ray.shutdown()


def worker_overhead(runs: int = 10) -> tuple[float, float]:
    """Median seconds of blocks2d 'one' loaded and solved in this process, and in a batch worker."""
    from tamp import load, solve
    from tamp.batch.jobs import Job, job_files, run_isolated

    folder = ROOT / "domains" / "blocks2d"
    files, settings = job_files(folder), Settings(max_time=60)
    solve(load(folder, name="one", seed=0), settings)  # imports done before timing
    here, there = [], []
    for seed in range(1, runs + 1):
        began = time.perf_counter()
        solve(load(folder, name="one", seed=seed), settings.with_(seed=seed))
        here.append(time.perf_counter() - began)
        began = time.perf_counter()
        run_isolated(files, Job("one", seed), settings)
        there.append(time.perf_counter() - began)
    return statistics.median(here), statistics.median(there)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domain", type=Path, default=ROOT / "domains" / "panda_kitchen")
    parser.add_argument("--seeds", default="1..10")
    parser.add_argument("--max-time", type=float, default=60.0)
    parser.add_argument("--ray", action="store_true", help="also run the batch on a local Ray (2 CPUs)")
    parser.add_argument("--overhead", action="store_true", help="only measure a worker's start-up cost")
    args = parser.parse_args()
    if args.overhead:
        here, there = worker_overhead()
        print(f"blocks2d 'one', load and solve, median of 10: in this process {1e3 * here:.1f} ms, in a batch "
              f"worker {1e3 * there:.1f} ms: {1e3 * (there - here):.0f} ms a run for the worker")
        return
    seeds = parse_seeds(args.seeds)
    settings = Settings(max_time=args.max_time)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        modes = [("local", 1), ("local", 2)] + ([("ray", 2)] if args.ray else [])
        for mode, workers in modes:
            out = Path(tmp) / f"{mode}-{workers}.jsonl"
            began = time.perf_counter()
            report = run_batch(args.domain, out, seeds=seeds, settings=settings, workers=workers,
                               use_ray=mode == "ray")
            seconds = time.perf_counter() - began
            times = [r["time"] for r in read_records(out) if r["status"] == "solved"]
            rows.append((f"{mode} x{workers}", report.ran, report.counts.get("solved", 0), seconds,
                         report.ran / seconds, statistics.median(times) if times else float("nan")))
    base = rows[0][4]
    print(f"{'workers':10} {'runs':>5} {'solved':>7} {'wall s':>8} {'runs/s':>7} {'speed-up':>8} {'median run s':>12}")
    for name, runs, solved, seconds, rate, median in rows:
        print(f"{name:10} {runs:5d} {solved:7d} {seconds:8.1f} {rate:7.3f} {rate / base:8.2f} {median:12.2f}")
    if args.ray:
        overhead = ray_task_overhead()
        per_solve = rows[1][5]
        machines, cpus = 100, 2
        total = 10_000 / (machines * cpus) * (per_solve + overhead)
        print(f"\nRay per-task overhead (no-op tasks, local Ray): {1e3 * overhead:.2f} ms")
        print(f"10,000 solves of {args.domain.name} on {machines} machines x {cpus} CPUs (median run "
              f"{per_solve:.2f} s + overhead): about {total:.0f} s ({total / 60:.1f} min), if the cluster "
              "scales linearly")


if __name__ == "__main__":
    main()
