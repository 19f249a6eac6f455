"""The example scripts run on the public API and print what they promise."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def run(script: str, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(EXAMPLES / script), *args], capture_output=True, text=True,
                          timeout=300, cwd=cwd)


def test_python_problem_without_files(tmp_path) -> None:
    r = run("python_problem.py", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    match = re.fullmatch(r"solved \[([\d, ]+)\] cost (\S+)\n", r.stdout)
    assert match, r.stdout
    visited = [0] + [int(x) for x in match.group(1).split(",")]
    # each step is a sampled +1 or +3, never onto a bad number (x % 5 == 4), ending at 7 or more
    assert all(b - a in (1, 3) and b % 5 != 4 for a, b in zip(visited, visited[1:])) and visited[-1] >= 7
    assert float(match.group(2)) == sum((b - a) ** 2 for a, b in zip(visited, visited[1:]))


def test_read_json(tmp_path) -> None:
    r = run("read_json.py", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "status: solved exit code: 0" in r.stdout and "pick" in r.stdout


def test_solve_kitchen_checks_and_draws(tmp_path) -> None:
    r = run("solve_kitchen.py", "--seed", "3", "--out", "k.png", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "replay check: collision-free, goal reached" in r.stdout
    assert (tmp_path / "k.png").read_bytes()[:4] == b"\x89PNG"


def test_bench_isolation_prints_the_cost_of_a_worker_and_the_same_plans(tmp_path) -> None:
    r = run("bench_isolation.py", "--seeds", "2", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    header, *rows = r.stdout.splitlines()
    assert header.split()[:2] == ["problem", "mode"] and len(rows) == 4
    for row in rows:
        name, mode, median, calls, extra, same = row.split()
        assert name.startswith("blocks2d/") and mode in ("none", "process")
        assert float(median) > 0 and int(calls) > 0 and same == "2/2"  # a worker changes no plan
        assert mode == "process" or float(extra) == 0  # the extra time is measured against in-process


def test_replay_json_replays_a_plan_file_and_exits_1_on_a_fault(tmp_path) -> None:
    import json

    solved = subprocess.run([sys.executable, "-m", "tamp", "solve", "--json", "--seed", "1"], capture_output=True,
                            text=True, timeout=300, cwd=tmp_path)
    assert solved.returncode == 0, solved.stderr
    (tmp_path / "plan.json").write_text(solved.stdout)
    r = run("replay_json.py", "plan.json", cwd=tmp_path)
    assert r.returncode == 0 and r.stdout.endswith("steps replayed: ok\n"), r.stdout + r.stderr
    doc = json.loads(solved.stdout)
    doc["scene"]["robot"]["start"][1] += 0.1  # the first motion no longer starts where the arm is
    (tmp_path / "bad.json").write_text(json.dumps(doc))
    r = run("replay_json.py", "bad.json", cwd=tmp_path)
    assert r.returncode == 1 and "step 1 (move_free): the arm is 1.00e-01 rad from the action's conf" in r.stdout
    assert r.stdout.endswith("problem(s)\n")


def test_replay_json_reads_a_batch_file_record_by_record(tmp_path) -> None:
    import json

    solved = subprocess.run([sys.executable, "-m", "tamp", "solve", "--json", "--seed", "2"], capture_output=True,
                            text=True, timeout=300, cwd=tmp_path)
    good = {"problem": "kitchen", "seed": 2, **json.loads(solved.stdout)}
    bad = json.loads(json.dumps(good))
    bad["seed"] = 3
    bad["goal"] = ["and", ["On", "cracker", "blue"]]
    lost = {"problem": "kitchen", "seed": 4, "status": "timeout", "plan": None}
    (tmp_path / "runs.jsonl").write_text("".join(json.dumps(d) + "\n" for d in (good, bad, lost)))
    r = run("replay_json.py", "runs.jsonl", cwd=tmp_path)
    lines = r.stdout.splitlines()
    assert r.returncode == 1, r.stdout + r.stderr
    assert lines[0] == f"kitchen seed 2: {len(good['plan'])} steps replayed: ok"
    assert lines[1].startswith("kitchen seed 3: goal (On cracker blue) does not hold")
    assert lines[-1] == "kitchen seed 4: not solved (timeout), not replayed"
