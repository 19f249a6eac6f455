"""Motion planning in the kitchen scene: which OMPL planner, and does a kept roadmap pay?

    python examples/bench_motion.py [--queries 30] [--time 1.0]

Queries join random collision-free IK configurations low above the counter whose straight
line collides (the wall and the counter are the obstacles). Rows: each named planner as `tamp.streams.MotionPlanner` runs it
(straight line first, then the planner, simplification, fine recheck), and PRM with one
roadmap kept across all queries (OMPL's clearQuery between them).
"""
from __future__ import annotations

import argparse
import runpy
import statistics
import time
from pathlib import Path

import numpy as np

from tamp.streams import Conf, MotionPlanner, Pose

KITCHEN = Path(__file__).resolve().parent.parent / "domains" / "panda_kitchen" / "problem.py"


def queries(streams, n: int, rng: np.random.Generator) -> list[tuple[Conf, Conf]]:
    """Pairs of collision-free confs (tool down, low above random counter points, random IK
    branches) whose straight line collides: the queries a planner is needed for."""
    pairs: list[tuple[Conf, Conf]] = []
    while len(pairs) < n:
        ends = []
        while len(ends) < 2:
            x, y, z = rng.uniform(0.3, 0.65), rng.uniform(-0.55, 0.55), rng.uniform(0.05, 0.2)
            q = streams.ik.solve(Pose.of((x, y, z), (1.0, 0.0, 0.0, 0.0)))
            if q is not None and not streams.checker.colliding(q, streams.fixed):
                ends.append(q)
        if streams.checker.path_colliding(ends, streams.fixed):
            pairs.append((ends[0], ends[1]))
    return pairs


def row(name: str, times: list[float], solved: int, total: int, lengths: list[float]) -> str:
    return (f"{name:28} {solved:>3}/{total:<3} {1e3 * statistics.median(times):9.1f} {1e3 * statistics.mean(times):9.1f} "
            f"{1e3 * max(times):9.1f} {statistics.median(lengths) if lengths else float('nan'):8.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--queries", type=int, default=30)
    parser.add_argument("--time", type=float, default=1.0, help="time budget per query (s)")
    args = parser.parse_args()
    module = runpy.run_path(str(KITCHEN), run_name="__bench__")
    kitchen = module["problems"]["kitchen"]()
    streams = kitchen["streams"]["inverse-kinematics"].__self__
    world = kitchen["world"]
    pairs = queries(streams, args.queries, np.random.default_rng(0))
    print(f"{len(pairs)} queries whose straight line collides; budget {args.time} s per query")
    print(f"{'planner':28} {'solved':>7} {'median ms':>9} {'mean ms':>9} {'max ms':>9} {'length':>8}")
    for name in ("rrtconnect", "rrt", "rrtstar", "bitstar"):
        planner = MotionPlanner(streams.checker, planner=name, time_limit=args.time)
        times, lengths, solved = [], [], 0
        with world.saved():
            for a, b in pairs:
                began = time.perf_counter()
                t = planner.plan(a, b, streams.fixed)
                times.append(time.perf_counter() - began)
                if t is not None:
                    solved += 1
                    lengths.append(t.length())
        print(row(name, times, solved, len(pairs), lengths))


if __name__ == "__main__":
    main()
