"""Hanging streams, per-call time limits, Ctrl-C, memory budgets and the time budget."""
from __future__ import annotations

import json
import logging
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tamp import Status, TampProblem, solve
from tests.algorithms.tiny import DOMAIN, STREAMS, init_facts, successor

ENDLESS_PROBLEM = '''
def walk(x):
    while True:           # values forever: the goal -1 is never reached, never disproved
        yield (x + 1,)
        x += 1

init = [("Num", 0), ("At", 0)]
goal = ("At", -1)
streams = {"next": walk, "bad": lambda x: False, "len": lambda x, y: 1.0}
'''


def hanging(x):
    if x >= 2:
        while True:  # loops without ever yielding
            pass
    yield (x + 1,)


def sleepy(x):
    if x == 1:
        time.sleep(30)
    yield (x + 1,)
    yield (x + 2,)


def tiny(streams, goal=("At", 4)) -> TampProblem:
    return TampProblem.from_python(DOMAIN, STREAMS, init_facts(), goal, streams)


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
def test_a_hanging_stream_cannot_overrun_the_budget(algorithm, caplog) -> None:
    problem = tiny({"next": hanging, "bad": lambda x: False, "len": lambda x, y: 1.0}, goal=("At", 5))
    start = time.perf_counter()
    with caplog.at_level(logging.WARNING, logger="tamp"):
        s = solve(problem, algorithm=algorithm, max_time=2.0)
    elapsed = time.perf_counter() - start
    assert elapsed < 2.0 * 1.1 + 1.0
    assert s.status in (Status.TIMEOUT, Status.FAILED)  # never "unsolvable" after a stream timed out
    assert "stream 'next' did not return within" in caplog.text
    assert s.stats["streams"]["next"]["errors"] >= 1


@pytest.mark.parametrize("algorithm", ["adaptive", "incremental"])
def test_stream_timeout_stops_one_slow_call_and_the_solve_goes_on(algorithm) -> None:
    problem = tiny({"next": sleepy, "bad": lambda x: False, "len": lambda x, y: 1.0}, goal=("At", 2))
    start = time.perf_counter()
    s = solve(problem, algorithm=algorithm, max_time=20.0, stream_timeout=0.3)
    assert time.perf_counter() - start < 10
    assert s.status is Status.SOLVED, s.message
    assert [st.args[1] for st in s.plan] == [2]  # 0 -> 2 directly: the call on 1 was stopped
    assert s.stats["streams"]["next"]["errors"] == 1


def test_strict_mode_turns_a_timeout_into_an_error() -> None:
    from tamp import TampError

    problem = tiny({"next": sleepy, "bad": lambda x: False, "len": lambda x, y: 1.0}, goal=("At", 3))
    with pytest.raises(TampError, match="stream 'next' did not return within 0.2s"):
        solve(problem, algorithm="incremental", max_time=20.0, stream_timeout=0.2, strict=True)


@pytest.mark.parametrize("algorithm", ["adaptive", "incremental"])
def test_fact_and_instance_budgets_cap_memory(algorithm) -> None:
    problem = tiny({"next": successor, "bad": lambda x: False, "len": lambda x, y: 1.0}, goal=("At", -1))
    s = solve(problem, algorithm=algorithm, max_time=30, max_facts=60)
    assert s.status is Status.TIMEOUT and "facts" in s.message
    assert 60 <= s.stats["facts"] < 200
    s = solve(problem, algorithm=algorithm, max_time=30, max_instances=40)
    assert s.status is Status.TIMEOUT and "stream instances" in s.message
    assert s.stats["instances"] >= 40


@pytest.fixture()
def endless(tmp_path) -> Path:
    folder = tmp_path / "endless"
    folder.mkdir()
    (folder / "domain.pddl").write_text(DOMAIN)
    (folder / "stream.pddl").write_text(STREAMS.replace("(:predicate (Bad ?x) (Num ?x))",
                                                        "(:stream bad :inputs (?x) :domain (Num ?x) :certified (Bad ?x))"))
    (folder / "problem.py").write_text(ENDLESS_PROBLEM)
    return folder


