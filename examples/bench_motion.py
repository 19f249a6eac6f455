"""Motion planning in the kitchen scene and into a cupboard: which OMPL planner?

    python examples/bench_motion.py [--scene kitchen|cupboard] [--queries 30] [--time 1.0]

``kitchen``: queries join random collision-free IK configurations low above the counter whose
straight line collides (the wall and the counter are the obstacles). ``cupboard``
(examples/shelf's ``fetch``: a box and a bottle stand in the cupboard, obstacles too): the hand
is inside the cupboard at both ends of every other query, at one end of the others (the other
low above the counter outside), pointing in under the roof as a side grasp holds it. Rows: each named planner as
`tamp.streams.MotionPlanner` runs it (straight line first, then the planner, simplification,
fine recheck) on its own, and the default: RRTConnect, going on with LBKPIECE after 2,000
checks. Checks are validity checks (the planners' budget is 20,000 a query).
"""
from __future__ import annotations

import argparse
import random
import runpy
import statistics
import time
from pathlib import Path

import numpy as np

from tamp.streams import Conf, MotionPlanner, Pose

ROOT = Path(__file__).resolve().parent.parent
SCENES = {"kitchen": (ROOT / "domains" / "panda_kitchen" / "problem.py", "kitchen"),
          "cupboard": (ROOT / "examples" / "shelf" / "problem.py", "fetch")}
DOWN = (1.0, 0.0, 0.0, 0.0)  # the tool pointing down (x, y, z, w)
FORWARD = (0.0, 0.7071068, 0.0, 0.7071068)  # the tool pointing along +x, in under the cupboard's roof


def queries(streams, blocking: frozenset[int], n: int, rng: np.random.Generator,
            scene: str) -> list[tuple[Conf, Conf]]:
    """Pairs of confs clear of ``blocking`` (random IK branches) whose straight line collides:
    the queries a planner is needed for."""
    def counter_point() -> Pose:
        if scene == "cupboard":  # outside the cupboard, on the counter before it or beside it
            x, y = rng.uniform(0.25, 0.45), rng.uniform(-0.5, 0.5)
        else:
            x, y = rng.uniform(0.3, 0.65), rng.uniform(-0.55, 0.55)
        return Pose.of((x, y, rng.uniform(0.05, 0.2)), DOWN)

    def inside_point() -> Pose:
        return Pose.of((rng.uniform(0.52, 0.64), rng.uniform(-0.1, 0.1), rng.uniform(0.05, 0.15)), FORWARD)

    def free(target) -> Conf:
        while True:
            q = streams.ik.solve(target())
            if q is not None and not streams.checker.colliding(q, blocking):
                return q

    pairs: list[tuple[Conf, Conf]] = []
    while len(pairs) < n:
        if scene == "cupboard":
            ends = [free(inside_point), free(inside_point if len(pairs) % 2 else counter_point)]
        else:
            ends = [free(counter_point), free(counter_point)]
        if streams.checker.path_colliding(ends, blocking):
            pairs.append((ends[0], ends[1]))
    return pairs


def obstacles(streams) -> frozenset[int]:
    """The fixed scene and every movable object where it stands."""
    return streams.fixed | streams.checker.ids(streams.world.movable())


def row(name: str, times: list[float], solved: int, total: int, lengths: list[float], checks: int) -> str:
    return (f"{name:34} {solved:>3}/{total:<3} {1e3 * statistics.median(times):9.1f} {1e3 * statistics.mean(times):9.1f} "
            f"{1e3 * max(times):9.1f} {statistics.median(lengths) if lengths else float('nan'):8.2f} {checks:>9}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--scene", choices=sorted(SCENES), default="kitchen")
    parser.add_argument("--queries", type=int, default=30)
    parser.add_argument("--time", type=float, default=1.0, help="time budget per query (s), a safety net")
    args = parser.parse_args()
    path, problem_name = SCENES[args.scene]
    random.seed(0)  # as `tamp solve --seed 0`: problem.py seeds its streams from `random`
    module = runpy.run_path(str(path), run_name="__bench__")
    problem = module["problems"][problem_name]()
    streams = problem["streams"]["inverse-kinematics"].__self__
    world = streams.world
    blocking = obstacles(streams)
    pairs = queries(streams, blocking, args.queries, np.random.default_rng(0), args.scene)
    print(f"{args.scene}: {len(pairs)} queries whose straight line collides; budget {args.time} s per query")
    print(f"{'planner':34} {'solved':>7} {'median ms':>9} {'mean ms':>9} {'max ms':>9} {'length':>8} {'checks':>9}")
    rows = [("rrtconnect, then lbkpiece (default)", "rrtconnect", "lbkpiece")]
    rows += [(f"{name} alone", name, None) for name in ("rrtconnect", "lbkpiece", "rrt", "rrtstar", "bitstar")]
    for label, name, fallback in rows:
        planner = MotionPlanner(streams.checker, planner=name, time_limit=args.time, fallback=fallback)
        times, lengths, solved = [], [], 0
        checks = streams.checker.calls
        with world.saved():
            for a, b in pairs:
                began = time.perf_counter()
                t = planner.plan(a, b, blocking)
                times.append(time.perf_counter() - began)
                if t is not None:
                    solved += 1
                    lengths.append(t.length())
        print(row(label, times, solved, len(pairs), lengths, streams.checker.calls - checks))


if __name__ == "__main__":
    main()
