"""Solve a blocks2d problem with the Python API and print the plan and the statistics.

    python examples/solve_blocks2d.py [PROBLEM] [ALGORITHM]
"""
import sys
from pathlib import Path

from tamp.api import solve
from tamp.loading import load

name = sys.argv[1] if len(sys.argv) > 1 else "blocked"
algorithm = sys.argv[2] if len(sys.argv) > 2 else "adaptive"
problem = load(Path(__file__).resolve().parent.parent / "domains" / "blocks2d", name=name, seed=0)
solution = solve(problem, algorithm=algorithm, max_time=60)
print(solution.status.value, solution.message)
for step in solution.plan or ():
    print(" ", step)
print("cost:", solution.cost)
for stream, counts in solution.stats["streams"].items():
    print(f"  {stream:10} calls={counts['calls']:4} successes={counts['successes']:4} time={counts['time']:.4f}s")
