"""Budgets that hold against any stream through the Python API: in-process interruption that
escalates, and stream calls in a worker process that is killed (issue 13)."""
from __future__ import annotations

import os
import signal
import threading
import time
from pathlib import Path

import pytest

from tamp import TampProblem
from tamp.api import solve
from tamp.errors import StreamError
from tamp.loading import load

ROOT = Path(__file__).resolve().parents[2]
WALK = ROOT / "tests" / "data" / "batch_walk"
BLOCKS2D = ROOT / "domains" / "blocks2d"
HOLDS = 2 * 1.1 + 1  # --max-time 2 held within 10% + 1 s


def walk(sampler, goal: int = 3) -> TampProblem:
    return TampProblem.from_python((WALK / "domain.pddl").read_text(), (WALK / "stream.pddl").read_text(),
                                   [("Num", 0), ("At", 0)], ("At", goal),
                                   {"next": sampler, "Bad": lambda x: False, "Len": lambda x, y: 1.0})


def swallow_sleeps() -> None:
    while True:
        try:
            time.sleep(100)
        except BaseException:
            pass


def nested(x):
    while True:
        try:
            swallow_sleeps()
        except BaseException:
            pass
    yield (x + 1,)


def timed(problem: TampProblem, **options):
    began = time.perf_counter()
    s = solve(problem, **options)
    return s, time.perf_counter() - began


@pytest.mark.parametrize("which", ["hang", "nested"])
def test_on_the_main_thread_a_swallowing_stream_is_stopped_within_the_budget(which) -> None:
    problem = load(WALK, name="hang") if which == "hang" else walk(nested)
    s, took = timed(problem, max_time=2)
    assert s.status.value == "timeout" and took < HOLDS
    assert s.stats["streams"]["next"]["errors"] == s.stats["streams"]["next"]["timeouts"] == 1
    assert "next failed 1 of 1 call(s) (1 timed out)" in s.message
    # it ignored the first interruption: its later calls would run in a worker process
    assert s.stats["isolation"] == {"mode": "auto", "isolated": ["next"], "forks": 0}


def test_off_the_main_thread_a_stream_sleeping_in_c_is_stopped_within_the_budget() -> None:
    found = []
    thread = threading.Thread(target=lambda: found.append(timed(load(WALK, name="hang"), max_time=2)))
    thread.start()
    thread.join(30)
    assert not thread.is_alive()
    s, took = found[0]
    assert s.status.value == "timeout" and took < HOLDS
    assert s.stats["isolation"]["mode"] == "process" and s.stats["isolation"]["forks"] == 1


def test_a_stream_blocking_signals_is_killed_in_its_worker_and_the_solve_goes_on() -> None:
    def steps(x):  # a list, not a generator: its outputs are back in this process before any kill
        if x == 1:
            signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGALRM})
            while True:
                try:
                    time.sleep(100)
                except BaseException:
                    pass
        return [(x + 1,), (x + 2,)]

    s, took = timed(walk(steps, goal=4), max_time=20, stream_timeout=1, isolation="process", seed=0)
    assert s.solved and [str(a) for a in s.plan] == ["(step 0 2)", "(step 2 4)"]
    assert s.stats["streams"]["next"]["errors"] == 1  # next(1), killed after 1 s
    assert s.stats["isolation"]["forks"] == 2  # a new worker after the kill
    assert took < 10


def test_a_worker_that_dies_is_a_failed_call_named_and_the_next_call_has_a_new_worker(caplog) -> None:
    def steps(x):
        if x == 1:
            os._exit(3)
        return [(x + 1,), (x + 2,)]

    s = solve(walk(steps, goal=4), max_time=20, isolation="process", seed=0)
    assert s.solved and [str(a) for a in s.plan] == ["(step 0 2)", "(step 2 4)"]
    assert "stream 'next' raised WorkerDied: the worker process ended (exit code 3) during the call" in caplog.text
    assert s.stats["streams"]["next"]["errors"] == 1 and s.stats["isolation"]["forks"] == 2


def test_a_value_that_cannot_cross_to_the_worker_is_a_named_error() -> None:
    def steps(x):
        yield (lambda: None,)

    with pytest.raises(StreamError, match="stream 'next' runs in a worker process: its result cannot be sent back"):
        solve(walk(steps), max_time=20, isolation="process")


@pytest.mark.parametrize("name,seed", [("blocked", 0), ("blocked", 1), ("one", 2)])
def test_streams_in_a_worker_give_the_plans_of_streams_in_process(name, seed) -> None:
    plans = []
    for isolation in ("none", "process"):
        s = solve(load(BLOCKS2D, name=name, seed=seed), seed=seed, max_time=60, isolation=isolation)
        assert s.solved and s.stats["isolation"]["forks"] == (isolation == "process")
        plans.append(s.to_json()["plan"])
    assert plans[0] == plans[1]


