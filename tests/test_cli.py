"""The tamp command through its real entry point: output formats, exit codes, messages, no tracebacks."""
from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).resolve().parent / "data"
BLOCKS2D = ROOT / "domains" / "blocks2d"
BLOCKSWORLD = ROOT / "domains" / "blocksworld"


def tamp(*args: str, timeout: float = 120, cwd=None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "tamp", *args], capture_output=True, text=True, timeout=timeout,
                          cwd=cwd)


def test_default_problem_solves_the_kitchen_and_draws_it(tmp_path) -> None:
    """`tamp solve` alone: the Panda kitchen, the plan on stdout, a GIF in the working directory."""
    (tmp_path / "tamp-kitchen.gif").write_text("the user's own file")
    r = tamp("solve", "--seed", "3", "--max-time", "100", timeout=200, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.strip().splitlines()
    assert lines[-1].startswith("; cost = ")
    assert all(l.startswith("(") for l in lines[:-1])
    actions = [l.split()[0][1:] + " " + l.split()[1] for l in lines[:-1] if l.startswith(("(pick", "(place"))]
    assert actions[-2:] == ["pick mustard", "place mustard"] and "pick cracker" in actions
    assert (tmp_path / "tamp-kitchen.gif").read_text() == "the user's own file"  # never overwritten
    assert "picture of the plan: tamp-kitchen-1.gif" in r.stderr
    assert (tmp_path / "tamp-kitchen-1.gif").read_bytes()[:6] == b"GIF89a"


def test_classical_plain_output_is_ipc_format() -> None:
    r = tamp("solve", str(BLOCKSWORLD / "domain.pddl"), str(BLOCKSWORLD / "problem.pddl"))
    assert r.returncode == 0
    lines = r.stdout.strip().splitlines()
    assert lines[-1] == f"; cost = {len(lines) - 1}"
    assert lines[0] == "(unstack a b)"


def test_json_is_one_object_with_the_documented_keys() -> None:
    r = tamp("solve", str(BLOCKS2D), "--seed", "1", "--json")
    assert r.returncode == 0
    doc = json.loads(r.stdout)
    assert set(doc) == {"status", "plan", "cost", "stats", "message", "certificate", "goal"}
    assert doc["goal"] == ["In", "a", "red"]  # the problem's goal, for a tool replaying the plan
    assert doc["status"] == "solved"
    step = doc["plan"][0]
    assert step["action"] == "move" and isinstance(step["args"][0], list) and isinstance(step["args"][0][0], float)
    assert any(s["action"] == "pick" and s["args"][0] in ("a", "b") for s in doc["plan"])
    assert doc["stats"]["streams"]["s-pose"]["calls"] >= 1


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
def test_algorithm_option(algorithm: str) -> None:
    r = tamp("solve", str(BLOCKS2D), "--problem", "one", "--algorithm", algorithm, "--json", "--seed", "2")
    doc = json.loads(r.stdout)
    assert r.returncode == 0 and doc["stats"]["algorithm"] == algorithm


def test_unsolvable_exit_code() -> None:
    problem = (DATA / "good" / "problem.pddl").read_text().replace("(door r2 r3)", "")
    path = DATA / "good" / "unsolvable.pddl"
    path.write_text(problem)
    try:
        r = tamp("solve", str(DATA / "good" / "domain.pddl"), str(path), "--json")
    finally:
        path.unlink()
    assert r.returncode == 1
    doc = json.loads(r.stdout)
    assert doc["status"] == "unsolvable" and doc["plan"] is None
    assert "unreachable" in doc["message"]


def test_timeout_exit_code() -> None:
    r = tamp("solve", str(BLOCKS2D), "--problem", "tight", "--max-iterations", "1", "--json")
    assert r.returncode == 3
    assert json.loads(r.stdout)["status"] == "timeout"


@pytest.mark.parametrize("args,fragment", [
    (["solve", str(DATA / "broken" / "wrong_arity.pddl"), str(DATA / "good" / "problem.pddl")],
     "wrong_arity.pddl:7:23: error: wrong arity"),
    (["solve", "missing-dir"], "file not found: missing-dir"),
    (["solve", str(BLOCKS2D), "--problem", "nope"], "no problem named 'nope'"),
    (["solve", str(DATA / "good" / "domain.pddl")], "need a domain and a problem"),
])
def test_bad_input_is_a_clear_message(args, fragment) -> None:
    r = tamp(*args)
    assert r.returncode == 2
    assert fragment in r.stderr
    assert "Traceback" not in r.stderr and r.stdout == ""


def test_bad_option_value() -> None:
    r = tamp("solve", "--max-time", "soon")
    assert r.returncode == 2 and "expected a number" in r.stderr and "Traceback" not in r.stderr


def test_bench_prints_a_table() -> None:
    r = tamp("bench", str(BLOCKS2D), "--problem", "one", "--seeds", "2", "--algorithms", "adaptive,incremental")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0].split()[:3] == ["problem", "algorithm", "solved"]
    assert any(l.startswith("blocks2d/one") and "adaptive" in l and "2/2" in l for l in lines)


