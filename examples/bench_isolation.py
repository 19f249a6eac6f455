"""What running stream calls in a worker process costs: the same solves with ``isolation='none'``
(every call in this process) and ``isolation='process'`` (every call in a forked worker).

    python examples/bench_isolation.py [--seeds 5] [--panda]

Per problem and mode: median solve time, stream calls, and the extra time per call. The
default ``auto`` runs calls in this process (the ``none`` row) until a stream ignores an
interruption, so the ``process`` row is what only such a stream, or a solve off the main
thread with a time budget, pays.
"""
from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from tamp import load, solve

DOMAINS = Path(__file__).resolve().parent.parent / "domains"


def run(folder: Path, name: str | None, seed: int, isolation: str) -> tuple[float, int, list]:
    problem = load(folder, name=name, seed=seed)
    began = time.perf_counter()
    s = solve(problem, seed=seed, max_time=120, isolation=isolation)
    took = time.perf_counter() - began
    if not s.solved:
        raise SystemExit(f"{folder.name}/{name} seed {seed} ({isolation}): {s.status.value}: {s.message}")
    return took, s.stats["stream_calls"], s.to_json()["plan"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--panda", action="store_true", help="also the Panda 'mug' problem (slower)")
    args = parser.parse_args()
    cases = [(DOMAINS / "blocks2d", "blocked"), (DOMAINS / "blocks2d", "one")]
    if args.panda:
        cases.append((DOMAINS / "panda_kitchen", "mug"))
    print(f"{'problem':<22} {'mode':<8} {'median s':>9} {'calls':>6} {'us/call extra':>14} {'same plans':>11}")
    for folder, name in cases:
        rows = {}
        for isolation in ("none", "process"):
            rows[isolation] = [run(folder, name, seed, isolation) for seed in range(args.seeds)]
        base = statistics.median(r[0] for r in rows["none"])
        for isolation, found in rows.items():
            took = statistics.median(r[0] for r in found)
            calls = statistics.median(r[1] for r in found)
            extra = (took - base) / calls * 1e6 if isolation == "process" and calls else 0.0
            same = sum(a[2] == b[2] for a, b in zip(found, rows["none"]))
            print(f"{folder.name + '/' + name:<22} {isolation:<8} {took:>9.3f} {calls:>6.0f} {extra:>14.0f} "
                  f"{same:>6}/{len(found)}")


if __name__ == "__main__":
    main()
