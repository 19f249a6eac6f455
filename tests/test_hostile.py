"""Hostile input and user code (issue: nothing overwritten, one JSON object, clear errors)."""
from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tamp.api import solve
from tamp.errors import ProblemDefinitionError, StreamError, TampError
from tamp.pddl import parse_domain
from tests.algorithms.test_streams import make

ROOT = Path(__file__).resolve().parent.parent
BLOCKS2D = ROOT / "domains" / "blocks2d"


def tamp(*args: str, cwd=None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "tamp", *args], capture_output=True, text=True, timeout=120, cwd=cwd)


def copy_blocks2d(tmp_path: Path, replace: tuple[str, str] | None = None, extra: str = "") -> Path:
    tmp_path.mkdir(parents=True, exist_ok=True)
    for name in ("domain.pddl", "stream.pddl"):
        (tmp_path / name).write_text((BLOCKS2D / name).read_text())
    text = (BLOCKS2D / "problem.py").read_text()
    if replace:
        assert replace[0] in text
        text = text.replace(*replace)
    (tmp_path / "problem.py").write_text(text + extra)
    return tmp_path


@pytest.mark.parametrize("value,fragment", [(-5.0, "returned -5.0"), (math.nan, "returned nan"),
                                            (np.array([1.0, 2.0]), "returned array")])
def test_bad_cost_function_values_are_named(value, fragment) -> None:
    with pytest.raises(StreamError, match=r"function 'len' " + fragment.replace("(", r"\(")):
        solve(make({"len": lambda x, y: value}), algorithm="incremental", max_time=10)


@pytest.mark.parametrize("answer", ["False", math.nan])
def test_a_test_must_answer_true_or_false(answer) -> None:
    with pytest.raises(StreamError, match="test 'bad' returned"):
        solve(make({"Bad": lambda x: answer}), algorithm="incremental", max_time=10)


@pytest.mark.parametrize("value", [math.nan, math.inf, -1.0])
def test_static_costs_must_be_finite_and_non_negative(value) -> None:
    with pytest.raises(ProblemDefinitionError, match="a finite number >= 0"):
        make(init=[("Num", 0), ("At", 0), ("=", ("Len", 0, 1), value)])


def test_reserved_symbols_and_unhashable_values_are_refused() -> None:
    with pytest.raises(TampError, match="'#0' has the form of tamp's own names"):
        solve(make(init=[("Num", 0), ("At", 0), ("Num", "#0")]), algorithm="incremental")

    class Bad:
        def __hash__(self):
            raise RuntimeError("no hash")

    with pytest.raises(TampError, match="hashing it raised RuntimeError: no hash"):
        solve(make(init=[("Num", 0), ("At", 0), ("Num", Bad())]), algorithm="incremental")


def test_a_stream_raising_generator_exit_is_a_failed_sample() -> None:
    def closing(x):
        raise GeneratorExit()
        yield

    s = solve(make({"next": closing}), algorithm="incremental", max_time=10)
    assert s.status.value == "failed" and "GeneratorExit" in s.message


def test_byte_order_mark_is_skipped(tmp_path) -> None:
    from tamp.loading import read_text

    path = tmp_path / "d.pddl"
    path.write_bytes("\ufeff(define (domain d) (:predicates (p)))".encode("utf-8"))
    assert "p" in parse_domain(read_text(path, "domain file"), str(path)).predicates