def test_through_the_api_a_stream_no_interruption_reaches_is_named_in_the_log() -> None:
    import subprocess
    import sys

    script = ("from tamp.loading import load\nfrom tamp.api import solve\n"
              f"solve(load({str(WALK)!r}, name='masked'), max_time=1)\n")
    proc = subprocess.Popen([sys.executable, "-c", script], stderr=subprocess.PIPE, text=True)
    try:
        proc.wait(timeout=6)  # it cannot end: the stream blocks SIGALRM and swallows the rest
    except subprocess.TimeoutExpired:
        proc.kill()
    err = proc.communicate()[1]
    assert proc.returncode == -signal.SIGKILL
    assert "did not stop at its time budget (1s): hanging() at " in err and "isolation='process' would stop it" in err


@pytest.mark.parametrize("isolation", ["none", "process"])
def test_panda_solves_one_after_another_give_the_plans_of_solves_alone(isolation) -> None:
    """OMPL's generator is process-wide; each motion query reseeds it from its planner's seed and
    query number, so a solve does not continue the sequence of the solves before it."""
    import json
    import subprocess
    import sys

    kitchen = ROOT / "domains" / "panda_kitchen"

    def plan(seed: int):
        s = solve(load(kitchen, name="mug", seed=seed), seed=seed, max_time=60, isolation=isolation)
        assert s.solved, s.message
        return s.to_json()["plan"]

    script = ("import json, sys\nfrom tamp import load, solve\n"
              f"s = solve(load({str(kitchen)!r}, name='mug', seed=0), seed=0, max_time=60)\n"
              "json.dump(s.to_json()['plan'], sys.stdout)\n")
    alone = json.loads(subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                                      timeout=120, check=True).stdout)
    plan(1)
    assert plan(0) == alone


def test_through_the_api_a_second_ctrl_c_stops_a_stream_that_swallowed_the_first() -> None:
    import json
    import sys

    from tests.test_hostile import ctrl_c_twice

    script = ("import json\nfrom tamp.loading import load\nfrom tamp.api import solve\n"
              f"problem = load({str(WALK)!r}, name='hang')\n"
              "s = solve(problem)\n"
              "print(json.dumps({'status': s.status.value, 'message': s.message}))\n")
    proc, out, err = ctrl_c_twice([sys.executable, "-c", script])
    assert proc.returncode == 0, err  # solve() returned, and the script went on
    assert json.loads(out)["status"] == "interrupted"


def test_the_worker_carries_large_values_ends_late_calls_and_forks_again() -> None:
    import numpy as np

    from tamp.algorithms.interrupt import StreamTimeout
    from tamp.algorithms.isolation import Worker

    def count(n):
        yield from range(n)

    worker = Worker({"big": lambda n: np.arange(n, dtype=float), "sleep": time.sleep, "count": count})
    try:
        value = worker.call("big", [1_000_000], {})  # 8 MB, more than a pipe holds at once
        assert value.shape == (1_000_000,) and value[-1] == 999_999.0
        numbers = worker.call("count", [3], {})
        assert next(numbers) == 0
        worker.deadline = time.perf_counter() + 0.5
        began = time.perf_counter()
        with pytest.raises(StreamTimeout):
            worker.call("sleep", [100], {})
        assert time.perf_counter() - began < 1.0 and worker.pid == 0  # killed
        assert list(numbers) == []  # its generator died with it
        worker.deadline = float("inf")
        assert worker.call("big", [3], {}).tolist() == [0.0, 1.0, 2.0] and worker.forks == 2
    finally:
        worker.close()


def test_a_generator_started_before_its_stream_was_isolated_stays_limited_in_process() -> None:
    from tamp.algorithms.runtime import StreamRuntime

    def steps(x):
        yield (x + 1,)
        swallow_sleeps()
        yield (x + 2,)

    runtime = StreamRuntime(walk(steps), stream_timeout=0.5)
    try:
        inst = runtime.get_instance(next(d for d in runtime.decls if d.name == "next"), (runtime.table.name(0),))
        runtime.call(inst)  # started in this process: one output
        runtime.isolation.ignored_interruption("next", 2)  # as if another instance had ignored one
        began = time.perf_counter()
        runtime.call(inst)  # resumes here: under this process's limit, not the worker's
        assert time.perf_counter() - began < 1.5
        assert runtime.stats["next"].timeouts == 1 and runtime.isolation.stats()["forks"] == 0
    finally:
        runtime.close()
