"""Benchmark the classical planner on shared/benchmarks and print a table.

    python examples/bench_classical.py [--max-time 60] [--filter sokoban] [--pyperplan] [--fd]

Each task runs as a whole ``tamp solve --json`` process (time includes Python
start-up); plans are checked by tamp's lifted validator and, where it reads the
domain, by unified-planning's. With --pyperplan and --fd the reference
planners run on the same task in the same script.
"""
from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from pathlib import Path

from tamp.bench.external import run_fast_downward, run_pyperplan
from tamp.bench.tasks import DEFAULT_ROOT, load_tasks
from tamp.bench.up_validate import up_validate


def run_tamp(domain: Path, problem: Path, max_time: float, extra: list[str]) -> tuple[dict, float]:
    cmd = [sys.executable, "-m", "tamp", "solve", str(domain), str(problem), "--json",
           "--max-time", str(max_time)] + extra
    start = time.perf_counter()
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=max_time * 1.5 + 10)
    except subprocess.TimeoutExpired:
        return {"status": "timeout", "plan": None, "cost": None, "stats": {}}, time.perf_counter() - start
    elapsed = time.perf_counter() - start
    try:
        return json.loads(proc.stdout), elapsed
    except json.JSONDecodeError:
        return {"status": "error", "plan": None, "cost": None, "stats": {}, "message": proc.stderr[-200:]}, elapsed


def geomean(xs: list[float]) -> float:
    return math.exp(sum(math.log(max(x, 1e-6)) for x in xs) / len(xs)) if xs else float("nan")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--root", type=Path, default=DEFAULT_ROOT)
    ap.add_argument("--max-time", type=float, default=60.0)
    ap.add_argument("--filter", default="", help="only tasks whose domain/name contains this")
    ap.add_argument("--pyperplan", action="store_true", help="also run pyperplan -s gbf -H hff (STRIPS tasks)")
    ap.add_argument("--fd", action="store_true", help="also run Fast Downward lama-first")
    ap.add_argument("--no-up", action="store_true", help="skip unified-planning validation")
    ap.add_argument("--tamp-args", default="", help="extra arguments for tamp solve, e.g. '--search eager'")
    args = ap.parse_args()

    from tamp.planning import load_pddl
    from tamp.validate import validate_plan

    tasks = [t for t in load_tasks(args.root) if args.filter in t.label]
    header = f"{'task':42} {'status':8} {'time':>7} {'len':>5} {'cost':>7} {'expanded':>9} {'ground':>7} {'search':>7} {'valid':>6}"
    if args.pyperplan:
        header += f" {'pyperplan':>10}"
    if args.fd:
        header += f" {'lama-first':>10}"
    print(header)
    print("-" * len(header))
    solved = 0
    invalid = 0
    ratios: list[tuple[float, float]] = []
    pyper_only: list[str] = []
    for t in tasks:
        out, elapsed = run_tamp(t.domain_file, t.problem_file, args.max_time, args.tamp_args.split())
        stats = out.get("stats", {})
        plan = out.get("plan")
        valid = "-"
        if plan is not None:
            solved += 1
            steps = [(s["action"], s["args"]) for s in plan]
            d, p = load_pddl(t.domain_file, t.problem_file)
            ours = validate_plan(d, p, steps).valid
            up = None if args.no_up else up_validate(t.domain_file, t.problem_file, steps)
            valid = ("own" if ours else "OWN!") + ("+up" if up else "+UP!" if up is False else "")
            invalid += (not ours) + (up is False)
        line = (f"{t.label:42} {out['status']:8} {elapsed:7.2f} {len(plan) if plan else '-':>5} "
                f"{out['cost'] if out.get('cost') is not None else '-':>7} {stats.get('expanded', '-'):>9} "
                f"{stats.get('ground_time', 0):7.2f} {stats.get('search_time', 0):7.2f} {valid:>6}")
        if args.pyperplan:
            if t.strips:
                pr = run_pyperplan(t.domain_file, t.problem_file, args.max_time)
                line += f" {pr.time:9.2f}{'' if pr.solved else '*'}"
                if pr.solved and pr.time > 1.0:
                    ratios.append((pr.time, elapsed if plan is not None else args.max_time))
                if pr.solved and plan is None:
                    pyper_only.append(t.label)
            else:
                line += f" {'n/a':>10}"
        if args.fd:
            fr = run_fast_downward(t.domain_file, t.problem_file, args.max_time)
            line += f" {fr.time:9.2f}{'' if fr.solved else '*'}"
        print(line, flush=True)
    print("-" * len(header))
    print(f"solved {solved} of {len(tasks)} within {args.max_time:g} s; invalid plans: {invalid}")
    if args.pyperplan:
        if ratios:
            gp, gt = geomean([r[0] for r in ratios]), geomean([r[1] for r in ratios])
            print(f"tasks where pyperplan needs > 1 s: {len(ratios)}; geometric mean time pyperplan {gp:.2f} s, "
                  f"tamp {gt:.2f} s: tamp is {gp / gt:.1f}x faster")
        print(f"solved by pyperplan but not by tamp: {pyper_only or 'none'}")
    print("(* = not solved)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