@pytest.mark.parametrize("algorithm", ["adaptive", "incremental"])
def test_max_time_is_honoured_by_the_process(endless, algorithm) -> None:
    start = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "tamp", "solve", str(endless), "--algorithm", algorithm,
                        "--max-time", "3", "--json"], capture_output=True, text=True, timeout=60)
    elapsed = time.perf_counter() - start
    assert r.returncode == 3, (r.returncode, r.stdout[-500:], r.stderr[-2000:])
    assert json.loads(r.stdout)["status"] == "timeout"
    assert elapsed < 3 * 1.1 + 1 + 1.0, elapsed  # + 1 s for starting Python and importing


def test_ctrl_c_ends_cleanly_with_status_interrupted(endless) -> None:
    proc = subprocess.Popen([sys.executable, "-m", "tamp", "solve", str(endless), "--json"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(3.0)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err
    doc = json.loads(out)
    assert doc["status"] == "interrupted" and doc["plan"] is None
    assert doc["stats"]["iterations"] >= 1  # the statistics of the work done so far
    assert "Traceback" not in err


FAULTY = {
    "wrong_arity": ("def walk(x):\n    yield (x + 1, x + 2)\n", 2, "stream 'next' yielded (1, 2)"),
    "raises_strict": ("def walk(x):\n    raise RuntimeError('sensor offline')\n    yield\n", 2,
                      "stream 'next' raised RuntimeError: sensor offline"),
    "nan": ("def walk(x):\n    yield (float('nan'),)\n", 2, "stream 'next' yielded an unusable value for ?y"),
    "hangs": ("def walk(x):\n    while True:\n        pass\n    yield\n", 3, "stream 'next' did not return within"),
}


@pytest.mark.parametrize("fault", sorted(FAULTY))
def test_faulty_streams_through_the_cli(tmp_path, fault) -> None:
    code, expected_exit, fragment = FAULTY[fault]
    folder = tmp_path / fault
    folder.mkdir()
    (folder / "domain.pddl").write_text(DOMAIN)
    (folder / "stream.pddl").write_text(STREAMS)
    (folder / "problem.py").write_text(code + 'init = [("Num", 0), ("At", 0)]\ngoal = ("At", 3)\n'
                                       'streams = {"next": walk, "bad": lambda x: False, "len": lambda x, y: 1.0}\n')
    args = [sys.executable, "-m", "tamp", "solve", str(folder), "--max-time", "2"]
    if fault == "raises_strict":
        args.append("--strict")
    began = time.perf_counter()
    r = subprocess.run(args, capture_output=True, text=True, timeout=60)
    took = time.perf_counter() - began
    assert r.returncode == expected_exit, r.stderr
    assert fragment in r.stderr
    assert "Traceback" not in r.stderr
    assert took < 2 * 1.1 + 1 + 1.5, took  # the budget's 10% + 1 s, and the process's start and load


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
def test_a_plan_whose_certificate_outlasts_the_budget_is_returned_without_it(algorithm, monkeypatch) -> None:
    """A plan was found, then its certificate (the facts it relies on, from the lifted validator)
    took longer than the budget: PDDLStream's strips_domain once did. The solve stops at its
    budget with the plan, saying the certificate was not computed. Before, the incremental
    algorithm's fallback computed it again with no limit, holding the process until the watchdog,
    and the optimistic algorithms, stopped while certifying their first plan, reported a timeout."""
    import tamp.algorithms.scaffold as scaffold

    def endless_certificate(*args, **kwargs):
        end = time.perf_counter() + 6.0
        while time.perf_counter() < end:  # Python code, interruptible
            pass
        return ()

    monkeypatch.setattr(scaffold, "plan_certificate", endless_certificate)
    problem = tiny({"next": successor, "bad": lambda x: False, "len": lambda x, y: 1.0}, goal=("At", 3))
    began = time.perf_counter()
    s = solve(problem, algorithm=algorithm, max_time=1.0)
    # the solve's own limit (1 s + 2 x 0.5 s of slack), then 0.05 s for the certificate
    assert time.perf_counter() - began < 3.0
    assert s.status is Status.SOLVED and s.certificate == ()
    assert [(step.action, step.args) for step in s.plan] in ([("step", (0, 1)), ("step", (1, 3))],
                                                           [("step", (0, 2)), ("step", (2, 3))])
    assert "its certificate was not computed (out of time)" in s.message
