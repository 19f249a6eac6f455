"""Solve the Panda kitchen problem with the public API, check the plan by replay, and draw it.

    python examples/solve_kitchen.py [--seed 3] [--out kitchen.gif]
"""
from __future__ import annotations

import argparse
from pathlib import Path

import tamp

KITCHEN = Path(__file__).resolve().parent.parent / "domains" / "panda_kitchen"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--problem", default="kitchen", help="kitchen or sort")
    parser.add_argument("--out", default="kitchen.gif", help=".gif, or .png for the start and the end")
    args = parser.parse_args()

    problem = tamp.load(KITCHEN, name=args.problem, seed=args.seed)
    solution = tamp.solve(problem, max_time=120, seed=args.seed)
    print(f"{solution.status.value} in {solution.stats['total_time']:.1f} s, cost {solution.cost}")
    if not solution.solved:
        print(solution.message)
        return
    for step in solution.plan:
        print(" ", step)
    problems = tamp.check_plan(problem, solution)
    print("replay check:", "collision-free, goal reached" if not problems else problems)
    ik = solution.stats["domain"]
    print(f"IK stream calls {ik['ik_calls']} ({ik['ik_solved']} solved), motions {ik['motion_calls']}")
    print("picture:", tamp.render_plan(problem, solution, args.out))


if __name__ == "__main__":
    main()
