"""problem.py contents mixing the faults users make (and the hostile ones): every run ends with a
documented exit code, one JSON object on stdout, and no traceback."""
from __future__ import annotations

import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

ROOT = Path(__file__).resolve().parents[2]
WALK = ROOT / "tests" / "data" / "batch_walk"

MODULE_FAULTS = [
    "", "print('noise from problem.py')", "import sys; sys.exit(0)", "import sys; sys.exit('bye')",
    "raise ValueError('bad module')", "class Boom(BaseException): pass\nraise Boom()", "import os; os.chdir('/')",
]
SAMPLERS = [
    "    yield (x + 1,)",
    "    print('noise from a stream'); yield (x + 1,)",
    "    yield (x + 1, x + 2)",                      # wrong arity
    "    yield None\n    yield (x + 1,)",
    "    return 5",                                  # not an iterable
    "    yield ({'a': 1},)",                         # unhashable
    "    yield (float('nan'),)",
    "    raise RuntimeError('sampler broke')\n    yield (x,)",
    "    import sys; sys.exit(4)\n    yield (x,)",
    "    class Boom(BaseException): pass\n    raise Boom()\n    yield (x,)",
    "    raise GeneratorExit\n    yield (x,)",
    "    import time; time.sleep(0.3); yield (x + 1,)",
    "    yield ('#0',)",                             # a name tamp keeps for itself
    "    while True:\n        try:\n            __import__('time').sleep(100)\n        except BaseException:\n"
    "            pass\n    yield (x,)",                # swallows every interruption
    "    import signal; signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGALRM})\n"
    "    while True:\n        try:\n            __import__('time').sleep(100)\n        except BaseException:\n"
    "            pass\n    yield (x,)",                # and blocks the alarm first
]
ISOLATION = ["auto", "process"]
TESTS = ["x % 5 == 4", "'False'", "float('nan')", "None", "__import__('numpy').bool_(False)",
         "__import__('numpy').array([1, 0])", "1 / 0"]
COSTS = ["float(y - x) ** 2", "-5", "'cheap'", "None", "float('inf')", "__import__('numpy').array([1.0, 2.0])"]
INITS = ["[('Num', 0), ('At', 0)]", "[('Num', 0), ('At', 0), ('Nope', 1)]", "[('Num',), ('At', 0)]",
         "'not a list'", "[('Num', 0), ('At', 0), ('=', ('Len', 0, 1), -1)]"]
GOALS = ["('At', 3)", "('At', 'q')", "('and', ('At', 3), ('Num', 3))", "('forall', ('?x',), ('At', '?x'))",
         "('At',)", "('bogus', 3)", "None"]
HOOKS = ["", "def check(plan):\n    raise KeyError('check broke')",
         "def statistics():\n    return 5", "def statistics():\n    raise ValueError('stats broke')"]


def problem_source(module: str, sampler: str, test: str, cost: str, init: str, goal: str, hook: str) -> str:
    return "\n".join([
        module, "",
        "def next_number(x):", sampler, "",
        "def bad(x):", f"    return {test}", "",
        "def length(x, y):", f"    return {cost}", "",
        f"init = {init}", f"goal = {goal}",
        "streams = {'next': next_number, 'Bad': bad, 'Len': length}", "", hook, ""])


@settings(max_examples=40, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(st.sampled_from(MODULE_FAULTS), st.sampled_from(SAMPLERS), st.sampled_from(TESTS), st.sampled_from(COSTS),
       st.sampled_from(INITS), st.sampled_from(GOALS), st.sampled_from(HOOKS), st.sampled_from(ISOLATION))
def test_any_mix_of_faults_ends_cleanly(tmp_path_factory, module, sampler, test, cost, init, goal, hook,
                                        isolation) -> None:
    folder = tmp_path_factory.mktemp("fuzz")
    for name in ("domain.pddl", "stream.pddl"):
        shutil.copy(WALK / name, folder / name)
    (folder / "problem.py").write_text(problem_source(module, sampler, test, cost, init, goal, hook))
    began = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "tamp", "solve", str(folder), "--json", "--max-time", "3",
                        "--output", "out.json", "--isolation", isolation], capture_output=True, text=True, timeout=60, cwd=folder)
    took = time.perf_counter() - began
    assert r.returncode in (0, 1, 2, 3, 4), (r.returncode, r.stderr[-2000:])
    assert took < 3 * 1.1 + 1 + 1.5, took  # the budget's 10% + 1 s, and the process's start and load
    assert "Traceback" not in r.stderr, r.stderr[-2000:]
    doc = json.loads(r.stdout)  # exactly one JSON object, whatever the user's code printed
    assert doc["status"] in ("solved", "unsolvable", "timeout", "failed", "error")
    assert (folder / "domain.pddl").read_text() == (WALK / "domain.pddl").read_text()  # inputs untouched