def test_huge_max_time_is_no_limit() -> None:
    r = tamp("solve", str(BLOCKS2D), "--problem", "one", "--max-time", "1e20", "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["status"] == "solved"


def test_render_without_a_hook_fails_before_solving(tmp_path) -> None:
    folder = copy_blocks2d(tmp_path, ("def render(plan, path):", "def _no_render(plan, path):"))
    r = tamp("solve", str(folder), "--problem", "one", "--render", str(tmp_path / "x.png"), "--json")
    assert r.returncode == 2 and "has no render(plan, path) function" in r.stderr
    doc = json.loads(r.stdout)  # exactly one JSON object
    assert doc["status"] == "error" and doc["stats"] == {}


def test_render_hook_returning_none_is_one_error_after_one_result(tmp_path) -> None:
    folder = copy_blocks2d(tmp_path, ("    return str(path)\n", "    return None\n"))
    r = tamp("solve", str(folder), "--problem", "one", "--render", str(tmp_path / "x.png"), "--json")
    assert r.returncode == 2 and "render(plan, path) returned None" in r.stderr
    assert json.loads(r.stdout)["status"] == "solved"  # one object: the result
    assert "picture of the plan" not in r.stderr


def test_render_hook_that_writes_nothing_is_an_error_and_no_picture_is_announced(tmp_path) -> None:
    folder = copy_blocks2d(tmp_path, ("def render(plan, path):", "def render(plan, path):\n    return path\n\n\ndef _unused(plan, path):"))
    r = tamp("solve", str(folder), "--problem", "one", "--render", str(tmp_path / "x.png"))
    assert r.returncode == 2 and "but wrote no such file" in r.stderr
    assert "picture of the plan" not in r.stderr and not (tmp_path / "x.png").exists()


def test_a_raising_statistics_hook_is_the_users_fault(tmp_path) -> None:
    folder = copy_blocks2d(tmp_path, extra="\n\ndef statistics():\n    raise KeyError('ik')\n")
    r = tamp("solve", str(folder), "--problem", "one")
    assert r.returncode == 2 and "problem.py's statistics() raised KeyError" in r.stderr
    assert "internal error" not in r.stderr


def test_output_never_overwrites_an_input(tmp_path) -> None:
    (tmp_path / "d").mkdir()
    folder = copy_blocks2d(tmp_path / "d")
    before = (folder / "domain.pddl").read_text()
    os.link(folder / "domain.pddl", tmp_path / "alias.pddl")
    r = tamp("solve", str(folder), "--problem", "one", "--output", str(tmp_path / "alias.pddl"))
    assert r.returncode == 2 and "it is one of the input files" in r.stderr
    # a problem.py that changes directory cannot turn a relative --output into an input
    (folder / "problem.py").write_text((folder / "problem.py").read_text() + f"\nimport os\nos.chdir({str(folder)!r})\n")
    r = tamp("solve", str(folder), "--problem", "one", "--output", "domain.pddl", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (folder / "domain.pddl").read_text() == before
    assert json.loads((tmp_path / "domain.pddl").read_text())["status"] == "solved"


def test_a_closed_pipe_ends_quietly() -> None:
    proc = subprocess.Popen([sys.executable, "-m", "tamp", "solve", str(ROOT / "domains" / "blocksworld")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.close()  # the reader is gone before the plan is printed
    err = proc.stderr.read().decode()
    code = proc.wait(timeout=60)
    assert "Traceback" not in err and "BrokenPipeError" not in err and "internal error" not in err
    assert code == 0


def test_json_is_one_object_whatever_user_code_prints_or_does(tmp_path) -> None:
    folder = copy_blocks2d(tmp_path, ("def sample_grasp(block):\n", "def sample_grasp(block):\n    print('hello')\n"),
                           extra="\nprint('loading')\n")
    r = tamp("solve", str(folder), "--problem", "one", "--json")
    assert r.returncode == 0 and json.loads(r.stdout)["status"] == "solved"
    assert "hello" in r.stderr and "loading" in r.stderr
    (folder / "problem.py").write_text((folder / "problem.py").read_text() + "\nimport sys\nsys.exit()\n")
    r = tamp("solve", str(folder), "--problem", "one", "--json")
    assert r.returncode == 2 and json.loads(r.stdout)["status"] == "error"
    assert "loading the problem raised SystemExit" in r.stderr
    for bad in (["--max-time", "abc"], ["--seed", "abc"], ["--no-such-option"]):
        r = tamp("solve", str(BLOCKS2D), "--json", *bad)
        assert r.returncode == 2 and json.loads(r.stdout)["status"] == "error", bad


def test_type_cycles_and_undeclared_goal_types_are_errors() -> None:
    with pytest.raises(TampError, match="type 'a' is its own ancestor"):
        parse_domain("(define (domain d) (:types a - b b - a) (:predicates (p)))")
    with pytest.raises(ProblemDefinitionError, match="type 'vehicle' of \\?x is not declared"):
        make(goal=("forall", ("?x - vehicle",), ("At", "?x")))


def test_deeply_nested_formulas_are_an_error_not_a_crash(tmp_path) -> None:
    deep = "(and " * 2000 + "(p)" + ")" * 2000
    (tmp_path / "domain.pddl").write_text(f"(define (domain d) (:predicates (p)) (:action a :parameters () "
                                          f":precondition {deep} :effect (p)))")
    (tmp_path / "problem.pddl").write_text("(define (problem q) (:domain d) (:init) (:goal (p)))")
    r = tamp("solve", str(tmp_path), "--json")
    assert r.returncode == 2 and "nested too deeply" in r.stderr and "Traceback" not in r.stderr
    assert json.loads(r.stdout)["status"] == "error"


def test_solves_in_threads_give_the_plans_of_solves_in_sequence() -> None:
    from concurrent.futures import ThreadPoolExecutor

    from tamp.loading import load

    def one(seed: int):
        s = solve(load(BLOCKS2D, name="blocked", seed=seed), seed=seed, max_time=60)
        return [str(step) for step in s.plan]

    alone = [one(seed) for seed in range(4)]
    with ThreadPoolExecutor(4) as pool:
        together = list(pool.map(one, range(4)))
    assert together == alone


@pytest.mark.parametrize("value", ["-5", "nan", "inf"])
def test_pddl_static_costs_must_be_finite_and_non_negative(value) -> None:
    from tamp.pddl.problem_parser import parse_problem

    d = parse_domain("(define (domain d) (:requirements :action-costs) (:predicates (p)) (:functions (total-cost) (c))"
                     " (:action a :parameters () :precondition () :effect (and (p) (increase (total-cost) (c)))))")
    with pytest.raises(TampError, match=f"the cost {value} is not a finite number >= 0") as info:
        parse_problem(f"(define (problem q) (:domain d) (:init (= (c) {value})) (:goal (p)))", d, "q.pddl")
    assert (info.value.location.line, info.value.location.column) == (1, 47)


def test_unstratified_derived_predicates_are_refused_at_their_rule() -> None:
    text = ("(define (domain d) (:predicates (p ?x) (q ?x) (r ?x))\n"
            "  (:derived (p ?x) (and (r ?x) (not (q ?x))))\n  (:derived (q ?x) (p ?x)))")
    with pytest.raises(TampError, match="'p' depends on its own negation") as info:
        parse_domain(text, "d.pddl")
    assert (info.value.location.line, info.value.location.column) == (2, 3)
    parse_domain(text.replace("(:derived (q ?x) (p ?x))", "(:derived (q ?x) (r ?x))"))  # stratified: fine


WALK = ROOT / "tests" / "data" / "batch_walk"


def test_a_stream_that_swallows_every_signal_is_stopped_and_then_isolated() -> None:
    import time

    began = time.perf_counter()
    r = tamp("solve", str(WALK), "--problem", "hang", "--max-time", "2", "--json")
    took = time.perf_counter() - began
    assert r.returncode == 3
    doc = json.loads(r.stdout)  # exactly one JSON object
    assert doc["status"] == "timeout" and doc["stats"]["streams"]["next"]["errors"] == 1
    assert doc["stats"]["isolation"] == {"mode": "auto", "isolated": ["next"], "forks": 0}
    assert "stream 'next' ignored an interruption" in r.stderr and "Traceback" not in r.stderr
    assert took < 2 * 1.1 + 1 + 1.5  # the budget's 10% + 1 s, and the process's start and load


@pytest.mark.parametrize("isolation", ["auto", "process"])
def test_a_stream_that_blocks_the_alarm_cannot_hold_the_budget(isolation) -> None:
    import time

    began = time.perf_counter()
    r = tamp("solve", str(WALK), "--problem", "masked", "--max-time", "2", "--json", "--isolation", isolation)
    took = time.perf_counter() - began
    assert r.returncode == 3 and "Traceback" not in r.stderr
    doc = json.loads(r.stdout)  # exactly one JSON object
    assert doc["status"] == "timeout"
    if isolation == "auto":  # nothing in-process reaches it: the watchdog ends the process, naming it
        assert "hanging() at " in doc["message"] and "problem.py:" in doc["message"]
        assert "ignores interruptions" in r.stderr
    else:  # its worker process is killed at the call's limit and the solve reports as usual
        assert doc["stats"]["streams"]["next"]["errors"] == 1 and doc["stats"]["isolation"]["forks"] == 1
        assert "stream 'next' did not return within" in r.stderr
    assert took < 2 * 1.1 + 1 + 1.5  # the budget's 10% + 1 s, and the process's start and load


def ctrl_c_twice(command: list[str]) -> tuple[subprocess.Popen, str, str]:
    """Run ``command``, press Ctrl-C once inside the hanging stream (which swallows it), then again.
    The first press waits for the stream's own "hanging" line on stderr (on a loaded machine a
    fixed wait could press it before the stream runs)."""
    import signal
    import time

    env = {**os.environ, "PYTHONFAULTHANDLER": "1"}  # on SIGABRT, every thread's stack goes to stderr

    def as_from_a_terminal() -> None:  # the child starts with Ctrl-C's default action, nothing blocked:
        signal.signal(signal.SIGINT, signal.SIG_DFL)  # in the full suite (only there, 2 runs of 3) a
        signal.pthread_sigmask(signal.SIG_SETMASK, set())  # child hung in the stream, never interrupted

    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
                            preexec_fn=as_from_a_terminal)
    lines = iter(proc.stderr.readline, "")
    assert any(line.strip() == "hanging" for line in lines)  # (anything logged before it is skipped)
    time.sleep(0.3)
    proc.send_signal(signal.SIGINT)
    time.sleep(0.5)
    assert proc.poll() is None  # the stream swallowed it
    proc.send_signal(signal.SIGINT)
    try:
        out, err = proc.communicate(timeout=10)
    except subprocess.TimeoutExpired:  # say where it hung (faulthandler's dump), then fail
        proc.send_signal(signal.SIGABRT)
        out, err = proc.communicate(timeout=10)
        pytest.fail(f"the second Ctrl-C did not end the process; its stderr:\n{err[-4000:]}")
    return proc, out, err


def test_a_second_ctrl_c_ends_a_solve_whose_stream_swallows_the_first() -> None:
    proc, out, err = ctrl_c_twice([sys.executable, "-m", "tamp", "solve", str(WALK), "--problem", "hang", "--json"])
    assert proc.returncode == 130
    doc = json.loads(out)
    assert doc["status"] == "interrupted" and "hanging() at " in doc["message"]


def test_off_the_main_thread_the_budget_still_stops_python_code() -> None:
    import threading
    import time

    def busy(x):
        while True:
            try:
                sum(range(100))
            except Exception:
                pass
        yield (x + 1,)

    from tamp import TampProblem

    problem = TampProblem.from_python((WALK / "domain.pddl").read_text(), (WALK / "stream.pddl").read_text(),
                                      [("Num", 0), ("At", 0)], ("At", 3),
                                      {"next": busy, "Bad": lambda x: False, "Len": lambda x, y: 1.0})
    found = []

    def run() -> None:
        began = time.perf_counter()
        found.append((solve(problem, max_time=2), time.perf_counter() - began))

    worker = threading.Thread(target=run)
    worker.start()
    worker.join(30)
    assert not worker.is_alive()
    s, took = found[0]
    assert s.status.value == "timeout" and took < 2 * 1.1 + 1
    assert s.stats["streams"]["next"]["errors"] == 1  # the call was stopped, as on the main thread


def test_outputs_are_checked_before_solving(tmp_path) -> None:
    folder = copy_blocks2d(tmp_path / "d")
    (tmp_path / "adir").mkdir()
    r = tamp("solve", str(folder), "--problem", "one", "--output", str(tmp_path / "adir"), "--json")
    assert r.returncode == 2 and "is a directory" in r.stderr and json.loads(r.stdout)["status"] == "error"
    r = tamp("solve", str(folder), "--problem", "one", "--output", str(tmp_path / "nowhere" / "x.json"))
    assert r.returncode == 2 and "does not exist" in r.stderr
    locked = tmp_path / "locked.json"
    locked.write_text("mine")
    locked.chmod(0o444)
    if not os.access(locked, os.W_OK):  # root may write anyway
        r = tamp("solve", str(folder), "--problem", "one", "--output", str(locked))
        assert r.returncode == 2 and "not writable" in r.stderr and locked.read_text() == "mine"


def test_batch_and_bench_outputs_in_a_missing_folder_are_refused_before_any_run(tmp_path) -> None:
    """``tamp batch --out`` and ``tamp bench --csv`` into a folder that does not exist: a clear
    message and exit 2 before solving (was an internal error after the first run, or after the
    whole bench)."""
    folder = copy_blocks2d(tmp_path / "d")
    r = tamp("batch", str(folder), "--problem", "one", "--seeds", "1", "--out", str(tmp_path / "nowhere" / "r.jsonl"), "-q")
    assert r.returncode == 2 and "does not exist" in r.stderr and "internal error" not in r.stderr, r.stderr
    assert "nowhere" in r.stderr and not (tmp_path / "nowhere").exists()
    r = tamp("bench", str(folder), "--problem", "one", "--seeds", "1", "--csv", str(tmp_path / "nowhere" / "b.csv"))
    assert r.returncode == 2 and "--csv" in r.stderr and "does not exist" in r.stderr, r.stderr
    assert "solved" not in r.stdout  # no table: nothing was run
    r = tamp("bench", str(folder), "--problem", "one", "--seeds", "1", "--csv", str(folder / "problem.py"))
    assert r.returncode == 2 and "refusing to write" in r.stderr and "problems =" in (folder / "problem.py").read_text()


def test_a_link_problem_py_makes_to_an_input_is_caught_after_it_ran(tmp_path) -> None:
    target = tmp_path / "out.json"
    folder = copy_blocks2d(tmp_path / "d", extra=f"\nimport os\nos.link(os.path.join(os.path.dirname(__file__), "
                                                   f"'domain.pddl'), {str(target)!r})\n")
    before = (folder / "domain.pddl").read_text()
    r = tamp("solve", str(folder), "--problem", "one", "--output", str(target))
    assert r.returncode == 2 and "one of the input files" in r.stderr
    assert (folder / "domain.pddl").read_text() == before


def test_a_stream_that_gives_nothing_for_an_object_is_named_when_no_plan_is_found(tmp_path) -> None:
    # a grasp sampler with no grasp of one block (as for an object wider than the hand opens)
    folder = copy_blocks2d(tmp_path, ("def sample_grasp(block):\n", "def sample_grasp(block):\n"
                                      "    if block == 'a':\n        return\n"))
    r = tamp("solve", str(folder), "--problem", "one", "--json", "--max-time", "20")
    out = json.loads(r.stdout)
    # poses are infinite, but no plan can pick 'a' whatever they give: proven (tamp/algorithms/proof.py)
    assert out["status"] == "unsolvable" and r.returncode == 1, out
    assert "streams that gave nothing at all: s-grasp('a')" in out["message"]
    assert out["stats"]["total_time"] < 10


def test_the_watchdog_names_tamps_own_code_when_that_is_what_holds_the_solve() -> None:
    """The watchdog reports the frame a solve is stuck in. Where the innermost frame is tamp's core
    (the lifted validator checking a plan, say), it says so and asks for a report; it once named
    the ``tamp`` console script, the outermost frame, as user code ignoring the budget. Where it
    is user code (a stream), that code is named, even when tamp's core called it."""
    import tamp
    from tamp.watchdog import user_frame

    core = Path(tamp.__file__).resolve().parent / "stuck_here.py"  # a frame whose code is tamp's own
    found: dict[str, str] = {}
    code = compile("def stuck():\n    found['where'] = user_frame(sys._getframe())\n", str(core), "exec")
    scope = {"found": found, "user_frame": user_frame, "sys": sys}
    exec(code, scope)
    scope["stuck"]()
    assert found["where"] == f"tamp's own stuck() at {core}:2 (a tamp bug: please report it)"

    def a_stream() -> str:
        return user_frame(sys._getframe())

    caller = compile("def call(f):\n    return f()\n", str(core), "exec")  # tamp's core calling user code
    exec(caller, scope)
    where = scope["call"](a_stream)
    assert where.startswith("a_stream() at ") and "test_hostile.py:" in where