def test_bench_csv_says_why_a_run_found_no_plan(tmp_path) -> None:
    """A run that ends without a plan keeps the solve's reason in the CSV's ``reason`` column
    (a relay run on a loaded machine ended 'failed' with nothing to say why)."""
    out = tmp_path / "runs.csv"
    r = tamp("bench", str(BLOCKS2D), "--problem", "clear", "--seeds", "1", "--algorithms", "focused",
             "--max-time", "0.5", "--csv", str(out))
    assert r.returncode == 0, r.stderr
    (row,) = list(csv.DictReader(out.open()))
    assert row["status"] == "timeout" and row["reason"].startswith("out of budget (time")


def test_bench_reports_an_algorithm_that_cannot_run_a_problem_and_goes_on() -> None:
    """fluent2d has a fluent stream, which the incremental algorithm refuses: its row says so, with
    the reason, and the adaptive algorithm's row (run after it) is still measured."""
    fluent2d = ROOT / "tests" / "corpus" / "fluent2d"
    r = tamp("bench", str(fluent2d), "--problem", "over", "--seeds", "1", "--algorithms", "incremental,adaptive")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert any(l.startswith("fluent2d/over") and "incremental" in l and "refused" in l for l in lines), r.stdout
    assert any(l.startswith("fluent2d/over") and "adaptive" in l and "1/1" in l for l in lines), r.stdout
    why = lines[lines.index("refused (the algorithm cannot run the problem):") + 1]
    assert why.startswith("fluent2d/over incremental:") and "fluent stream" in why


def test_a_stream_that_raises_is_failed_with_exit_4_not_unsolvable(tmp_path) -> None:
    """s-ik raises TypeError on every call: the solve cannot prove anything, so it says 'failed',
    names the stream and exits 4. (A callable with the wrong parameters is refused at load: exit 2.)"""
    text = (BLOCKS2D / "problem.py").read_text().replace(
        "def inverse_kinematics(block, pose, grasp):\n", "def inverse_kinematics(block, pose, grasp):\n"
        "    raise TypeError(f'no IK for {block}')\n")
    (tmp_path / "problem.py").write_text(text)
    for name in ("domain.pddl", "stream.pddl"):
        (tmp_path / name).write_text((BLOCKS2D / name).read_text())
    r = tamp("solve", str(tmp_path), "--problem", "one", "--max-time", "20", "--json")
    doc = json.loads(r.stdout)
    assert r.returncode == 4 and doc["status"] == "failed", (r.returncode, doc["message"])
    assert "s-ik raised on all" in doc["message"] and "TypeError" in doc["message"]
    assert "Traceback" not in r.stderr
    wrong = (BLOCKS2D / "problem.py").read_text().replace("def inverse_kinematics(block, pose, grasp):",
                                                          "def inverse_kinematics(block, pose):")
    (tmp_path / "problem.py").write_text(wrong)
    r = tamp("check", str(tmp_path))
    assert r.returncode == 2 and "streams['s-ik']: error: cannot take what 's-ik' passes it" in r.stderr
    assert "inverse_kinematics(block, pose)" in r.stderr and "3 input(s) (?b ?p ?g)" in r.stderr
